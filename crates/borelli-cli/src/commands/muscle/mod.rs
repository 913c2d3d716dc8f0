//! `borelli muscle`: the curves of a Hill-type muscle (`curves`) and a model's muscles over a motion
//! (`analyze`), NotesBook chapter 3.

pub mod analyze;
pub mod curves;

use anyhow::Result;
use clap::{Args, Subcommand};

use crate::output::GlobalArgs;

/// Muscle physiology (NotesBook chapter 3): Hill's force–velocity curve and power, force–length,
/// tendon, pennation, activation, twitch, tetanus, recruitment and moment–angle curves; a model's
/// muscle lengths, moment arms, fibre states and forces over a motion.
#[derive(Debug, Args)]
pub struct MuscleCommand {
    #[command(subcommand)]
    pub command: MuscleSubcommand,
}

#[derive(Debug, Subcommand)]
pub enum MuscleSubcommand {
    Curves(curves::CurvesArgs),
    Analyze(analyze::AnalyzeArgs),
}

pub fn run(command: &MuscleCommand, global: &GlobalArgs) -> Result<()> {
    match &command.command {
        MuscleSubcommand::Curves(args) => curves::run(args, global),
        MuscleSubcommand::Analyze(args) => analyze::run(args, global),
    }
}
