//! The flags of `borelli muscle analyze`.

use std::path::PathBuf;

use clap::Args;

use crate::flags::muscle_model::{ActivationArg, MuscleModelArgs};
use crate::flags::TrajectoryArgs;
use crate::model_arg::ModelArgs;

/// Analyse every muscle of a model over a motion: muscle_analysis.csv and plots of lengths, moment
/// arms, pennation and tendon forces, written into the output directory.
///
/// Muscles whose model gives their physiology (the NotesBook arm's and elbow's biceps and triceps,
/// an OpenSim model's muscles, a model file's muscles with a [muscles.physiology] table) get their
/// fibre length, pennation angle and tendon force from the muscle–tendon equilibrium at the
/// motion's muscle–tendon velocity, with their own parameters and the --curves and --tendon asked
/// for (OpenSim's tables: with each muscle's own curves and tendon); the others get their geometry
/// only, and the summary says so.
///
/// The motion is a synthetic --trajectory, a recorded --motion (a .mot/.sto of coordinates, as IK
/// writes it, on any MODEL), or the coordinates file of an OpenSim AnalyzeTool --setup with a
/// MuscleAnalysis; with none of them, every unlocked coordinate with a finite range moves from its
/// minimum to its maximum (cycloidal, 2 s). A recorded motion is prepared as OpenSim's tools prepare it (padded, optionally
/// low-pass filtered, splined for the speeds) and also written as OpenSim's MuscleAnalysis tables:
/// NAME_MuscleAnalysis_Length.sto, _FiberLength.sto, _TendonLength.sto and (always with --motion,
/// with compute_moments in a setup) _MomentArm_COORD.sto and _Moment_COORD.sto (tendon force ×
/// moment arm at --activation).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli muscle analyze notesbook-elbow --trajectory cycloidal:elbow_flexion=0..145:2
  borelli muscle analyze notesbook-elbow --trajectory linear:elbow_flexion=145..0:1 --activation 0.5 --tendon rigid
  borelli muscle analyze notesbook-arm --curves degroote2016 --output arm-muscles
  borelli muscle analyze subject01_simbody.osim --motion subject01_walk1_ik.mot --lowpass 6 --time-range 0.5 1.5
  borelli muscle analyze --setup Setup_Analyze.xml")]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The synthetic motion [default: every unlocked coordinate with a finite range from its
    /// minimum to its maximum, cycloidal, 2 s].
    #[command(flatten)]
    pub trajectory: TrajectoryArgs,
    /// A recorded motion (.mot/.sto of coordinates: rotational ones in degrees when its header says
    /// inDegrees=yes) on MODEL, analysed at its own time stamps.
    #[arg(long, value_name = "FILE.mot", conflicts_with_all = ["setup", "trajectory"])]
    pub motion: Option<PathBuf>,
    /// Low-pass cutoff for --motion's coordinates, Hz (OpenSim's padded, zero-phase third-order
    /// Butterworth filter) [default: not filtered].
    #[arg(long, value_name = "HZ", requires = "motion")]
    pub lowpass: Option<f64>,
    /// First and last times of --motion analysed, s [default: the whole motion].
    #[arg(long, num_args = 2, value_names = ["A", "B"], requires = "motion")]
    pub time_range: Option<Vec<f64>>,
    /// An OpenSim AnalyzeTool setup (.xml) with a MuscleAnalysis: its model, coordinates file, time
    /// range, low-pass cutoff, muscle and coordinate lists, paths relative to the setup file;
    /// written to its results_directory (created if missing), or --output. MODEL is not used.
    #[arg(long, value_name = "SETUP.xml", conflicts_with = "trajectory")]
    pub setup: Option<PathBuf>,
    /// Directory the files are written into (created if missing) [default:
    /// borelli-output/muscle-analyze; with --setup, its results_directory].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub muscle_model: MuscleModelArgs,
    #[command(flatten)]
    pub activation: ActivationArg,
}
