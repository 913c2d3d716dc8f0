//! `borelli`: the engineering biomechanics of human motion from the command line.
//!
//! A thin front: parse the arguments, run one subcommand, and turn its error into a message on stderr
//! and an exit code (1 for bad input or a failed check, 2 for a usage error caught by the parser).

mod animation;
mod c3d_arg;
mod commands;
mod coordinates;
mod flags;
mod model_arg;
mod output;
mod parse;
mod plot;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::output::GlobalArgs;

/// Engineering biomechanics of human motion: models, kinematics, and the NotesBook's worked examples.
#[derive(Debug, Parser)]
#[command(name = "borelli", version, about, long_about = None)]
#[command(after_help = "Examples:
  borelli examples
  borelli model info notesbook-arm --subject female
  borelli fk notesbook-arm --set shoulder_flexion=-135 --set elbow_flexion=90 --set wrist_flexion=45
  borelli ik notesbook-arm --target hand_tip=0.085,-0.426 --orientation hand=0
  borelli simulate
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli id notesbook-elbow --set elbow_flexion=31 --speed elbow_flexion=361.5 --acceleration elbow_flexion=3192 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli fd notesbook-elbow --set elbow_flexion=90 --duration 2
  borelli muscle curves
  borelli muscle analyze notesbook-elbow --trajectory cycloidal:elbow_flexion=0..145:2
  borelli dynamics-check whole-body
  borelli anatomy muscles --joint knee --action flexion
  borelli anatomy range-of-motion elbow
  borelli anthropometry --subject male --height 1.78 --mass 75 --segment forearm
  borelli convert walk.c3d --c3d-axes x:-90
  borelli scale --setup subject01_Setup_Scale.xml")]
struct Cli {
    #[command(flatten)]
    global: GlobalArgs,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Examples(commands::examples::ExamplesArgs),
    Model(commands::model::ModelCommand),
    Fk(commands::fk::FkArgs),
    Ik(commands::ik::IkArgs),
    Scale(commands::scale::ScaleArgs),
    Id(commands::id::IdArgs),
    Analyze(commands::analyze::AnalyzeArgs),
    Fd(commands::fd::FdArgs),
    Simulate(commands::simulate::SimulateArgs),
    Statics(commands::statics::StaticsArgs),
    Cg(commands::cg::CgArgs),
    Convert(commands::convert::ConvertArgs),
    Muscle(commands::muscle::MuscleCommand),
    DynamicsCheck(commands::dynamics_check::DynamicsCheckArgs),
    Anatomy(commands::anatomy::AnatomyCommand),
    Anthropometry(commands::anthropometry::AnthropometryArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Examples(args) => commands::examples::run(args, &cli.global),
        Command::Model(args) => commands::model::run(args, &cli.global),
        Command::Fk(args) => commands::fk::run(args, &cli.global),
        Command::Ik(args) => commands::ik::run(args, &cli.global),
        Command::Scale(args) => commands::scale::run(args, &cli.global),
        Command::Id(args) => commands::id::run(args, &cli.global),
        Command::Analyze(args) => commands::analyze::run(args, &cli.global),
        Command::Fd(args) => commands::fd::run(args, &cli.global),
        Command::Simulate(args) => commands::simulate::run(args, &cli.global),
        Command::Statics(args) => commands::statics::run(args, &cli.global),
        Command::Cg(args) => commands::cg::run(args, &cli.global),
        Command::Convert(args) => commands::convert::run(args, &cli.global),
        Command::Muscle(args) => commands::muscle::run(args, &cli.global),
        Command::DynamicsCheck(args) => commands::dynamics_check::run(args, &cli.global),
        Command::Anatomy(args) => commands::anatomy::run(args, &cli.global),
        Command::Anthropometry(args) => commands::anthropometry::run(args, &cli.global),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(1)
        }
    }
}
