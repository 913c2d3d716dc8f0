//! External loads as body forces for the dynamics algorithms: each load moved to its body's
//! frame, and onto the body that carries it when it is welded to another.

use crate::kinematics::check_input;
use crate::kinematics::KinematicsError;
use crate::loads::{ExternalLoad, LoadFrame};
use crate::model::{Data, Model};
use crate::spatial::Force;

/// Whether any load is given in ground axes, so that the carriers' poses in ground are needed.
pub(crate) fn any_in_ground(loads: &[ExternalLoad]) -> bool {
    loads.iter().any(|l| l.frame != LoadFrame::Body)
}

/// Converts loads (forces at body points, ground or body axes) into spatial forces in body frames
/// about the body origins, written into `data.external_force`: a welded body keeps its own, and a
/// carrier gets its own plus those of the bodies welded to it (a load on a welded body acts on the
/// body that carries it). Needs the carriers' poses in ground when a load is in ground axes. Returns whether any load was applied; with no
/// loads the buffer is cleared once and then left alone.
pub(crate) fn apply_external_loads(
    model: &Model,
    data: &mut Data,
    loads: &[ExternalLoad],
) -> Result<bool, KinematicsError> {
    if loads.is_empty() && !data.has_external {
        return Ok(false);
    }
    data.external_force.fill(Force::zero());
    data.has_external = false;
    if loads.is_empty() {
        return Ok(false);
    }
    let tree = &model.tree;
    let nb = model.bodies().len();
    for l in loads {
        let values = [
            l.point.x, l.point.y, l.point.z, l.force.x, l.force.y, l.force.z, l.torque.x,
            l.torque.y, l.torque.z,
        ];
        check_input("load", &values, 9)?;
        let b = l.body.0;
        if b >= nb {
            return Err(KinematicsError::Unsupported(format!(
                "load '{}' is on body {b}, but the model has {nb} bodies",
                l.label
            )));
        }
        let (point, force, torque) = match l.frame {
            LoadFrame::Body => (l.point, l.force, l.torque),
            LoadFrame::World => {
                let r = data.body_pose[tree.carrier[b]].rotation * tree.pose_in_carrier[b].rotation;
                (l.point, r.transpose() * l.force, r.transpose() * l.torque)
            }
            LoadFrame::GroundPoint => {
                // The body's pose in ground, its carrier's composed with its place on it:
                // p_body = Rᵀ (p − o).
                let (carrier, local) = (&data.body_pose[tree.carrier[b]], &tree.pose_in_carrier[b]);
                let r = carrier.rotation * local.rotation;
                let origin = carrier.transform_point(&local.translation);
                let rt = r.transpose();
                (rt * (l.point - origin), rt * l.force, rt * l.torque)
            }
        };
        data.external_force[b] += Force {
            angular: point.cross(&force) + torque,
            linear: force,
        };
    }
    for b in 1..nb {
        let c = tree.carrier[b];
        if c != b && c != 0 {
            let f = tree.pose_in_carrier[b].act_force(&data.external_force[b]);
            data.external_force[c] += f;
        }
    }
    data.has_external = true;
    Ok(true)
}

/// Power `Σ v_i · f_ext,i` of the external loads last applied by a dynamics algorithm, W, with the
/// twists of the same call.
pub(crate) fn external_power(model: &Model, data: &Data) -> f64 {
    if !data.has_external {
        return 0.0;
    }
    model
        .tree
        .joints
        .iter()
        .map(|&j| {
            let i = j + 1;
            data.body_velocity[i].dot(&data.external_force[i])
        })
        .sum()
}
