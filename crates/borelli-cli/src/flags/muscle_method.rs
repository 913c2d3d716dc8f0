//! How a load is shared among the muscles: the method and its parameters, and the contraction
//! whose specific tension sets each muscle's capacity.

use anyhow::{bail, Result};
use borelli_core::model::Model;
use borelli_core::statics::ContractionType;
use borelli_io::tools::muscle_method::MuscleMethod;
use clap::{Args, ValueEnum};

use crate::model_arg::names;

/// `--method`, `--muscle`, `--antagonist-tension`, `--exponent`, `--contraction`.
#[derive(Debug, Clone, Args)]
pub struct MuscleMethodArgs {
    /// How the load is shared among the muscles [default: torques, no muscles].
    #[arg(long, value_enum, value_name = "METHOD")]
    pub method: Option<MethodArg>,
    /// single: the muscle that pulls.
    #[arg(long, value_name = "NAME")]
    pub muscle: Option<String>,
    /// pretension: tension every antagonist holds, N.
    #[arg(long, value_name = "N", value_parser = non_negative)]
    pub antagonist_tension: Option<f64>,
    /// static-opt: the exponent p of Σ (t/Fmax)^p, p ≥ 1 [default: 2].
    #[arg(long, value_name = "P")]
    pub exponent: Option<f64>,
    /// Contraction whose specific tension sets each muscle's capacity (NotesBook §3.2).
    #[arg(long, value_enum, default_value_t = ContractionArg::Isometric)]
    pub contraction: ContractionArg,
}

impl MuscleMethodArgs {
    /// The method the flags name on `model`, with `default` (a study's) where `--method` is not
    /// given and `default_tension` where `--antagonist-tension` is not; flags that belong to
    /// another method are refused, as is a method missing its parameter.
    pub fn method(
        &self,
        model: &Model,
        default: Option<MethodArg>,
        default_tension: Option<f64>,
    ) -> Result<MuscleMethod> {
        let method = self.method.or(default).unwrap_or(MethodArg::Torques);
        if self.muscle.is_some() && method != MethodArg::Single {
            bail!("--muscle applies to --method single only");
        }
        if self.antagonist_tension.is_some() && method != MethodArg::Pretension {
            bail!("--antagonist-tension applies to --method pretension only");
        }
        if self.exponent.is_some() && method != MethodArg::StaticOpt {
            bail!("--exponent applies to --method static-opt only");
        }
        Ok(match method {
            MethodArg::Torques => MuscleMethod::Torques,
            MethodArg::Single => {
                let Some(muscle) = self.muscle.clone() else {
                    bail!(
                        "--method single needs --muscle NAME; the muscles of model '{}' are: {}",
                        model.name(),
                        names(model.muscles().iter().map(|m| m.name.as_str()))
                    );
                };
                MuscleMethod::Single { muscle }
            }
            MethodArg::Pinv => MuscleMethod::Pinv,
            MethodArg::Nnls => MuscleMethod::Nnls,
            MethodArg::Pretension => {
                let Some(antagonist_tension) = self.antagonist_tension.or(default_tension) else {
                    bail!("--method pretension needs --antagonist-tension N (the NotesBook uses 80 N for the male arm, 60 N for the female)");
                };
                MuscleMethod::Pretension { antagonist_tension }
            }
            MethodArg::StaticOpt => MuscleMethod::StaticOpt {
                exponent: self.exponent.unwrap_or(2.0),
            },
        })
    }
}

/// `--method`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Joint torques and reactions, no muscles.
    Torques,
    /// One muscle (--muscle) pulls; the others are slack.
    Single,
    /// Minimum norm of tensions and reactions (the NotesBook's pinv); muscles may push.
    Pinv,
    /// Antagonists at --antagonist-tension, agonists solved, roles switched as needed.
    Pretension,
    /// Non-negative least squares on the tensions; reactions keep their sign freedom.
    Nnls,
    /// Static optimization: minimum Σ (t/Fmax)^p within 0 ≤ t ≤ Fmax (--exponent, default 2).
    #[value(name = "static-opt")]
    StaticOpt,
}

/// `--contraction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ContractionArg {
    /// 30 N/cm².
    Isometric,
    /// 20–24 N/cm².
    Concentric,
    /// 40–48 N/cm².
    Eccentric,
    /// 90 N/cm².
    Maximal,
}

impl ContractionArg {
    /// The core's contraction type.
    pub fn core(self) -> ContractionType {
        match self {
            ContractionArg::Isometric => ContractionType::Isometric,
            ContractionArg::Concentric => ContractionType::Concentric,
            ContractionArg::Eccentric => ContractionType::Eccentric,
            ContractionArg::Maximal => ContractionType::Maximal,
        }
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a non-negative number of newtons")),
    }
}
