//! OpenSim's tools as library types, one shape for all: built from a setup file (relative paths
//! against the setup's folder, as OpenSim resolves them) or from values; [`Tool::run`] with a
//! progress callback returns typed results, which a separate [`Tool::write`] puts where the setup
//! (or the caller) says, creating the folders, file by file atomically. Nothing here prints: what
//! a user should know comes back as [`Note`]s.
//!
//! - [`InverseKinematicsTool`]: a marker trial solved frame by frame (`<InverseKinematicsTool>`).
//! - [`InverseDynamicsTool`]: the generalized forces of a measured motion
//!   (`<InverseDynamicsTool>`).
//! - [`MuscleAnalysisTool`]: muscle lengths, moment arms, fibre states and forces along a
//!   measured motion (`<AnalyzeTool>` with a `<MuscleAnalysis>`).
//! - [`StaticOptimizationTool`]: the muscle activations and actuator controls of least effort
//!   that produce a measured motion (`<AnalyzeTool>` with a `<StaticOptimization>`).
//! - [`JointReactionTool`]: the loads joints carry under a forces file's muscle and actuator
//!   forces (`<AnalyzeTool>` with a `<JointReaction>`).
//!
//! Beside them, the studies every front-end runs on a model, each returning a typed,
//! serializable result, with its notes as values:
//! - [`inverse_pose`]: a pose that meets point and angle targets; [`forward_kinematics`]:
//!   points, bodies, muscles and an end point's Jacobian in one pose; [`centre_of_gravity`]: of a
//!   model or chosen segments;
//! - [`simulate`]: a motion, profiled or along a Cartesian path, through forward kinematics
//!   sample by sample, with the [`stick_figure`] a drawing shows;
//! - [`forward_dynamics`]: the muscles a forward simulation drives, each with its physiology;
//! - [`dynamics_check`]: RNEA, CRBA and ABA on a batch of [`crate::dynamics_states`], checked
//!   against each other;
//! - [`statics`]: muscle tensions or joint torques in a pose and along a motion, the NotesBook's
//!   studies; [`dynamics`]: inverse dynamics in a state and along a synthetic motion, with the
//!   muscle methods;
//! - [`muscle_analysis::analyse_motion`]: a model's muscles along a synthetic motion;
//!   [`muscle_curves`]: the curves of a Hill-type muscle;
//! - [`model_info`]: what a model holds, its mobility, the built-in models; [`model_export`]: a
//!   model as a model file of its own;
//! - [`anatomy`] (joints, ranges of motion, muscles, accelerations) and [`anthropometry`]
//!   (segments scaled to a subject): the anatomy data as values;
//! - [`c3d_conversion`]: a C3D file as OpenSim's `.trc` and GRF `.mot`;
//! - [`notesbook_examples`]: the NotesBook's worked examples checked against the book.
//!
//! Their loads are given by point name ([`loads`]), their muscle methods by muscle name
//! ([`muscle_method`]), their state by coordinate names ([`coordinates`]); their serialized
//! results give angles in degrees under names that say so ([`units`]).

mod analyze_setup;
pub mod anatomy;
pub mod anthropometry;
pub mod c3d_conversion;
pub mod centre_of_gravity;
pub mod coordinates;
pub mod dynamics;
pub mod dynamics_check;
pub mod forward_dynamics;
pub mod forward_kinematics;
mod inverse_dynamics;
mod inverse_kinematics;
pub mod inverse_pose;
pub mod joint_reaction;
pub mod loads;
pub mod model_export;
pub mod model_info;
pub mod muscle_analysis;
pub mod muscle_curves;
pub mod muscle_method;
pub mod notesbook_examples;
mod scale;
pub mod simulate;
pub mod static_optimization;
pub mod statics;
pub mod stick_figure;
pub mod units;

use std::fmt;

use serde::Serialize;

use crate::files::{WriteError, WrittenFile};
use crate::model_source::LoadError;
use crate::opensim::{IdTrialError, IkTrialError, OpenSimFileError, TableError};

pub use inverse_dynamics::{read_external_loads, IdResults, InverseDynamicsTool};
pub use inverse_kinematics::{IkOutputs, IkResults, InverseKinematicsTool};
pub use joint_reaction::{JointReactionResults, JointReactionTool};
pub use muscle_analysis::{MuscleAnalysisResults, MuscleAnalysisTool};
pub use scale::{
    BodyScaling, MarkerPairDistance, MarkerPlacement, MeasurementResult, ScaleResults, ScaleTool,
    StaticPose,
};
pub use static_optimization::{StaticOptimizationResults, StaticOptimizationTool};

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
    /// A muscle analysis that cannot be prepared or run.
    #[error(transparent)]
    MuscleAnalysis(Box<muscle_analysis::MuscleAnalysisError>),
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
    /// A statics or muscle-force problem that cannot be set up or solved.
    #[error(transparent)]
    Statics(#[from] borelli_core::statics::StaticsError),
    /// Kinematics that cannot be computed (sizes, non-finite coordinates).
    #[error(transparent)]
    Kinematics(#[from] borelli_core::kinematics::KinematicsError),
    /// A motion that cannot be built or sampled.
    #[error(transparent)]
    Motion(#[from] borelli_core::motion::MotionError),
    /// A value the tool cannot take.
    #[error("{0}")]
    Invalid(String),
}

impl From<muscle_analysis::MuscleAnalysisError> for ToolError {
    fn from(e: muscle_analysis::MuscleAnalysisError) -> Self {
        ToolError::MuscleAnalysis(Box::new(e))
    }
}
