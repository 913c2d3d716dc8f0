//! `borelli dynamics-check`: rigid-body dynamics on a batch of states read from a JSON file —
//! inverse dynamics (RNEA), the mass matrix (CRBA) and forward dynamics (ABA) — with each state's
//! consistency checks between the three algorithms (NotesBook ch. 6; Featherstone 2008 ch. 5–7).
//! The batch format is `borelli_io::dynamics_states`, the check
//! `borelli_io::tools::dynamics_check`.
//!
//! The states and results are in SI units in the core's conventions (rad, m, rad/s, m/s, N·m, N;
//! a free joint's `q = [x y z qx qy qz qw]` and `v` = linear then angular velocity in the child
//! frame, as Pinocchio's free-flyer), so they can be exchanged with other dynamics engines directly.

mod args;
mod render;
mod run;

pub use args::DynamicsCheckArgs;
pub use run::run;
