//! Joint torques and full joint reactions that hold a pose against gravity and external loads, with
//! no muscles: every joint's actuator supplies the generalized force along its coordinates and the
//! structure the rest (the static backward pass of Newton–Euler, Featherstone 2008 §5.3 with q̇ = q̈ = 0).

use super::{equilibrium, Equilibrium, EquilibriumOptions, StaticsError};
use crate::loads::{ExternalLoad, Wrench};
use crate::model::{CoordinateId, Data, JointId, Model};
use crate::spatial::Vec3;

/// What one joint carries in static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLoad {
    /// The joint.
    pub joint: JointId,
    /// Joint centre in ground, m.
    pub centre: Vec3,
    /// Total wrench applied by the parent on the child subtree, about the centre, ground axes.
    pub wrench: Wrench,
    /// Generalized force along each of the joint's coordinates (N·m or N), positive in the
    /// coordinate's direction: what an actuator (or the muscles) must supply.
    pub torques: Vec<(CoordinateId, f64)>,
    /// The part of `wrench` the joint's structure carries: its projection on the wrenches that do no
    /// work on the joint's coordinates (a hinge about Z: the force and the moments about X and Y).
    pub reaction: Wrench,
}

/// Joint torques and reactions at every joint for the pose in `data` (after forward kinematics).
pub fn joint_loads(
    model: &Model,
    data: &Data,
    loads: &[ExternalLoad],
    gravity: bool,
) -> Result<Vec<JointLoad>, StaticsError> {
    let options = EquilibriumOptions {
        gravity,
        joints: Some(vec![]),
    };
    let eq: Equilibrium = equilibrium(model, data, loads, &options)?;
    let zero = vec![0.0; model.muscles().len()];
    Ok(model
        .joints()
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let id = JointId(j);
            let c = eq.centre(id);
            let w = eq.joint_wrench(id, &zero);
            let wc = w.components();
            let pose = data.body_pose(joint.child);
            // Twists of the joint's coordinates at the centre, as [v; ω], orthonormalized for the projection.
            let twists: Vec<[f64; 6]> = joint
                .v_range()
                .map(|k| {
                    let t = pose.act(data.motion_subspace_column(k));
                    let v = t.linear + t.angular.cross(&c);
                    [v.x, v.y, v.z, t.angular.x, t.angular.y, t.angular.z]
                })
                .collect();
            let torques = joint
                .v_range()
                .zip(&twists)
                .map(|(k, s)| (CoordinateId(k), s.iter().zip(&wc).map(|(a, b)| a * b).sum()))
                .collect();
            let mut q: Vec<[f64; 6]> = Vec::new();
            for s in &twists {
                let mut v = *s;
                for e in &q {
                    let d: f64 = v.iter().zip(e).map(|(a, b)| a * b).sum();
                    v.iter_mut().zip(e).for_each(|(x, y)| *x -= d * y);
                }
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n > 1e-12 {
                    q.push(v.map(|x| x / n));
                }
            }
            let mut r = wc;
            for e in &q {
                let d: f64 = r.iter().zip(e).map(|(a, b)| a * b).sum();
                r.iter_mut().zip(e).for_each(|(x, y)| *x -= d * y);
            }
            JointLoad {
                joint: id,
                centre: c,
                wrench: w,
                torques,
                reaction: Wrench::from_components(&r),
            }
        })
        .collect())
}
