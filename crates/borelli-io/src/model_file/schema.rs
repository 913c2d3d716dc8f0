//! The serde form of a Borelli model file (`*.toml`), field by field as a user writes it.
//!
//! Units are SI (m, kg, kg·m², m/s²) except where a field's name ends in `_deg`: the file is a
//! boundary, and angles a person types are in degrees. Values of custom-joint functions stay in SI
//! (rad or m) because they map coordinate values to axis values inside the mechanics.
//! `models/README.md` documents the same schema for users, with an example of every field.

use std::fmt;

use borelli_core::model::CoordinateFunction;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use toml::Spanned;

/// A whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The model's name.
    pub name: String,
    /// Gravity in the ground frame, m/s²; default `[0, -9.81, 0]` (+Y superior).
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// The rigid segments (not `ground`, which every model has).
    #[serde(default)]
    pub bodies: Vec<Spanned<BodyEntry>>,
    /// The joints, each connecting a child body to its parent.
    #[serde(default)]
    pub joints: Vec<Spanned<JointEntry>>,
    /// Named points fixed on bodies: landmarks, markers, muscle attachments.
    #[serde(default)]
    pub points: Vec<Spanned<PointEntry>>,
    /// Muscles as paths through named points, wrapping over surfaces.
    #[serde(default)]
    pub muscles: Vec<Spanned<MuscleEntry>>,
    /// Wrap surfaces fixed on bodies, which muscle paths may wrap over.
    #[serde(default)]
    pub wrap_surfaces: Vec<Spanned<WrapSurfaceEntry>>,
    /// Coordinates that follow other coordinates.
    #[serde(default)]
    pub couplers: Vec<Spanned<CouplerEntry>>,
}

/// One `[[couplers]]` entry: `dependent = function(independent)`, OpenSim's
/// `CoordinateCouplerConstraint` (SI to SI, as custom-joint functions).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplerEntry {
    /// Unique name among couplers.
    pub name: String,
    /// The coordinate that follows.
    pub dependent: String,
    /// The coordinate it follows.
    pub independent: String,
    /// The function, rad or m in and out.
    pub function: CoordinateFunction,
}

/// One `[[bodies]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyEntry {
    /// Unique name.
    pub name: String,
    /// Mass, kg (≥ 0).
    pub mass: f64,
    /// Centre of mass in the body frame, m; default the body origin.
    #[serde(default)]
    pub centre_of_mass: [f64; 3],
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia: InertiaEntry,
}

/// An inertia tensor about the centre of mass, kg·m²: either the principal moments
/// `[xx, yy, zz]` along the body axes, or a table `{ xx, yy, zz, xy, xz, yz }` of tensor entries
/// (products default to 0; `xy` is the tensor's entry `I[0][1] = −∫xy dm`, as OpenSim's `inertia_xy`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InertiaEntry {
    /// Principal moments along the body axes.
    Principal([f64; 3]),
    /// Full symmetric tensor.
    Tensor(InertiaTensor),
}

/// The six independent entries of a symmetric inertia tensor, kg·m².
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaTensor {
    /// `I[0][0]`.
    pub xx: f64,
    /// `I[1][1]`.
    pub yy: f64,
    /// `I[2][2]`.
    pub zz: f64,
    /// `I[0][1] = I[1][0]`.
    #[serde(default)]
    pub xy: f64,
    /// `I[0][2] = I[2][0]`.
    #[serde(default)]
    pub xz: f64,
    /// `I[1][2] = I[2][1]`.
    #[serde(default)]
    pub yz: f64,
}

impl<'de> Deserialize<'de> for InertiaEntry {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct InertiaVisitor;
        impl<'de> Visitor<'de> for InertiaVisitor {
            type Value = InertiaEntry;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "principal moments [xx, yy, zz] or a table { xx, yy, zz, xy, xz, yz }, kg·m²",
                )
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                <[f64; 3]>::deserialize(de::value::SeqAccessDeserializer::new(seq))
                    .map(InertiaEntry::Principal)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                InertiaTensor::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(InertiaEntry::Tensor)
            }
        }
        deserializer.deserialize_any(InertiaVisitor)
    }
}

/// The kinds of joint a file can name in `type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// No relative motion (0 coordinates).
    Weld,
    /// Hinge about `axis` (1 rotational coordinate).
    Revolute,
    /// Slider along `axis` (1 translational coordinate).
    Prismatic,
    /// Two rotations about `axes[0]` then `axes[1]` (2 rotational coordinates).
    Universal,
    /// Three body-fixed rotations about `axes` (3 rotational coordinates).
    Gimbal,
    /// Ball and socket by quaternion (3 rotational velocity coordinates).
    Spherical,
    /// Rotation about Z and translations along X and Y (coordinates rz, tx, ty).
    Planar,
    /// Six-dof floating joint (coordinates tx, ty, tz, then rotations wx, wy, wz).
    Free,
    /// OpenSim's custom joint: `rotations` and `translations` driven by functions of its coordinates.
    Custom,
}

/// One `[[joints]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointEntry {
    /// Unique name.
    pub name: String,
    /// The kind of joint.
    #[serde(rename = "type")]
    pub joint_type: JointType,
    /// Parent body name (`ground` for a root).
    pub parent: String,
    /// Child body name: the body this joint moves.
    pub child: String,
    /// Revolute and prismatic joints: the axis in the joint frame (need not be unit).
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
    /// Universal (2) and gimbal (3) joints: the rotation axes in order, body-fixed.
    #[serde(default)]
    pub axes: Option<Vec<[f64; 3]>>,
    /// Origin of the joint frame in the parent body frame, m; default `[0, 0, 0]`.
    #[serde(default)]
    pub location_in_parent: [f64; 3],
    /// Orientation of the joint frame in the parent body frame: body-fixed X-Y-Z angles, degrees
    /// (`R = Rx(a)·Ry(b)·Rz(c)`, OpenSim's convention); default `[0, 0, 0]`.
    #[serde(default)]
    pub orientation_in_parent_deg: [f64; 3],
    /// Origin of the joint's child-side frame in the child body frame, m; default `[0, 0, 0]`.
    #[serde(default)]
    pub location_in_child: [f64; 3],
    /// Orientation of the joint's child-side frame in the child body frame, body-fixed X-Y-Z,
    /// degrees; default `[0, 0, 0]`.
    #[serde(default)]
    pub orientation_in_child_deg: [f64; 3],
    /// One per degree of freedom, in the joint's order; when omitted (not for custom joints), they
    /// are unbounded and named after the joint (`hip`, `hip_1`, `hip_rz`, ...).
    #[serde(default)]
    pub coordinates: Vec<Spanned<CoordinateEntry>>,
    /// Custom joints: up to three rotation axes, applied in order; missing ones are held at zero.
    #[serde(default)]
    pub rotations: Option<Vec<TransformAxisEntry>>,
    /// Custom joints: up to three translation axes; missing ones are held at zero.
    #[serde(default)]
    pub translations: Option<Vec<TransformAxisEntry>>,
}

/// One `[[joints.coordinates]]` entry. Rotational coordinates take `range_deg` and `default_deg`
/// (degrees); translational ones `range` and `default` (m).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateEntry {
    /// Unique name among all coordinates of the model.
    pub name: String,
    /// Rotational: `[min, max]`, degrees; omitted = unbounded.
    #[serde(default)]
    pub range_deg: Option<[f64; 2]>,
    /// Rotational: value in the default pose, degrees; default 0 (or the nearer range end).
    #[serde(default)]
    pub default_deg: Option<f64>,
    /// Translational: `[min, max]`, m; omitted = unbounded.
    #[serde(default)]
    pub range: Option<[f64; 2]>,
    /// Translational: value in the default pose, m; default 0 (or the nearer range end).
    #[serde(default)]
    pub default: Option<f64>,
    /// Held at its default value by inverse kinematics; default `false`.
    #[serde(default)]
    pub locked: bool,
}

/// One axis of a custom joint: `{ axis = [...], coordinates = ["knee_angle"], function = {...} }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformAxisEntry {
    /// Direction in the joint frame (need not be unit).
    pub axis: [f64; 3],
    /// Names of the joint's coordinates the function reads, in order; default none.
    #[serde(default)]
    pub coordinates: Vec<String>,
    /// The function from those coordinates (rad or m) to the axis value (rad for rotations, m for
    /// translations); default the identity when one coordinate is listed, zero when none is.
    #[serde(default)]
    pub function: Option<CoordinateFunction>,
}

/// What a point is for, as the file names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKindEntry {
    /// An end-effector or anatomical landmark.
    Landmark,
    /// A motion-capture marker.
    Marker,
    /// A muscle origin, via point or insertion.
    MuscleAttachment,
}

/// One `[[points]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointEntry {
    /// Unique name.
    pub name: String,
    /// The body it is fixed to.
    pub body: String,
    /// Location in the body frame, m.
    pub location: [f64; 3],
    /// What it is for.
    pub kind: PointKindEntry,
}

/// One `[[muscles]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleEntry {
    /// Unique name.
    pub name: String,
    /// Point names from origin to insertion (at least two).
    pub path: Vec<String>,
    /// Physiological cross-sectional area, cm² (the file is a boundary; stored in m²).
    #[serde(default)]
    pub pcsa_cm2: Option<f64>,
    /// Maximum isometric fibre force F₀, N, instead of a PCSA.
    #[serde(default)]
    pub max_isometric_force: Option<f64>,
    /// Pennation angle at optimal fibre length, degrees.
    #[serde(default)]
    pub pennation_deg: Option<f64>,
    /// Path points that take part only while a coordinate lies in a range.
    #[serde(default)]
    pub conditional: Vec<ConditionalEntry>,
    /// Path points whose location moves with coordinates.
    #[serde(default)]
    pub moving: Vec<MovingEntry>,
    /// Wrap surfaces the path wraps over, in order.
    #[serde(default)]
    pub wraps: Vec<WrapEntry>,
    /// The Hill-type description a forward simulation drives it with.
    #[serde(default)]
    pub physiology: Option<Spanned<PhysiologyEntry>>,
}

/// A `[muscles.physiology]` table: the muscle's Hill-type parameters (Zajac 1989), its normalized
/// curves, its tendon and its excitation-to-activation dynamics (NotesBook chapter 3).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysiologyEntry {
    /// Maximum isometric fibre force F₀, N.
    pub max_isometric_force: f64,
    /// Optimal fibre length l_M0, m.
    pub optimal_fibre_length: f64,
    /// Tendon slack length l_s, m.
    pub tendon_slack_length: f64,
    /// Pennation angle α₀ at optimal fibre length, degrees; default 0.
    #[serde(default)]
    pub pennation_at_optimum_deg: f64,
    /// Maximum contraction velocity, optimal fibre lengths per second; default 10.
    #[serde(default = "default_max_contraction_velocity")]
    pub max_contraction_velocity: f64,
    /// `rigid` or `compliant`.
    pub tendon: TendonEntry,
    /// The curve set and its parameters; absent when the source's curves are not Borelli's (a
    /// simulation then needs a set chosen for it).
    #[serde(default)]
    pub curves: Option<CurvesEntry>,
    /// The activation law and its time constants; absent when the source's law is not Borelli's.
    #[serde(default)]
    pub activation: Option<ActivationEntry>,
}

fn default_max_contraction_velocity() -> f64 {
    10.0
}

/// How a muscle's tendon is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TendonEntry {
    /// Inextensible: the fibre length follows the path.
    Rigid,
    /// Elastic: the fibre length is a state, with the tendon's force–strain curve.
    Compliant,
}

/// `curves = { type = "thelen2003", ... }` or `{ type = "degroote2016", ... }`: a published set,
/// each parameter defaulting to the published value.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum CurvesEntry {
    /// Thelen (2003), OpenSim's `Thelen2003Muscle`.
    #[serde(rename = "thelen2003")]
    Thelen2003 {
        /// Active force–length width γ; default 0.45.
        active_shape: Option<f64>,
        /// Passive exponential shape factor k_PE; default 4.
        passive_shape: Option<f64>,
        /// Fibre strain at which the passive force is F₀; default 0.6.
        passive_strain_at_one_norm_force: Option<f64>,
        /// Tendon strain at which the tendon force is F₀; default 0.04.
        tendon_strain_at_one_norm_force: Option<f64>,
        /// Force–velocity curvature A_f; default 0.25.
        force_velocity_curvature: Option<f64>,
        /// Eccentric force plateau, units of F₀; default 1.4.
        lengthening_plateau: Option<f64>,
    },
    /// De Groote et al. (2016), OpenSim's `DeGrooteFregly2016Muscle`.
    #[serde(rename = "degroote2016")]
    DeGroote2016 {
        /// Fibre strain at which the passive force reaches F₀; default 0.6.
        passive_strain_at_one_norm_force: Option<f64>,
        /// Tendon strain at which the tendon force is F₀; default 0.049.
        tendon_strain_at_one_norm_force: Option<f64>,
    },
}

/// `activation = { law = "thelen2003", activation_time_constant, deactivation_time_constant }`,
/// `{ law = "degroote2016", ..., tanh_steepness }` or `{ law = "linear", time_constant }`, s; the
/// time constants default to the law's published ones (linear: required).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "law", deny_unknown_fields)]
pub enum ActivationEntry {
    /// Thelen 2003: τ_act default 0.015 s, τ_deact 0.05 s.
    #[serde(rename = "thelen2003")]
    Thelen2003 {
        /// τ_act, s.
        activation_time_constant: Option<f64>,
        /// τ_deact, s.
        deactivation_time_constant: Option<f64>,
    },
    /// De Groote 2016: τ_act default 0.015 s, τ_deact 0.06 s, tanh steepness 10.
    #[serde(rename = "degroote2016")]
    DeGroote2016 {
        /// τ_act, s.
        activation_time_constant: Option<f64>,
        /// τ_deact, s.
        deactivation_time_constant: Option<f64>,
        /// The steepness b of the tanh blend, dimensionless.
        tanh_steepness: Option<f64>,
    },
    /// `da/dt = (u − a)/τ`.
    #[serde(rename = "linear")]
    Linear {
        /// τ, s.
        time_constant: f64,
    },
}

/// One `[[muscles.conditional]]` entry: `point` takes part while `coordinate` lies in the range,
/// given in degrees for a rotational coordinate (`range_deg`) or metres (`range`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionalEntry {
    /// A point of the muscle's path.
    pub point: String,
    /// The coordinate that switches it.
    pub coordinate: String,
    /// `[min, max]`, degrees, for a rotational coordinate.
    #[serde(default)]
    pub range_deg: Option<[f64; 2]>,
    /// `[min, max]`, m, for a translational coordinate.
    #[serde(default)]
    pub range: Option<[f64; 2]>,
}

/// One `[[muscles.moving]]` entry: `point`'s x, y and z in its body frame as functions of
/// coordinates (SI to SI, as custom-joint functions); a component left out keeps the point's
/// `location`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingEntry {
    /// A point of the muscle's path.
    pub point: String,
    /// x, m.
    #[serde(default)]
    pub x: Option<LocationEntry>,
    /// y, m.
    #[serde(default)]
    pub y: Option<LocationEntry>,
    /// z, m.
    #[serde(default)]
    pub z: Option<LocationEntry>,
}

/// One component of a moving point's location: a function of one coordinate (or a constant).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocationEntry {
    /// The coordinate the function reads; none for a constant.
    #[serde(default)]
    pub coordinate: Option<String>,
    /// The function, m.
    pub function: CoordinateFunction,
}

/// One wrap of a muscle's path: over `surface`, between the path's `points` (1-based positions
/// in `path`, first and last; the whole path when absent), by `method` (`hybrid`, `midpoint` or
/// `axial`; default `hybrid`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapEntry {
    /// A `[[wrap_surfaces]]` name.
    pub surface: String,
    /// `[first, last]`, 1-based positions in the muscle's `path`.
    #[serde(default)]
    pub points: Option<[usize; 2]>,
    /// The ellipsoid method.
    #[serde(default)]
    pub method: Option<String>,
}

/// One `[[wrap_surfaces]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapSurfaceEntry {
    /// Unique name among wrap surfaces.
    pub name: String,
    /// The body it is fixed to (`ground` allowed).
    pub body: String,
    /// `{ type = "sphere", radius }`, `{ type = "cylinder", radius, length }` (axis along its Z),
    /// `{ type = "ellipsoid", semi_axes = [a, b, c] }` or `{ type = "torus", inner_radius,
    /// outer_radius }`, m.
    pub shape: ShapeEntry,
    /// Centre in the body frame, m.
    #[serde(default)]
    pub location: [f64; 3],
    /// Body-fixed X-Y-Z angles of its frame in the body frame, degrees.
    #[serde(default)]
    pub orientation_deg: [f64; 3],
    /// `all` (default), `x`, `-x`, `y`, `-y`, `z` or `-z`: the side the path may wrap over.
    #[serde(default)]
    pub quadrant: Option<String>,
}

/// A wrap surface's shape, m.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeEntry {
    /// A sphere.
    Sphere { radius: f64 },
    /// A cylinder along its Z axis.
    Cylinder { radius: f64, length: f64 },
    /// An ellipsoid with these semi-axes.
    Ellipsoid { semi_axes: [f64; 3] },
    /// A torus around its Z axis.
    Torus {
        inner_radius: f64,
        outer_radius: f64,
    },
}
