//! Joint reaction loads as OpenSim's `JointReaction` analysis reports them (Steele et al. 2012,
//! *Gait Posture* 36:256): the force and moment a joint applies to its child body — everything the
//! joint transmits between the two segments, its constraint load and the generalized force along
//! its own axes — at the origin of the joint's frame on the child, or their opposite on the parent
//! moved to the origin of the joint's frame on the parent (`M_P = −M_C − (p_P − p_C) × (−F)`).
//!
//! Computed from the transmitted wrenches of the last [`super::rnea`] call (Featherstone 2008
//! §5.3: `f_i` is the force joint i transmits to the subtree it carries), so the motion and every
//! applied load — gravity, external loads, muscle and actuator forces — must have been given to it.

use super::rnea::joint_wrench;
use crate::model::{Data, JointId, Model};
use crate::spatial::Vec3;

/// Which body of a joint the reaction acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReactionBody {
    /// The child body, at the origin of the joint's frame in it (OpenSim's `child`).
    Child,
    /// The parent body, at the origin of the joint's frame in it (OpenSim's `parent`).
    Parent,
}

/// A joint's reaction: force (N) and moment (N·m) about `point`, all in ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReaction {
    /// Force on the body, N, ground axes.
    pub force: Vec3,
    /// Moment on the body about `point`, N·m, ground axes.
    pub moment: Vec3,
    /// Where it acts: the origin of the joint's frame on the body, m, in ground.
    pub point: Vec3,
}

/// The reaction of `joint` on `body` from the last [`super::rnea`] call in `data` (which left the
/// poses of the bodies in ground, `Data::body_pose`).
pub fn joint_reaction(
    model: &Model,
    data: &Data,
    joint: JointId,
    body: ReactionBody,
) -> JointReaction {
    let j = &model.joints()[joint.0];
    let on_child = joint_wrench(model, data, joint);
    let child = data.body_pose(j.child);
    let child_point = child.transform_point(&j.child_offset.translation);
    match body {
        ReactionBody::Child => JointReaction {
            force: on_child.force,
            moment: on_child.moment,
            point: child_point,
        },
        ReactionBody::Parent => {
            let parent = data.body_pose(j.parent);
            let parent_point = parent.transform_point(&j.parent_offset.translation);
            let force = -on_child.force;
            JointReaction {
                force,
                moment: -on_child.moment - (parent_point - child_point).cross(&force),
                point: parent_point,
            }
        }
    }
}
