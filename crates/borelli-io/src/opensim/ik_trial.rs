//! One marker trial through inverse kinematics as OpenSim's InverseKinematicsTool solves it
//! (FORMATS.md §5): the markers in the model, the marker file and the tasks; every selected frame
//! solved on its own, warm-started from the frame before; the coordinates written in degrees and
//! the marker errors per frame.
//!
//! For each frame the objective is OpenSim's
//!
//! `½ Σᵢ wᵢ‖xᵢᵉˣᵖ − xᵢ(q)‖² / Σᵢ wᵢ + Σⱼ ωⱼ (qⱼ − qⱼ*)²`
//!
//! over the markers present in that frame and the applied coordinate tasks, minimized by
//! [`inverse_kinematics`] (which minimizes `½ Σ w′|e|²`: marker weights enter as `wᵢ / Σ wᵢ`,
//! coordinate weights as `2 ωⱼ`), with clamped coordinates inside their ranges (OpenSim's
//! `AssemblySolver` restricts only those) and locked coordinates held at their defaults. The
//! frames go through an [`IkTracker`]: a solution that rests on a range bound is solved again from
//! other starts (for the first frame, the default pose staged outward from the pelvis), so that
//! the fit does not stop on a bound its optimum does not lie on.
//!
//! [`inverse_kinematics`]: borelli_core::kinematics::inverse::inverse_kinematics

use borelli_core::kinematics::inverse::{IkSettings, IkStatus, IkTarget, IkTracker};
use borelli_core::model::{PointId, PointKind};

use super::error::{IkTrialError, TableError};
use super::setup::{CoordinateTarget, IkCoordinateTask, IkMarkerTask};
use super::storage::Table;
use super::trc::MarkerTable;
use crate::model_source::LoadedModel;

/// Times within this of a time range's ends count as inside it, s: marker files round their times.
const TIME_TOLERANCE: f64 = 1e-6;

/// What one trial solves besides the model and the markers.
#[derive(Debug, Clone, Default)]
pub struct IkTrialTasks {
    /// Marker weights; only markers named here with `apply = true` that are also in the model and
    /// the marker file take part (see [`marker_tasks_for_all`] for every common marker).
    pub markers: Vec<IkMarkerTask>,
    /// Coordinate tasks (`apply = false` ones are skipped).
    pub coordinates: Vec<IkCoordinateTask>,
    /// The values of `from_file` coordinate tasks, rad or m (a table converted by
    /// [`Table::to_radians`]), looked up at each frame's time.
    pub coordinate_values: Option<Table>,
    /// First and last times solved, s, inclusive; `None`: every frame.
    pub time_range: Option<(f64, f64)>,
}

/// One solved frame (its coordinates are [`IkTrial::coordinates`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IkFrame {
    /// The marker file's time stamp, s.
    #[serde(rename = "time_s")]
    pub time: f64,
    /// Markers that took part (present in this frame).
    pub markers_used: usize,
    /// Σ‖eᵢ‖² over those markers, unweighted, m².
    #[serde(rename = "total_squared_error_m2")]
    pub total_squared_error: f64,
    /// √(Σ‖eᵢ‖² / n), m.
    #[serde(rename = "rms_error_m")]
    pub rms_error: f64,
    /// The largest ‖eᵢ‖, m.
    #[serde(rename = "max_error_m")]
    pub max_error: f64,
    /// Solver iterations, those of restarts from other starts included.
    pub iterations: usize,
    /// Why the solver stopped.
    pub status: IkStatus,
}

/// A solved trial: one [`IkFrame`] per selected frame, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct IkTrial {
    /// The markers that take part (when present in a frame), in marker-file order.
    pub markers: Vec<String>,
    /// The frames.
    pub frames: Vec<IkFrame>,
    /// Every frame's coordinates one after the other, each in the model's coordinate order, rad
    /// or m (see [`IkTrial::coordinates`]).
    values: Vec<f64>,
}

/// The solver settings of OpenSim's IK tool at `accuracy` (the setup's `<accuracy>`, OpenSim's
/// default 1e-5): a frame is solved when the Levenberg–Marquardt step is shorter than `accuracy`
/// × (|q| + `accuracy`), the digits to which OpenSim says its solution can be trusted; damping
/// starts small (τ = 1e-9), since each frame starts from the previous frame's solution; and the
/// final Jacobian is not analysed.
///
/// OpenSim's assembler hands `accuracy` to its L-BFGS optimizer as the gradient test
/// `|∇f| ≤ accuracy · max(1, |q|)` (Nocedal's `lbfgs`). On the gait2354 walk, where lumbar
/// rotation hardly changes the marker error, stopping Levenberg–Marquardt at a gradient of 1e-5
/// leaves it up to 0.8° from OpenSim's motion, whose line searches end within 0.12° of the
/// minimum; the step test stays within 0.001° of the fully converged motion.
pub fn ik_tool_settings(accuracy: f64) -> IkSettings {
    IkSettings {
        step_tolerance: accuracy,
        damping: 1e-9,
        jacobian_analysis: false,
        ..IkSettings::default()
    }
}

/// One task of weight 1 for every marker of `model` that `markers` also has, in marker-file
/// order: the tasks of a trial solved without a setup.
pub fn marker_tasks_for_all(model: &LoadedModel, markers: &MarkerTable) -> Vec<IkMarkerTask> {
    markers
        .names()
        .iter()
        .filter(|name| model_marker(model, name).is_some())
        .map(|name| IkMarkerTask {
            name: name.clone(),
            apply: true,
            weight: 1.0,
        })
        .collect()
}

fn model_marker(model: &LoadedModel, name: &str) -> Option<usize> {
    model
        .model
        .points()
        .iter()
        .position(|p| p.kind == PointKind::Marker && p.name == name)
}

/// Solves the frames of `markers` that `tasks.time_range` selects, each from the previous frame's
/// solution (the first from the model's default pose), with the clamped coordinates of `model`
/// inside their ranges; a frame whose solution rests on a range bound is also solved from other
/// starts and keeps the lowest objective ([`IkTracker`]; [`IkFrame::iterations`] counts every
/// solve). `progress(done, total)` is called after every frame (see [`ik_tool_settings`] for
/// OpenSim's `settings`).
///
/// Errors when no marker is common to the model, the marker file and the applied tasks, no frame
/// lies in the time range, a coordinate task names a coordinate the model lacks (or a `from_file`
/// task has no values), or a frame cannot be solved (an input that is not finite). A frame whose
/// solve stops at the iteration limit is kept, with [`IkStatus::MaxIterations`].
pub fn solve_ik_trial(
    model: &LoadedModel,
    markers: &MarkerTable,
    tasks: &IkTrialTasks,
    settings: &IkSettings,
    mut progress: impl FnMut(usize, usize),
) -> Result<IkTrial, IkTrialError> {
    let m = &model.model;
    // (marker-file column, model point, weight) of every marker taking part.
    let mut used = Vec::new();
    for (column, name) in markers.names().iter().enumerate() {
        let task = tasks.markers.iter().find(|t| &t.name == name && t.apply);
        if let (Some(task), Some(point)) = (task, model_marker(model, name)) {
            used.push((column, m.point(PointId(point)), task.weight));
        }
    }
    if used.is_empty() {
        return Err(IkTrialError::NoMarkers {
            model: m.name().to_string(),
        });
    }
    let mut coordinate_tasks = Vec::new();
    for task in tasks.coordinates.iter().filter(|t| t.apply) {
        let id = m
            .coordinate_id(&task.name)
            .ok_or_else(|| IkTrialError::UnknownCoordinate {
                name: task.name.clone(),
            })?;
        let column = match task.target {
            CoordinateTarget::FromFile => {
                let values = tasks
                    .coordinate_values
                    .as_ref()
                    .and_then(|table| table.column_index(&task.name).map(|c| (table, c)));
                Some(values.ok_or_else(|| IkTrialError::NoCoordinateValues {
                    name: task.name.clone(),
                })?)
            }
            _ => None,
        };
        coordinate_tasks.push((id, task, column));
    }
    for c in m.coordinates() {
        if c.q_index.is_none() {
            return Err(IkTrialError::NoConfigurationEntry {
                name: c.name.clone(),
            });
        }
    }
    let selected: Vec<usize> = (0..markers.frame_count())
        .filter(|&f| {
            let t = markers.times()[f];
            tasks.time_range.is_none_or(|(first, last)| {
                t >= first - TIME_TOLERANCE && t <= last + TIME_TOLERANCE
            })
        })
        .collect();
    if selected.is_empty() {
        let (first, last) = tasks.time_range.unwrap_or((f64::NAN, f64::NAN));
        return Err(IkTrialError::NoFrames { first, last });
    }

    let mut tracker = IkTracker::new(m, used.len() + coordinate_tasks.len());
    let clamped: Vec<bool> = m
        .coordinates()
        .iter()
        .map(|c| {
            model
                .coordinates
                .iter()
                .any(|o| o.name == c.name && o.clamped)
        })
        .collect();
    tracker
        .set_bounded(&clamped)
        .map_err(|error| IkTrialError::Solve {
            time: markers.times()[selected[0]],
            error,
        })?;
    let mut targets = Vec::with_capacity(tracker.max_targets());
    let mut frames = Vec::with_capacity(selected.len());
    let mut values = Vec::with_capacity(selected.len() * m.coordinates().len());
    for (done, &f) in selected.iter().enumerate() {
        let time = markers.times()[f];
        targets.clear();
        let present = used.iter().filter_map(|&(column, point, weight)| {
            Some((markers.position(f, column)?, point, weight))
        });
        let total_weight: f64 = present.clone().map(|(_, _, w)| w).sum();
        for (position, point, weight) in present {
            let normalized = if total_weight > 0.0 {
                weight / total_weight
            } else {
                0.0
            };
            targets.push(
                IkTarget::point(point.body, point.location, position).with_weight(normalized),
            );
        }
        let markers_used = targets.len();
        for &(id, task, values) in &coordinate_tasks {
            let value = match (task.target, values) {
                (CoordinateTarget::ManualValue(v), _) => v,
                (CoordinateTarget::FromFile, Some((table, column))) => table
                    .value_at(column, time)
                    .ok_or_else(|| IkTrialError::NoCoordinateValues {
                        name: task.name.clone(),
                    })?,
                _ => m.coordinate(id).default_value,
            };
            targets.push(IkTarget::coordinate(id, value).with_weight(2.0 * task.weight));
        }
        let report = tracker
            .solve_frame(m, &targets, settings)
            .map_err(|error| IkTrialError::Solve { time, error })?;
        let q = report.q;
        let errors = &report.target_errors[..markers_used];
        let total_squared_error: f64 = errors.iter().map(|e| e * e).sum();
        values.extend(
            m.coordinates()
                .iter()
                .map(|c| c.q_index.map_or(f64::NAN, |i| q[i])),
        );
        frames.push(IkFrame {
            time,
            markers_used,
            total_squared_error,
            rms_error: if markers_used > 0 {
                (total_squared_error / markers_used as f64).sqrt()
            } else {
                0.0
            },
            max_error: errors.iter().copied().fold(0.0, f64::max),
            iterations: report.iterations,
            status: report.status,
        });
        progress(done + 1, selected.len());
    }
    Ok(IkTrial {
        markers: used
            .iter()
            .map(|&(column, _, _)| markers.names()[column].clone())
            .collect(),
        frames,
        values,
    })
}

impl IkTrial {
    /// Frame `frame`'s coordinates, in the model's coordinate order, rad or m; empty past the
    /// last frame.
    pub fn coordinates(&self, frame: usize) -> &[f64] {
        let n = self.values.len() / self.frames.len().max(1);
        self.values.get(frame * n..(frame + 1) * n).unwrap_or(&[])
    }

    /// The motion as OpenSim's IK writes it: a table named `Coordinates` with every coordinate of
    /// `model` (the model the trial was solved on), rotational coordinates in degrees, the others
    /// in m (or as the model defines them), one row per frame at the marker file's times. Errors
    /// when a coordinate's name cannot be a column label (`time`, or with tabs or padding).
    pub fn motion(&self, model: &LoadedModel) -> Result<Table, TableError> {
        let labels: Vec<String> = model
            .model
            .coordinates()
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let n = labels.len();
        let columns = (0..n)
            .map(|k| self.values.iter().skip(k).step_by(n).copied().collect())
            .collect();
        let mut table = Table::new("Coordinates", labels, self.times(), columns, false)?;
        table.to_degrees(|label| model.is_rotational(label));
        Ok(table)
    }

    /// The marker errors per frame as OpenSim's `_ik_marker_errors.sto`: `total_squared_error`
    /// (m²), `marker_error_RMS` and `marker_error_max` (m).
    pub fn marker_errors(&self) -> Result<Table, TableError> {
        let labels = [
            "total_squared_error",
            "marker_error_RMS",
            "marker_error_max",
        ]
        .map(String::from)
        .to_vec();
        let columns = vec![
            self.frames.iter().map(|f| f.total_squared_error).collect(),
            self.frames.iter().map(|f| f.rms_error).collect(),
            self.frames.iter().map(|f| f.max_error).collect(),
        ];
        Table::new(
            "Model Marker Errors from IK",
            labels,
            self.times(),
            columns,
            false,
        )
    }

    /// The frames' times, s.
    pub fn times(&self) -> Vec<f64> {
        self.frames.iter().map(|f| f.time).collect()
    }

    /// The frame with the largest marker error.
    pub fn worst_frame(&self) -> Option<&IkFrame> {
        self.frames
            .iter()
            .max_by(|a, b| a.max_error.total_cmp(&b.max_error))
    }

    /// √(mean squared marker error) over every marker of every frame, m.
    pub fn rms_error(&self) -> f64 {
        let squared: f64 = self.frames.iter().map(|f| f.total_squared_error).sum();
        let count: usize = self.frames.iter().map(|f| f.markers_used).sum();
        if count > 0 {
            (squared / count as f64).sqrt()
        } else {
            0.0
        }
    }
}
