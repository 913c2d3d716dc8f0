//! `borelli fd`: forward dynamics (NotesBook §6.1, "given the muscle actuation forces, calculate
//! the motion") through `borelli_io::tools::forward_dynamics`: a simulation from an initial state
//! under joint torques, muscle tensions or muscle excitations, and loads, with the joint limits as
//! stiff springs, written as fd.csv, plots of the coordinates, the energy and the muscles, and an
//! animation; the energy drift per second measures the integration error.

mod args;
mod render;
mod run;

pub use args::FdArgs;
pub use run::run;
