//! `borelli scale`: OpenSim's ScaleTool from its setup file — a generic model scaled to the
//! subject by marker distances and manual factors, its markers placed on a static trial.

mod args;
mod render;
mod run;

pub use args::ScaleArgs;
pub use run::run;
