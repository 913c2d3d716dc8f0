//! The C3D flags of the commands that read marker or force-platform files: how a C3D lab's axes
//! map onto Borelli's, and when a force platform counts as unloaded.

use borelli_io::c3d::{C3dSettings, LabAxes};
use clap::Args;

/// How a `.c3d` marker or ground-reaction file is converted.
#[derive(Debug, Clone, Args)]
pub struct C3dArgs {
    /// For .c3d input: the rotation from the lab's axes to Borelli's (+X anterior, +Y up, +Z
    /// right), AXIS:DEG[,AXIS:DEG…] applied left to right; x:-90 turns a Z-up lab's +Z into +Y
    /// [default: as recorded].
    #[arg(
        long = "c3d-axes",
        value_name = "AXIS:DEG,...",
        allow_hyphen_values = true
    )]
    pub axes: Option<LabAxes>,
    /// For .c3d input: vertical force, N, at or below which a force platform is unloaded (its
    /// centre of pressure and free torque written as 0).
    #[arg(long = "c3d-threshold", value_name = "N", default_value_t = 0.0, value_parser = parse_threshold)]
    pub threshold: f64,
}

impl C3dArgs {
    /// The settings the io readers take.
    pub fn settings(&self) -> C3dSettings {
        C3dSettings {
            axes: self.axes.unwrap_or_default(),
            force_threshold: self.threshold,
        }
    }
}

fn parse_threshold(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|f| f.is_finite() && *f >= 0.0)
        .ok_or_else(|| format!("'{s}' is not a force ≥ 0 in N"))
}
