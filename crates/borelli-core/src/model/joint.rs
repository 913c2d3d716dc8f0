//! Joint kinds and their kinematics: the joint transform `X_J(q)`, the motion subspace `S(q)` and the
//! velocity-product term `c_J = Ṡ q̇`, all expressed in the joint's child frame
//! (Featherstone 2008 §4.1–4.4; Seth et al. 2011 for the custom joint). A kind's configuration
//! space — neutral, integrate, difference and their Jacobians — is in `configuration.rs`.

use super::function::{CoordinateFunction, PreparedFunction};
use crate::spatial::{rotation_about, Mat3, Motion, Transform, Vec3};

/// What moves at a joint: the engineering joint, with the anatomical joints it stands for.
///
/// Revolute joints are the hinge and pivot joints of anatomy, universal joints the ellipsoidal
/// (condyloid) and saddle joints, [`JointKind::Gimbal`] and [`JointKind::Spherical`] the ball-and-socket
/// joints, [`JointKind::Planar`] the gliding joints, [`JointKind::Weld`] the immovable and slightly
/// movable joints (NotesBook §2.2).
#[derive(Debug, Clone, PartialEq)]
pub enum JointKind {
    /// No relative motion (0 dof).
    Weld,
    /// Rotation about a unit `axis` of the joint frame (1 dof, rad).
    Revolute { axis: Vec3 },
    /// Translation along a unit `axis` of the joint frame (1 dof, m).
    Prismatic { axis: Vec3 },
    /// Rotation about `axes[0]`, then about `axes[1]` of the rotated frame (2 dof, rad).
    Universal { axes: [Vec3; 2] },
    /// Ball and socket described by three successive body-fixed rotations about `axes` (3 dof, rad),
    /// as OpenSim's `BallJoint` and the hip of gait models: each angle has its own range.
    Gimbal { axes: [Vec3; 3] },
    /// Ball and socket described by a unit quaternion (nq = 4, nv = 3: angular velocity in the child
    /// frame), free of gimbal lock; `q` order `[x, y, z, w]` as Pinocchio.
    Spherical,
    /// Rotation about the joint frame's Z axis and translation along its X and Y axes
    /// (3 dof, coordinates `[rz (rad), tx (m), ty (m)]` as OpenSim's `PlanarJoint`).
    Planar,
    /// Six-dof floating joint: `q = [x, y, z, qx, qy, qz, qw]` (nq = 7), `v` = linear then angular
    /// velocity in the child frame (nv = 6), as Pinocchio's free-flyer.
    Free,
    /// OpenSim's custom joint: three rotations and three translations, each a function of the joint's
    /// coordinates.
    Custom(Box<CustomJoint>),
}

/// One axis of a [`CustomJoint`]: a unit direction and the function of coordinates that drives it.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformAxis {
    /// Unit direction in the joint frame.
    pub axis: Vec3,
    /// Value of the axis (rad for rotations, m for translations).
    pub function: CoordinateFunction,
    /// Which of the joint's coordinates the function reads, by position in the joint's coordinate list.
    pub coordinates: Vec<usize>,
}

impl TransformAxis {
    /// An axis held at zero.
    pub fn fixed(axis: Vec3) -> Self {
        TransformAxis {
            axis,
            function: CoordinateFunction::Constant { value: 0.0 },
            coordinates: vec![],
        }
    }

    /// An axis equal to one coordinate.
    pub fn coordinate(axis: Vec3, index: usize) -> Self {
        TransformAxis {
            axis,
            function: CoordinateFunction::identity(),
            coordinates: vec![index],
        }
    }
}

/// OpenSim's `CustomJoint` spatial transform: `X_J = Trans(Σ tᵢ(q) dᵢ) · R(r₁(q), a₁) · R(r₂(q), a₂) · R(r₃(q), a₃)`,
/// translations along directions of the parent-side joint frame, rotations body-fixed in order
/// (Seth et al. 2011, *Procedia IUTAM* 2:212; OpenSim `SpatialTransform`).
#[derive(Debug, Clone, PartialEq)]
pub struct CustomJoint {
    /// Number of coordinates the joint owns.
    pub coordinate_count: usize,
    /// The three rotation axes, applied in order.
    pub rotations: [TransformAxis; 3],
    /// The three translation axes.
    pub translations: [TransformAxis; 3],
}

/// Largest number of elementary motions in one joint (a custom joint has six).
pub(crate) const MAX_ELEMENTS: usize = 6;
/// Largest number of coordinates of one joint.
pub(crate) const MAX_JOINT_DOF: usize = 6;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ElementKind {
    Rotation,
    Translation,
}

/// An elementary motion of a joint sequence: a rotation about or translation along `axis` by `f(q)`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Element {
    pub kind: ElementKind,
    pub axis: Vec3,
    /// `f`, its splines solved when the model is built.
    pub function: PreparedFunction,
    pub coordinates: Vec<usize>,
}

impl JointKind {
    /// Configuration size nq.
    pub fn nq(&self) -> usize {
        match self {
            JointKind::Spherical => 4,
            JointKind::Free => 7,
            other => other.nv(),
        }
    }

    /// Velocity size nv (the joint's degrees of freedom).
    pub fn nv(&self) -> usize {
        match self {
            JointKind::Weld => 0,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Universal { .. } => 2,
            JointKind::Gimbal { .. } | JointKind::Spherical | JointKind::Planar => 3,
            JointKind::Free => 6,
            JointKind::Custom(c) => c.coordinate_count,
        }
    }

    /// A short engineering name ("revolute", "spherical", ...).
    pub fn type_name(&self) -> &'static str {
        match self {
            JointKind::Weld => "weld",
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::Universal { .. } => "universal",
            JointKind::Gimbal { .. } => "gimbal",
            JointKind::Spherical => "spherical",
            JointKind::Planar => "planar",
            JointKind::Free => "free",
            JointKind::Custom(_) => "custom",
        }
    }

    /// Whether a coordinate (by position in the joint) is a rotation (rad) rather than a translation (m).
    pub fn coordinate_is_rotation(&self, index: usize) -> bool {
        match self {
            JointKind::Prismatic { .. } => false,
            JointKind::Planar => index == 0,
            JointKind::Free => index >= 3,
            JointKind::Custom(c) => c.rotations.iter().any(|a| a.coordinates.contains(&index)),
            _ => true,
        }
    }

    /// The joint as a sequence of elementary motions, for the kinds evaluated that way; its
    /// functions, which the builder has validated, prepared (splines solved once).
    pub(crate) fn elements(&self) -> Vec<Element> {
        let rot = |axis: Vec3, i: usize| Element {
            kind: ElementKind::Rotation,
            axis,
            function: PreparedFunction::Direct(CoordinateFunction::identity()),
            coordinates: vec![i],
        };
        let trans = |axis: Vec3, i: usize| Element {
            kind: ElementKind::Translation,
            axis,
            function: PreparedFunction::Direct(CoordinateFunction::identity()),
            coordinates: vec![i],
        };
        match self {
            JointKind::Universal { axes } => vec![rot(axes[0], 0), rot(axes[1], 1)],
            JointKind::Gimbal { axes } => vec![rot(axes[0], 0), rot(axes[1], 1), rot(axes[2], 2)],
            JointKind::Planar => vec![trans(Vec3::x(), 1), trans(Vec3::y(), 2), rot(Vec3::z(), 0)],
            JointKind::Custom(c) => {
                let mut out = Vec::with_capacity(6);
                for t in &c.translations {
                    if !is_zero_axis(t) {
                        out.push(Element {
                            kind: ElementKind::Translation,
                            axis: t.axis,
                            function: PreparedFunction::new(&t.function),
                            coordinates: t.coordinates.clone(),
                        });
                    }
                }
                for r in &c.rotations {
                    if !is_zero_axis(r) {
                        out.push(Element {
                            kind: ElementKind::Rotation,
                            axis: r.axis,
                            function: PreparedFunction::new(&r.function),
                            coordinates: r.coordinates.clone(),
                        });
                    }
                }
                out
            }
            _ => vec![],
        }
    }
}

fn is_zero_axis(a: &TransformAxis) -> bool {
    matches!(a.function, CoordinateFunction::Constant { value } if value == 0.0)
}

/// Joint transform, motion subspace and velocity-product term of one joint.
///
/// `q`: the joint's nq entries; `v`: its nv entries (may be `None` when only positions are needed);
/// `s`: receives the nv columns of `S` in the child joint frame. Returns `(X_J, c_J)` with `c_J` zero
/// when `v` is `None`.
pub(crate) fn evaluate_joint(
    kind: &JointKind,
    elements: &[Element],
    q: &[f64],
    v: Option<&[f64]>,
    s: &mut [Motion],
) -> (Transform, Motion) {
    match kind {
        JointKind::Weld => (Transform::identity(), Motion::zero()),
        JointKind::Revolute { axis } => {
            s[0] = Motion {
                angular: *axis,
                linear: Vec3::zeros(),
            };
            (
                Transform::from_rotation(rotation_about(axis, q[0])),
                Motion::zero(),
            )
        }
        JointKind::Prismatic { axis } => {
            s[0] = Motion {
                angular: Vec3::zeros(),
                linear: *axis,
            };
            (Transform::from_translation(axis * q[0]), Motion::zero())
        }
        JointKind::Spherical => {
            for (i, col) in s.iter_mut().enumerate().take(3) {
                *col = Motion {
                    angular: unit(i),
                    linear: Vec3::zeros(),
                };
            }
            (
                Transform::from_rotation(quaternion_rotation(&q[0..4])),
                Motion::zero(),
            )
        }
        JointKind::Free => {
            for i in 0..3 {
                s[i] = Motion {
                    angular: Vec3::zeros(),
                    linear: unit(i),
                };
                s[i + 3] = Motion {
                    angular: unit(i),
                    linear: Vec3::zeros(),
                };
            }
            (
                Transform {
                    rotation: quaternion_rotation(&q[3..7]),
                    translation: Vec3::new(q[0], q[1], q[2]),
                },
                Motion::zero(),
            )
        }
        _ => evaluate_sequence(elements, q, v, s),
    }
}

/// Evaluates `X_J = E₁(s₁)·…·Eₙ(sₙ)` with `sₖ = fₖ(q)`.
///
/// Each elementary unit twist ξₖ, re-expressed in the child frame, is `(Eₖ₊₁⋯Eₙ)⁻¹ ξₖ`; then
/// `S = Σₖ ξₖ ∂sₖ/∂q`. Its apparent rate in the child frame is `ξ̇ₖ = −v_{child/k} ×ₘ ξₖ`, with
/// `v_{child/k} = Σ_{m>k} ξₘ ṡₘ`, so `c_J = Σₖ (ṡₖ ξ̇ₖ + s̈ₖ|_{q̈=0} ξₖ)` (Featherstone 2008 eq. 3.41).
fn evaluate_sequence(
    elements: &[Element],
    q: &[f64],
    v: Option<&[f64]>,
    s: &mut [Motion],
) -> (Transform, Motion) {
    let n = elements.len();
    let mut local = [Transform::identity(); MAX_ELEMENTS];
    let mut xi = [Motion::zero(); MAX_ELEMENTS];
    let mut grad = [[0.0; MAX_JOINT_DOF]; MAX_ELEMENTS];
    let mut sdot = [0.0; MAX_ELEMENTS];
    let mut sddot = [0.0; MAX_ELEMENTS];
    let mut args = [0.0; MAX_JOINT_DOF];
    for (k, e) in elements.iter().enumerate() {
        for (a, &c) in e.coordinates.iter().enumerate() {
            args[a] = q[c];
        }
        let value = e.function.evaluate(
            &args[..e.coordinates.len()],
            &mut grad[k][..e.coordinates.len()],
        );
        local[k] = match e.kind {
            ElementKind::Rotation => Transform::from_rotation(rotation_about(&e.axis, value)),
            ElementKind::Translation => Transform::from_translation(e.axis * value),
        };
        if let Some(v) = v {
            sdot[k] = e
                .coordinates
                .iter()
                .enumerate()
                .map(|(a, &c)| grad[k][a] * v[c])
                .sum();
            sddot[k] = second_directional_derivative(e, q, v);
        }
    }
    let mut tail = Transform::identity();
    for k in (0..n).rev() {
        let unit_twist = match elements[k].kind {
            ElementKind::Rotation => Motion {
                angular: elements[k].axis,
                linear: Vec3::zeros(),
            },
            ElementKind::Translation => Motion {
                angular: Vec3::zeros(),
                linear: elements[k].axis,
            },
        };
        xi[k] = tail.act_inv(&unit_twist);
        tail = local[k].compose(&tail);
    }
    for col in s.iter_mut() {
        *col = Motion::zero();
    }
    for (k, e) in elements.iter().enumerate() {
        for (a, &c) in e.coordinates.iter().enumerate() {
            s[c] += xi[k].scale(grad[k][a]);
        }
    }
    let mut c_j = Motion::zero();
    if v.is_some() {
        let mut v_rel = Motion::zero();
        for k in (0..n).rev() {
            c_j += v_rel.cross(&xi[k]).scale(-sdot[k]) + xi[k].scale(sddot[k]);
            v_rel += xi[k].scale(sdot[k]);
        }
    }
    (tail, c_j)
}

/// `q̇ᵀ (∂²f/∂q²) q̇` for one element, from its function's exact second derivative.
fn second_directional_derivative(e: &Element, q: &[f64], v: &[f64]) -> f64 {
    let mut qe = [0.0; MAX_JOINT_DOF];
    let mut ve = [0.0; MAX_JOINT_DOF];
    for (a, &c) in e.coordinates.iter().enumerate() {
        qe[a] = q[c];
        ve[a] = v[c];
    }
    let m = e.coordinates.len();
    e.function.second_directional_derivative(&qe[..m], &ve[..m])
}

fn unit(i: usize) -> Vec3 {
    let mut u = Vec3::zeros();
    u[i] = 1.0;
    u
}

/// Rotation matrix of the quaternion `[x, y, z, w]` (normalized first).
pub fn quaternion_rotation(q: &[f64]) -> Mat3 {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (x, y, z, w) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Mat3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}
