//! `borelli simulate`: a motion through forward kinematics (`borelli_io::tools::simulate`),
//! written as a CSV table, plots and a stick-figure animation. With no arguments: the NotesBook's
//! FPK trajectory of the male arm (§4.2.1).

mod args;
mod render;
mod run;

pub use args::SimulateArgs;
pub use run::run;
