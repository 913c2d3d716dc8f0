//! Loads on the bodies of a model, below statics and dynamics both: ideal actuators whose control
//! sets a force ([`Actuator`]: on a coordinate, at a point, a couple), an external force and couple
//! at a point of a body ([`ExternalLoad`], in ground or body axes), a force and moment about a point
//! ([`Wrench`]), and the d'Alembert inertial loads of a motion ([`inertial_loads`], NotesBook §6.2),
//! which added to the external loads turn the Newton–Euler equations into static equilibrium.

mod actuator;
mod error;
mod external_load;
mod inertial;
mod wrench;

pub use actuator::{Actuator, ActuatorKind};
pub use error::LoadError;
pub use external_load::{ExternalLoad, LoadFrame};
pub use inertial::inertial_loads;
pub use wrench::Wrench;
