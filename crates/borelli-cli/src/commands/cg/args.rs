//! The flags of `borelli cg`.

use clap::Args;

use crate::coordinates;
use crate::model_arg::ModelArgs;

/// Centre of gravity `Σ mᵢ pᵢ / Σ mᵢ` of the whole model or of the segments named with --segment, in
/// one pose: in ground (m) and, with --frame, in that segment's frame.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli cg notesbook-arm                                  # the arm held horizontal: 0.292 m from the shoulder
  borelli cg notesbook-arm --segment forearm --segment hand --set elbow_flexion=90
  borelli cg whole-body --sex female --height 1.65 --mass 60 --frame pelvis")]
pub struct CgArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Set a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    #[arg(long = "set", value_name = "COORD=VALUE", value_parser = coordinates::parse_set)]
    pub set: Vec<(String, f64)>,
    /// A segment to include; repeat for more [default: every segment].
    #[arg(long = "segment", value_name = "NAME")]
    pub segments: Vec<String>,
    /// Also give the centre of gravity in this segment's frame.
    #[arg(long, value_name = "SEGMENT")]
    pub frame: Option<String>,
}
