//! A point led along a Cartesian path by the closed-form inverse kinematics of the planar chain
//! that carries it (NotesBook §4.2.2, the IPK trajectory): at every step the chain's branches are
//! solved ([`PlanarChain::solve`]) and the one nearest the previous step's angles is kept, so the
//! chain moves continuously; the first step takes an admissible branch when there is one.
//!
//! A 3R chain follows the whole pose `(x, y, φ)`; a 2R chain follows the position `(x, y)` and
//! leaves φ to fall where the position puts it. The motion stops at the first step out of reach.

use std::f64::consts::PI;

use super::planar::{ElbowBranch, PlanarBranch, PlanarChain, PlanarTarget};
use crate::kinematics::KinematicsError;
use crate::model::{BodyId, CoordinateId, Data, Model};
use crate::motion::PlanarPose;
use crate::spatial::Vec3;

/// A path followed step by step.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarPathFollowing {
    /// The chain's coordinates, proximal first (2 or 3).
    pub coordinates: Vec<CoordinateId>,
    /// Times of the steps reached, s.
    pub times: Vec<f64>,
    /// The configuration at each step reached (len `model.nq()`; rad and m).
    pub q: Vec<Vec<f64>>,
    /// The branch kept at each step reached.
    pub branches: Vec<ElbowBranch>,
    /// Steps (1-based) whose configuration lies outside a coordinate's range.
    pub inadmissible_steps: Vec<usize>,
    /// Where the path left the chain's reach, when it did.
    pub stop: Option<PathStop>,
}

/// The first step of a path out of reach.
#[derive(Debug, Clone, PartialEq)]
pub struct PathStop {
    /// The step, 1-based.
    pub step: usize,
    /// Its time, s.
    pub time: f64,
    /// Why it cannot be reached.
    pub reason: String,
}

/// Leads the point `local` (m, body frame) of `body` along `path` (times in s, poses in ground,
/// m and rad) by the closed form of the planar 2R or 3R chain from ground to it, every other
/// coordinate held at `reference_q` (len nq). Stops at the first step out of reach
/// ([`PlanarPathFollowing::stop`]).
///
/// Errors when the chain to the point is not a planar 2R or 3R chain ([`PlanarChain::new`]).
/// `data` (buffers of `model`) is overwritten.
pub fn follow_planar_path(
    model: &Model,
    data: &mut Data,
    body: BodyId,
    local: &Vec3,
    reference_q: &[f64],
    path: &[(f64, PlanarPose)],
) -> Result<PlanarPathFollowing, KinematicsError> {
    let chain = PlanarChain::new(model, data, body, local, reference_q)?;
    let mut out = PlanarPathFollowing {
        coordinates: chain.coordinates.clone(),
        times: Vec::with_capacity(path.len()),
        q: Vec::with_capacity(path.len()),
        branches: Vec::with_capacity(path.len()),
        inadmissible_steps: Vec::new(),
        stop: None,
    };
    let mut previous: Option<Vec<f64>> = None;
    for (k, (t, pose)) in path.iter().enumerate() {
        let target = if chain.dof() == 3 {
            PlanarTarget::Pose {
                x: pose.x,
                y: pose.y,
                phi: pose.phi,
            }
        } else {
            PlanarTarget::Position {
                x: pose.x,
                y: pose.y,
            }
        };
        let result = chain.solve(model, data, &target)?;
        let chosen: Option<&PlanarBranch> = match &previous {
            None => result
                .admissible()
                .next()
                .or_else(|| result.branches.first()),
            Some(prev) => result.branches.iter().min_by(|a, b| {
                angle_distance(&a.angles, prev).total_cmp(&angle_distance(&b.angles, prev))
            }),
        };
        let Some(branch) = chosen else {
            out.stop = Some(PathStop {
                step: k + 1,
                time: *t,
                reason: result.reachability.to_string(),
            });
            break;
        };
        if !branch.admissible {
            out.inadmissible_steps.push(k + 1);
        }
        previous = Some(branch.angles.clone());
        out.times.push(*t);
        out.q.push(branch.q.clone());
        out.branches.push(branch.label);
    }
    Ok(out)
}

/// Sum of squared angle differences, each wrapped to (−π, π].
fn angle_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y + PI).rem_euclid(2.0 * PI) - PI;
            d * d
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{forward_kinematics, point_position};
    use crate::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
    use crate::models::two_link::{two_link, TwoLinkParameters};
    use crate::motion::CartesianOffsets;
    use crate::notesbook::arm_kinematics::ipk_trajectory_steps;

    fn hand_angle(data: &Data, body: BodyId) -> f64 {
        let r = &data.body_pose(body).rotation;
        r[(1, 0)].atan2(r[(0, 0)])
    }

    #[test]
    fn forward_kinematics_of_every_step_of_the_notesbook_ipk_path_reaches_its_pose() {
        for subject in NotesbookSubject::ALL {
            let model = notesbook_arm(subject);
            let mut data = Data::new(&model);
            let tip = model.point(model.point_id("hand_tip").unwrap());
            let path = CartesianOffsets::notesbook_ipk().step_poses();
            let r = follow_planar_path(
                &model,
                &mut data,
                tip.body,
                &tip.location,
                &model.default_configuration(),
                &path,
            )
            .unwrap();
            // §4.2.2: both arms reach all 48 steps of the book's path.
            assert_eq!(r.times.len(), 48, "{subject:?}");
            assert!(r.stop.is_none());
            for (q, (t, pose)) in r.q.iter().zip(&path) {
                forward_kinematics(&model, &mut data, q).unwrap();
                let p = point_position(&data, tip.body, &tip.location);
                assert!(
                    (p.x - pose.x).abs() < 1e-9 && (p.y - pose.y).abs() < 1e-9,
                    "t = {t}"
                );
                let dphi = (hand_angle(&data, tip.body) - pose.phi + PI).rem_euclid(2.0 * PI) - PI;
                assert!(dphi.abs() < 1e-9, "t = {t}");
            }
        }
    }

    #[test]
    fn the_path_keeps_the_branches_of_the_notesbook_ipk_trajectory() {
        let subject = NotesbookSubject::AdultFemale;
        let model = notesbook_arm(subject);
        let mut data = Data::new(&model);
        let tip = model.point(model.point_id("hand_tip").unwrap());
        let r = follow_planar_path(
            &model,
            &mut data,
            tip.body,
            &tip.location,
            &model.default_configuration(),
            &CartesianOffsets::notesbook_ipk().step_poses(),
        )
        .unwrap();
        let book = ipk_trajectory_steps(subject, 48);
        for (k, s) in book.iter().enumerate() {
            let angles = s.angles.unwrap();
            for (j, a) in angles.iter().enumerate() {
                assert!((r.q[k][j] - a).abs() < 1e-12, "step {} θ{}", k + 1, j + 1);
            }
            assert_eq!(Some(r.branches[k]), s.branch);
        }
        // The female elbow straightens toward the singularity θ₂ = 0 at step 48.
        let elbow = r.q[47][1].to_degrees();
        assert!(elbow > 0.0 && elbow < 10.0, "{elbow}");
    }

    #[test]
    fn a_two_link_chain_follows_the_position_and_stops_where_the_path_leaves_its_reach() {
        let model = two_link(&TwoLinkParameters::notesbook_male_arm()).unwrap();
        let mut data = Data::new(&model);
        let tip = model.point(model.point_id("tip").unwrap());
        let reach: f64 = TwoLinkParameters::notesbook_male_arm().length.iter().sum();
        // From half the reach straight out along +X, 0.1 × reach per step: step 7 is beyond it.
        let path: Vec<(f64, PlanarPose)> = (0..8)
            .map(|k| {
                let x = reach * (0.5 + 0.1 * k as f64);
                (0.1 * k as f64, PlanarPose::new(x, 0.0, 0.0))
            })
            .collect();
        let r = follow_planar_path(
            &model,
            &mut data,
            tip.body,
            &tip.location,
            &model.default_configuration(),
            &path,
        )
        .unwrap();
        assert_eq!(r.coordinates.len(), 2);
        assert_eq!(r.times.len(), 6);
        let stop = r.stop.as_ref().unwrap();
        assert_eq!(stop.step, 7);
        assert!((stop.time - 0.6).abs() < 1e-12);
        for (q, (_, pose)) in r.q.iter().zip(&path) {
            forward_kinematics(&model, &mut data, q).unwrap();
            let p = point_position(&data, tip.body, &tip.location);
            assert!((p.x - pose.x).abs() < 1e-9 && p.y.abs() < 1e-9);
        }
    }
}
