//! The flags of `borelli scale`.

use std::path::PathBuf;

use clap::Args;

/// Scale a generic OpenSim model to a subject as OpenSim's ScaleTool does: segment factors from
/// marker-pair distances on a static trial and manual scales (in the setup's scaling_order),
/// masses brought to the subject's, joint frames, path points, wrap surfaces, markers and muscle
/// lengths scaled; then the static pose solved by inverse kinematics and the markers moved onto
/// the trial's. Writes the setup's scaled model, scale set, static pose and marker-placed model
/// (.osim files that keep everything the generic model had).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli scale --setup subject01_Setup_Scale.xml
  borelli scale --setup Setup_Scale.xml --model FullBodyModel_Hamner2010_v2_0.osim --output scaled/
  borelli scale --setup subject01_Setup_Scale.xml --format json")]
pub struct ScaleArgs {
    /// An OpenSim ScaleTool setup (.xml); paths relative to its folder.
    #[arg(long, value_name = "FILE.xml")]
    pub setup: PathBuf,
    /// The generic model (.osim), in place of the setup's model_file (required when that is
    /// Unassigned).
    #[arg(long, value_name = "GENERIC.osim")]
    pub model: Option<PathBuf>,
    /// Write every output into DIR (created if missing) under its own file name, instead of
    /// where the setup puts it.
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
}
