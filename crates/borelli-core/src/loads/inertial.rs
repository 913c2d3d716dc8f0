//! The d'Alembert inertial loads of a motion (NotesBook §6.2): each body's `−(I a + v ×* I v)`, which
//! added to gravity and the external loads turn the Newton–Euler equations of motion into the
//! equations of static equilibrium.

use super::{ExternalLoad, LoadFrame};
use crate::model::{BodyId, Data, Model};
use crate::spatial::Vec3;

/// The d'Alembert inertial load of every body, `−(I a + v ×* I v)`, as body-axes loads at the body
/// origins, for the pose, twists and accelerations of the last
/// [`crate::kinematics::forward_kinematics_acceleration`] call. Added to the external loads of the
/// static equilibrium equations they give the dynamic equations of motion (Newton–Euler).
pub fn inertial_loads(model: &Model, data: &Data) -> Vec<ExternalLoad> {
    (1..model.bodies().len())
        .filter(|&i| model.bodies()[i].mass > 0.0 || model.bodies()[i].inertia.abs().max() > 0.0)
        .map(|i| {
            let inertia = model.spatial_inertia(BodyId(i));
            let v = data.body_velocity(BodyId(i));
            let a = data.body_acceleration(BodyId(i));
            let f = inertia.apply(&a) + v.cross_force(&inertia.apply(&v));
            ExternalLoad {
                label: format!("inertia of {}", model.bodies()[i].name),
                body: BodyId(i),
                point: Vec3::zeros(),
                force: -f.linear,
                torque: -f.angular,
                frame: LoadFrame::Body,
            }
        })
        .collect()
}
