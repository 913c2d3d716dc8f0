//! Levers of the musculoskeletal system (NotesBook §1.4): a segment turning about a joint (the fulcrum)
//! moved by a muscle (the effort) against a load. The class follows from the order of the three
//! along the segment:
//!
//! - first class, fulcrum between effort and load (the head nod, a see-saw);
//! - second class, load between fulcrum and effort (rising on the toes, a wheelbarrow);
//! - third class, effort between fulcrum and load (the biceps at the elbow).
//!
//! The mechanical advantage is `MA = d_effort / d_load`, the ratios of the moment arms of the two lines
//! of action about the joint axis: the factor by which the lever multiplies the muscle's force. A
//! third-class lever has `MA < 1`, a mechanical disadvantage the muscle pays for speed and range.

use super::StaticsError;
use crate::model::{BodyId, CoordinateId, CoordinateKind, Data, Model, MuscleId, PointId};
use crate::spatial::Vec3;

/// The three classes of lever (NotesBook §1.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LeverClass {
    /// Fulcrum between effort and load (head nod).
    First,
    /// Load between fulcrum and effort (the foot rising on the toes).
    Second,
    /// Effort between fulcrum and load (forearm, biceps and elbow).
    Third,
}

impl LeverClass {
    /// 1, 2 or 3.
    pub fn number(self) -> u8 {
        match self {
            LeverClass::First => 1,
            LeverClass::Second => 2,
            LeverClass::Third => 3,
        }
    }

    /// `first-class`, `second-class` or `third-class`.
    pub fn name(self) -> &'static str {
        match self {
            LeverClass::First => "first-class",
            LeverClass::Second => "second-class",
            LeverClass::Third => "third-class",
        }
    }
}

/// A lever: its class and mechanical advantage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lever {
    /// Class, from the order of fulcrum, effort and load along the segment.
    pub class: LeverClass,
    /// `effort_arm / load_arm`, dimensionless; below 1 the muscle pulls harder than the load weighs.
    pub mechanical_advantage: f64,
    /// Moment arm of the effort's line of action about the fulcrum, m (≥ 0).
    pub effort_arm: f64,
    /// Moment arm of the load's line of action about the fulcrum, m (> 0).
    pub load_arm: f64,
}

/// The lever of three positions along one line (m, from any origin on the line), with the effort and
/// the load perpendicular to it, so that the moment arms are the distances from the fulcrum.
/// An effort at the fulcrum (`MA = 0`) and an effort at the load's distance count as third class.
///
/// ```
/// use borelli_core::statics::{lever_from_positions, LeverClass};
/// // Forearm: elbow at 0, biceps insertion 4 cm, load in the hand 30 cm (NotesBook §5.1 example 2).
/// let lever = lever_from_positions(0.0, 0.04, 0.30).unwrap();
/// assert_eq!(lever.class, LeverClass::Third);
/// assert!((lever.mechanical_advantage - 0.04 / 0.30).abs() < 1e-12);
/// ```
pub fn lever_from_positions(fulcrum: f64, effort: f64, load: f64) -> Result<Lever, StaticsError> {
    if ![fulcrum, effort, load].iter().all(|v| v.is_finite()) {
        return Err(StaticsError::BadInput {
            what: format!(
                "lever positions must be finite (fulcrum {fulcrum}, effort {effort}, load {load} m)"
            ),
        });
    }
    let (e, l) = (effort - fulcrum, load - fulcrum);
    if l == 0.0 {
        return Err(StaticsError::BadInput {
            what: "the load acts at the fulcrum: it has no moment arm, so there is no lever".into(),
        });
    }
    Ok(Lever {
        class: class_of(e, l),
        mechanical_advantage: e.abs() / l.abs(),
        effort_arm: e.abs(),
        load_arm: l.abs(),
    })
}

/// Class from the effort's and load's signed positions relative to the fulcrum.
fn class_of(effort: f64, load: f64) -> LeverClass {
    if effort * load < 0.0 {
        LeverClass::First
    } else if effort.abs() > load.abs() {
        LeverClass::Second
    } else {
        LeverClass::Third
    }
}

/// Where a lever's load acts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadPoint {
    /// A named point of the model (`hand_tip`).
    Point(PointId),
    /// A segment's centre of mass (its own weight as the load).
    CentreOfMass(BodyId),
    /// A point of a body, body frame, m.
    OnBody {
        /// The body.
        body: BodyId,
        /// Location in the body frame, m.
        location: Vec3,
    },
}

/// Positions below this, m, count as on the joint axis.
const ON_AXIS: f64 = 1e-9;

/// The lever a muscle and a load make about a rotational coordinate, in the pose of the last
/// forward-kinematics call in `data` (NotesBook §1.4).
///
/// The fulcrum is the centre of the coordinate's joint; the effort acts where the muscle's path
/// reaches the segments the joint moves (its insertion for an origin–insertion muscle); the load acts
/// at `load` with direction `load_direction` (ground axes, any length: gravity is `(0, −1, 0)`). The
/// class comes from the order of the three along the segment: positions projected on the plane
/// normal to the coordinate's axis and then on the line from the fulcrum through the load point. The
/// moment arms are those of the actual lines of action about the axis: the muscle's, equal to its
/// moment arm `−∂L/∂q` (NotesBook §4.2.1, §5.2), and the load's, `|((p − c) × d̂) · â|`.
///
/// Errors: ids not in the model, a translational coordinate, a muscle that does not cross the joint,
/// a load not on the segments the joint moves, a zero or non-finite direction, and a load at the
/// fulcrum or whose line of action passes through the axis (no moment arm, no lever).
pub fn classify_lever(
    model: &Model,
    data: &Data,
    coordinate: CoordinateId,
    muscle: MuscleId,
    load: LoadPoint,
    load_direction: Vec3,
) -> Result<Lever, StaticsError> {
    let bad = |what: String| StaticsError::BadInput { what };
    if coordinate.0 >= model.coordinates().len() {
        return Err(bad(format!(
            "coordinate #{} is not in the model",
            coordinate.0
        )));
    }
    if muscle.0 >= model.muscles().len() {
        return Err(bad(format!("muscle #{} is not in the model", muscle.0)));
    }
    let c = model.coordinate(coordinate);
    if c.kind != CoordinateKind::Rotational {
        return Err(StaticsError::Unsupported(format!(
            "a lever turns about a rotational coordinate; '{}' is translational",
            c.name
        )));
    }
    let joint = &model.joints()[c.joint.0];
    let lever_body = joint.child;
    let on_lever = |b: BodyId| model.is_ancestor(lever_body, b);

    let (load_body, load_local) = match load {
        LoadPoint::Point(p) => {
            if p.0 >= model.points().len() {
                return Err(bad(format!("point #{} is not in the model", p.0)));
            }
            let point = model.point(p);
            (point.body, point.location)
        }
        LoadPoint::CentreOfMass(b) => {
            if b.0 >= model.bodies().len() {
                return Err(bad(format!("body #{} is not in the model", b.0)));
            }
            (b, model.body(b).centre_of_mass)
        }
        LoadPoint::OnBody { body, location } => {
            if body.0 >= model.bodies().len() {
                return Err(bad(format!("body #{} is not in the model", body.0)));
            }
            if location.iter().any(|v| !v.is_finite()) {
                return Err(bad("the load's location must be finite".into()));
            }
            (body, location)
        }
    };
    if !on_lever(load_body) {
        return Err(bad(format!(
            "the load acts on '{}', which joint '{}' does not move",
            model.body(load_body).name,
            joint.name
        )));
    }
    let norm = load_direction.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(bad(
            "the load direction must be a finite, non-zero vector".into()
        ));
    }
    let load_dir = load_direction / norm;

    // The coordinate's unit twist in ground: angular velocity ω and the velocity of the centre.
    let fulcrum = data
        .body_pose(lever_body)
        .transform_point(&joint.child_offset.translation);
    let twist = data
        .body_pose(lever_body)
        .act(data.motion_subspace_column(c.v_index));
    let omega = twist.angular;
    if omega.norm() < 1e-12 {
        return Err(StaticsError::Unsupported(format!(
            "coordinate '{}' does not turn its segment in this pose",
            c.name
        )));
    }
    let axis = omega.normalize();
    // Generalized force per unit force at p: f · (v₀ + ω × p), the moment about the axis for a hinge.
    let per_unit = |f: &Vec3, p: &Vec3| f.dot(&(twist.linear + omega.cross(p)));

    let mut workspace = crate::kinematics::PathWorkspace::new(model);
    let route = crate::kinematics::compute_muscle_path(model, data, muscle, &mut workspace);
    let path = route.vertices();
    let position = |k: usize| path[k].position;
    let mut effort_point = None;
    let mut effort_moment = 0.0;
    for k in 0..path.len() {
        if !on_lever(path[k].body) {
            continue;
        }
        let p = position(k);
        let mut pull = Vec3::zeros();
        for nb in [k.checked_sub(1), (k + 1 < path.len()).then_some(k + 1)]
            .into_iter()
            .flatten()
        {
            if route.is_arc(k.min(nb)) {
                continue;
            }
            let d = position(nb) - p;
            if d.norm() > 1e-12 {
                pull += d.normalize();
            }
            if effort_point.is_none() && !on_lever(path[nb].body) {
                effort_point = Some(p);
            }
        }
        effort_moment += per_unit(&pull, &p);
    }
    let Some(effort_point) = effort_point else {
        return Err(bad(format!(
            "muscle '{}' does not cross joint '{}'",
            model.muscle(muscle).name,
            joint.name
        )));
    };

    let load_point = data.body_pose(load_body).transform_point(&load_local);
    let in_plane = |p: Vec3| {
        let r = p - fulcrum;
        r - axis * r.dot(&axis)
    };
    let load_r = in_plane(load_point);
    let load_distance = load_r.norm();
    if load_distance < ON_AXIS {
        return Err(bad(
            "the load acts on the joint axis: it has no moment arm, so there is no lever".into(),
        ));
    }
    let along = load_r / load_distance;
    let effort_position = in_plane(effort_point).dot(&along);

    let load_arm = per_unit(&load_dir, &load_point).abs();
    if load_arm < ON_AXIS {
        return Err(bad(
            "the load's line of action passes through the joint axis: it has no moment arm, so \
             there is no lever"
                .into(),
        ));
    }
    let effort_arm = effort_moment.abs();
    Ok(Lever {
        class: class_of(effort_position, load_distance),
        mechanical_advantage: effort_arm / load_arm,
        effort_arm,
        load_arm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_give_each_class() {
        // Head nod: neck extensors behind the atlanto-occipital joint, the head's weight in front.
        let nod = lever_from_positions(0.0, -0.04, 0.03).unwrap();
        assert_eq!(nod.class, LeverClass::First);
        assert!((nod.mechanical_advantage - 4.0 / 3.0).abs() < 1e-12);
        // Foot on its toes: fulcrum at the metatarsal heads, body weight at the ankle, the Achilles
        // tendon at the heel.
        let foot = lever_from_positions(0.0, 0.20, 0.15).unwrap();
        assert_eq!(foot.class, LeverClass::Second);
        assert!(foot.mechanical_advantage > 1.0);
        // The same with the line running the other way.
        let mirrored = lever_from_positions(1.0, 0.8, 0.85).unwrap();
        assert_eq!(mirrored.class, LeverClass::Second);
        let forearm = lever_from_positions(0.0, 0.04, 0.30).unwrap();
        assert_eq!(forearm.class, LeverClass::Third);
        assert!(forearm.mechanical_advantage < 1.0);
    }

    #[test]
    fn a_load_at_the_fulcrum_or_a_non_finite_position_is_an_error() {
        assert!(lever_from_positions(0.1, 0.2, 0.1).is_err());
        assert!(lever_from_positions(0.0, f64::NAN, 0.1).is_err());
        assert_eq!(
            lever_from_positions(0.0, 0.0, 0.1).unwrap().class,
            LeverClass::Third
        );
    }

    #[test]
    fn class_numbers_and_names() {
        assert_eq!(LeverClass::First.number(), 1);
        assert_eq!(LeverClass::Third.name(), "third-class");
    }
}
