//! `borelli cg`: the centre of gravity of the whole body or of chosen segments in a pose, in ground
//! and in a segment's frame (NotesBook §5.1, the composite formula), computed by
//! `borelli_io::tools::centre_of_gravity`.

mod args;
mod render;
mod run;

pub use args::CgArgs;
pub use run::run;
