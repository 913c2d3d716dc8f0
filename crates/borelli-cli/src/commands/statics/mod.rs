//! `borelli statics`: muscle tensions and joint reactions that hold a pose (NotesBook §5.2), in one
//! pose or along a trajectory (pseudostatics), by the method the user picks; with no method, the
//! joint torques and reactions with no muscles. The studies are `borelli_io::tools::statics`.

mod args;
mod render;
mod run;

pub use args::StaticsArgs;
pub use run::run;
