//! `borelli muscle`: the curves of a Hill-type muscle (`curves`) and a model's muscles over a motion
//! (`analyze`), NotesBook chapter 3.

pub mod analyze;
pub mod curves;

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use borelli_core::muscle::{ActivationDynamics, CurveSet};
use clap::{Args, Subcommand};

pub use crate::flags::muscle_model::{CurvesArg, TendonArg};
use serde_json::{json, Value};

use crate::output::{write_atomic, GlobalArgs, Table};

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

/// The name of a curve set in file columns (`thelen2003`).
pub fn set_key(set: &CurveSet) -> String {
    set.name().to_lowercase()
}

/// The activation dynamics published with a curve set, with OpenSim's time constants: Thelen 2003
/// (τ_act 15 ms, τ_deact 50 ms) or De Groote 2016 (15 ms, 60 ms, tanh steepness 10).
pub fn activation_dynamics(set: &CurveSet) -> ActivationDynamics {
    match set {
        CurveSet::Thelen2003(_) => ActivationDynamics::thelen_2003_default(),
        CurveSet::DeGroote2016(_) => ActivationDynamics::de_groote_2016_default(),
    }
}

/// A number for a CSV cell: 6 decimals, empty when not finite (a slack unit has no fibre length).
pub fn cell(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else {
        String::new()
    }
}

/// The files a command writes into its output directory, each with a line saying what it holds.
pub struct Files {
    dir: PathBuf,
    written: Vec<(PathBuf, String)>,
}

impl Files {
    /// Creates `dir` if missing.
    pub fn in_dir(dir: &Path) -> Result<Self> {
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create directory {}", dir.display()))?;
        Ok(Files {
            dir: dir.to_path_buf(),
            written: Vec::new(),
        })
    }

    /// Writes `bytes` to `name` in the directory.
    pub fn write(&mut self, name: &str, bytes: &[u8], content: impl Into<String>) -> Result<()> {
        let path = self.dir.join(name);
        write_atomic(&path, bytes)?;
        self.written.push((path, content.into()));
        Ok(())
    }

    /// The table and JSON list of the files written.
    pub fn report(&self) -> (Table, Value) {
        let mut t = Table::new(
            format!("files written to {}", self.dir.display()),
            &["file", "content"],
        );
        let mut list = Vec::new();
        for (path, content) in &self.written {
            t.push(vec![path.display().to_string(), content.clone()]);
            list.push(json!({"path": path.display().to_string(), "content": content}));
        }
        (t, Value::Array(list))
    }
}
