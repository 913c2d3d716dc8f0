//! Recursive Newton–Euler inverse dynamics (Featherstone 2008 Table 5.1; Luh, Walker & Paul 1980).
//!
//! Forward pass over the moving tree (bodies welded together move as one, their inertias lumped),
//! with ground accelerating at `−g` so that gravity needs no term of its own:
//! `v_i = λT_i⁻¹ v_λ + S_i q̇_i`, `a_i = λT_i⁻¹ a_λ + S_i q̈_i + c_J + v_i ×ₘ S_i q̇_i`,
//! `f_i = I_i a_i + v_i ×* I_i v_i − f_ext,i`.
//! Backward pass: `τ_i = S_iᵀ f_i`, `f_λ += λT_i f_i`. `f_i` is the spatial force joint i transmits to
//! the subtree it carries: its reaction.

use super::body_forces::{any_in_ground, apply_external_loads};
use crate::kinematics::{carrier_kinematics, CarrierPass, KinematicsError};
use crate::loads::{ExternalLoad, Wrench};
use crate::model::{BodyId, Data, JointId, Model};
use crate::spatial::{Force, Motion, Transform};

/// Generalized forces τ (len nv; N·m or N) that produce accelerations `a` at `(q, v)` under gravity
/// and `loads`; `q` len nq, `v` and `a` len nv. Every joint's transmitted force is left in `data`
/// ([`joint_wrench`]).
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    loads: &[ExternalLoad],
) -> Result<&'d [f64], KinematicsError> {
    let pass = CarrierPass {
        ground_acceleration: Motion {
            angular: Default::default(),
            linear: -model.gravity(),
        },
        world_poses: any_in_ground(loads),
    };
    carrier_kinematics(model, data, q, Some(v), Some(a), pass)?;
    let tree = &model.tree;
    for &j in &tree.joints {
        let i = j + 1;
        let inertia = &tree.lumped_inertia[i];
        let vi = &data.body_velocity[i];
        data.joint_force[i] =
            inertia.apply(&data.body_acceleration[i]) + vi.cross_force(&inertia.apply(vi));
    }
    if apply_external_loads(model, data, loads)? {
        for &j in &tree.joints {
            let i = j + 1;
            data.joint_force[i] -= data.external_force[i];
        }
    }
    for &j in tree.joints.iter().rev() {
        let joint = &model.joints()[j];
        let i = j + 1;
        let f = data.joint_force[i];
        for k in joint.v_range() {
            data.tau[k] = data.motion_subspace[k].dot(&f);
        }
        let parent = tree.parent[i];
        if parent > 0 {
            let fp = data.pose_in_parent[i].act_force(&f);
            data.joint_force[parent] += fp;
        }
    }
    Ok(&data.tau)
}

/// The wrench joint `joint` applies to the subtree it carries, from the last [`rnea`] call: force
/// (N) and moment (N·m) about the joint centre, ground axes — the NotesBook's joint reaction `F_E`
/// together with the torque the joint's actuators supply.
///
/// A weld's wrench is assembled here from what RNEA left: the inertial force of the welded bodies
/// below it (they move with their carrier), less their external loads, plus the forces of the
/// joints with degrees of freedom that hang from them.
pub fn joint_wrench(model: &Model, data: &Data, joint: JointId) -> Wrench {
    let j = &model.joints()[joint.0];
    let tree = &model.tree;
    let b = j.child.0;
    let carrier = tree.carrier[b];
    let (pose, f) = if carrier == b {
        (carrier_pose(model, data, b), data.joint_force[b])
    } else {
        let in_carrier = tree.pose_in_carrier[b];
        let (vc, ac) = if carrier == 0 {
            let g = Motion {
                angular: Default::default(),
                linear: -model.gravity(),
            };
            (Motion::zero(), g)
        } else {
            (data.body_velocity[carrier], data.body_acceleration[carrier])
        };
        let (vb, ab) = (in_carrier.act_inv(&vc), in_carrier.act_inv(&ac));
        let inertia = &tree.lumped_inertia[b];
        let mut f = inertia.apply(&ab) + vb.cross_force(&inertia.apply(&vb));
        let to_b = in_carrier.inverse();
        for c in b..model.bodies().len() {
            if tree.carrier[c] != carrier || !model.is_ancestor(j.child, BodyId(c)) {
                continue;
            }
            if data.has_external {
                let x = to_b.compose(&tree.pose_in_carrier[c]);
                f -= x.act_force(&data.external_force[c]);
            }
        }
        for &m in &tree.joints {
            let mj = &model.joints()[m];
            if tree.carrier[mj.parent.0] == carrier && model.is_ancestor(j.child, mj.parent) {
                f += to_b
                    .compose(&data.pose_in_parent[m + 1])
                    .act_force(&data.joint_force[m + 1]);
            }
        }
        (carrier_pose(model, data, carrier).compose(&in_carrier), f)
    };
    let f: Force = pose.act_force(&f);
    let centre = pose.transform_point(&j.child_offset.translation);
    Wrench {
        force: f.linear,
        moment: f.angular - centre.cross(&f.linear),
    }
}

/// A carrier's pose in ground from the poses in the parent carriers that [`rnea`] left (it does
/// not place bodies in ground unless a load needs it).
fn carrier_pose(model: &Model, data: &Data, carrier: usize) -> Transform {
    let mut pose = Transform::identity();
    let mut c = carrier;
    while c > 0 {
        pose = data.pose_in_parent[c].compose(&pose);
        c = model.tree.parent[c];
    }
    pose
}
