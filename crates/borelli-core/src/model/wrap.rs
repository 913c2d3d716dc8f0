//! Wrap surfaces: smooth bodies a muscle path may curve over instead of running straight through
//! bone (Delp et al. 2007, *IEEE Trans. Biomed. Eng.* 54(11), OpenSim's `WrapObject`). A surface is
//! fixed on a body; a muscle opts in through a [`PathWrap`] naming it.

use super::{BodyId, WrapObjectId};
use crate::spatial::{Transform, Vec3};

/// The shape of a wrap surface in its own frame (origin at its centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WrapShape {
    /// A sphere of the given radius, m.
    Sphere { radius: f64 },
    /// A cylinder along the surface frame's Z axis, centred on the origin; radius and full length, m.
    Cylinder { radius: f64, length: f64 },
    /// An ellipsoid with the given semi-axes along X, Y and Z, m.
    Ellipsoid { semi_axes: Vec3 },
    /// A torus in the XY plane around Z: the tube's radius (`inner_radius`) and the distance from
    /// the centre to the tube's centre line (`outer_radius`), m.
    Torus {
        inner_radius: f64,
        outer_radius: f64,
    },
}

/// Which side of a surface a path may wrap over (OpenSim's `quadrant`): everywhere, or only where
/// the given surface-frame coordinate (0 = X, 1 = Y, 2 = Z) is positive or negative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quadrant {
    /// Any side.
    #[default]
    All,
    /// Only where the coordinate along this axis is ≥ 0.
    Positive(usize),
    /// Only where the coordinate along this axis is ≤ 0.
    Negative(usize),
}

impl Quadrant {
    /// The quadrant named `all`, `x`, `y`, `z` (optionally `+x` …) or `-x`, `-y`, `-z`, as OpenSim
    /// writes it (lower case); `None` for any other text.
    ///
    /// ```
    /// use borelli_core::model::Quadrant;
    /// assert_eq!(Quadrant::from_name("-y"), Some(Quadrant::Negative(1)));
    /// assert_eq!(Quadrant::from_name("all"), Some(Quadrant::All));
    /// assert_eq!(Quadrant::from_name("-all"), None);
    /// ```
    pub fn from_name(text: &str) -> Option<Quadrant> {
        if text == "all" {
            return Some(Quadrant::All);
        }
        let (negative, axis) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text.strip_prefix('+').unwrap_or(text)),
        };
        let axis = match axis {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return None,
        };
        Some(if negative {
            Quadrant::Negative(axis)
        } else {
            Quadrant::Positive(axis)
        })
    }
}

/// A wrap surface fixed on a body.
#[derive(Debug, Clone, PartialEq)]
pub struct WrapObject {
    /// Name, unique among wrap objects.
    pub name: String,
    /// The body it is fixed to.
    pub body: BodyId,
    /// Pose of the surface frame in the body frame.
    pub pose: Transform,
    /// Its shape.
    pub shape: WrapShape,
    /// The side the path may wrap over.
    pub quadrant: Quadrant,
}

/// How a path wraps over an ellipsoid (OpenSim's `PathWrap` `method`). Borelli computes every
/// ellipsoid wrap with OpenSim's `hybrid` method; the others are kept as the file names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WrapMethod {
    /// OpenSim's default: the wrapping plane through both ends, then a constrained search.
    #[default]
    Hybrid,
    /// OpenSim's `midpoint` method.
    Midpoint,
    /// OpenSim's `axial` method.
    Axial,
}

/// A muscle's wrap over a surface: which surface, over which of its path points, and how
/// (OpenSim's `PathWrap`).
#[derive(Debug, Clone, PartialEq)]
pub struct PathWrap {
    /// The surface.
    pub wrap_object: WrapObjectId,
    /// The path points the wrap acts between, 0-based and inclusive into
    /// [`super::Muscle::path`] (conditional points included; at a pose the wrap acts from the
    /// first active point at or after the start to the last active point at or before the end,
    /// as OpenSim's `GeometryPath::applyWrapObjects`); `None` for the whole path.
    pub range: Option<[usize; 2]>,
    /// The ellipsoid method the file asks for.
    pub method: WrapMethod,
}

/// At most this many wraps per muscle (the path's wraps are placed on the stack for each
/// evaluation, so that evaluating allocates nothing).
pub const MAX_PATH_WRAPS: usize = 8;
