//! Statics of any model (NotesBook ch. 5): centres of gravity, loads, levers and friction, the joint
//! torques and full joint reactions that hold a pose, and muscle-force redundancy — the equilibrium
//! equations solved for muscle tensions and joint reactions by the method a user chooses.

mod capacity;
mod centre_of_gravity;
mod equilibrium;
mod error;
mod friction;
mod joint_loads;
mod lever;
mod methods;
mod pseudostatics;
pub mod solvers;

pub use capacity::{muscle_capacity, ContractionType, SPECIFIC_TENSION_N_PER_CM2};
pub use centre_of_gravity::{centre_of_gravity, centre_of_gravity_from_weights};
pub use equilibrium::{equilibrium, AnalysedJoint, Equilibrium, EquilibriumOptions};
pub use error::StaticsError;
pub use friction::{impending_pull, optimal_pull, surface_force, ImpendingPull, SurfaceForce};
pub use joint_loads::{joint_loads, JointLoad};
pub use lever::{classify_lever, lever_from_positions, Lever, LeverClass, LoadPoint};
pub use methods::{
    solve_muscle_forces, JointReaction, MuscleForceMethod, MuscleForceSolution, StaticsIssue,
};
pub use pseudostatics::{
    pseudostatics, Pseudostatics, PseudostaticsEvent, PseudostaticsSample, VaryingLoads,
};
