//! Inverse dynamics of a measured trial as OpenSim 4's InverseDynamicsTool computes it
//! (FORMATS.md §6): the coordinates of an IK `.mot` padded, resampled when their time step is not
//! uniform, low-pass filtered, converted to radians, fitted with natural quintic splines and
//! differentiated; then at each of the table's own time stamps in the time range, the residual
//! generalized forces τ = M(q) q̈ + C(q, q̇) − G(q) − Jᵀ f_ext by recursive Newton–Euler, the
//! ExternalLoads applied at their points of application in the current pose, constraints ignored.

use std::path::{Path, PathBuf};

use borelli_core::dynamics::rnea;
use borelli_core::kinematics::{forward_kinematics, KinematicsError};
use borelli_core::loads::{ExternalLoad, LoadFrame};
use borelli_core::model::{BodyId, Data};
use borelli_core::motion::{
    butterworth_lowpass, pad_mirrored, MotionError, QuinticKnots, QuinticSpline,
};
use borelli_core::spatial::Vec3;

use super::error::{OpenSimFileError, TableError};
use super::external_loads::{read_external_loads_file, AppliedForce, LoadData};
use super::model::{read_osim_file_parts, MotionType, OsimModel, OsimParts};
use super::setup::{read_id_setup_file, IdSetup};
use super::storage::{read_storage_file, Table};
use crate::c3d::C3dSettings;

/// The name OpenSim gives the table of generalized forces (its first header line).
pub const ID_TABLE_NAME: &str = "Inverse Dynamics Generalized Forces";

/// Why an inverse-dynamics trial could not be prepared or solved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IdTrialError {
    /// A model, motion, loads or setup file that does not read.
    #[error(transparent)]
    File(#[from] OpenSimFileError),
    /// A setup without a file the tool needs.
    #[error("{setup}: the setup names no {what}")]
    MissingSetting {
        /// The setup file.
        setup: String,
        /// What it lacks (`<model_file>`).
        what: &'static str,
    },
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
    /// An external force on, or expressed in, a body the model does not have.
    #[error("external force '{force}' names body '{body}', which the model does not have")]
    UnknownBody {
        /// The force.
        force: String,
        /// The body.
        body: String,
    },
    /// A pose the dynamics could not evaluate.
    #[error("at time {time} s: {error}")]
    Dynamics {
        /// The frame's time, s.
        time: f64,
        /// What the kinematics found.
        error: KinematicsError,
    },
    /// A result table that cannot be built (a coordinate name that is not a valid label).
    #[error(transparent)]
    Table(#[from] TableError),
}

/// How the coordinates are prepared and which frames are solved.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IdTrialSettings {
    /// Low-pass cutoff for the coordinates, Hz (`lowpass_cutoff_frequency_for_coordinates`);
    /// `None`: not filtered (OpenSim's default −1).
    pub lowpass_cutoff: Option<f64>,
    /// First and last times solved, s, clipped to the (padded) data as OpenSim clips them;
    /// `None`: the coordinates file's first and last times. (OpenSim's own default, an infinite
    /// range, would also solve the padding, where no loads are measured.)
    pub time_range: Option<(f64, f64)>,
}

/// A trial ready to solve frame by frame: the model, the splined coordinates, the loads and the
/// output time stamps.
#[derive(Debug, Clone)]
pub struct IdTrial {
    osim: OsimModel,
    /// One spline per model coordinate, in `v` order; rad or m against s.
    splines: Vec<QuinticSpline>,
    loads: Option<LoadData>,
    /// Per force of `loads`, in file order: the bodies it acts on, its force is expressed in and
    /// its point is expressed in, looked up by name once.
    load_bodies: Vec<[BodyId; 3]>,
    /// The output time stamps, s.
    times: Vec<f64>,
    /// Model coordinates the coordinates file has no column for.
    missing: Vec<String>,
}

/// A trial read from an `<InverseDynamicsTool>` setup, with where the setup says to write.
#[derive(Debug, Clone)]
pub struct IdSetupTrial {
    /// The setup as read.
    pub setup: IdSetup,
    /// The trial.
    pub trial: IdTrial,
    /// The coordinates file used.
    pub coordinates_file: PathBuf,
    /// `results_directory/output_gen_force_file`, when the setup names an output file.
    pub output_file: Option<PathBuf>,
}

impl IdSetupTrial {
    /// Reads the setup at `path` and everything it names (model, coordinates, ExternalLoads and
    /// their data), relative paths against the setup's folder. `coordinates` replaces the setup's
    /// `<coordinates_file>` when given; a `.c3d` ExternalLoads datafile is converted with `c3d`.
    pub fn read(
        path: &Path,
        coordinates: Option<&Path>,
        c3d: &C3dSettings,
    ) -> Result<IdSetupTrial, IdTrialError> {
        let setup = read_id_setup_file(path)?;
        let missing = |what| IdTrialError::MissingSetting {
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
        let osim = read_osim_file_parts(&model_file, OsimParts::SKELETON)?;
        let table = read_storage_file(&coordinates_file)?;
        let loads = setup
            .external_loads_file
            .as_ref()
            .map(|file| {
                read_external_loads_file(file)?
                    .read_data(c3d)?
                    .with_cubic_splines()
            })
            .transpose()?;
        let settings = IdTrialSettings {
            lowpass_cutoff: setup.lowpass_cutoff_frequency_for_coordinates,
            time_range: setup.time_range,
        };
        let trial = IdTrial::new(
            osim,
            &table,
            &coordinates_file.display().to_string(),
            loads,
            settings,
        )?;
        let output_file = setup
            .output_gen_force_file
            .as_ref()
            .map(|file| setup.results_directory.join(file));
        Ok(IdSetupTrial {
            setup,
            trial,
            coordinates_file,
            output_file,
        })
    }
}

impl IdTrial {
    /// Prepares `coordinates` (a table named `origin` in errors, with a column per model
    /// coordinate — a coordinate without one stays at its default value — in degrees for rotational coordinates when it says `inDegrees=yes`) as OpenSim's
    /// InverseDynamicsTool does (FORMATS.md §6), with `loads` acting on the model.
    ///
    /// With a cutoff: the table is padded by `nRows / 2` mirrored rows at each end (times too);
    /// if its mean time step exceeds the smallest by more than machine epsilon it is resampled at
    /// the smallest step from its first time, by quintic splines; then each column is filtered by
    /// [`butterworth_lowpass`]. The output times are the table's own stamps from the one at or
    /// before the range's start to the one at or before its end.
    pub fn new(
        osim: OsimModel,
        coordinates: &Table,
        origin: &str,
        loads: Option<LoadData>,
        settings: IdTrialSettings,
    ) -> Result<IdTrial, IdTrialError> {
        let signal = |column: &str, error| IdTrialError::Signal {
            file: origin.to_string(),
            column: column.to_string(),
            error,
        };
        // A coordinate without a column keeps its default value, as in OpenSim (which says so).
        let missing: Vec<String> = osim
            .model
            .coordinates()
            .iter()
            .filter(|c| coordinates.column(&c.name).is_none())
            .map(|c| c.name.clone())
            .collect();
        let mut columns: Vec<Vec<f64>> = osim
            .model
            .coordinates()
            .iter()
            .map(|c| match coordinates.column(&c.name) {
                Some(column) => column.to_vec(),
                None => vec![c.default_value; coordinates.row_count()],
            })
            .collect();
        let names: Vec<&str> = osim
            .model
            .coordinates()
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let mut times = coordinates.times().to_vec();
        if times.is_empty() {
            return Err(signal(
                "time",
                MotionError::NotEnoughSamples {
                    what: "inverse dynamics",
                    needed: 3,
                    found: 0,
                },
            ));
        }
        let recorded = (times[0], times[times.len() - 1]);
        if let Some(cutoff) = settings.lowpass_cutoff {
            let pad = times.len() / 2;
            times = pad_mirrored(&times, pad).map_err(|e| signal("time", e))?;
            for (column, name) in columns.iter_mut().zip(&names) {
                *column = pad_mirrored(column, pad).map_err(|e| signal(name, e))?;
            }
            let dt = smallest_step(&times);
            let mean = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
            if mean - dt > f64::EPSILON {
                let resampled = resample_times(&times, dt);
                let splines = fit_quintic(&times, &columns, &names, signal)?;
                // The columns share their knots: each time is placed among them once.
                let positions: Vec<_> = match splines.first() {
                    Some(spline) => resampled.iter().map(|&t| spline.position(t)).collect(),
                    None => Vec::new(),
                };
                for (column, spline) in columns.iter_mut().zip(&splines) {
                    *column = positions.iter().map(|&p| spline.evaluate_at(p).0).collect();
                }
                times = resampled;
            }
            for (column, name) in columns.iter_mut().zip(&names) {
                *column = butterworth_lowpass(column, dt, cutoff).map_err(|e| signal(name, e))?;
            }
        }
        if coordinates.in_degrees() {
            for (column, c) in columns.iter_mut().zip(&osim.coordinates) {
                if c.motion_type == MotionType::Rotational && !missing.contains(&c.name) {
                    column.iter_mut().for_each(|v| *v = v.to_radians());
                }
            }
        }
        let splines = fit_quintic(&times, &columns, &names, signal)?;
        let (first, last) = (times[0], times[times.len() - 1]);
        let (start, end) = settings.time_range.unwrap_or(recorded);
        let (start, end) = (start.max(first), end.min(last));
        let output = times[find_index(&times, start)..=find_index(&times, end)].to_vec();
        let mut load_bodies = Vec::new();
        if let Some(loads) = &loads {
            for force in loads.forces_at(output[0])? {
                load_bodies.push([
                    body_id(&osim, &force, force.body)?,
                    body_id(&osim, &force, force.force_frame)?,
                    body_id(&osim, &force, force.point_frame)?,
                ]);
            }
        }
        Ok(IdTrial {
            osim,
            splines,
            loads,
            load_bodies,
            times: output,
            missing,
        })
    }

    /// The model.
    pub fn osim(&self) -> &OsimModel {
        &self.osim
    }

    /// The model coordinates the coordinates file has no column for: they stay at their default
    /// values, at rest.
    pub fn missing_coordinates(&self) -> &[String] {
        &self.missing
    }

    /// The output time stamps, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The output column labels in the model's `v` order (the multibody-tree order):
    /// `<coord>_moment` for rotational coordinates and `<coord>_force` for the others.
    pub fn labels(&self) -> Vec<String> {
        self.osim
            .coordinates
            .iter()
            .map(|c| match c.motion_type {
                MotionType::Rotational => format!("{}_moment", c.name),
                _ => format!("{}_force", c.name),
            })
            .collect()
    }

    /// Buffers for [`IdTrial::solve_frame`]: the model's [`Data`], q, q̇, q̈ and one load per
    /// external force.
    pub fn workspace(&self) -> IdWorkspace {
        let n = self.splines.len();
        IdWorkspace {
            data: Data::new(&self.osim.model),
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            loads: Vec::with_capacity(self.load_bodies.len()),
        }
    }

    /// q (rad, m), q̇ and q̈ at `time` (s) from the coordinate splines, each len nv.
    pub fn state_at(&self, time: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.splines.len();
        let (mut q, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.state_into(time, &mut q, &mut v, &mut a);
        (q, v, a)
    }

    /// [`IdTrial::state_at`] into buffers of len nv.
    fn state_into(&self, time: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        // The splines share their knots: the time is placed among them once.
        let Some(position) = self.splines.first().map(|s| s.position(time)) else {
            return;
        };
        for (i, spline) in self.splines.iter().enumerate() {
            (q[i], v[i], a[i]) = spline.evaluate_at(position);
        }
    }

    /// The generalized forces of output frame `frame` (N·m or N, len nv, `v` order), in
    /// `workspace` (from [`IdTrial::workspace`]); allocates nothing.
    pub fn solve_frame<'w>(
        &self,
        frame: usize,
        workspace: &'w mut IdWorkspace,
    ) -> Result<&'w [f64], IdTrialError> {
        let time = self.times[frame];
        let dynamics = |error| IdTrialError::Dynamics { time, error };
        let ws = workspace;
        self.state_into(time, &mut ws.q, &mut ws.v, &mut ws.a);
        let model = &self.osim.model;
        if let Some(data_loads) = &self.loads {
            // A load whose point or axes belong to a third body needs the poses before the
            // dynamics; the rest the dynamics places itself.
            if self
                .load_bodies
                .iter()
                .any(|&bodies| placement(bodies, true).is_none())
            {
                forward_kinematics(model, &mut ws.data, &ws.q).map_err(dynamics)?;
            }
            let (data, loads) = (&ws.data, &mut ws.loads);
            data_loads.visit_forces_at(time, |index, force| {
                let load = self.external_load(&force, self.load_bodies[index], data);
                match loads.get_mut(index) {
                    Some(slot) => {
                        // The label stays: only the numbers change from frame to frame.
                        slot.body = load.body;
                        slot.point = load.point;
                        slot.force = load.force;
                        slot.torque = load.torque;
                        slot.frame = load.frame;
                    }
                    None => loads.push(ExternalLoad {
                        label: force.name.to_string(),
                        ..load
                    }),
                }
            })?;
        }
        rnea(model, &mut ws.data, &ws.q, &ws.v, &ws.a, &ws.loads).map_err(dynamics)
    }

    /// Every output frame solved: the table OpenSim writes as `inverse_dynamics.sto`.
    pub fn solve(&self) -> Result<Table, IdTrialError> {
        let mut workspace = self.workspace();
        let mut columns = vec![Vec::with_capacity(self.times.len()); self.splines.len()];
        for frame in 0..self.times.len() {
            for (column, &value) in columns
                .iter_mut()
                .zip(self.solve_frame(frame, &mut workspace)?)
            {
                column.push(value);
            }
        }
        self.table(columns)
    }

    /// The result table from columns of generalized forces, one per coordinate in `v` order, one
    /// value per output time.
    pub fn table(&self, columns: Vec<Vec<f64>>) -> Result<Table, IdTrialError> {
        Ok(Table::new(
            ID_TABLE_NAME,
            self.labels(),
            self.times.clone(),
            columns,
            false,
        )?)
    }

    /// A measured force as a load on its body (`bodies`: the body, the force's frame and the
    /// point's frame), without a label: as given when [`placement`] says the dynamics can place
    /// it; otherwise the point taken into the body's frame through the current pose in `data`
    /// (forward kinematics done), the force and torque in ground axes or the body's.
    fn external_load(
        &self,
        force: &AppliedForce,
        bodies: [BodyId; 3],
        data: &Data,
    ) -> ExternalLoad {
        let [body, frame, point_frame] = bodies;
        let on_body = |frame| ExternalLoad {
            label: String::new(),
            body,
            point: force.point.unwrap_or_else(Vec3::zeros),
            force: force.force,
            torque: force.torque,
            frame,
        };
        if let Some(load_frame) = placement(bodies, force.point.is_some()) {
            return on_body(load_frame);
        }
        let pose = data.body_pose(body);
        let point = force.point.map_or_else(Vec3::zeros, |p| {
            if point_frame == body {
                p
            } else {
                let ground = data.body_pose(point_frame);
                let world = ground.rotation * p + ground.translation;
                pose.rotation.transpose() * (world - pose.translation)
            }
        });
        let (load_frame, f, t) = if frame == body {
            (LoadFrame::Body, force.force, force.torque)
        } else {
            let r = data.body_pose(frame).rotation;
            (LoadFrame::World, r * force.force, r * force.torque)
        };
        ExternalLoad {
            label: String::new(),
            body,
            point,
            force: f,
            torque: t,
            frame: load_frame,
        }
    }
}

/// Every buffer one frame of [`IdTrial::solve_frame`] writes, made by [`IdTrial::workspace`].
#[derive(Debug, Clone)]
pub struct IdWorkspace {
    data: Data,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    loads: Vec<ExternalLoad>,
}

/// How the dynamics can take a load on `[body, axes, point]` as it is given, without the
/// bodies' poses: axes of the body or of ground with the point on the body (or no point), or
/// axes and point both in ground. `None`: the load must be placed through the poses first.
fn placement([body, frame, point_frame]: [BodyId; 3], has_point: bool) -> Option<LoadFrame> {
    let ground = BodyId(0);
    match (frame, point_frame == body || !has_point) {
        (f, true) if f == body => Some(LoadFrame::Body),
        (f, true) if f == ground => Some(LoadFrame::World),
        (f, false) if f == ground && point_frame == ground => Some(LoadFrame::GroundPoint),
        _ => None,
    }
}

fn body_id(osim: &OsimModel, force: &AppliedForce, name: &str) -> Result<BodyId, IdTrialError> {
    osim.model
        .body_id(name)
        .ok_or_else(|| IdTrialError::UnknownBody {
            force: force.name.to_string(),
            body: name.to_string(),
        })
}

/// The natural quintic spline of each column (named by `names` in errors) at knots `times`,
/// fitted together on one factorization.
fn fit_quintic(
    times: &[f64],
    columns: &[Vec<f64>],
    names: &[&str],
    signal: impl Fn(&str, MotionError) -> IdTrialError,
) -> Result<Vec<QuinticSpline>, IdTrialError> {
    let knots = QuinticKnots::new(times).map_err(|e| signal("time", e))?;
    let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    knots
        .interpolate_columns(&columns)
        .map_err(|(j, e)| signal(names[j], e))
}

fn smallest_step(times: &[f64]) -> f64 {
    times
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

/// OpenSim's resampled stamps: from the first time, adding `dt` while not past the last.
fn resample_times(times: &[f64], dt: f64) -> Vec<f64> {
    let last = times[times.len() - 1];
    let mut out = Vec::new();
    let mut t = times[0];
    while t <= last {
        out.push(t);
        t += dt;
    }
    out
}

/// OpenSim's `Storage::findIndex`: the last row whose time is at or before `time` (0 when none).
fn find_index(times: &[f64], time: f64) -> usize {
    times.partition_point(|&t| t <= time).saturating_sub(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn find_index_takes_the_stamp_at_or_before() {
        let times = [0.0, 0.1, 0.2, 0.3];
        assert_eq!(find_index(&times, 0.15), 1);
        assert_eq!(find_index(&times, 0.2), 2);
        assert_eq!(find_index(&times, -1.0), 0);
        assert_eq!(find_index(&times, 9.0), 3);
    }

    #[test]
    fn resampled_stamps_accumulate_the_step() {
        let t = resample_times(&[0.0, 0.25, 0.5, 1.0], 0.25);
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    }
}
