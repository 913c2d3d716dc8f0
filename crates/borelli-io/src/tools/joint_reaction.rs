//! OpenSim's AnalyzeTool running a JointReaction (Steele et al. 2012, *Gait Posture* 36:256): the
//! loads the named joints carry along a measured motion once the muscle and actuator forces of a
//! forces file (a static optimization's `_force.sto`) act with gravity and the external loads.
//!
//! At each frame the state (q, q̇) is the prepared motion's; the muscles pull along their paths
//! with the file's tensions, the actuators push with its forces, and — as OpenSim does — the
//! accelerations are those these forces produce (forward dynamics, [`aba`]), so that the
//! reactions belong to a motion the forces explain. [`rnea`] then gives every joint's transmitted
//! wrench, reported by [`joint_reaction`] on the child or the parent, expressed in ground, the
//! child, the parent or any body, with its point of application: OpenSim's
//! `<name>_JointReaction_ReactionLoads.sto`, columns `<joint>_on_<body>_in_<frame>_fx … mz, px … pz`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use borelli_core::dynamics::{aba, joint_reaction, rnea, ReactionBody};
use borelli_core::kinematics::{forward_kinematics, visit_muscle_pulls};
use borelli_core::loads::{Actuator, ExternalLoad, LoadFrame};
use borelli_core::model::{BodyId, Data, JointId, MuscleId};
use serde::Serialize;

use super::analyze_setup::AnalyzeInputs;
use super::static_optimization::analysis_frames;
use super::{Note, Progress, Tool, ToolError};
use crate::c3d::C3dSettings;
use crate::files::{write_atomic, WrittenFile};
use crate::model_source::LoadedModel;
use crate::opensim::{
    read_storage_file, write_storage, Analysis, IdTrial, IdTrialSettings, LoadData, Table,
};

/// The frame a reaction is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExpressedIn {
    /// Ground axes; the point in ground.
    Ground,
    /// A body's axes; the point in its frame.
    Body(BodyId),
}

/// One reaction asked for: a joint, the body it acts on, the frame it is expressed in.
#[derive(Debug, Clone, PartialEq)]
pub struct ReactionRequest {
    /// The joint.
    pub joint: JointId,
    /// Its child or parent.
    pub on: ReactionBody,
    /// Ground or a body.
    pub expressed_in: ExpressedIn,
}

/// A forces file's columns bound to the model: per muscle and per actuator, its column.
#[derive(Debug, Clone)]
struct ForceColumns {
    table: Table,
    muscles: Vec<(MuscleId, usize)>,
    actuators: Vec<(usize, usize)>,
}

/// A measured motion's joint reactions, ready to run.
#[derive(Debug, Clone)]
pub struct JointReactionTool {
    name: String,
    analysis_name: String,
    source: String,
    trial: IdTrial,
    actuators: Vec<Actuator>,
    forces: ForceColumns,
    requests: Vec<ReactionRequest>,
    time_range: Option<(f64, f64)>,
    results_directory: Option<PathBuf>,
    notes: Vec<Note>,
}

impl JointReactionTool {
    /// The AnalyzeTool setup at `path` with its `<JointReaction>`: model, coordinates, external
    /// loads, force sets, time range, low-pass cutoff, the forces file, the joints with the
    /// bodies and frames, relative paths against its folder; `forces` replaces the analysis'
    /// `<forces_file>` when given. Results to its `<results_directory>`.
    pub fn from_setup_file(
        path: &Path,
        forces: Option<&Path>,
        c3d: &C3dSettings,
    ) -> Result<Self, ToolError> {
        let inputs = AnalyzeInputs::read(path, c3d)?;
        let Some(analysis) = inputs.setup.analyses.iter().find_map(|a| match a {
            Analysis::JointReaction(jr) => Some(jr.clone()),
            _ => None,
        }) else {
            return Err(inputs.lacks(path, "JointReaction"));
        };
        let forces_file = match forces {
            Some(file) => file.to_path_buf(),
            None => analysis
                .forces_file
                .clone()
                .ok_or_else(|| ToolError::MissingSetting {
                    setup: path.display().to_string(),
                    what: "<forces_file> in its <JointReaction>",
                })?,
        };
        let forces_table = read_storage_file(&forces_file)?;
        let AnalyzeInputs {
            setup,
            model,
            coordinates,
            coordinates_origin,
            loads,
            actuators,
            trial_settings,
            ..
        } = inputs;
        let requests = requests(
            &model,
            &analysis.joint_names,
            &analysis.apply_on_bodies,
            &analysis.express_in_frame,
        )
        .map_err(|e| ToolError::Invalid(format!("{}: {e}", path.display())))?;
        let mut tool = Self::new(
            model,
            &coordinates,
            &coordinates_origin,
            loads,
            trial_settings,
            actuators,
            forces_table,
            &forces_file.display().to_string(),
            requests,
        )?;
        tool.name = setup.name.clone();
        tool.analysis_name = analysis.name.clone();
        tool.source = path.display().to_string();
        tool.time_range = analysis.time_range;
        tool.results_directory = Some(setup.results_directory);
        Ok(tool)
    }

    /// The reactions `requests` of `coordinates` (a table named `origin`, IK output) on `model`
    /// under `loads`, with `actuators` beside the muscles, their forces from `forces` (named
    /// `forces_origin`: a column per muscle and actuator, N or N·m). No results directory until
    /// [`JointReactionTool::set_results_directory`].
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: LoadedModel,
        coordinates: &Table,
        origin: &str,
        loads: Option<LoadData>,
        settings: IdTrialSettings,
        actuators: Vec<Actuator>,
        forces: Table,
        forces_origin: &str,
        requests: Vec<ReactionRequest>,
    ) -> Result<Self, ToolError> {
        let mut notes = Vec::new();
        let mut unforced = Vec::new();
        let mut muscles = Vec::new();
        for (i, muscle) in model.model.muscles().iter().enumerate() {
            match forces.column_index(&muscle.name) {
                Some(c) => muscles.push((MuscleId(i), c)),
                None => unforced.push(muscle.name.clone()),
            }
        }
        let mut actuator_columns = Vec::new();
        for (j, actuator) in actuators.iter().enumerate() {
            match forces.column_index(&actuator.name) {
                Some(c) => actuator_columns.push((j, c)),
                None => unforced.push(actuator.name.clone()),
            }
        }
        if !unforced.is_empty() {
            notes.push(Note(format!(
                "{forces_origin} has no column for {}: they apply no force",
                unforced.join(", ")
            )));
        }
        if requests.is_empty() {
            return Err(ToolError::Invalid("no joint reaction asked for".into()));
        }
        let name = model.model.name().to_string();
        let trial = IdTrial::new(model, coordinates, origin, loads, settings)?;
        Ok(JointReactionTool {
            name,
            analysis_name: "JointReaction".into(),
            source: origin.to_string(),
            trial,
            actuators,
            forces: ForceColumns {
                table: forces,
                muscles,
                actuators: actuator_columns,
            },
            requests,
            time_range: None,
            results_directory: None,
            notes,
        })
    }

    /// Where the table goes (`None`: nowhere).
    pub fn set_results_directory(&mut self, dir: Option<PathBuf>) {
        self.results_directory = dir;
    }

    /// Where the table goes.
    pub fn results_directory(&self) -> Option<&Path> {
        self.results_directory.as_deref()
    }

    /// The tool's name: the first part of its file's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The prepared trial.
    pub fn trial(&self) -> &IdTrial {
        &self.trial
    }

    /// What a user should know about the run.
    pub fn notes(&self) -> &[Note] {
        &self.notes
    }

    /// The column labels, nine per request.
    fn labels(&self) -> Vec<String> {
        let model = &self.trial.model().model;
        let body = |b: BodyId| model.bodies()[b.0].name.clone();
        self.requests
            .iter()
            .flat_map(|r| {
                let joint = &model.joints()[r.joint.0];
                let on = match r.on {
                    ReactionBody::Child => body(joint.child),
                    ReactionBody::Parent => body(joint.parent),
                };
                let frame = match r.expressed_in {
                    ExpressedIn::Ground => "ground".to_string(),
                    ExpressedIn::Body(b) => body(b),
                };
                ["fx", "fy", "fz", "mx", "my", "mz", "px", "py", "pz"]
                    .map(|c| format!("{}_on_{on}_in_{frame}_{c}", joint.name))
            })
            .collect()
    }
}

/// The reactions per frame.
#[derive(Debug, Clone, Serialize)]
pub struct JointReactionResults {
    /// The tool's name.
    pub name: String,
    /// What the tool was built from.
    pub source: String,
    /// OpenSim's `ReactionLoads` table: forces N, moments N·m, points m.
    pub reaction_loads: Table,
    /// Time the frames took, s.
    #[serde(rename = "solve_time_s")]
    pub solve_seconds: f64,
}

impl Tool for JointReactionTool {
    type Results = JointReactionResults;

    fn run(&self, progress: &mut dyn FnMut(Progress)) -> Result<JointReactionResults, ToolError> {
        let model = &self.trial.model().model;
        let times = self.trial.times();
        let frames: Vec<usize> = analysis_frames(times, self.time_range).collect();
        let labels = self.labels();
        let mut columns = vec![Vec::with_capacity(frames.len()); labels.len()];
        let mut id = self.trial.workspace();
        let mut data = Data::new(model);
        let mut loads: Vec<ExternalLoad> = Vec::new();
        let mut tau = vec![0.0; model.nv()];
        let mut accelerations = vec![0.0; model.nv()];
        let mut kept_times = Vec::with_capacity(frames.len());
        let started = Instant::now();
        for (done, &frame) in frames.iter().enumerate() {
            let time = times[frame];
            let failed = |e: borelli_core::kinematics::KinematicsError| {
                ToolError::Invalid(format!("at time {time} s: {e}"))
            };
            self.trial.solve_frame(frame, &mut id)?;
            let (q, v, _) = id.state();
            forward_kinematics(model, &mut data, q).map_err(failed)?;
            loads.clear();
            loads.extend_from_slice(id.loads());
            tau.fill(0.0);
            let force = |column: usize| {
                self.forces
                    .table
                    .value_at(column, time)
                    .filter(|f| f.is_finite())
                    .ok_or_else(|| {
                        ToolError::Invalid(format!(
                            "the forces file has no finite value of '{}' at time {time} s",
                            self.forces.table.labels()[column]
                        ))
                    })
            };
            for &(muscle, column) in &self.forces.muscles {
                let tension = force(column)?;
                visit_muscle_pulls(
                    model,
                    &mut data,
                    muscle,
                    |body, point, pull| {
                        // No label: these loads are never reported, and a name would allocate.
                        loads.push(ExternalLoad {
                            label: String::new(),
                            body,
                            point: *point,
                            force: pull * tension,
                            torque: Default::default(),
                            frame: LoadFrame::World,
                        })
                    },
                    |coordinate, value| {
                        tau[model.coordinate(coordinate).v_index] += value * tension
                    },
                );
            }
            for &(j, column) in &self.forces.actuators {
                let actuator = &self.actuators[j];
                let f = force(column)?;
                match actuator.coordinate() {
                    Some(c) => tau[model.coordinate(c).v_index] += f,
                    None => actuator.push_loads(f, &data, &mut loads),
                }
            }
            accelerations
                .copy_from_slice(aba(model, &mut data, q, v, &tau, &loads).map_err(failed)?);
            rnea(model, &mut data, q, v, &accelerations, &loads).map_err(failed)?;
            let mut k = 0;
            for request in &self.requests {
                let r = joint_reaction(model, &data, request.joint, request.on);
                let (force, moment, point) = match request.expressed_in {
                    ExpressedIn::Ground => (r.force, r.moment, r.point),
                    ExpressedIn::Body(b) => {
                        let pose = data.body_pose(b);
                        let to = pose.rotation.transpose();
                        (
                            to * r.force,
                            to * r.moment,
                            to * (r.point - pose.translation),
                        )
                    }
                };
                for value in force.iter().chain(moment.iter()).chain(point.iter()) {
                    columns[k].push(*value);
                    k += 1;
                }
            }
            kept_times.push(time);
            progress(Progress {
                done: done + 1,
                total: frames.len(),
            });
        }
        Ok(JointReactionResults {
            name: self.name.clone(),
            source: self.source.clone(),
            reaction_loads: Table::new("Joint Reaction Loads", labels, kept_times, columns, false)?,
            solve_seconds: started.elapsed().as_secs_f64(),
        })
    }

    fn write(&self, results: &JointReactionResults) -> Result<Vec<WrittenFile>, ToolError> {
        let Some(dir) = &self.results_directory else {
            return Ok(Vec::new());
        };
        let file = dir.join(format!(
            "{}_{}_ReactionLoads.sto",
            self.name, self.analysis_name
        ));
        Ok(vec![write_atomic(
            &file,
            write_storage(&results.reaction_loads, 8).as_bytes(),
            "joint reaction loads per frame (N, N·m, m)",
        )?])
    }
}

/// The requests of a `<JointReaction>`: `joints` (empty for every joint with a child), and per
/// joint `child`/`parent` and `ground`/`child`/`parent`/a body name — one word for all, or as
/// many as joints (OpenSim's defaults: child, ground).
pub fn requests(
    model: &LoadedModel,
    joints: &[String],
    on: &[String],
    expressed_in: &[String],
) -> Result<Vec<ReactionRequest>, String> {
    let m = &model.model;
    let ids: Vec<JointId> = if joints.is_empty() {
        (0..m.joints().len()).map(JointId).collect()
    } else {
        joints
            .iter()
            .map(|name| {
                m.joint_id(name).ok_or_else(|| {
                    format!(
                        "the model has no joint '{name}' (its joints: {})",
                        m.joints()
                            .iter()
                            .map(|j| j.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })
            })
            .collect::<Result<_, _>>()?
    };
    let pick = |list: &[String], i: usize, default: &str, what: &str| -> Result<String, String> {
        match list.len() {
            0 => Ok(default.to_string()),
            1 => Ok(list[0].clone()),
            n if n == ids.len() => Ok(list[i].clone()),
            n => Err(format!(
                "{what} lists {n} entries for {} joints (give one for all, or one per joint)",
                ids.len()
            )),
        }
    };
    ids.iter()
        .enumerate()
        .map(|(i, &joint)| {
            let j = &m.joints()[joint.0];
            let on = match pick(on, i, "child", "<apply_on_bodies>")?.to_lowercase().as_str() {
                "child" => ReactionBody::Child,
                "parent" => ReactionBody::Parent,
                other => {
                    return Err(format!(
                        "<apply_on_bodies> must say child or parent, found '{other}'"
                    ))
                }
            };
            let frame = pick(expressed_in, i, "ground", "<express_in_frame>")?;
            let expressed_in = match frame.to_lowercase().as_str() {
                "ground" => ExpressedIn::Ground,
                "child" => ExpressedIn::Body(j.child),
                "parent" => ExpressedIn::Body(j.parent),
                _ => ExpressedIn::Body(m.body_id(&frame).ok_or_else(|| {
                    format!("<express_in_frame> names '{frame}', which is not ground, child, parent or a body of the model")
                })?),
            };
            Ok(ReactionRequest {
                joint,
                on,
                expressed_in,
            })
        })
        .collect()
}
