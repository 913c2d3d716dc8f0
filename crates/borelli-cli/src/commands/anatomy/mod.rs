//! `borelli anatomy`: anatomy as data: the main joints, their classification, normal ranges of
//! motion, the muscles that move them, and typical accelerations (NotesBook ch. 2–4), from the
//! library's [`borelli_io::tools::anatomy`].

mod args;
mod render;
mod run;

pub use args::AnatomyCommand;
pub use run::run;
