//! `borelli analyze --setup FILE`: an OpenSim AnalyzeTool setup run as `opensim-cmd run-tool`
//! runs it — each of its StaticOptimization, JointReaction and MuscleAnalysis in order, writing
//! OpenSim's tables to its results directory.

mod args;
mod render;
mod run;

pub use args::AnalyzeArgs;
pub use run::run;
