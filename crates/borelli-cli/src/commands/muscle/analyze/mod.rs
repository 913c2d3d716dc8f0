//! `borelli muscle analyze`: every muscle of a model over a motion — muscle–tendon length and
//! velocity, the moment arm about every coordinate it crosses, and, for muscles with physiology,
//! the fibre length, pennation angle and tendon force at a given activation (and passive, at
//! none) from the muscle–tendon equilibrium — as a CSV and SVG plots; over a recorded motion
//! (`--motion`) or an OpenSim AnalyzeTool setup (`--setup`), also the `.sto` tables OpenSim's
//! MuscleAnalysis writes (the library's `MuscleAnalysisTool`).

mod args;
mod render;
mod run;

pub use args::AnalyzeArgs;
pub use run::run;
