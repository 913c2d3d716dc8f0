//! OpenSim's tools as library types, one shape for all: built from a setup file (relative paths
//! against the setup's folder, as OpenSim resolves them) or from values; [`Tool::run`] with a
//! progress callback returns typed results, which a separate [`Tool::write`] puts where the setup
//! (or the caller) says, creating the folders, file by file atomically. Nothing here prints: what
//! a user should know comes back as [`Note`]s.
//!
//! - [`InverseKinematicsTool`]: a marker trial solved frame by frame (`<InverseKinematicsTool>`).
//! - [`InverseDynamicsTool`]: the generalized forces of a measured motion
//!   (`<InverseDynamicsTool>`).
//!
//! Beside them, the studies every front-end runs on a model, each returning a typed,
//! serializable result: [`inverse_pose`] (a pose that meets point and angle targets), and
//! [`forward_dynamics`] (the muscles a forward simulation drives, each with its physiology). Their
//! state is given by coordinate names ([`coordinates`]); their serialized results give angles in
//! degrees under names that say so ([`units`]).

pub mod coordinates;
pub mod forward_dynamics;
mod inverse_dynamics;
mod inverse_kinematics;
pub mod inverse_pose;
pub mod units;

use std::fmt;

use serde::Serialize;

use crate::files::{WriteError, WrittenFile};
use crate::model_source::LoadError;
use crate::opensim::{IdTrialError, IkTrialError, OpenSimFileError, TableError};

pub use inverse_dynamics::{read_external_loads, IdResults, InverseDynamicsTool};
pub use inverse_kinematics::{IkOutputs, IkResults, InverseKinematicsTool};

/// A tool of the lab pipeline.
pub trait Tool {
    /// What a run returns.
    type Results;

    /// Runs the tool; `progress` is told after each step (a frame) how many of how many are done.
    fn run(&self, progress: &mut dyn FnMut(Progress)) -> Result<Self::Results, ToolError>;

    /// Writes `results` to the files the tool was given (a setup's outputs, or the caller's),
    /// creating their folders; returns what was written, in order.
    fn write(&self, results: &Self::Results) -> Result<Vec<WrittenFile>, ToolError>;
}

/// How far a run has got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Steps done.
    pub done: usize,
    /// Steps in all.
    pub total: usize,
}

/// Something a user should know about a run that is not an error: a setting Borelli treats
/// differently from OpenSim, part of a model it leaves out, a default it takes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Note(pub String);

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// Why a tool could not be built, run or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ToolError {
    /// A setup, data or model file that does not read.
    #[error(transparent)]
    File(#[from] OpenSimFileError),
    /// A model that does not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// An inverse-kinematics trial that cannot be solved.
    #[error(transparent)]
    Ik(#[from] IkTrialError),
    /// An inverse-dynamics trial that cannot be prepared or solved.
    #[error(transparent)]
    Id(#[from] IdTrialError),
    /// A result table that cannot be built.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A result file that cannot be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A setup that lacks a file the tool needs.
    #[error("{setup}: the setup names no {what}")]
    MissingSetting {
        /// The setup file.
        setup: String,
        /// What it lacks (`<model_file>`).
        what: &'static str,
    },
    /// A value the tool cannot take.
    #[error("{0}")]
    Invalid(String),
}
