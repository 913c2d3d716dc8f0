//! OpenSim's InverseDynamicsTool: the residual generalized forces of a measured motion, frame by
//! frame (see [`IdTrial`]), from an `<InverseDynamicsTool>` setup or from a model, a coordinates
//! table and external loads; writes OpenSim's `.sto` to `<results_directory>/<output_gen_force_file>`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use super::{Note, Progress, Tool, ToolError};
use crate::c3d::C3dSettings;
use crate::files::{write_atomic, WrittenFile};
use crate::model_source::LoadedModel;
use crate::opensim::{
    read_external_loads_file, read_id_setup_file, read_osim_file_parts, read_storage_file,
    write_storage, IdTrial, IdTrialSettings, LoadData, OsimParts, Table,
};

/// A measured motion's inverse dynamics, ready to run.
#[derive(Debug, Clone)]
pub struct InverseDynamicsTool {
    name: String,
    source: String,
    trial: IdTrial,
    output_file: Option<PathBuf>,
    notes: Vec<Note>,
}

impl InverseDynamicsTool {
    /// The setup at `path` with everything it names (model, coordinates, ExternalLoads and their
    /// data), relative paths against its folder; `coordinates` replaces the setup's
    /// `<coordinates_file>` when given, and a `.c3d` ExternalLoads datafile is converted with
    /// `c3d`. The output is `<results_directory>/<output_gen_force_file>`.
    pub fn from_setup_file(
        path: &Path,
        coordinates: Option<&Path>,
        c3d: &C3dSettings,
    ) -> Result<Self, ToolError> {
        let setup = read_id_setup_file(path)?;
        let missing = |what| ToolError::MissingSetting {
            setup: path.display().to_string(),
            what,
        };
        let model_file = setup
            .model_file
            .clone()
            .ok_or_else(|| missing("<model_file>"))?;
        let coordinates_file = match coordinates {
            Some(file) => file.to_path_buf(),
            None => setup
                .coordinates_file
                .clone()
                .ok_or_else(|| missing("<coordinates_file>"))?,
        };
        let model = LoadedModel::from_osim(
            read_osim_file_parts(&model_file, OsimParts::SKELETON)?,
            &model_file.display().to_string(),
        );
        let table = read_storage_file(&coordinates_file)?;
        let loads = setup
            .external_loads_file
            .as_ref()
            .map(|file| read_external_loads(file, c3d))
            .transpose()?;
        let settings = IdTrialSettings {
            lowpass_cutoff: setup.lowpass_cutoff_frequency_for_coordinates,
            time_range: setup.time_range,
            ..Default::default()
        };
        let excluded = |keyword: &str| {
            setup
                .forces_to_exclude
                .iter()
                .any(|f| f.eq_ignore_ascii_case(keyword))
        };
        let has_muscles = !model.model.muscles().is_empty() || !model.unread_muscles.is_empty();
        let mut tool = Self::new(
            model,
            &table,
            &coordinates_file.display().to_string(),
            loads,
            settings,
        )?;
        if has_muscles && !["All", "Muscles", "Actuators"].iter().any(|k| excluded(k)) {
            tool.notes.push(Note(
                "the setup keeps the muscles (forces_to_exclude names neither Muscles, Actuators \
                 nor All); OpenSim would apply their passive forces, Borelli applies only gravity \
                 and the external loads"
                    .into(),
            ));
        }
        tool.name = setup.name.clone();
        tool.source = path.display().to_string();
        // Already inside the results directory (see `IdSetup::output_gen_force_file`).
        tool.output_file = setup.output_gen_force_file;
        Ok(tool)
    }

    /// The inverse dynamics of `coordinates` (a table named `origin`, IK output: a column per
    /// model coordinate, degrees when it says so) on `model` under `loads`, prepared with
    /// `settings` (see [`IdTrial::new`]); no output file until
    /// [`InverseDynamicsTool::set_output_file`]. Any model Borelli reads will do.
    pub fn new(
        model: LoadedModel,
        coordinates: &Table,
        origin: &str,
        loads: Option<LoadData>,
        settings: IdTrialSettings,
    ) -> Result<Self, ToolError> {
        let mut notes = Vec::new();
        if !model.warnings.is_empty() {
            notes.push(Note(format!(
                "{} parts of model '{}' are not represented (wrap surfaces, moving path points, …); inverse dynamics does not use them",
                model.warnings.len(),
                model.model.name()
            )));
        }
        let name = model.model.name().to_string();
        let trial = IdTrial::new(model, coordinates, origin, loads, settings)?;
        if !trial.missing_coordinates().is_empty() {
            notes.push(Note(format!(
                "the coordinates file has no column for {}; they stay at their default values, as in OpenSim",
                trial.missing_coordinates().join(", ")
            )));
        }
        Ok(InverseDynamicsTool {
            name,
            source: origin.to_string(),
            trial,
            output_file: None,
            notes,
        })
    }

    /// The tool's name (the setup's `name`, or the model's).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What the tool was built from: the setup file, or the coordinates file.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The prepared trial: model, splined coordinates, loads, output times.
    pub fn trial(&self) -> &IdTrial {
        &self.trial
    }

    /// Where the generalized forces go.
    pub fn output_file(&self) -> Option<&Path> {
        self.output_file.as_deref()
    }

    /// Sends the generalized forces to `path` (`None`: nowhere).
    pub fn set_output_file(&mut self, path: Option<PathBuf>) {
        self.output_file = path;
    }

    /// What a user should know: parts of the model left out, coordinates without data, forces
    /// the setup keeps that Borelli does not apply.
    pub fn notes(&self) -> &[Note] {
        &self.notes
    }
}

/// An ExternalLoads file with its data read and splined as OpenSim's tool splines them.
pub fn read_external_loads(file: &Path, c3d: &C3dSettings) -> Result<LoadData, ToolError> {
    Ok(read_external_loads_file(file)?
        .read_data(c3d)?
        .with_cubic_splines()?)
}

/// A solved trial.
#[derive(Debug, Clone, Serialize)]
pub struct IdResults {
    /// The tool's name.
    pub name: String,
    /// What the tool was built from: the setup file, or the coordinates file.
    pub source: String,
    /// The generalized forces as OpenSim writes them: `<coord>_moment` (N·m) and `<coord>_force`
    /// (N) per frame.
    pub generalized_forces: Table,
    /// Time the frames took to solve, s.
    #[serde(rename = "solve_time_s")]
    pub solve_seconds: f64,
}

impl Tool for InverseDynamicsTool {
    type Results = IdResults;

    fn run(&self, progress: &mut dyn FnMut(Progress)) -> Result<IdResults, ToolError> {
        let frames = self.trial.times().len();
        let mut workspace = self.trial.workspace();
        let mut columns = vec![Vec::with_capacity(frames); self.trial.labels().len()];
        let started = Instant::now();
        for frame in 0..frames {
            let tau = self.trial.solve_frame(frame, &mut workspace)?;
            for (column, &value) in columns.iter_mut().zip(tau) {
                column.push(value);
            }
            progress(Progress {
                done: frame + 1,
                total: frames,
            });
        }
        let solve_seconds = started.elapsed().as_secs_f64();
        Ok(IdResults {
            name: self.name.clone(),
            source: self.source.clone(),
            generalized_forces: self.trial.table(columns)?,
            solve_seconds,
        })
    }

    fn write(&self, results: &IdResults) -> Result<Vec<WrittenFile>, ToolError> {
        let Some(path) = &self.output_file else {
            return Ok(Vec::new());
        };
        Ok(vec![write_atomic(
            path,
            write_storage(&results.generalized_forces, 8).as_bytes(),
            "generalized forces per frame (N·m, N)",
        )?])
    }
}
