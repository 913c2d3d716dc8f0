//! The flags of `borelli anthropometry`.

use clap::{Args, ValueEnum};

use crate::model_arg::Subject;

/// Body segment parameters scaled to a subject's sex, height and mass: length, mass, centre of mass
/// from the proximal end, and principal moments of inertia about the centre of mass.
///
/// The subject is given as to the scaled built-in models (--subject, --height, --mass; de Leva's
/// mean subject by default).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli anthropometry --subject male --height 1.78 --mass 75 --segment forearm
  borelli anthropometry --subject female --height 1.65 --mass 60
  borelli anthropometry --subject male --height 1.78 --mass 75 --table winter --format json
  borelli anthropometry --subject female")]
pub struct AnthropometryArgs {
    /// Sex of the subject (selects de Leva's male or female table) [default: male].
    #[arg(long, visible_alias = "sex", value_enum)]
    pub subject: Option<Subject>,
    /// Height (stature) of the subject, m [default: de Leva's mean, 1.741 m male, 1.735 m female].
    #[arg(long, value_name = "M")]
    pub height: Option<f64>,
    /// Body mass of the subject, kg [default: de Leva's mean, 73.0 kg male, 61.9 kg female].
    #[arg(long, value_name = "KG")]
    pub mass: Option<f64>,
    /// Only this segment (forearm, thigh, ...) [default: every segment].
    #[arg(long)]
    pub segment: Option<String>,
    /// Segment table.
    #[arg(long, value_enum, default_value_t = Source::DeLeva)]
    pub table: Source,
}

/// `--table`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Source {
    /// de Leva (1996), adjustments to Zatsiorsky–Seluyanov, Table 4, by sex.
    DeLeva,
    /// Winter (2009), Biomechanics and Motor Control of Human Movement, Table 4.1 (sex ignored).
    Winter,
}
