//! The flags of `borelli fk`.

use clap::Args;

use crate::coordinates;
use crate::model_arg::ModelArgs;

/// Forward kinematics: positions of every point, poses of every body, muscle lengths, angles and
/// moment arms, and the end point's Jacobian, in one pose.
///
/// Coordinates not given with --set stay at their defaults. Values outside a coordinate's range are
/// computed and reported as warnings.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli fk notesbook-arm --set shoulder_flexion=-135 --set elbow_flexion=90 --set wrist_flexion=45
  borelli fk notesbook-arm --subject female --set elbow_flexion=90 --format json")]
pub struct FkArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Set a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    #[arg(long = "set", value_name = "COORD=VALUE", value_parser = coordinates::parse_set)]
    pub set: Vec<(String, f64)>,
    /// Point whose Jacobian is analysed [default: hand_tip, tip, or the model's last landmark].
    #[arg(long, value_name = "POINT")]
    pub point: Option<String>,
}
