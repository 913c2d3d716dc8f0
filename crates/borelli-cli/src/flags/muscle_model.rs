//! The muscle-model flags: which published curve sets a Hill-type muscle uses (`--curves`), how
//! its tendon is modelled (`--tendon`), and at what activation (`--activation`).

use borelli_core::muscle::{CurveSet, TendonModel};
use clap::{Args, ValueEnum};

/// `--curves` and `--tendon`.
#[derive(Debug, Clone, Args)]
pub struct MuscleModelArgs {
    /// Published curve sets of the Hill-type muscles (force–length, force–velocity, tendon).
    #[arg(long, value_enum, value_name = "SET", default_value_t = CurvesArg::Both)]
    pub curves: CurvesArg,
    /// How the tendons are modelled.
    #[arg(long, value_enum, default_value_t = TendonArg::Compliant)]
    pub tendon: TendonArg,
}

impl MuscleModelArgs {
    /// The curve sets asked for, in order.
    pub fn curve_sets(&self) -> Vec<CurveSet> {
        self.curves.sets()
    }

    /// The tendon asked for.
    pub fn tendon_model(&self) -> TendonModel {
        self.tendon.model()
    }
}

/// `--activation`.
#[derive(Debug, Clone, Args)]
pub struct ActivationArg {
    /// Activation of every Hill-type muscle, 0 (passive) to 1 (maximal).
    #[arg(long, value_name = "A", default_value = "1", value_parser = parse_activation)]
    pub activation: f64,
}

/// Which published curve sets to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CurvesArg {
    /// Thelen (2003), OpenSim's Thelen2003Muscle.
    Thelen2003,
    /// De Groote et al. (2016), OpenSim's DeGrooteFregly2016Muscle.
    #[value(name = "degroote2016")]
    DeGroote2016,
    /// Both, side by side.
    Both,
}

impl CurvesArg {
    /// The curve sets, Thelen's first.
    pub fn sets(self) -> Vec<CurveSet> {
        match self {
            CurvesArg::Thelen2003 => vec![CurveSet::thelen2003()],
            CurvesArg::DeGroote2016 => vec![CurveSet::de_groote2016()],
            CurvesArg::Both => vec![CurveSet::thelen2003(), CurveSet::de_groote2016()],
        }
    }
}

/// How the tendon is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TendonArg {
    /// Inextensible at its slack length.
    Rigid,
    /// Elastic, along the curve set's tendon force–strain curve.
    Compliant,
}

impl TendonArg {
    /// The core's tendon model.
    pub fn model(self) -> TendonModel {
        match self {
            TendonArg::Rigid => TendonModel::Rigid,
            TendonArg::Compliant => TendonModel::Compliant,
        }
    }
}

/// Parses an activation in [0, 1] (clap value parser).
pub fn parse_activation(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(a) if (0.0..=1.0).contains(&a) => Ok(a),
        _ => Err(format!(
            "'{s}' is not an activation: a number from 0 (passive) to 1 (maximal)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn activation_outside_zero_to_one_is_refused_naming_the_value() {
        assert_eq!(parse_activation("0.5"), Ok(0.5));
        assert_eq!(parse_activation("1"), Ok(1.0));
        for bad in ["1.5", "-0.1", "NaN", "full"] {
            assert!(parse_activation(bad).unwrap_err().contains(bad), "{bad}");
        }
    }
}
