//! `borelli anthropometry`: body segment lengths, masses, centres of mass and moments of inertia
//! scaled to a subject (de Leva 1996 or Winter 2009), from the library's
//! [`borelli_io::tools::anthropometry`].

mod args;
mod render;
mod run;

pub use args::AnthropometryArgs;
pub use run::run;
