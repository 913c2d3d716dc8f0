//! The flags of `borelli convert`.

use std::path::PathBuf;

use clap::Args;

use crate::c3d_arg::C3dArgs;

/// Convert a C3D file into OpenSim's text files: its markers as FILE.trc (in POINT:UNITS) and,
/// when it has force platforms, their ground reactions on the subject as FILE_grf.mot (force,
/// centre of pressure and free torque per plate, at the analog rate, columns named as OpenSim's
/// GRF files: ground_force_vx…, 1_ground_force_vx… for the second plate).
///
/// The files go beside the C3D file unless --output names a folder, as the trial's other files
/// are looked for beside it; a file replaced is said on stderr.
///
/// --format csv: one row, the counts and the files written.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli convert walk.c3d
  borelli convert walk.c3d --c3d-axes x:-90 --c3d-threshold 20 --output converted")]
pub struct ConvertArgs {
    /// The C3D file.
    #[arg(value_name = "FILE.c3d")]
    pub input: PathBuf,
    /// Directory the files are written into (created if missing) [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}
