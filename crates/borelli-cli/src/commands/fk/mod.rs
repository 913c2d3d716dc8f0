//! `borelli fk`: forward kinematics in one pose: every point, body and muscle, and the Jacobian of
//! the end point (NotesBook §4.2.1), computed by `borelli_io::tools::forward_kinematics`.

mod args;
mod render;
mod run;

pub use args::FkArgs;
pub use run::run;
