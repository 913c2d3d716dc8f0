//! A model's state by coordinate names, in degrees for angles and metres for lengths (per second
//! and per second squared for speeds and accelerations), as three groups that build on each other:
//! a pose, a pose with speeds, and a pose with speeds and accelerations.

use borelli_core::model::Model;
use clap::Args;

use crate::coordinates::{parse_set, to_model_units};

/// `--set`: a pose.
#[derive(Debug, Clone, Default, Args)]
pub struct PoseArgs {
    /// Set a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    /// Coordinates not named stay at their defaults.
    #[arg(long = "set", value_name = "COORD=VALUE", value_parser = parse_set, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,
}

impl PoseArgs {
    /// The values in the model's units (rad or m), by name.
    pub fn values(&self, model: &Model) -> Vec<(String, f64)> {
        to_model_units(model, &self.set)
    }
}

/// `--set` and `--speed`: a pose and its speeds.
#[derive(Debug, Clone, Default, Args)]
pub struct StateArgs {
    #[command(flatten)]
    pub pose: PoseArgs,
    /// A coordinate's speed: COORD=VALUE in deg/s (m/s for translations); repeat for more.
    /// Coordinates not named are at rest.
    #[arg(long = "speed", value_name = "COORD=DEG/S", value_parser = parse_set, allow_hyphen_values = true)]
    pub speed: Vec<(String, f64)>,
}

impl StateArgs {
    /// The speeds in the model's units (rad/s or m/s), by name.
    pub fn speeds(&self, model: &Model) -> Vec<(String, f64)> {
        to_model_units(model, &self.speed)
    }
}

/// `--set`, `--speed` and `--acceleration`: the state inverse dynamics takes.
#[derive(Debug, Clone, Default, Args)]
pub struct DynamicStateArgs {
    #[command(flatten)]
    pub state: StateArgs,
    /// A coordinate's acceleration: COORD=VALUE in deg/s² (m/s² for translations); repeat for
    /// more.
    #[arg(long = "acceleration", value_name = "COORD=DEG/S²", value_parser = parse_set, allow_hyphen_values = true)]
    pub acceleration: Vec<(String, f64)>,
}

impl DynamicStateArgs {
    /// The accelerations in the model's units (rad/s² or m/s²), by name.
    pub fn accelerations(&self, model: &Model) -> Vec<(String, f64)> {
        to_model_units(model, &self.acceleration)
    }

    /// Whether any of `--set`, `--speed`, `--acceleration` is given.
    pub fn is_given(&self) -> bool {
        !(self.state.pose.set.is_empty()
            && self.state.speed.is_empty()
            && self.acceleration.is_empty())
    }
}
