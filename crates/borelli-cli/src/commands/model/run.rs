//! `borelli model`: flags to the library's model summaries, printed.

use anyhow::{bail, Context, Result};
use borelli_io::opensim::OsimParts;
use borelli_io::tools::model_export::{export_model, model_file_name};
use borelli_io::tools::model_info::{built_in_models, model_info, model_mobility};

use super::args::{ExportArgs, ModelCommand, ModelSubcommand};
use super::render::ExportedFiles;
use crate::output::{note_replaced, print, print_text, Format, GlobalArgs};

/// Runs the subcommand and prints its result.
pub fn run(args: &ModelCommand, global: &GlobalArgs) -> Result<()> {
    match &args.command {
        ModelSubcommand::Info(a) => print(&model_info(&a.model.load()?), global),
        ModelSubcommand::Mobility(a) => print(&model_mobility(&a.model.load()?), global),
        ModelSubcommand::Export(a) => export(a, global),
        ModelSubcommand::List(_) => print(&built_in_models(), global),
    }
}

/// Writes the model file on stdout (TOML, or JSON with `--format json`) or into `--output`.
fn export(args: &ExportArgs, global: &GlobalArgs) -> Result<()> {
    if args.output.is_none() && global.format == Format::Csv {
        bail!(
            "a model file has no CSV form: --format table prints it as TOML, --format json as \
             JSON, or give --output FILE"
        );
    }
    let loaded = args.model.load_parts(OsimParts::ALL)?;
    for warning in &loaded.warnings {
        eprintln!("warning: {warning}");
    }
    let name = match &args.name {
        Some(name) => name.clone(),
        None => model_file_name(&loaded, &args.model.options().subject),
    };
    let exported = export_model(&loaded.model, &name);
    let Some(path) = &args.output else {
        return match global.format {
            Format::Json => {
                let document = exported
                    .document()
                    .context("the model file written does not read back as TOML")?;
                print_text(&(serde_json::to_string_pretty(&document)? + "\n"))
            }
            _ => print_text(&exported.text),
        };
    };
    let file = exported.write(path)?;
    let files = vec![file];
    note_replaced(&files, global);
    print(&ExportedFiles { model: name, files }, global)
}
