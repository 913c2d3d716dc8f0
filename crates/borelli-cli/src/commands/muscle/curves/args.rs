//! The flags of `borelli muscle curves`.

use std::path::PathBuf;

use clap::Args;

use crate::flags::muscle_model::MuscleModelArgs;
use crate::model_arg::Subject;

/// Plot every muscle curve of NotesBook chapter 3 into the output directory (an SVG and a CSV of
/// the same samples for each) and print the files and key numbers.
///
/// The curves are drawn for a generic muscle: F₀ = 900 N (the book's 10 cm² at 90 N/cm²), optimal
/// fibre length 0.10 m, tendon slack length 0.20 m, no pennation, v_max = 10 l_M0/s (so
/// v₀ = 1 m/s), Hill curvature a/F₀ = 0.25 (Thelen 2003) and eccentric plateau 1.8 F₀. The
/// moment–angle curve is drawn for a muscle of a model (default: the NotesBook elbow's biceps),
/// with the physiology the model gives it and the --curves and --tendon asked for.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli muscle curves                              # everything into borelli-output/muscle-curves/
  borelli muscle curves --curves thelen2003 --output thelen
  borelli muscle curves --model notesbook-arm --muscle biceps --coordinate elbow_flexion --tendon rigid")]
pub struct CurvesArgs {
    /// Directory the files are written into (created if missing).
    #[arg(
        long,
        short,
        value_name = "DIR",
        default_value = "borelli-output/muscle-curves"
    )]
    pub output: PathBuf,
    #[command(flatten)]
    pub muscle_model: MuscleModelArgs,
    /// Model of the moment–angle curve: a built-in name or a model file.
    #[arg(long, value_name = "MODEL", default_value = "notesbook-elbow")]
    pub model: String,
    /// Subject (sex) of a built-in model that has both [default: male].
    #[arg(long, visible_alias = "sex", value_enum)]
    pub subject: Option<Subject>,
    /// Muscle of the moment–angle curve (it needs Hill-type parameters).
    #[arg(long, value_name = "NAME", default_value = "biceps")]
    pub muscle: String,
    /// Coordinate the moment–angle curve sweeps over its range [default: the free coordinate about
    /// which the muscle has the largest moment arm at mid-range].
    #[arg(long, value_name = "COORD")]
    pub coordinate: Option<String>,
}
