use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::c3d_arg::C3dArgs;

/// Run an OpenSim AnalyzeTool setup: static optimization (muscle activations and forces of least
/// effort), joint reaction loads, muscle analysis.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli analyze --setup subject01_Setup_StaticOptimization.xml
  borelli analyze --setup subject01_Setup_JointReaction.xml
  borelli analyze --setup subject01_Setup_StaticOptimization.xml --method nnls --output nnls
  borelli analyze --setup subject01_Setup_StaticOptimization.xml --exponent 3")]
pub struct AnalyzeArgs {
    /// The AnalyzeTool setup (.xml); relative paths inside it resolve against its folder.
    #[arg(long)]
    pub setup: PathBuf,
    /// Write every table to this folder instead of the setup's <results_directory>.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The static optimization's muscle-force method: OpenSim's least effort, or the NotesBook's
    /// pseudoinverse or non-negative least squares, over the same frames.
    #[arg(long, value_enum, default_value_t = Method::LeastEffort)]
    pub method: Method,
    /// The exponent p of the least effort Σ|a|^p, replacing the setup's <activation_exponent>.
    #[arg(long)]
    pub exponent: Option<f64>,
    /// The joint reaction's forces file, replacing the setup's <forces_file>.
    #[arg(long)]
    pub forces: Option<PathBuf>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

/// A static optimization method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Least Σ|a|^p within the activation and control bounds (OpenSim's static optimization).
    LeastEffort,
    /// The least-squares controls with no bounds (muscles may push).
    Pseudoinverse,
    /// Non-negative least squares: muscles pull, actuators free.
    Nnls,
}
