//! The flags of `borelli statics`.

use std::path::PathBuf;

use borelli_io::tools::statics::StaticsStudy;
use clap::{Args, ValueEnum};

use crate::flags::{LoadArgs, MuscleMethodArgs, PoseArgs, TrajectoryArgs};
use crate::model_arg::ModelArgs;

/// Statics: the muscle tensions and joint reactions that hold a pose against gravity and loads
/// (NotesBook §5.2).
///
/// With --method the equilibrium equations are solved for muscle tensions and joint reactions:
/// single (one muscle pulls, --muscle), pinv (minimum norm of all unknowns; muscles may push),
/// nnls (least squares with non-negative tensions and free reactions), pretension (antagonists held at
/// --antagonist-tension, the NotesBook's acceptable method) or static-opt (minimum Σ (t/Fmax)^p within
/// each muscle's capacity, --exponent p). Without
/// --method (or with torques) the joint torques an actuator at each joint would supply are printed,
/// with the reactions, and no muscles.
///
/// Reactions are the force and moment on the child segment from the parent, in ground axes, the
/// moment about the joint centre. A negative tension means the muscle would have to push, which is
/// physically impossible; it is flagged.
#[derive(Debug, Args)]
#[command(mut_arg("model", |a| a.default_value("notesbook-elbow")))]
#[command(after_help = "Examples:
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method pinv
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method static-opt --exponent 3
  borelli statics notesbook-elbow --set elbow_flexion=100 --load hand_tip=0,-22.24   # joint torques
  borelli statics notesbook-arm --set shoulder_flexion=-90 --set elbow_flexion=90 --no-gravity --load hand_tip=10,0
  borelli statics --trajectory cycloidal:elbow_flexion=10..145:10s --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli statics --study notesbook-elbow                 # NotesBook §5.2: pre-tension 80 N over the motion
  borelli statics --study notesbook-elbow --subject female --method pinv --output female-pinv")]
pub struct StaticsArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub pose: PoseArgs,
    #[command(flatten)]
    pub loads: LoadArgs,
    #[command(flatten)]
    pub methods: MuscleMethodArgs,
    #[command(flatten)]
    pub motion: TrajectoryArgs,
    /// A built-in study: its model, motion, load and method; flags given as well override them.
    #[arg(long, value_enum, conflicts_with_all = ["model", "trajectory", "set"])]
    pub study: Option<StudyArg>,
    /// Directory the files are written into (created if missing) [default: borelli-output/statics
    /// with a motion; in one pose nothing is written unless given, then statics.json].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

/// The built-in studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StudyArg {
    /// NotesBook §5.2: the elbow from 10° to 145° (cycloidal, 10 s), 22.24 N at the hand tip,
    /// antagonist pre-tension 80 N (male) or 60 N (female).
    NotesbookElbow,
}

impl StudyArg {
    /// The library's study.
    pub fn study(self) -> StaticsStudy {
        match self {
            StudyArg::NotesbookElbow => StaticsStudy::NotesbookElbow,
        }
    }
}
