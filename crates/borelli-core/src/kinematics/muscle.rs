//! Muscle path kinematics for line-segment paths (origin, via points, insertion; NotesBook §4.2.1):
//! length `L = Σ |p_{k+1} − p_k|` over the points active at the pose, the line of action at the
//! insertion, and moment arms `r_j = −∂L/∂q_j` (Sherman, Seth & Delp 2013, *Proc. ASME IDETC*,
//! "What is a moment arm?"), computed exactly from point Jacobians:
//! `∂L/∂q = −Σ_k f_kᵀ ∂p_k/∂q`, with `f_k = e_k − e_{k−1}` the sum of the unit vectors from point k
//! toward its neighbours. A point fixed on its body has `∂p_k/∂q = J_k`; a moving point (OpenSim's
//! `MovingPathPoint`) adds `R_body R_frame (∂x/∂q, ∂y/∂q, ∂z/∂q)` from its location functions. A
//! conditional point (`ConditionalPathPoint`) is left out while its coordinate is outside its
//! range; the length jumps there and has no derivative, so the moment arms are those of the side
//! the pose is on.

use super::jacobian::point_jacobian;
use super::KinematicsError;
use crate::model::{
    BodyId, CoordinateId, Data, JointKind, LocationFunction, Model, MuscleId, PathPoint,
    PathPointKind, CONDITIONAL_RANGE_TOLERANCE,
};
use crate::spatial::Vec3;

/// A point of a muscle's path at the pose of the last forward-kinematics call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPosition {
    /// Index in [`crate::model::Muscle::path`].
    pub index: usize,
    /// The body the point lies on.
    pub body: BodyId,
    /// Location in the body frame, m (for a moving point, where its functions put it now).
    pub local: Vec3,
    /// Position in ground, m.
    pub position: Vec3,
}

/// Point `index` of a muscle's path at the pose of the last forward-kinematics call, `None` while
/// it is a conditional point whose coordinate lies outside its range.
pub fn path_point_position(
    model: &Model,
    data: &Data,
    muscle: MuscleId,
    index: usize,
) -> Option<PathPosition> {
    let path_point = &model.muscle(muscle).path[index];
    let point = model.point(path_point.point);
    let local = match &path_point.kind {
        PathPointKind::Fixed => point.location,
        PathPointKind::Conditional { coordinate, range } => {
            let c = coordinate_value(model, data, *coordinate);
            if c < range[0] - CONDITIONAL_RANGE_TOLERANCE
                || c > range[1] + CONDITIONAL_RANGE_TOLERANCE
            {
                return None;
            }
            point.location
        }
        PathPointKind::Moving(moving) => {
            let mut gradient = [0.0];
            let mut xyz = Vec3::zeros();
            for (x, l) in xyz.iter_mut().zip(&moving.location) {
                *x = evaluate(model, data, l, &mut gradient);
            }
            moving.frame.transform_point(&xyz)
        }
    };
    Some(PathPosition {
        index,
        body: point.body,
        local,
        position: data.body_pose(point.body).transform_point(&local),
    })
}

/// The points of a muscle's path active at the pose of the last forward-kinematics call, origin
/// first. Allocates nothing.
pub fn muscle_path<'a>(
    model: &'a Model,
    data: &'a Data,
    muscle: MuscleId,
) -> impl Iterator<Item = PathPosition> + 'a {
    (0..model.muscle(muscle).path.len())
        .filter_map(move |k| path_point_position(model, data, muscle, k))
}

/// Length of a muscle path in the last computed pose, m: the polyline through its active points.
pub fn muscle_length(model: &Model, data: &Data, muscle: MuscleId) -> f64 {
    let mut points = muscle_path(model, data, muscle).map(|p| p.position);
    let Some(mut previous) = points.next() else {
        return 0.0;
    };
    points
        .map(|p| {
            let d = (p - previous).norm();
            previous = p;
            d
        })
        .sum()
}

/// Unit direction of the muscle's pull on its insertion: from the insertion toward the previous
/// active path point, in ground. `None` when those two points coincide.
pub fn muscle_line_of_action(model: &Model, data: &Data, muscle: MuscleId) -> Option<Vec3> {
    let (mut before, mut last) = (None, None);
    for p in muscle_path(model, data, muscle) {
        before = last.replace(p.position);
    }
    let d = before? - last?;
    let len = d.norm();
    (len > 1e-12).then(|| d / len)
}

/// Angle in the ground XY plane of [`muscle_line_of_action`], rad in (−π, π]: the NotesBook's
/// `φ_B = atan2(−y_b, −x_b)` for a muscle from the shoulder at the origin (§4.2.1).
pub fn muscle_angle(model: &Model, data: &Data, muscle: MuscleId) -> Option<f64> {
    muscle_line_of_action(model, data, muscle).map(|u| u.y.atan2(u.x))
}

/// Moment arms `−∂L/∂v_k` about every degree of freedom (len nv; m for rotational coordinates, the
/// dimensionless `−∂L/∂x` for translational ones), from the poses of the last forward-kinematics call:
/// `r = Σ_k (J_kᵀ f_k + m_k)` over the active points, `m_k` the moving-point term of the module
/// doc. A segment of zero length contributes nothing. Allocates nothing (the Jacobian buffer lives
/// in `data`).
pub fn moment_arms(
    model: &Model,
    data: &mut Data,
    muscle: MuscleId,
    out: &mut [f64],
) -> Result<(), KinematicsError> {
    if out.len() != model.nv() {
        return Err(KinematicsError::WrongLength {
            what: "moment-arm buffer",
            expected: model.nv(),
            found: out.len(),
        });
    }
    out.fill(0.0);
    let [mut jacobian, other] = std::mem::take(&mut data.path_jacobians);
    let result = accumulate_moment_arms(model, data, muscle, &mut jacobian, out);
    data.path_jacobians = [jacobian, other];
    result
}

fn accumulate_moment_arms(
    model: &Model,
    data: &Data,
    muscle: MuscleId,
    jacobian: &mut nalgebra::DMatrix<f64>,
    out: &mut [f64],
) -> Result<(), KinematicsError> {
    let path = &model.muscle(muscle).path;
    let mut add = |p: &PathPosition, f: Vec3| -> Result<(), KinematicsError> {
        if f == Vec3::zeros() {
            return Ok(());
        }
        point_jacobian(model, data, p.body, &p.local, jacobian)?;
        for (k, o) in out.iter_mut().enumerate() {
            *o += f.x * jacobian[(0, k)] + f.y * jacobian[(1, k)] + f.z * jacobian[(2, k)];
        }
        moving_term(model, data, &path[p.index], p.body, &f, |c, value| {
            out[model.coordinate(c).v_index] += value;
        });
        Ok(())
    };
    let mut points = muscle_path(model, data, muscle);
    let (mut previous, mut current) = (None, points.next());
    for next in points {
        if let Some(c) = current {
            add(&c, pull(&c.position, previous, Some(next.position)))?;
            previous = Some(c.position);
        }
        current = Some(next);
    }
    if let Some(c) = current {
        add(&c, pull(&c.position, previous, None))?;
    }
    Ok(())
}

/// The geometric moment arm about a revolute or prismatic coordinate: the moment about the joint axis
/// (or force along it) of a unit tension acting on the bodies the joint moves, `Σ ((p_k − o) × f_k)·a`
/// with `f_k` the unit pulls at the active path points on those bodies (NotesBook §5.2's
/// `r_x sin φ − r_y cos φ`), plus `f_k · ∂p_k/∂q` for a moving point driven by this coordinate, so
/// that it equals [`moment_arms`]' `−∂L/∂q`. `None` for other joint kinds.
pub fn moment_arm_geometric(
    model: &Model,
    data: &Data,
    muscle: MuscleId,
    coordinate: CoordinateId,
) -> Option<f64> {
    let c = model.coordinate(coordinate);
    let joint = &model.joints()[c.joint.0];
    let frame = data.body_pose(joint.parent).compose(&joint.parent_offset);
    let (revolute, axis_local) = match joint.kind {
        JointKind::Revolute { axis } => (true, axis),
        JointKind::Prismatic { axis } => (false, axis),
        _ => return None,
    };
    // The axis is fixed in the joint frame; for a revolute joint also the point it passes through.
    let axis = frame.rotation * axis_local;
    let origin = data
        .body_pose(joint.child)
        .transform_point(&joint.child_offset.translation);
    let path = &model.muscle(muscle).path;
    let mut total = 0.0;
    let mut add = |p: &PathPosition, f: Vec3| {
        moving_term(model, data, &path[p.index], p.body, &f, |id, value| {
            if id == coordinate {
                total += value;
            }
        });
        if model.is_ancestor(joint.child, p.body) {
            total += if revolute {
                (p.position - origin).cross(&f).dot(&axis)
            } else {
                f.dot(&axis)
            };
        }
    };
    let mut points = muscle_path(model, data, muscle);
    let (mut previous, mut current) = (None, points.next());
    for next in points {
        if let Some(c) = current {
            add(&c, pull(&c.position, previous, Some(next.position)));
            previous = Some(c.position);
        }
        current = Some(next);
    }
    if let Some(c) = current {
        add(&c, pull(&c.position, previous, None));
    }
    Some(total)
}

/// `f_k`: the sum of the unit vectors from `p` toward its neighbours (zero-length pieces left out).
fn pull(p: &Vec3, previous: Option<Vec3>, next: Option<Vec3>) -> Vec3 {
    let mut f = Vec3::zeros();
    for q in [previous, next].into_iter().flatten() {
        let d = q - p;
        let len = d.norm();
        if len > 1e-12 {
            f += d / len;
        }
    }
    f
}

/// For a moving point, calls `sink(c, f · R_body R_frame ∂x/∂c)` for each location function and
/// its coordinate `c`; nothing for other points.
fn moving_term(
    model: &Model,
    data: &Data,
    path_point: &PathPoint,
    body: BodyId,
    f: &Vec3,
    mut sink: impl FnMut(CoordinateId, f64),
) {
    let PathPointKind::Moving(moving) = &path_point.kind else {
        return;
    };
    let rotation = data.body_pose(body).rotation * moving.frame.rotation;
    let mut gradient = [0.0];
    for (axis, l) in moving.location.iter().enumerate() {
        let Some(c) = l.coordinate else {
            continue;
        };
        evaluate(model, data, l, &mut gradient);
        sink(c, f.dot(&rotation.column(axis)) * gradient[0]);
    }
}

/// A location function at the coordinate values of the last pose; its derivative in `gradient`.
fn evaluate(model: &Model, data: &Data, l: &LocationFunction, gradient: &mut [f64; 1]) -> f64 {
    match l.coordinate {
        Some(c) => l
            .function
            .evaluate(&[coordinate_value(model, data, c)], gradient),
        None => {
            gradient[0] = 0.0;
            l.function.evaluate(&[], &mut [])
        }
    }
}

/// A coordinate's value in the last pose; the builder admits only coordinates that are entries of
/// `q` on path points.
fn coordinate_value(model: &Model, data: &Data, c: CoordinateId) -> f64 {
    model.coordinate(c).q_index.map_or(f64::NAN, |i| data.q[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::{
        BodySpec, CoordinateFunction, CoordinateSpec, JointSpec, ModelBuilder, MovingLocation,
        MuscleSpec, PathPointSpec, PointKind, PointSpec,
    };
    use crate::spatial::{Mat3, Transform};

    /// A link turning by θ about ground's Z: an origin O = (0, 1, 0) on ground, a via point
    /// V = (0.5, 0.5, 0) on ground that takes part while θ ∈ [0, 1], and an insertion on the link
    /// at x(θ) = 0.5 + 0.1 θ along it.
    fn model() -> Model {
        let mut b = ModelBuilder::new("moving");
        b.add_body(BodySpec {
            name: "link".into(),
            mass: 1.0,
            centre_of_mass: Vec3::zeros(),
            inertia: Mat3::identity() * 0.01,
        });
        b.add_joint(
            JointSpec::new(
                "hinge",
                JointKind::Revolute { axis: Vec3::z() },
                "ground",
                "link",
            )
            .with_coordinates(vec![CoordinateSpec::new("theta", [-3.0, 3.0])]),
        );
        for (name, body, location) in [
            ("O", "ground", Vec3::new(0.0, 1.0, 0.0)),
            ("V", "ground", Vec3::new(0.5, 0.5, 0.0)),
            ("I", "link", Vec3::new(0.5, 0.0, 0.0)),
        ] {
            b.add_point(PointSpec {
                name: name.into(),
                body: body.into(),
                location,
                kind: PointKind::MuscleAttachment,
            });
        }
        let constant = |value| LocationFunction {
            coordinate: None,
            function: CoordinateFunction::Constant { value },
        };
        b.add_muscle(MuscleSpec::through(
            "m",
            vec![
                PathPointSpec::fixed("O"),
                PathPointSpec {
                    point: "V".into(),
                    kind: PathPointKind::Conditional {
                        coordinate: "theta".into(),
                        range: [0.0, 1.0],
                    },
                },
                PathPointSpec {
                    point: "I".into(),
                    kind: PathPointKind::Moving(Box::new(MovingLocation {
                        frame: Transform::identity(),
                        location: [
                            LocationFunction {
                                coordinate: Some("theta".into()),
                                function: CoordinateFunction::Linear {
                                    slope: 0.1,
                                    intercept: 0.5,
                                },
                            },
                            constant(0.0),
                            constant(0.0),
                        ],
                    })),
                },
            ],
        ));
        b.build().unwrap()
    }

    fn length_and_arm(model: &Model, data: &mut Data, theta: f64) -> (f64, f64) {
        forward_kinematics(model, data, &[theta]).unwrap();
        let mut arm = [0.0];
        moment_arms(model, data, MuscleId(0), &mut arm).unwrap();
        (muscle_length(model, data, MuscleId(0)), arm[0])
    }

    #[test]
    fn moving_insertion_and_conditional_via_point_give_the_analytic_length_and_minus_dl_dq() {
        let model = model();
        let mut data = Data::new(&model);
        let o = Vec3::new(0.0, 1.0, 0.0);
        let v = Vec3::new(0.5, 0.5, 0.0);
        let insertion = |t: f64| Vec3::new(t.cos(), t.sin(), 0.0) * (0.5 + 0.1 * t);
        for theta in [-1.2, -0.4, 0.3, 0.8, 1.5, 2.4] {
            let (length, arm) = length_and_arm(&model, &mut data, theta);
            let via = (0.0..=1.0).contains(&theta);
            let expected = if via {
                (v - o).norm() + (insertion(theta) - v).norm()
            } else {
                (insertion(theta) - o).norm()
            };
            assert!((length - expected).abs() < 1e-14, "θ = {theta}");
            assert_eq!(
                muscle_path(&model, &data, MuscleId(0)).count(),
                2 + usize::from(via)
            );
            let h = 1e-6;
            let fd = -(length_and_arm(&model, &mut data, theta + h).0
                - length_and_arm(&model, &mut data, theta - h).0)
                / (2.0 * h);
            assert!((arm - fd).abs() < 1e-8, "θ = {theta}: {arm} vs {fd}");
            // The geometric moment arm carries the moving point's own term too.
            forward_kinematics(&model, &mut data, &[theta]).unwrap();
            let geometric =
                moment_arm_geometric(&model, &data, MuscleId(0), CoordinateId(0)).unwrap();
            assert!((geometric - arm).abs() < 1e-12, "θ = {theta}");
        }
    }

    #[test]
    fn a_conditional_point_switches_at_its_range_edges_with_opensims_tolerance() {
        let model = model();
        let mut data = Data::new(&model);
        let count = |data: &mut Data, theta: f64| {
            forward_kinematics(&model, data, &[theta]).unwrap();
            muscle_path(&model, data, MuscleId(0)).count()
        };
        assert_eq!(count(&mut data, 1.0 + 0.9e-5), 3);
        assert_eq!(count(&mut data, 1.0 + 1.1e-5), 2);
        assert_eq!(count(&mut data, -0.9e-5), 3);
        assert_eq!(count(&mut data, -1.1e-5), 2);
    }

    #[test]
    fn a_path_point_on_an_unknown_coordinate_is_a_build_error_naming_it() {
        let mut b = ModelBuilder::new("bad");
        b.add_point(PointSpec {
            name: "a".into(),
            body: "ground".into(),
            location: Vec3::zeros(),
            kind: PointKind::MuscleAttachment,
        });
        b.add_point(PointSpec {
            name: "b".into(),
            body: "ground".into(),
            location: Vec3::x(),
            kind: PointKind::MuscleAttachment,
        });
        b.add_muscle(MuscleSpec::through(
            "m",
            vec![
                PathPointSpec::fixed("a"),
                PathPointSpec {
                    point: "a".into(),
                    kind: PathPointKind::Conditional {
                        coordinate: "knee".into(),
                        range: [0.0, 1.0],
                    },
                },
                PathPointSpec::fixed("b"),
            ],
        ));
        let err = b.build().unwrap_err().to_string();
        assert!(
            err.contains("muscle 'm'") && err.contains("'knee'"),
            "{err}"
        );
    }
}
