//! What the analyses of an AnalyzeTool setup that apply forces share (static optimization, joint
//! reaction): its model, its coordinates, its ExternalLoads with their data, and the actuators of
//! its `<force_set_files>`, read once with the motion prepared as OpenSim's AnalyzeTool prepares
//! it.

use std::path::Path;

use borelli_core::loads::Actuator;
use borelli_core::motion::Accelerations;

use super::inverse_dynamics::read_external_loads;
use super::{Note, ToolError};
use crate::c3d::C3dSettings;
use crate::model_source::{load_model, LoadedModel, ModelOptions};
use crate::opensim::{
    read_actuators_file, read_analyze_setup_file, read_storage_file, AnalyzeSetup, IdTrialSettings,
    LoadData, Table,
};

/// An AnalyzeTool setup with the files it names read.
pub(crate) struct AnalyzeInputs {
    /// The setup.
    pub setup: AnalyzeSetup,
    /// `<model_file>`, muscles included.
    pub model: LoadedModel,
    /// `<coordinates_file>`.
    pub coordinates: Table,
    /// The coordinates file's path, for errors.
    pub coordinates_origin: String,
    /// `<external_loads_file>` with its data, splined.
    pub loads: Option<LoadData>,
    /// The actuators of every `<force_set_files>` file, in order.
    pub actuators: Vec<Actuator>,
    /// What the force sets hold that is not applied.
    pub notes: Vec<Note>,
    /// The motion's preparation: the tool's low-pass cutoff and range, the AnalyzeTool's
    /// accelerations.
    pub trial_settings: IdTrialSettings,
}

impl AnalyzeInputs {
    /// Reads the setup at `path` and what it names; a `.c3d` ExternalLoads datafile is converted
    /// with `c3d`.
    pub fn read(path: &Path, c3d: &C3dSettings) -> Result<Self, ToolError> {
        let setup = read_analyze_setup_file(path)?;
        let missing = |what| ToolError::MissingSetting {
            setup: path.display().to_string(),
            what,
        };
        let model_file = setup
            .model_file
            .clone()
            .ok_or_else(|| missing("<model_file>"))?;
        let coordinates_file = setup
            .coordinates_file
            .clone()
            .ok_or_else(|| missing("<coordinates_file>"))?;
        let model = load_model(&model_file.display().to_string(), &ModelOptions::default())?;
        let coordinates = read_storage_file(&coordinates_file)?;
        let loads = setup
            .external_loads_file
            .as_ref()
            .map(|file| read_external_loads(file, c3d))
            .transpose()?;
        let mut actuators = Vec::new();
        let mut notes = Vec::new();
        for file in &setup.force_set_files {
            let set = read_actuators_file(file, &model.model)?;
            if !set.skipped.is_empty() {
                notes.push(Note(format!(
                    "{}: {} not applied (Borelli applies CoordinateActuator, PointActuator and TorqueActuator)",
                    file.display(),
                    set.skipped.join(", ")
                )));
            }
            actuators.extend(set.actuators);
        }
        if setup.replace_force_set {
            notes.push(Note(
                "replace_force_set is true: the model's muscles still take part, as the force sets hold none"
                    .into(),
            ));
        }
        let trial_settings = IdTrialSettings {
            lowpass_cutoff: setup.lowpass_cutoff_frequency_for_coordinates,
            time_range: setup.time_range,
            accelerations: Accelerations::OfSplinedSpeeds,
        };
        Ok(AnalyzeInputs {
            setup,
            model,
            coordinates,
            coordinates_origin: coordinates_file.display().to_string(),
            loads,
            actuators,
            notes,
            trial_settings,
        })
    }

    /// An error for a setup whose analyses hold no `<tag>`.
    pub fn lacks(&self, path: &Path, tag: &str) -> ToolError {
        ToolError::Invalid(format!(
            "{}: the AnalyzeTool runs {}, not a <{tag}>",
            path.display(),
            self.setup.analysis_tags().join(", ")
        ))
    }
}
