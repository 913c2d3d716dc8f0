//! Ideal actuators: forces whose size a control sets, as OpenSim's `CoordinateActuator`,
//! `PointActuator` and `TorqueActuator` define them (the residual and reserve actuators of a
//! static optimization or CMC). Each delivers `control × optimal_force`:
//!
//! - on a coordinate: a generalized force (N·m or N) along it;
//! - at a point of a body: a force along a direction fixed in ground or in the body;
//! - on a body: a couple about an axis fixed in ground or in the body, and its opposite on a
//!   second body (ground when absent).

use nalgebra::DMatrix;

use super::{ExternalLoad, LoadFrame};
use crate::kinematics::{point_jacobian_full, KinematicsError};
use crate::model::{BodyId, CoordinateId, Data, Model};
use crate::spatial::Vec3;

/// An actuator with its strength and control bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Its name (OpenSim's `name`, a column of the results).
    pub name: String,
    /// What it acts on.
    pub kind: ActuatorKind,
    /// Force (N) or torque (N·m) at a control of 1 (OpenSim's `optimal_force`), > 0.
    pub optimal_force: f64,
    /// Smallest control (OpenSim's `min_control`; `−∞` for none).
    pub min_control: f64,
    /// Largest control (OpenSim's `max_control`; `+∞` for none).
    pub max_control: f64,
}

/// What an [`Actuator`] acts on, and in which axes.
#[derive(Debug, Clone, PartialEq)]
pub enum ActuatorKind {
    /// A generalized force along one coordinate (`CoordinateActuator`).
    Coordinate {
        /// The coordinate.
        coordinate: CoordinateId,
    },
    /// A force at a point of a body (`PointActuator`).
    Point {
        /// The body it pushes.
        body: BodyId,
        /// The point, m: in the body frame, or in ground when `point_in_ground`.
        point: Vec3,
        /// Whether `point` is a location in ground (the force then acts at that place).
        point_in_ground: bool,
        /// Unit direction of the force, in ground axes when `force_in_ground`, else the body's.
        direction: Vec3,
        /// Whether `direction` is fixed in ground.
        force_in_ground: bool,
    },
    /// A couple on `body`, its opposite on `reaction_body` (`TorqueActuator` `bodyA`, `bodyB`).
    Torque {
        /// The body the couple turns (`bodyA`).
        body: BodyId,
        /// The body that takes the opposite couple (`bodyB`; ground for none).
        reaction_body: BodyId,
        /// Unit axis, in ground axes when `axis_in_ground`, else `body`'s.
        axis: Vec3,
        /// Whether `axis` is fixed in ground.
        axis_in_ground: bool,
    },
}

impl Actuator {
    /// The loads it applies at `force` (N or N·m, that is control × optimal force) on the bodies,
    /// appended to `loads`: a force at its point, or a couple and its opposite. A coordinate
    /// actuator applies none (see [`Actuator::coordinate`]). `data` holds the poses of the last
    /// forward-kinematics call; only a couple about an axis fixed in its body needs them, to
    /// turn the opposite couple into ground axes.
    pub fn push_loads(&self, force: f64, data: &Data, loads: &mut Vec<ExternalLoad>) {
        match &self.kind {
            ActuatorKind::Coordinate { .. } => {}
            ActuatorKind::Point {
                body,
                point,
                point_in_ground,
                direction,
                force_in_ground,
            } => {
                let frame = match (point_in_ground, force_in_ground) {
                    (false, true) => LoadFrame::World,
                    (false, false) => LoadFrame::Body,
                    // A point in ground: the force goes through that place, in ground axes.
                    (true, _) => LoadFrame::GroundPoint,
                };
                loads.push(ExternalLoad {
                    label: self.name.clone(),
                    body: *body,
                    point: *point,
                    force: direction * force,
                    torque: Vec3::zeros(),
                    frame,
                });
            }
            ActuatorKind::Torque {
                body,
                reaction_body,
                axis,
                axis_in_ground,
            } => {
                let frame = if *axis_in_ground {
                    LoadFrame::World
                } else {
                    LoadFrame::Body
                };
                loads.push(ExternalLoad {
                    label: self.name.clone(),
                    body: *body,
                    point: Vec3::zeros(),
                    force: Vec3::zeros(),
                    torque: axis * force,
                    frame,
                });
                if reaction_body.0 != 0 {
                    let n = if *axis_in_ground {
                        *axis
                    } else {
                        data.body_pose(*body).rotation * axis
                    };
                    loads.push(ExternalLoad {
                        label: format!("{} (reaction)", self.name),
                        body: *reaction_body,
                        point: Vec3::zeros(),
                        force: Vec3::zeros(),
                        torque: -n * force,
                        frame: LoadFrame::World,
                    });
                }
            }
        }
    }

    /// The coordinate a coordinate actuator drives; `None` for the others.
    pub fn coordinate(&self) -> Option<CoordinateId> {
        match self.kind {
            ActuatorKind::Coordinate { coordinate } => Some(coordinate),
            _ => None,
        }
    }

    /// The generalized force (len nv, N·m or N in the `v` order) of a unit force of the actuator
    /// (1 N or 1 N·m) at the pose of the last forward-kinematics call in `data`: `e_k` for a
    /// coordinate, `J_pᵀ d` for a force along `d` at a point, `(J_ω,A − J_ω,B)ᵀ n` for a couple
    /// about `n` (Featherstone 2008 §2.13: the generalized force of a spatial force is its
    /// projection through the Jacobian's transpose). `jacobian` is a 6 × nv buffer.
    pub fn unit_generalized_force(
        &self,
        model: &Model,
        data: &Data,
        jacobian: &mut DMatrix<f64>,
        out: &mut [f64],
    ) -> Result<(), KinematicsError> {
        if out.len() != model.nv() {
            return Err(KinematicsError::WrongLength {
                what: "actuator generalized-force buffer",
                expected: model.nv(),
                found: out.len(),
            });
        }
        out.fill(0.0);
        match &self.kind {
            ActuatorKind::Coordinate { coordinate } => {
                out[model.coordinate(*coordinate).v_index] = 1.0;
            }
            ActuatorKind::Point {
                body,
                point,
                point_in_ground,
                direction,
                force_in_ground,
            } => {
                let pose = data.body_pose(*body);
                let local = if *point_in_ground {
                    pose.rotation.transpose() * (point - pose.translation)
                } else {
                    *point
                };
                let d = if *force_in_ground {
                    *direction
                } else {
                    pose.rotation * direction
                };
                point_jacobian_full(model, data, *body, &local, jacobian)?;
                for (k, o) in out.iter_mut().enumerate() {
                    *o = d.x * jacobian[(0, k)] + d.y * jacobian[(1, k)] + d.z * jacobian[(2, k)];
                }
            }
            ActuatorKind::Torque {
                body,
                reaction_body,
                axis,
                axis_in_ground,
            } => {
                let n = if *axis_in_ground {
                    *axis
                } else {
                    data.body_pose(*body).rotation * axis
                };
                for (b, sign) in [(*body, 1.0), (*reaction_body, -1.0)] {
                    if b.0 == 0 {
                        continue;
                    }
                    point_jacobian_full(model, data, b, &Vec3::zeros(), jacobian)?;
                    for (k, o) in out.iter_mut().enumerate() {
                        *o += sign
                            * (n.x * jacobian[(3, k)]
                                + n.y * jacobian[(4, k)]
                                + n.z * jacobian[(5, k)]);
                    }
                }
            }
        }
        Ok(())
    }
}
