//! Rigid-body dynamics of any model (NotesBook ch. 6) in Featherstone's spatial-vector form, body
//! frames throughout: recursive Newton–Euler inverse dynamics with every joint's reaction, the
//! composite-rigid-body mass matrix, the articulated-body forward dynamics, energy, time integration
//! (RK4, Dormand–Prince 5(4)), forward simulation, and muscle tensions from inverse dynamics.

mod aba;
mod body_forces;
mod crba;
mod energy;
pub mod integrate;
mod joint_reaction;
mod matrix_form;
mod muscle_forces;
mod rnea;
mod simulate;

pub use aba::aba;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use integrate::{
    DormandPrinceSettings, IntegrationError, IntegrationStats, Integrator, IntegratorWorkspace,
    Rk4Settings,
};
pub use joint_reaction::{joint_reaction, JointReaction, ReactionBody};
pub use matrix_form::{matrix_form, MatrixForm};
pub use muscle_forces::{dynamic_muscle_forces, dynamic_muscle_forces_over_motion, InertialLoads};
pub use rnea::{joint_wrench, rnea};
pub use simulate::{
    momentum, simulate, simulate_with_progress, Drive, DriveFunction, EnergyDrift, ForwardDynamics,
    Inputs, LimitSprings, Momentum, MuscleDrive, Simulation, SimulationError, SimulationSettings,
    MINIMUM_ACTIVATION, WORK_STATES,
};
