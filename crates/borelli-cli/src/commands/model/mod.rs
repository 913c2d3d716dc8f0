//! `borelli model`: what a model holds (`info`), its mobility (`mobility`), the built-in models
//! (`list`), and a model written as a model file of its own (`export`).

mod args;
mod render;
mod run;

pub use args::ModelCommand;
pub use run::run;
