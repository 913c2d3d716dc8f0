//! A synthetic motion: a trajectory spec and how many samples to take of it.

use borelli_core::motion::TrajectorySpec;
use clap::Args;

use crate::parse::parse_trajectory;

/// `--trajectory`, `--samples`.
#[derive(Debug, Clone, Default, Args)]
pub struct TrajectoryArgs {
    /// Along a motion: KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION, KIND one of cycloidal,
    /// linear, quintic (degrees, metres, seconds); coordinates not listed stay at their defaults.
    #[arg(long, value_name = "SPEC", value_parser = parse_trajectory)]
    pub trajectory: Option<TrajectorySpec>,
    /// Samples of the motion, first and last included [default: 101].
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: Option<u32>,
}

impl TrajectoryArgs {
    /// The samples of a motion: `--samples`, else 101 (0.1 s apart over a 10 s motion).
    pub fn samples_or_default(&self) -> usize {
        self.samples.unwrap_or(101) as usize
    }
}
