//! The flags of `borelli model`.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::model_arg::ModelArgs;

/// Inspect a model: its bodies, joints, coordinates, points and muscles.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli model info notesbook-arm
  borelli model info notesbook-elbow --subject female --format json
  borelli model mobility notesbook-arm
  borelli model export notesbook-arm > my-arm.toml
  borelli model list")]
pub struct ModelCommand {
    #[command(subcommand)]
    pub command: ModelSubcommand,
}

/// `borelli model`'s subcommands.
#[derive(Debug, Subcommand)]
pub enum ModelSubcommand {
    Info(InfoArgs),
    Mobility(MobilityArgs),
    Export(ExportArgs),
    List(ListArgs),
}

/// Mobility (degrees of freedom) of a model by Grübler's planar or Kutzbach's spatial equation, with
/// the counts of links and joints it comes from (NotesBook §4.1.1).
///
/// --format csv: one row, the counts of links and of joints by degrees of freedom, the equation
/// and the mobility.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model mobility notesbook-arm")]
pub struct MobilityArgs {
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Write a model as a Borelli model file (TOML), on stdout or into a file: a starting point for a
/// model of your own.
///
/// The file names the model --name; a built-in model by its name and subject
/// (notesbook-arm-female, whole-body-male-1.741m-73kg), a model read from a file by the name the
/// file gives it, so that exporting an exported file again gives the same text.
///
/// On stdout the model file is the result: --format table (the default) prints the TOML text,
/// --format json the same document as JSON (the keys of the model file's schema,
/// models/README.md), and --format csv is refused. With --output the file is written and the
/// result is the file written (csv: one row per file).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli model export notesbook-arm > my-arm.toml
  borelli model export notesbook-arm --subject female --output female-arm.toml
  borelli model export whole-body --subject female --height 1.65 --mass 60 --name jane --output jane.toml
  borelli model export arm26.osim --format json")]
pub struct ExportArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Write the model file here (its folder created if missing) instead of on stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// The name the model file gives the model [default: a built-in model's name and subject, a
    /// model file's own name].
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
}

/// Bodies with mass and centre of mass, joints with their type and coordinates with ranges (degrees),
/// the coordinate couplers (which coordinate follows which), points, muscles, nq and nv, and
/// whether the model is planar.
///
/// --format csv: the coordinates (name, joint, unit, range, default, locked), the table a setup
/// or a motion is written against.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model info notesbook-arm --subject female")]
pub struct InfoArgs {
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The built-in models.
#[derive(Debug, Args)]
#[command(after_help = "Example:
  borelli model list --format json")]
pub struct ListArgs {}
