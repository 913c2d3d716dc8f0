//! `borelli ik`: inverse pose kinematics (every closed-form branch of a planar 2R/3R chain, or the
//! numerical solution for any model, NotesBook §4.2.2), and marker trials (`.trc` or `.c3d`)
//! solved frame by frame as OpenSim's IK tool solves them, from its setup file or flags.

mod args;
mod render;
mod run;

pub use args::IkArgs;
pub use run::run;
