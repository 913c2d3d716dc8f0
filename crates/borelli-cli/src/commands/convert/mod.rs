//! `borelli convert`: a C3D file as the text files OpenSim's tools read, the markers as a `.trc`
//! and the force platforms' ground reactions as a GRF `.mot` (FORMATS.md §1, §2), by the
//! library's [`borelli_io::tools::c3d_conversion`].

mod args;
mod render;
mod run;

pub use args::ConvertArgs;
pub use run::run;
