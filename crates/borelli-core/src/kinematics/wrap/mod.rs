//! Muscle wrapping: the path of a muscle over smooth surfaces fixed on bodies (OpenSim's
//! `WrapObject`s; Delp et al. 2007, *IEEE Trans. Biomed. Eng.* 54(11); Garner & Pandy 2000,
//! *Comput. Methods Biomech. Biomed. Eng.* 3(1)).
//!
//! Two levels, both pure and allocation-free:
//!
//! - [`wrap_segment`] wraps one straight segment `p → s` over one surface, in the surface frame:
//!   a wrap happens when the straight segment would pass through the surface (and the
//!   [`Quadrant`] allows it); the result is the two tangent points and the length over the surface
//!   between them. The shapes follow OpenSim's conventions, each in its own file with the
//!   equations: `sphere.rs` (great circle), `cylinder.rs` (helix, straight on the unrolled
//!   cylinder, finite length), `ellipsoid.rs` (OpenSim's `hybrid` wrapping plane, the section arc)
//!   and `torus.rs` (threading the ring, over the tube).
//! - [`wrap_path`] applies several surfaces in order to a polyline of path points in ground, as
//!   OpenSim's `GeometryPath::applyWrapObjects` does.
//!
//! A path point inside a surface gives no wrap over it (OpenSim's `insideRadius`), as does a
//! segment whose straight line only touches it.

mod cylinder;
mod ellipsoid;
mod sphere;
mod torus;

use crate::model::{Quadrant, WrapShape};
use crate::spatial::{Transform, Vec3};

/// The shortest path from p to s over one surface, all in the surface frame (over an ellipsoid,
/// the shortest path within OpenSim's wrapping plane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrapping {
    /// Where the straight piece from `p` touches the surface (tangent point), m.
    pub first_tangent: Vec3,
    /// Where the straight piece to `s` leaves the surface (tangent point), m.
    pub last_tangent: Vec3,
    /// Length of the path over the surface from `first_tangent` to `last_tangent`, m.
    pub arc_length: f64,
}

impl Wrapping {
    /// Length of the whole wrapped path from `p` to `s`: both straight pieces plus the arc, m.
    pub fn path_length(&self, p: &Vec3, s: &Vec3) -> f64 {
        (self.first_tangent - p).norm() + self.arc_length + (s - self.last_tangent).norm()
    }
}

/// What wrapping one segment over one surface gives, in OpenSim's terms (`WrapObject::WrapAction`):
/// a wrap the segment must take because its straight line passes through the surface, a wrap that
/// the quadrant asks for although the line misses the surface (the path then takes, among such
/// segments, the one whose length grows least), no wrap, or no wrap because an end point is inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Outcome {
    NoWrap,
    Inside,
    Wrapped(Wrapping),
    Mandatory(Wrapping),
}

impl Outcome {
    fn wrapping(&self) -> Option<Wrapping> {
        match *self {
            Outcome::Wrapped(w) | Outcome::Mandatory(w) => Some(w),
            Outcome::NoWrap | Outcome::Inside => None,
        }
    }
}

/// Wraps the straight segment p→s over the surface if the straight line would pass through it
/// (and the quadrant allows); None when the straight segment is the path.
///
/// `p`, `s`: the segment's ends in the surface frame, m. Each shape's rules (which segments wrap,
/// which way round a quadrant sends them) are in its file's doc; ellipsoids use OpenSim's `hybrid`
/// method. Never returns NaN: non-finite input, a surface of zero or negative size, or a
/// degenerate configuration gives `None` (or, for iterations, the best path found).
///
/// ```
/// use borelli_core::kinematics::wrap::wrap_segment;
/// use borelli_core::model::{Quadrant, WrapShape};
/// use borelli_core::spatial::Vec3;
/// let (p, s) = (Vec3::new(-0.1, 0.01, 0.0), Vec3::new(0.1, 0.01, 0.0));
/// let w = wrap_segment(&WrapShape::Sphere { radius: 0.02 }, Quadrant::All, &p, &s).unwrap();
/// assert!(w.path_length(&p, &s) > (s - p).norm());
/// ```
pub fn wrap_segment(shape: &WrapShape, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Option<Wrapping> {
    classify(shape, quadrant, p, s).wrapping()
}

pub(crate) fn classify(shape: &WrapShape, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Outcome {
    let finite = p.iter().chain(s.iter()).all(|x| x.is_finite());
    if !finite {
        return Outcome::NoWrap;
    }
    match *shape {
        WrapShape::Sphere { radius } => sphere::wrap(radius, quadrant, p, s),
        WrapShape::Cylinder { radius, length } => cylinder::wrap(radius, length, quadrant, p, s),
        WrapShape::Ellipsoid { semi_axes } => ellipsoid::wrap(&semi_axes, quadrant, p, s),
        WrapShape::Torus {
            inner_radius,
            outer_radius,
        } => torus::wrap(inner_radius, outer_radius, quadrant, p, s),
    }
}

/// The axis and sign (+1 or −1) a quadrant restricts, or None for [`Quadrant::All`] (and for an
/// axis index beyond Z, which restricts nothing).
pub(crate) fn side(quadrant: Quadrant) -> Option<(usize, f64)> {
    match quadrant {
        Quadrant::Positive(k) if k < 3 => Some((k, 1.0)),
        Quadrant::Negative(k) if k < 3 => Some((k, -1.0)),
        _ => None,
    }
}

/// Whether `x` is on the side of the surface a quadrant allows, with OpenSim's convention that a
/// coordinate of exactly 0 counts as positive (`DSIGN`). Always true for [`Quadrant::All`].
pub(crate) fn on_allowed_side(quadrant: Quadrant, x: &Vec3) -> bool {
    match side(quadrant) {
        None => true,
        Some((k, sign)) => (x[k] >= 0.0) == (sign > 0.0),
    }
}

/// `x > 0`, false for NaN: the guard on sizes that rejects both.
pub(crate) fn positive(x: f64) -> bool {
    x > 0.0
}

/// A wrap surface placed in ground for one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct PlacedWrap<'a> {
    /// The surface's shape.
    pub shape: &'a WrapShape,
    /// The side the path may wrap over.
    pub quadrant: Quadrant,
    /// Surface frame in ground.
    pub pose: Transform,
    /// The path points this wrap may act between: 0-based, inclusive, into `points`; `None` for the
    /// whole path (OpenSim's `range`, which is 1-based, with `-1 -1` for the whole path).
    pub range: Option<[usize; 2]>,
}

/// One vertex of the wrapped path: an original path point, or a tangent point of wrap k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathVertex {
    /// The path point with this index into `points`.
    Point(usize),
    /// A tangent point of the wrap with this index into `wraps`, in ground, m. Two consecutive
    /// `Tangent`s of the same wrap bound the arc over that surface.
    Tangent { wrap: usize, position: Vec3 },
}

/// The wrapped path (buffers reused between calls: `clear`, never reallocate once sized).
#[derive(Debug, Clone, Default)]
pub struct WrappedPath {
    /// The path in order, from the first path point to the last.
    pub vertices: Vec<PathVertex>,
    /// Total length: straight pieces plus arcs, m.
    pub length: f64,
    /// Per wrap: the arc length over it in the current path (0 when it does not wrap), m.
    arcs: Vec<f64>,
    /// The order the wraps are applied in (OpenSim swaps the first two in one case).
    order: Vec<usize>,
    /// Per position in `order`: the last outcome of that wrap, for the swap rule.
    results: Vec<Kind>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    NoWrap,
    Inside,
    Wrapped,
    Mandatory,
}

impl WrappedPath {
    /// Buffers for paths of up to `points` path points and `wraps` wraps.
    pub fn with_capacity(points: usize, wraps: usize) -> Self {
        Self {
            vertices: Vec::with_capacity(points + 2 * wraps),
            length: 0.0,
            arcs: Vec::with_capacity(wraps),
            order: Vec::with_capacity(wraps),
            results: Vec::with_capacity(wraps),
        }
    }

    /// Ground position of a vertex.
    pub fn position(&self, points: &[Vec3], vertex: usize) -> Vec3 {
        match self.vertices[vertex] {
            PathVertex::Point(i) => points[i],
            PathVertex::Tangent { position, .. } => position,
        }
    }

    /// Arc length over wrap `k` in the last computed path (0 when the path does not touch it), m.
    pub fn arc_length(&self, wrap: usize) -> f64 {
        self.arcs.get(wrap).copied().unwrap_or(0.0)
    }
}

/// The tolerance on the change of the path length between two passes over the wraps that ends
/// the passes, m (OpenSim's `GeometryPath::applyWrapObjects`).
const PASS_TOLERANCE: f64 = 0.0005;
/// At most this many passes when a path has two or more wraps (OpenSim's value).
const MAX_PASSES: usize = 8;

/// Applies the wraps in order to the polyline through `points` (ground), as OpenSim's
/// GeometryPath::applyWrapObjects does: each wrap acts on the segments within its range of the
/// path as it stands after the earlier wraps; total length = straight pieces + arcs.
///
/// For each wrap in turn its old tangent points are removed, then every segment of the current path
/// within its range (except an arc of the same wrap) is tried with [`wrap_segment`]: the first
/// segment whose straight line passes through the surface is taken; failing that, of the segments
/// the quadrant asks to wrap, the one whose length grows least. Its two tangent points are
/// inserted. With two or more wraps this pass repeats, each wrap seeing the others' tangent points,
/// until the length changes by less than 0.5 mm (at most 8 passes); when after the first pass the
/// first wrap did not wrap and the second had a point inside it, the two swap order. A range that
/// does not fit `points` is clipped to it. `out` must have been made by
/// [`WrappedPath::with_capacity`] with at least `points.len()` and `wraps.len()` to stay
/// allocation-free.
pub fn wrap_path(points: &[Vec3], wraps: &[PlacedWrap], out: &mut WrappedPath) {
    out.vertices.clear();
    out.vertices
        .extend((0..points.len()).map(PathVertex::Point));
    out.arcs.clear();
    out.arcs.resize(wraps.len(), 0.0);
    out.order.clear();
    out.order.extend(0..wraps.len());
    out.results.clear();
    out.results.resize(wraps.len(), Kind::NoWrap);
    out.length = path_length(points, out);
    if wraps.is_empty() || points.len() < 2 {
        return;
    }
    let passes = if wraps.len() < 2 { 1 } else { MAX_PASSES };
    let mut last_length = f64::INFINITY;
    for pass in 0..passes {
        for slot in 0..wraps.len() {
            let k = out.order[slot];
            out.results[slot] = apply_one(points, wraps, k, out);
        }
        out.length = path_length(points, out);
        if (out.length - last_length).abs() < PASS_TOLERANCE {
            break;
        }
        last_length = out.length;
        if pass == 0
            && wraps.len() > 1
            && out.results[0] == Kind::NoWrap
            && out.results[1] == Kind::Inside
        {
            out.order.swap(0, 1);
            remove_tangents(out, 0);
        }
    }
}

/// One wrap's turn in a pass: takes its old tangent points out, tries the segments in its range
/// and inserts the best wrap. Returns the outcome of the last segment tried (OpenSim's `result`).
fn apply_one(points: &[Vec3], wraps: &[PlacedWrap], k: usize, out: &mut WrappedPath) -> Kind {
    remove_tangents(out, k);
    let wrap = &wraps[k];
    let last_point = points.len() - 1;
    let [first, last] = match wrap.range {
        Some([a, b]) => [a.min(last_point), b.min(last_point)],
        None => [0, last_point],
    };
    let start = out
        .vertices
        .iter()
        .position(|v| *v == PathVertex::Point(first));
    let end = out
        .vertices
        .iter()
        .position(|v| *v == PathVertex::Point(last));
    let (Some(start), Some(end)) = (start, end) else {
        return Kind::NoWrap;
    };
    let mut kind = Kind::NoWrap;
    let mut best: Option<(usize, Wrapping)> = None;
    let mut least_change = f64::INFINITY;
    for a in start..end {
        let (va, vb) = (out.vertices[a], out.vertices[a + 1]);
        if let (PathVertex::Tangent { wrap: wa, .. }, PathVertex::Tangent { wrap: wb, .. }) =
            (va, vb)
        {
            if wa == wb {
                continue;
            }
        }
        let pa = out.position(points, a);
        let pb = out.position(points, a + 1);
        let local_a = wrap.pose.inverse_transform_point(&pa);
        let local_b = wrap.pose.inverse_transform_point(&pb);
        match classify(wrap.shape, wrap.quadrant, &local_a, &local_b) {
            Outcome::Mandatory(w) => {
                kind = Kind::Mandatory;
                best = Some((a, w));
                break;
            }
            Outcome::Wrapped(w) => {
                kind = Kind::Wrapped;
                let change = w.path_length(&local_a, &local_b) - (local_b - local_a).norm();
                if change < least_change {
                    least_change = change;
                    best = Some((a, w));
                }
            }
            Outcome::Inside => kind = Kind::Inside,
            Outcome::NoWrap => kind = Kind::NoWrap,
        }
    }
    if let Some((a, w)) = best {
        let t1 = wrap.pose.transform_point(&w.first_tangent);
        let t2 = wrap.pose.transform_point(&w.last_tangent);
        out.vertices.insert(
            a + 1,
            PathVertex::Tangent {
                wrap: k,
                position: t1,
            },
        );
        out.vertices.insert(
            a + 2,
            PathVertex::Tangent {
                wrap: k,
                position: t2,
            },
        );
        out.arcs[k] = w.arc_length;
    }
    kind
}

fn remove_tangents(out: &mut WrappedPath, k: usize) {
    let found = out
        .vertices
        .iter()
        .position(|v| matches!(v, PathVertex::Tangent { wrap, .. } if *wrap == k));
    if let Some(i) = found {
        out.vertices.remove(i);
        out.vertices.remove(i);
    }
    out.arcs[k] = 0.0;
}

/// Straight pieces plus the arcs between two tangent points of the same wrap.
fn path_length(points: &[Vec3], out: &WrappedPath) -> f64 {
    let mut length = 0.0;
    for i in 1..out.vertices.len() {
        match (out.vertices[i - 1], out.vertices[i]) {
            (PathVertex::Tangent { wrap: a, .. }, PathVertex::Tangent { wrap: b, .. })
                if a == b =>
            {
                length += out.arcs[a];
            }
            _ => length += (out.position(points, i) - out.position(points, i - 1)).norm(),
        }
    }
    length
}

/// The point at `angle` from `e1` toward `e2` on the circle of `radius` about the origin in the
/// plane spanned by the orthonormal `e1`, `e2`.
pub(crate) fn in_plane(e1: &Vec3, e2: &Vec3, radius: f64, angle: f64) -> Vec3 {
    radius * (angle.cos() * e1 + angle.sin() * e2)
}

#[cfg(test)]
mod tests;
