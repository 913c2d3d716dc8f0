//! OpenSim's AnalyzeTool running a MuscleAnalysis: every muscle of a model along a motion — its
//! muscle–tendon length and lengthening velocity, its moment arm about every coordinate, and,
//! where the model gives its physiology, the fibre length, pennation angle and tendon force from
//! the muscle–tendon equilibrium — built from an `<AnalyzeTool>` setup or from a model and a
//! coordinates table, and written as OpenSim names its tables:
//! `<results_directory>/<name>_<analysis>_<Quantity>.sto` (`Length`, `FiberLength`,
//! `TendonLength` and, with `compute_moments`, `MomentArm_<coordinate>` and `Moment_<coordinate>`).
//!
//! The motion is prepared by [`MeasuredMotion`] (padded, resampled, filtered, splined, as
//! OpenSim's `AnalyzeTool::setStatesFromMotion`), so any model Borelli reads will do, not only an
//! `.osim`. A synthetic motion of the same model is analysed by [`analyse_motion`], without the
//! OpenSim tables.

use std::path::{Path, PathBuf};

use borelli_core::kinematics::{forward_kinematics, moment_arms, muscle_length, KinematicsError};
use borelli_core::model::{CoordinateId, CoordinateKind, Data, Model, MuscleId};
use borelli_core::motion::{
    Accelerations, CoordinateRange, JointSamples, MeasuredColumn, MeasuredMotion,
    MeasuredMotionSettings, MotionError, ProfileKind, TrajectorySpec,
};
use borelli_core::muscle::{
    CurveSet, HillTypeMuscle, MuscleError, MuscleTendonEquilibrium, TendonModel,
};
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::units::{to_user, unit};
use super::{Note, Progress, Tool, ToolError};
use crate::files::{write_atomic, WrittenFile};
use crate::model_source::{load_model, LoadedModel, ModelOptions};
use crate::opensim::{
    read_analyze_setup_file, read_storage_file, write_storage, MotionType, Table,
};

/// A moment arm counts as crossing a coordinate above this magnitude, m.
const CROSSING_ARM: f64 = 1e-9;

/// Duration of [`full_range_sweep`], s.
const SWEEP_DURATION: f64 = 2.0;

/// Why a muscle analysis could not be prepared or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MuscleAnalysisError {
    /// A coordinate column that cannot be filtered or splined (too few rows, times not increasing).
    #[error("{file}: column '{column}': {error}")]
    Signal {
        /// The coordinates file.
        file: String,
        /// The column.
        column: String,
        /// What the filter or the spline found.
        error: MotionError,
    },
    /// A coordinates table with no column for any of the model's coordinates.
    #[error("{file}: no column names a coordinate of model '{model}' (its coordinates: {coordinates}); is it a motion of another model?")]
    NoCoordinateColumn {
        /// The coordinates file.
        file: String,
        /// The model's name.
        model: String,
        /// The model's coordinates, comma-separated.
        coordinates: String,
    },
    /// A model without muscles.
    #[error("model '{model}' has no muscles to analyse")]
    NoMuscles {
        /// The model's name.
        model: String,
    },
    /// A pose whose muscle paths could not be evaluated.
    #[error("at time {time} s: {error}")]
    Kinematics {
        /// s.
        time: f64,
        /// What the kinematics found.
        error: KinematicsError,
    },
    /// A muscle–tendon equilibrium that could not be solved.
    #[error("{muscle} ({curves}, {tendon} tendon) at t = {time:.4} s: {error}")]
    Equilibrium {
        /// The muscle.
        muscle: String,
        /// The curve set's name.
        curves: &'static str,
        /// `rigid` or `compliant`.
        tendon: &'static str,
        /// s.
        time: f64,
        /// What the equilibrium found.
        error: MuscleError,
    },
}

/// How the fibre states of the muscles with physiology are computed beside their geometry: each
/// of `curve_sets` with `tendon` at `activation`, to compare the published curve sets on the
/// model's own Hill-type parameters. (OpenSim's tables use each muscle's own curves and tendon.)
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleModelSettings {
    /// The curve sets compared; the first also stands in for a muscle's own curves when its
    /// source's are not Borelli's (OpenSim's Millard 2012).
    pub curve_sets: Vec<CurveSet>,
    /// Rigid or compliant tendon.
    pub tendon: TendonModel,
    /// Activation of every muscle, 0 (passive) to 1 (maximal).
    pub activation: f64,
}

impl Default for MuscleModelSettings {
    /// Thelen 2003 and De Groote 2016, compliant tendon, fully active.
    fn default() -> Self {
        MuscleModelSettings {
            curve_sets: vec![CurveSet::thelen2003(), CurveSet::de_groote2016()],
            tendon: TendonModel::Compliant,
            activation: 1.0,
        }
    }
}

/// `rigid` or `compliant`.
pub fn tendon_name(tendon: TendonModel) -> &'static str {
    match tendon {
        TendonModel::Rigid => "rigid",
        TendonModel::Compliant => "compliant",
    }
}

/// A motion of a model at its samples: times (s), q (len nq) and q̇ (len nv) per sample, the
/// coordinates that move, and its description for titles (the trajectory or the file).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysedMotion {
    /// s.
    pub times: Vec<f64>,
    /// rad or m, len `model.nq()` each.
    pub q: Vec<Vec<f64>>,
    /// rad/s or m/s, len `model.nv()` each.
    pub v: Vec<Vec<f64>>,
    /// The coordinates the motion drives.
    pub moving: Vec<CoordinateId>,
    /// The trajectory as typed, or the coordinates file.
    pub description: String,
}

impl AnalysedMotion {
    /// The samples of a synthetic trajectory driving `moving`, described by `description`.
    pub fn from_samples(
        samples: JointSamples,
        moving: Vec<CoordinateId>,
        description: String,
    ) -> Self {
        AnalysedMotion {
            times: samples.times,
            q: samples.q,
            v: samples.v,
            moving,
            description,
        }
    }

    /// A coordinates table (`origin` in errors: a column per coordinate of `model`, rotational
    /// ones in degrees when it says `inDegrees=yes`, a coordinate without one at its default
    /// value) prepared by [`MeasuredMotion::prepare`] with `settings` and sampled at its own time
    /// stamps in the range; the coordinates with a column are the moving ones.
    pub fn from_table(
        model: &LoadedModel,
        table: &Table,
        origin: &str,
        settings: &MeasuredMotionSettings,
    ) -> Result<Self, MuscleAnalysisError> {
        let coordinates = model.model.coordinates();
        let moving: Vec<CoordinateId> = (0..coordinates.len())
            .map(CoordinateId)
            .filter(|&c| table.column(&coordinates[c.0].name).is_some())
            .collect();
        if !coordinates.is_empty() && moving.is_empty() {
            return Err(MuscleAnalysisError::NoCoordinateColumn {
                file: origin.to_string(),
                model: model.name().to_string(),
                coordinates: coordinates
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let columns: Vec<MeasuredColumn> = coordinates
            .iter()
            .zip(&model.coordinates)
            .map(|(c, info)| match table.column(&c.name) {
                Some(column) => MeasuredColumn {
                    name: c.name.clone(),
                    values: column.to_vec(),
                    degrees: table.in_degrees() && info.motion_type == MotionType::Rotational,
                },
                None => MeasuredColumn {
                    name: c.name.clone(),
                    values: vec![c.default_value; table.row_count()],
                    degrees: false,
                },
            })
            .collect();
        let motion = MeasuredMotion::prepare(table.times(), columns, settings).map_err(|e| {
            MuscleAnalysisError::Signal {
                file: origin.to_string(),
                column: e.column,
                error: e.error,
            }
        })?;
        let n = motion.column_count();
        let (mut values, mut rates, mut second) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let m = &model.model;
        let times = motion.times().to_vec();
        let mut q = Vec::with_capacity(times.len());
        let mut v = Vec::with_capacity(times.len());
        for &t in &times {
            motion.state_into(t, &mut values, &mut rates, &mut second);
            let mut qi = m.default_configuration();
            let mut vi = vec![0.0; m.nv()];
            for (i, c) in coordinates.iter().enumerate() {
                // A rotation of a quaternion ball joint is not set by angle: it rests.
                if let Some(k) = c.q_index {
                    qi[k] = values[i];
                    vi[c.v_index] = rates[i];
                }
            }
            q.push(qi);
            v.push(vi);
        }
        Ok(AnalysedMotion {
            times,
            q,
            v,
            moving,
            description: origin.to_string(),
        })
    }
}

/// Every unlocked coordinate of `model` with a finite range swept from its minimum to its
/// maximum by a 2 s cycloid (degrees or metres, as a trajectory is typed).
pub fn full_range_sweep(model: &Model) -> Result<TrajectorySpec, ToolError> {
    let coordinates: Vec<CoordinateRange> = model
        .coordinates()
        .iter()
        .filter(|c| !c.locked && c.q_index.is_some())
        .filter(|c| c.range[0].is_finite() && c.range[1].is_finite())
        .map(|c| CoordinateRange {
            name: c.name.clone(),
            start: to_user(c.kind, c.range[0]),
            end: to_user(c.kind, c.range[1]),
        })
        .collect();
    if coordinates.is_empty() {
        return Err(ToolError::Invalid(format!(
            "model '{}' has no unlocked coordinate with a finite range to sweep; give the motion as a trajectory",
            model.name()
        )));
    }
    Ok(TrajectorySpec {
        kind: ProfileKind::Cycloidal,
        coordinates,
        duration: SWEEP_DURATION,
    })
}

/// An OpenSim MuscleAnalysis over a motion, ready to run.
#[derive(Debug, Clone)]
pub struct MuscleAnalysisTool {
    name: String,
    analysis_name: String,
    source: String,
    model: LoadedModel,
    motion: AnalysedMotion,
    muscles: Vec<MuscleId>,
    moment_arm_coordinates: Vec<CoordinateId>,
    compute_moments: bool,
    settings: MuscleModelSettings,
    results_directory: Option<PathBuf>,
    notes: Vec<Note>,
}

impl MuscleAnalysisTool {
    /// The `<AnalyzeTool>` setup at `path` with its first `<MuscleAnalysis>`: its model,
    /// coordinates file, time range, low-pass cutoff, `<muscle_list>` and
    /// `<moment_arm_coordinate_list>` (`all` for every one), `<compute_moments>`, relative paths
    /// against the setup's folder as OpenSim resolves them; results go to its
    /// `<results_directory>` (created when missing). A setup whose analyses hold no
    /// MuscleAnalysis (a JointReaction) is an error naming the analyses found.
    pub fn from_setup_file(path: &Path) -> Result<Self, ToolError> {
        let setup = read_analyze_setup_file(path)?;
        let Some(analysis) = setup.muscle_analysis().cloned() else {
            return Err(ToolError::Invalid(format!(
                "{}: the AnalyzeTool runs {}, not a <MuscleAnalysis>; `borelli analyze --setup` runs it",
                path.display(),
                setup.analysis_tags().join(", ")
            )));
        };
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
        if let Some((a, b)) = setup.time_range {
            if a > b {
                return Err(ToolError::Invalid(format!(
                    "{}: <initial_time> {a} is after <final_time> {b}",
                    path.display()
                )));
            }
        }
        let model = load_model(&model_file.display().to_string(), &ModelOptions::default())?;
        let table = read_storage_file(&coordinates_file)?;
        let settings = MeasuredMotionSettings {
            lowpass_cutoff: setup.lowpass_cutoff_frequency_for_coordinates,
            time_range: setup.time_range,
            accelerations: Accelerations::OfSplinedSpeeds,
        };
        let mut tool = Self::new(
            model,
            &table,
            &coordinates_file.display().to_string(),
            &settings,
        )?;
        let in_setup = |e: ToolError| ToolError::Invalid(format!("{}: {e}", path.display()));
        tool.set_muscle_list(&analysis.muscles).map_err(in_setup)?;
        tool.set_moment_arm_coordinate_list(&analysis.moment_arm_coordinates)
            .map_err(in_setup)?;
        tool.compute_moments = analysis.compute_moments;
        tool.name = setup.name.clone();
        tool.analysis_name = analysis.name.clone();
        tool.source = path.display().to_string();
        tool.results_directory = Some(setup.results_directory);
        Ok(tool)
    }

    /// The analysis of `coordinates` (a table named `origin`, IK output) on `model`, prepared
    /// with `settings` ([`AnalysedMotion::from_table`]): every muscle, moment arms and moments
    /// about every coordinate, named after the model, with the default
    /// [`MuscleModelSettings`]; no results directory until
    /// [`MuscleAnalysisTool::set_results_directory`].
    pub fn new(
        model: LoadedModel,
        coordinates: &Table,
        origin: &str,
        settings: &MeasuredMotionSettings,
    ) -> Result<Self, ToolError> {
        let m = &model.model;
        if m.muscles().is_empty() {
            return Err(MuscleAnalysisError::NoMuscles {
                model: m.name().to_string(),
            }
            .into());
        }
        let motion = AnalysedMotion::from_table(&model, coordinates, origin, settings)?;
        let mut notes = Vec::new();
        if !model.warnings.is_empty() {
            notes.push(Note(format!(
                "{} parts of model '{}' are not represented (wrap surfaces, moving path points); muscle paths go through the fixed points only",
                model.warnings.len(),
                m.name()
            )));
        }
        Ok(MuscleAnalysisTool {
            name: m.name().to_string(),
            analysis_name: "MuscleAnalysis".into(),
            source: origin.to_string(),
            muscles: (0..m.muscles().len()).map(MuscleId).collect(),
            moment_arm_coordinates: (0..m.coordinates().len()).map(CoordinateId).collect(),
            compute_moments: true,
            settings: MuscleModelSettings::default(),
            results_directory: None,
            model,
            motion,
            notes,
        })
    }

    /// Analyses only the muscles named (OpenSim's `<muscle_list>`; empty or `all`: every one).
    pub fn set_muscle_list(&mut self, names: &[String]) -> Result<(), ToolError> {
        let m = &self.model.model;
        self.muscles = listed(names, "muscle_list", m.name(), m.muscles().len(), |n| {
            m.muscle_id(n).map(|id| id.0)
        })?
        .into_iter()
        .map(MuscleId)
        .collect();
        Ok(())
    }

    /// Writes moment arms and moments about only the coordinates named (OpenSim's
    /// `<moment_arm_coordinate_list>`; empty or `all`: every one).
    pub fn set_moment_arm_coordinate_list(&mut self, names: &[String]) -> Result<(), ToolError> {
        let m = &self.model.model;
        self.moment_arm_coordinates = listed(
            names,
            "moment_arm_coordinate_list",
            m.name(),
            m.coordinates().len(),
            |n| m.coordinate_id(n).map(|id| id.0),
        )?
        .into_iter()
        .map(CoordinateId)
        .collect();
        Ok(())
    }

    /// Whether the `MomentArm_` and `Moment_` tables are written (OpenSim 4 writes both or
    /// neither).
    pub fn set_compute_moments(&mut self, on: bool) {
        self.compute_moments = on;
    }

    /// How the fibre states are computed.
    pub fn set_muscle_model(&mut self, settings: MuscleModelSettings) {
        self.settings = settings;
    }

    /// Where the tables go (`None`: nowhere).
    pub fn set_results_directory(&mut self, dir: Option<PathBuf>) {
        self.results_directory = dir;
    }

    /// The tool's name (the setup's `name`, or the model's): the first part of its files' names.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model.
    pub fn model(&self) -> &LoadedModel {
        &self.model
    }

    /// The prepared motion.
    pub fn motion(&self) -> &AnalysedMotion {
        &self.motion
    }

    /// Where the tables go.
    pub fn results_directory(&self) -> Option<&Path> {
        self.results_directory.as_deref()
    }

    /// What a user should know: parts of the model left out.
    pub fn notes(&self) -> &[Note] {
        &self.notes
    }
}

/// The indices of the `names` of a `<tag>` list among `count` items (`find` looks one up);
/// empty or `all`: every one, as OpenSim's `all`.
fn listed(
    names: &[String],
    tag: &str,
    model: &str,
    count: usize,
    find: impl Fn(&str) -> Option<usize>,
) -> Result<Vec<usize>, ToolError> {
    if names.is_empty() || names.iter().any(|n| n.eq_ignore_ascii_case("all")) {
        return Ok((0..count).collect());
    }
    names
        .iter()
        .map(|name| {
            find(name).ok_or_else(|| {
                ToolError::Invalid(format!(
                    "<{tag}> names '{name}', which model '{model}' does not have"
                ))
            })
        })
        .collect()
}

/// A moving coordinate's values over the motion, serialized as `{"name": …, "values_deg": […]}`
/// (or `values_m`).
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateSeries {
    /// The coordinate.
    pub name: String,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// rad or m, per sample.
    pub values: Vec<f64>,
}

impl Serialize for CoordinateSeries {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(2))?;
        map.serialize_entry("name", &self.name)?;
        let values: Vec<f64> = self.values.iter().map(|&v| to_user(self.kind, v)).collect();
        map.serialize_entry(&format!("values_{}", unit(self.kind)), &values)?;
        map.end()
    }
}

/// A muscle's moment arm about one coordinate it crosses, per sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MomentArmSeries {
    /// The coordinate.
    pub coordinate: String,
    /// −∂L/∂q, m (or dimensionless about a translational coordinate), per sample.
    #[serde(rename = "moment_arm_m")]
    pub moment_arm: Vec<f64>,
}

/// A Hill-type muscle's fibre state along the motion with one curve set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FibreSeries {
    /// The curve set, serialized by its name in lower case (`thelen2003`, `degroote2016`).
    #[serde(serialize_with = "curve_set_key_ser")]
    pub curves: CurveSet,
    /// Fibre length, m, per sample; NaN (`null`) where the unit is slack.
    #[serde(rename = "fibre_length_m")]
    pub fibre_length: Vec<f64>,
    /// Pennation angle, rad (serialized in degrees); NaN where slack.
    #[serde(
        rename = "pennation_deg",
        serialize_with = "super::units::degrees_list"
    )]
    pub pennation: Vec<f64>,
    /// Tendon force at the activation, N.
    #[serde(rename = "tendon_force_n")]
    pub tendon_force: Vec<f64>,
    /// Tendon force without activation, N.
    #[serde(rename = "passive_force_n")]
    pub passive_force: Vec<f64>,
    /// Samples at which the unit is slack.
    pub slack_samples: usize,
}

/// A curve set's name in lower case, as file columns and JSON give it (`thelen2003`).
pub fn curve_set_key(set: &CurveSet) -> String {
    set.name().to_lowercase()
}

fn curve_set_key_ser<S: Serializer>(set: &CurveSet, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&curve_set_key(set))
}

/// One muscle along the motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleSeries {
    /// The muscle.
    pub name: String,
    /// Whether the model gives its physiology (else geometry only).
    pub physiology: bool,
    /// Muscle–tendon length, m, per sample.
    #[serde(rename = "length_m")]
    pub length: Vec<f64>,
    /// Lengthening velocity dL/dt = −Σ r q̇, m/s, per sample.
    #[serde(rename = "velocity_m_per_s")]
    pub velocity: Vec<f64>,
    /// About each coordinate it crosses (a moment arm above 1 nm somewhere), in model order.
    pub moment_arms: Vec<MomentArmSeries>,
    /// One per curve set of [`MuscleModelSettings`], when it has physiology.
    pub fibres: Vec<FibreSeries>,
}

/// One of OpenSim's MuscleAnalysis tables: its quantity (`Length`, `MomentArm_knee_angle_r`) and
/// its table, one column per muscle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityTable {
    /// The storage's name and the last part of the file's name.
    pub quantity: String,
    /// One column per muscle analysed.
    pub table: Table,
    /// What it holds, for listings.
    pub content: String,
}

/// A muscle analysis: the series of every muscle analysed and, for a tool, OpenSim's tables.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MuscleAnalysisResults {
    /// The model's name.
    pub model: String,
    /// The motion: the trajectory as typed, or the coordinates file.
    pub motion: String,
    /// Activation of the fibre states, 0 to 1.
    pub activation: f64,
    /// `rigid` or `compliant`.
    pub tendon: &'static str,
    /// Sample times, s.
    #[serde(rename = "times_s")]
    pub times: Vec<f64>,
    /// The coordinates the motion drives, per sample.
    pub coordinates: Vec<CoordinateSeries>,
    /// Every muscle analysed.
    pub muscles: Vec<MuscleSeries>,
    /// OpenSim's tables (not serialized: they are written as files, and hold the series above
    /// with each muscle's own curves and tendon).
    #[serde(skip)]
    pub tables: Vec<QuantityTable>,
}

impl Tool for MuscleAnalysisTool {
    type Results = MuscleAnalysisResults;

    fn run(&self, progress: &mut dyn FnMut(Progress)) -> Result<MuscleAnalysisResults, ToolError> {
        let model = &self.model.model;
        let (mut results, geometry) =
            analyse(model, &self.muscles, &self.motion, &self.settings, progress)?;
        results.tables = self.tables(model, &geometry)?;
        Ok(results)
    }

    fn write(&self, results: &MuscleAnalysisResults) -> Result<Vec<WrittenFile>, ToolError> {
        let Some(dir) = &self.results_directory else {
            return Ok(Vec::new());
        };
        results
            .tables
            .iter()
            .map(|t| {
                let file = dir.join(format!(
                    "{}_{}_{}.sto",
                    self.name, self.analysis_name, t.quantity
                ));
                Ok(write_atomic(
                    &file,
                    write_storage(&t.table, 8).as_bytes(),
                    t.content.clone(),
                )?)
            })
            .collect()
    }
}

impl MuscleAnalysisTool {
    /// OpenSim's MuscleAnalysis tables (its storages `Length`, `FiberLength`, `TendonLength` and,
    /// with compute_moments, `Moment_<coordinate>` and `MomentArm_<coordinate>`), one column per
    /// muscle. Fibre and tendon lengths come from the equilibrium with each muscle's own curves
    /// and tendon at the activation (tendon length l_MT − l_M cos α; a slack unit's tendon at its
    /// slack length, its fibre NaN); a moment is the tendon force times the moment arm.
    fn tables(
        &self,
        model: &Model,
        geometry: &[Geometry],
    ) -> Result<Vec<QuantityTable>, ToolError> {
        let labels: Vec<String> = geometry
            .iter()
            .map(|g| model.muscle(g.id).name.clone())
            .collect();
        let times = &self.motion.times;
        let n = times.len();
        let fallback = self
            .settings
            .curve_sets
            .first()
            .copied()
            .unwrap_or_else(CurveSet::thelen2003);
        let mut fibre = Vec::with_capacity(geometry.len());
        let mut tendon = Vec::with_capacity(geometry.len());
        let mut force = Vec::with_capacity(geometry.len());
        for g in geometry {
            let muscle = model.muscle(g.id);
            match muscle.hill_type_muscle(fallback) {
                Some(unit) => {
                    let states =
                        fibre_states(&unit, g, times, self.settings.activation, &muscle.name)?;
                    let slack_length = unit.parameters.tendon_slack_length;
                    tendon.push(
                        states
                            .iter()
                            .zip(&g.length)
                            .map(|(f, length)| {
                                if f.fibre_length.is_nan() {
                                    slack_length
                                } else {
                                    length - f.fibre_length * f.pennation.cos()
                                }
                            })
                            .collect::<Vec<_>>(),
                    );
                    fibre.push(states.iter().map(|f| f.fibre_length).collect::<Vec<_>>());
                    force.push(states.iter().map(|f| f.tendon_force).collect::<Vec<_>>());
                }
                None => {
                    fibre.push(vec![f64::NAN; n]);
                    tendon.push(vec![f64::NAN; n]);
                    force.push(vec![f64::NAN; n]);
                }
            }
        }
        let table = |quantity: String, columns: Vec<Vec<f64>>, content: String| {
            Ok::<_, ToolError>(QuantityTable {
                table: Table::new(
                    quantity.as_str(),
                    labels.clone(),
                    times.clone(),
                    columns,
                    true,
                )?,
                quantity,
                content,
            })
        };
        let mut tables = vec![
            table(
                "Length".into(),
                geometry.iter().map(|g| g.length.clone()).collect(),
                "OpenSim MuscleAnalysis: muscle–tendon lengths (m)".into(),
            )?,
            table(
                "FiberLength".into(),
                fibre,
                "OpenSim MuscleAnalysis: fibre lengths (m)".into(),
            )?,
            table(
                "TendonLength".into(),
                tendon,
                "OpenSim MuscleAnalysis: tendon lengths (m)".into(),
            )?,
        ];
        // OpenSim 4 records moment arms, like moments, only with compute_moments.
        if !self.compute_moments {
            return Ok(tables);
        }
        for &c in &self.moment_arm_coordinates {
            let coordinate = model.coordinate(c);
            let k = coordinate.v_index;
            let arms: Vec<Vec<f64>> = geometry
                .iter()
                .map(|g| g.arms.iter().map(|a| a[k]).collect())
                .collect();
            let moments = arms
                .iter()
                .zip(&force)
                .map(|(r, f)| r.iter().zip(f).map(|(r, f)| r * f).collect())
                .collect();
            tables.push(table(
                format!("Moment_{}", coordinate.name),
                moments,
                format!(
                    "OpenSim MuscleAnalysis: moments about {} (N·m or N)",
                    coordinate.name
                ),
            )?);
            tables.push(table(
                format!("MomentArm_{}", coordinate.name),
                arms,
                format!(
                    "OpenSim MuscleAnalysis: moment arms about {} (m)",
                    coordinate.name
                ),
            )?);
        }
        Ok(tables)
    }
}

/// Every muscle of `model` along `motion` (a synthetic trajectory's samples, or a measured
/// motion), with the fibre states `settings` asks for; `progress` is told after each sample.
/// No OpenSim tables: those come from [`MuscleAnalysisTool`].
pub fn analyse_motion(
    model: &Model,
    motion: &AnalysedMotion,
    settings: &MuscleModelSettings,
    progress: &mut dyn FnMut(Progress),
) -> Result<MuscleAnalysisResults, ToolError> {
    if model.muscles().is_empty() {
        return Err(MuscleAnalysisError::NoMuscles {
            model: model.name().to_string(),
        }
        .into());
    }
    let muscles: Vec<MuscleId> = (0..model.muscles().len()).map(MuscleId).collect();
    Ok(analyse(model, &muscles, motion, settings, progress)?.0)
}

/// A muscle's path along the motion.
struct Geometry {
    id: MuscleId,
    /// m.
    length: Vec<f64>,
    /// m/s, positive lengthening.
    velocity: Vec<f64>,
    /// Per sample, len nv.
    arms: Vec<Vec<f64>>,
}

/// One Hill-type muscle's state at one sample.
#[derive(Clone, Copy)]
struct FibreState {
    /// m; NaN when slack.
    fibre_length: f64,
    /// rad; NaN when slack.
    pennation: f64,
    /// N, at the activation.
    tendon_force: f64,
    /// N, at zero activation.
    passive_force: f64,
}

fn analyse(
    model: &Model,
    muscles: &[MuscleId],
    motion: &AnalysedMotion,
    settings: &MuscleModelSettings,
    progress: &mut dyn FnMut(Progress),
) -> Result<(MuscleAnalysisResults, Vec<Geometry>), ToolError> {
    let n = motion.times.len();
    let mut geometry: Vec<Geometry> = muscles
        .iter()
        .map(|&id| Geometry {
            id,
            length: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            arms: Vec::with_capacity(n),
        })
        .collect();
    let mut data = Data::new(model);
    let mut arms = vec![0.0; model.nv()];
    for i in 0..n {
        let time = motion.times[i];
        let kinematics = |error| MuscleAnalysisError::Kinematics { time, error };
        forward_kinematics(model, &mut data, &motion.q[i]).map_err(kinematics)?;
        for g in &mut geometry {
            g.length.push(muscle_length(model, &mut data, g.id));
            moment_arms(model, &mut data, g.id, &mut arms).map_err(kinematics)?;
            // dL/dt = Σ (∂L/∂q) q̇ = −Σ r q̇.
            let velocity: f64 = -arms
                .iter()
                .zip(&motion.v[i])
                .map(|(r, v)| r * v)
                .sum::<f64>();
            g.velocity.push(velocity);
            g.arms.push(arms.clone());
        }
        progress(Progress {
            done: i + 1,
            total: n,
        });
    }
    let mut series = Vec::with_capacity(geometry.len());
    for g in &geometry {
        let muscle = model.muscle(g.id);
        let moment_arms = model
            .coordinates()
            .iter()
            .filter(|c| g.arms.iter().any(|a| a[c.v_index].abs() > CROSSING_ARM))
            .map(|c| MomentArmSeries {
                coordinate: c.name.clone(),
                moment_arm: g.arms.iter().map(|a| a[c.v_index]).collect(),
            })
            .collect();
        let mut fibres = Vec::new();
        if let Some(physiology) = &muscle.physiology {
            for set in &settings.curve_sets {
                let unit = HillTypeMuscle {
                    parameters: physiology.parameters,
                    curves: *set,
                    tendon: settings.tendon,
                };
                let states =
                    fibre_states(&unit, g, &motion.times, settings.activation, &muscle.name)?;
                fibres.push(FibreSeries {
                    curves: *set,
                    fibre_length: states.iter().map(|s| s.fibre_length).collect(),
                    pennation: states.iter().map(|s| s.pennation).collect(),
                    tendon_force: states.iter().map(|s| s.tendon_force).collect(),
                    passive_force: states.iter().map(|s| s.passive_force).collect(),
                    slack_samples: states.iter().filter(|s| s.fibre_length.is_nan()).count(),
                });
            }
        }
        series.push(MuscleSeries {
            name: muscle.name.clone(),
            physiology: muscle.physiology.is_some(),
            length: g.length.clone(),
            velocity: g.velocity.clone(),
            moment_arms,
            fibres,
        });
    }
    let coordinates = motion
        .moving
        .iter()
        .map(|&c| {
            let coordinate = model.coordinate(c);
            let k = coordinate.q_index.unwrap_or_default();
            CoordinateSeries {
                name: coordinate.name.clone(),
                kind: coordinate.kind,
                values: motion.q.iter().map(|q| q[k]).collect(),
            }
        })
        .collect();
    Ok((
        MuscleAnalysisResults {
            model: model.name().to_string(),
            motion: motion.description.clone(),
            activation: settings.activation,
            tendon: tendon_name(settings.tendon),
            times: motion.times.clone(),
            coordinates,
            muscles: series,
            tables: Vec::new(),
        },
        geometry,
    ))
}

/// A Hill-type unit's fibre states along a muscle's path: the equilibrium at each sample's length
/// and velocity, at `activation` and passive.
fn fibre_states(
    unit: &HillTypeMuscle,
    g: &Geometry,
    times: &[f64],
    activation: f64,
    name: &str,
) -> Result<Vec<FibreState>, MuscleAnalysisError> {
    (0..times.len())
        .map(|i| {
            let equilibrium = |a| {
                unit.equilibrium(g.length[i], g.velocity[i], a)
                    .map_err(|error| MuscleAnalysisError::Equilibrium {
                        muscle: name.to_string(),
                        curves: unit.curves.name(),
                        tendon: tendon_name(unit.tendon),
                        time: times[i],
                        error,
                    })
            };
            let active = equilibrium(activation)?;
            let passive = equilibrium(0.0)?;
            let (fibre_length, pennation) = match active {
                MuscleTendonEquilibrium::Taut(s) => (s.fibre_length, s.pennation_angle),
                MuscleTendonEquilibrium::Slack => (f64::NAN, f64::NAN),
            };
            Ok(FibreState {
                fibre_length,
                pennation,
                tendon_force: active.tendon_force(),
                passive_force: passive.tendon_force(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tool on the NotesBook elbow flexing at 90°/s from 10° to 100° over 1 s, sampled at
    /// 100 Hz, as an IK result in degrees would give it.
    fn elbow_flexion_tool() -> MuscleAnalysisTool {
        let model = load_model("notesbook-elbow", &ModelOptions::default()).unwrap();
        let times: Vec<f64> = (0..=100).map(|i| 0.01 * i as f64).collect();
        let angles = times.iter().map(|t| 10.0 + 90.0 * t).collect();
        let motion = Table::new(
            "elbow",
            vec!["elbow_flexion".into()],
            times,
            vec![angles],
            true,
        )
        .unwrap();
        MuscleAnalysisTool::new(
            model,
            &motion,
            "elbow.mot",
            &MeasuredMotionSettings::default(),
        )
        .unwrap()
    }

    fn table<'a>(results: &'a MuscleAnalysisResults, quantity: &str) -> &'a Table {
        &results
            .tables
            .iter()
            .find(|t| t.quantity == quantity)
            .unwrap_or_else(|| panic!("no {quantity} table"))
            .table
    }

    #[test]
    fn a_measured_motion_of_a_built_in_model_gives_moment_arms_as_minus_the_length_slope() {
        let tool = elbow_flexion_tool();
        let results = tool.run(&mut |_| {}).unwrap();
        assert_eq!(results.times.len(), 101);
        let lengths = table(&results, "Length");
        let arms = table(&results, "MomentArm_elbow_flexion");
        assert_eq!(lengths.labels(), ["biceps", "triceps"]);
        let step = 0.9f64.to_radians();
        for muscle in ["biceps", "triceps"] {
            let l = lengths.column(muscle).unwrap();
            let r = arms.column(muscle).unwrap();
            for i in 1..100 {
                // r = −∂L/∂q by central differences over ±0.9°.
                let slope = (l[i + 1] - l[i - 1]) / (2.0 * step);
                assert!(
                    (r[i] + slope).abs() < 1e-5,
                    "{muscle} at {i}: {} vs {}",
                    r[i],
                    -slope
                );
            }
        }
        // The biceps flexes the elbow and the triceps extends it; at 90°/s the biceps shortens at
        // r q̇ (dL/dt = −r q̇).
        let biceps = &results.muscles[0];
        assert!(biceps.moment_arms[0].moment_arm[50] > 0.02);
        assert!(results.muscles[1].moment_arms[0].moment_arm[50] < -0.01);
        let q_dot = 90f64.to_radians();
        for i in 10..90 {
            let expected = -biceps.moment_arms[0].moment_arm[i] * q_dot;
            assert!((biceps.velocity[i] - expected).abs() < 1e-9);
        }
        // Fibre and tendon lie along the path: l_MT = l_T + l_M cos α.
        let (fibre, tendon) = (
            table(&results, "FiberLength"),
            table(&results, "TendonLength"),
        );
        let (l, f, t) = (
            lengths.column("biceps").unwrap(),
            fibre.column("biceps").unwrap(),
            tendon.column("biceps").unwrap(),
        );
        for i in 0..l.len() {
            assert!(t[i] + f[i] >= l[i] - 1e-12 && t[i] < l[i], "sample {i}");
        }
    }

    #[test]
    fn the_muscle_and_coordinate_lists_choose_the_columns_and_the_tables() {
        let mut tool = elbow_flexion_tool();
        tool.set_muscle_list(&["triceps".into()]).unwrap();
        tool.set_moment_arm_coordinate_list(&["elbow_flexion".into()])
            .unwrap();
        let results = tool.run(&mut |_| {}).unwrap();
        let quantities: Vec<&str> = results.tables.iter().map(|t| t.quantity.as_str()).collect();
        assert_eq!(
            quantities,
            [
                "Length",
                "FiberLength",
                "TendonLength",
                "Moment_elbow_flexion",
                "MomentArm_elbow_flexion"
            ]
        );
        assert!(results
            .tables
            .iter()
            .all(|t| t.table.labels() == ["triceps"]));
        let e = tool.set_muscle_list(&["deltoid".into()]).unwrap_err();
        assert!(e.to_string().contains("'deltoid'"), "{e}");
        tool.set_muscle_list(&["all".into()]).unwrap();
        tool.set_compute_moments(false);
        let results = tool.run(&mut |_| {}).unwrap();
        assert_eq!(results.tables.len(), 3);
        assert_eq!(results.tables[0].table.labels(), ["biceps", "triceps"]);
    }

    #[test]
    fn tables_are_written_as_opensim_names_them_into_a_new_results_directory() {
        let mut tool = elbow_flexion_tool();
        tool.set_compute_moments(false);
        let dir = tempfile::tempdir().unwrap();
        let results_directory = dir.path().join("results/muscles");
        tool.set_results_directory(Some(results_directory.clone()));
        let results = tool.run(&mut |_| {}).unwrap();
        let files = tool.write(&results).unwrap();
        let name = tool.name().to_string();
        for (file, quantity) in files.iter().zip(["Length", "FiberLength", "TendonLength"]) {
            assert_eq!(
                file.path,
                results_directory.join(format!("{name}_MuscleAnalysis_{quantity}.sto"))
            );
            assert!(file.path.is_file());
        }
    }

    #[test]
    fn a_setup_running_joint_reaction_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let setup = dir.path().join("setup.xml");
        std::fs::write(
            &setup,
            "<OpenSimDocument><AnalyzeTool name=\"walk\"><AnalysisSet><objects>\
             <JointReaction name=\"JR\"/></objects></AnalysisSet></AnalyzeTool></OpenSimDocument>",
        )
        .unwrap();
        let e = MuscleAnalysisTool::from_setup_file(&setup).unwrap_err();
        assert!(e.to_string().contains("<JointReaction>"), "{e}");
    }
}
