//! `borelli id`: inverse dynamics (NotesBook §6.2). The joint torques and every joint's reaction that
//! produce a motion (q, q̇, q̈) under gravity and loads, by recursive Newton–Euler; with --method, the
//! muscle tensions and structural reactions instead, the d'Alembert inertial loads added to the
//! statics equilibrium equations. In one state or along a trajectory
//! (`borelli_io::tools::dynamics`), or a measured trial as OpenSim's tool runs it ([`trial`]).

mod args;
mod render;
mod run;
mod trial;

pub use args::IdArgs;
pub use run::run;
