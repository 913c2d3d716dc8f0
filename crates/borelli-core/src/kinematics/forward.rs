//! Forward kinematics: one pass from ground to the leaves (Featherstone 2008 §3.5, eq. 3.31–3.33):
//!
//! `λT_i = P_i · X_J(q_i) · C_i⁻¹`, `0T_i = 0T_λ · λT_i`,
//! `v_i = λT_i⁻¹ v_λ + S_i q̇_i`, `a_i = λT_i⁻¹ a_λ + S_i q̈_i + c_J + v_i ×ₘ (S_i q̇_i)`,
//! with `P_i`, `C_i` the joint's parent and child offsets and all twists in body coordinates.

use super::{check_input, KinematicsError};
use crate::model::{evaluate_joint, Data, Model};
use crate::spatial::{
    coordinate_axis_rotation, rotate_about_coordinate_axis, sin_cos_all, Motion, Transform,
};

/// Poses of every body for configuration `q` (len `model.nq()`, rad and m), written into `data`.
pub fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<(), KinematicsError> {
    check_input("q", q, model.nq())?;
    run(model, data, q, None, None, true, Motion::zero());
    Ok(())
}

/// Poses and twists of every body for `q` (len nq) and `v` (len nv, rad/s and m/s).
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<(), KinematicsError> {
    check_input("q", q, model.nq())?;
    check_input("v", v, model.nv())?;
    run(model, data, q, Some(v), None, true, Motion::zero());
    Ok(())
}

/// Poses, twists and spatial accelerations for `q`, `v` and `a` (len nv, rad/s² and m/s²).
/// Ground does not accelerate: gravity is not included.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<(), KinematicsError> {
    check_input("q", q, model.nq())?;
    check_input("v", v, model.nv())?;
    check_input("a", a, model.nv())?;
    run(model, data, q, Some(v), Some(a), true, Motion::zero());
    Ok(())
}

/// What a dynamics algorithm needs from the kinematics pass.
#[derive(Clone, Copy)]
pub(crate) struct CarrierPass {
    /// Ground's spatial acceleration: the dynamics algorithms pass `−g` (Featherstone 2008 §5.3)
    /// so that gravity needs no term of its own.
    pub(crate) ground_acceleration: Motion,
    /// Whether the carriers' poses in ground are wanted (to apply loads given in ground axes).
    pub(crate) world_poses: bool,
}

/// Poses in the parent carrier, twists and (when `a` is given) accelerations in body frames;
/// poses in ground only when `pass.world_poses`.
pub(crate) fn carrier_kinematics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    pass: CarrierPass,
) -> Result<(), KinematicsError> {
    check_input("q", q, model.nq())?;
    if let Some(v) = v {
        check_input("v", v, model.nv())?;
    }
    if let Some(a) = a {
        check_input("a", a, model.nv())?;
    }
    run(
        model,
        data,
        q,
        v,
        a,
        pass.world_poses,
        pass.ground_acceleration,
    );
    Ok(())
}

/// One pass from ground to the leaves over the joints with degrees of freedom. `pose_in_parent[i]`
/// is body i's pose in the carrier of its parent (its parent in the moving tree); a welded body is
/// placed from its carrier when asked for ([`Data::body_pose`]).
fn run(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    world_poses: bool,
    ground_acceleration: Motion,
) {
    let tree = &model.tree;
    if world_poses {
        data.q.copy_from_slice(q);
    }
    if a.is_some() {
        data.body_acceleration[0] = ground_acceleration;
    }
    sin_cos_all(q, &mut data.q_sin, &mut data.q_cos);
    for &j in &tree.joints {
        let joint = &model.joints()[j];
        let i = j + 1;
        let parent = tree.parent[i];
        let vr = joint.v_range();
        if let Some(axis) = tree.coordinate_axis[j] {
            // Revolute about a coordinate axis: λT = (P_R R_a(q), P_t); its S = (e_a, 0) and
            // c_J = 0 are constant, written once by `Data::new`.
            let (sin, cos) = (data.q_sin[joint.q_start], data.q_cos[joint.q_start]);
            let offset = &tree.carrier_offset[j];
            let translation_only = tree.carrier_offset_is_translation[j];
            let local = Transform {
                rotation: if translation_only {
                    coordinate_axis_rotation(axis, sin, cos)
                } else {
                    rotate_about_coordinate_axis(&offset.rotation, axis, sin, cos)
                },
                translation: offset.translation,
            };
            data.pose_in_parent[i] = local;
            if world_poses {
                let p = &data.body_pose[parent];
                data.body_pose[i] = if translation_only {
                    Transform {
                        rotation: rotate_about_coordinate_axis(&p.rotation, axis, sin, cos),
                        translation: p.rotation * offset.translation + p.translation,
                    }
                } else {
                    p.compose(&local)
                };
            }
        } else {
            general_joint(model, data, j, q, v);
            if world_poses {
                data.body_pose[i] = data.body_pose[parent].compose(&data.pose_in_parent[i]);
            }
        }
        let local = data.pose_in_parent[i];
        if let Some(v) = v {
            let mut v_joint = Motion::zero();
            for (k, col) in vr.clone().zip(&data.motion_subspace[vr.clone()]) {
                v_joint += col.scale(v[k]);
            }
            let v_i = local.act_inv(&data.body_velocity[parent]) + v_joint;
            data.body_velocity[i] = v_i;
            if let Some(a) = a {
                let mut a_joint = Motion::zero();
                for (k, col) in vr.clone().zip(&data.motion_subspace[vr.clone()]) {
                    a_joint += col.scale(a[k]);
                }
                data.body_acceleration[i] = local.act_inv(&data.body_acceleration[parent])
                    + a_joint
                    + data.joint_bias[i]
                    + v_i.cross(&v_joint);
            }
        }
    }
}

/// Pose in the parent carrier, motion subspace and (with `v`) velocity-product term of joint `j`
/// in the general case.
fn general_joint(model: &Model, data: &mut Data, j: usize, q: &[f64], v: Option<&[f64]>) {
    let joint = &model.joints()[j];
    let tree = &model.tree;
    let i = j + 1;
    let vr = joint.v_range();
    let (x_j, c_j) = evaluate_joint(
        &joint.kind,
        &joint.elements,
        &q[joint.q_range()],
        v.map(|v| &v[vr.clone()]),
        &mut data.motion_subspace[vr.clone()],
    );
    let offset = &tree.carrier_offset[j];
    data.pose_in_parent[i] = if joint.child_offset_is_identity {
        if tree.carrier_offset_is_translation[j] {
            // P·X_J with P a pure translation: X_J's rotation, P's translation plus X_J's.
            Transform {
                rotation: x_j.rotation,
                translation: offset.translation + x_j.translation,
            }
        } else {
            offset.compose(&x_j)
        }
    } else {
        for col in &mut data.motion_subspace[vr.clone()] {
            *col = joint.child_offset.act(col);
        }
        offset.compose(&x_j).compose(&joint.child_offset_inverse)
    };
    data.joint_bias[i] = joint.child_offset.act(&c_j);
}
