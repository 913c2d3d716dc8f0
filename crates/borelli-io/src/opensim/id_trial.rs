//! Inverse dynamics of a measured trial as OpenSim 4's InverseDynamicsTool computes it
//! (FORMATS.md §6): the coordinates of an IK `.mot` padded, resampled when their time step is not
//! uniform, low-pass filtered, converted to radians, fitted with natural quintic splines and
//! differentiated; then at each of the table's own time stamps in the time range, the residual
//! generalized forces τ = M(q) q̈ + C(q, q̇) − G(q) − Jᵀ f_ext by recursive Newton–Euler, the
//! ExternalLoads applied at their points of application in the current pose, constraints ignored.

use borelli_core::dynamics::rnea;
use borelli_core::kinematics::{forward_kinematics, KinematicsError};
use borelli_core::loads::{ExternalLoad, LoadFrame};
use borelli_core::model::{BodyId, Data};
use borelli_core::motion::{MeasuredColumn, MeasuredMotion, MeasuredMotionSettings, MotionError};
use borelli_core::spatial::Vec3;

use super::error::{OpenSimFileError, TableError};
use super::external_loads::{AppliedForce, LoadData};
use super::model::MotionType;
use super::storage::Table;
use crate::model_source::LoadedModel;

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
    /// A coordinates file with no column for any of the model's coordinates: a motion of
    /// another model.
    #[error("{file}: no column names a coordinate of model '{model}' (its coordinates: {coordinates}); is it a motion of another model?")]
    NoCoordinateColumn {
        /// The coordinates file.
        file: String,
        /// The model's name.
        model: String,
        /// The model's coordinates, comma-separated.
        coordinates: String,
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

/// How the coordinates are prepared and which frames are solved: the low-pass cutoff and the
/// time range of the core's measured-motion preparation.
pub type IdTrialSettings = MeasuredMotionSettings;

/// A trial ready to solve frame by frame: the model, the splined coordinates, the loads and the
/// output time stamps.
#[derive(Debug, Clone)]
pub struct IdTrial {
    model: LoadedModel,
    /// The model's coordinates in `v` order, splined; rad or m against s; its output stamps.
    motion: MeasuredMotion,
    loads: Option<LoadData>,
    /// Per force of `loads`, in file order: the bodies it acts on, its force is expressed in and
    /// its point is expressed in, looked up by name once.
    load_bodies: Vec<[BodyId; 3]>,
    /// Model coordinates the coordinates file has no column for.
    missing: Vec<String>,
}

impl IdTrial {
    /// Prepares `coordinates` (a table named `origin` in errors, with a column per model
    /// coordinate — a coordinate without one stays at its default value — in degrees for
    /// rotational coordinates when it says `inDegrees=yes`) as OpenSim's InverseDynamicsTool does
    /// (FORMATS.md §6, [`MeasuredMotion::prepare`]: padded, resampled, low-pass filtered and
    /// splined), with `loads` acting on the model. The output times are the table's own stamps
    /// from the one at or before the range's start to the one at or before its end.
    pub fn new(
        model: LoadedModel,
        coordinates: &Table,
        origin: &str,
        loads: Option<LoadData>,
        settings: IdTrialSettings,
    ) -> Result<IdTrial, IdTrialError> {
        // A coordinate without a column keeps its default value, as in OpenSim (which says so).
        let missing: Vec<String> = model
            .model
            .coordinates()
            .iter()
            .filter(|c| coordinates.column(&c.name).is_none())
            .map(|c| c.name.clone())
            .collect();
        if !model.model.coordinates().is_empty() && missing.len() == model.model.coordinates().len()
        {
            return Err(IdTrialError::NoCoordinateColumn {
                file: origin.to_string(),
                model: model.name().to_string(),
                coordinates: missing.join(", "),
            });
        }
        let columns: Vec<MeasuredColumn> = model
            .model
            .coordinates()
            .iter()
            .zip(&model.coordinates)
            .map(|(c, info)| match coordinates.column(&c.name) {
                Some(column) => MeasuredColumn {
                    name: c.name.clone(),
                    values: column.to_vec(),
                    degrees: coordinates.in_degrees() && info.motion_type == MotionType::Rotational,
                },
                None => MeasuredColumn {
                    name: c.name.clone(),
                    values: vec![c.default_value; coordinates.row_count()],
                    degrees: false,
                },
            })
            .collect();
        let motion =
            MeasuredMotion::prepare(coordinates.times(), columns, &settings).map_err(|e| {
                IdTrialError::Signal {
                    file: origin.to_string(),
                    column: e.column,
                    error: e.error,
                }
            })?;
        let mut load_bodies = Vec::new();
        if let Some(loads) = &loads {
            for force in loads.forces_at(motion.times()[0])? {
                load_bodies.push([
                    body_id(&model, &force, force.body)?,
                    body_id(&model, &force, force.force_frame)?,
                    body_id(&model, &force, force.point_frame)?,
                ]);
            }
        }
        Ok(IdTrial {
            model,
            motion,
            loads,
            load_bodies,
            missing,
        })
    }

    /// The model.
    pub fn model(&self) -> &LoadedModel {
        &self.model
    }

    /// The model coordinates the coordinates file has no column for: they stay at their default
    /// values, at rest.
    pub fn missing_coordinates(&self) -> &[String] {
        &self.missing
    }

    /// The output time stamps, s.
    pub fn times(&self) -> &[f64] {
        self.motion.times()
    }

    /// The output column labels in the model's `v` order (the multibody-tree order):
    /// `<coord>_moment` for rotational coordinates and `<coord>_force` for the others.
    pub fn labels(&self) -> Vec<String> {
        self.model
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
        let n = self.motion.column_count();
        IdWorkspace {
            data: Data::new(&self.model.model),
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            loads: Vec::with_capacity(self.load_bodies.len()),
        }
    }

    /// q (rad, m), q̇ and q̈ at `time` (s) from the coordinate splines, each len nv.
    pub fn state_at(&self, time: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.motion.column_count();
        let (mut q, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.motion.state_into(time, &mut q, &mut v, &mut a);
        (q, v, a)
    }

    /// The generalized forces of output frame `frame` (N·m or N, len nv, `v` order), in
    /// `workspace` (from [`IdTrial::workspace`]); allocates nothing.
    pub fn solve_frame<'w>(
        &self,
        frame: usize,
        workspace: &'w mut IdWorkspace,
    ) -> Result<&'w [f64], IdTrialError> {
        let time = self.motion.times()[frame];
        let dynamics = |error| IdTrialError::Dynamics { time, error };
        let ws = workspace;
        self.motion
            .state_into(time, &mut ws.q, &mut ws.v, &mut ws.a);
        let model = &self.model.model;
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
        let frames = self.times().len();
        let mut columns = vec![Vec::with_capacity(frames); self.motion.column_count()];
        for frame in 0..frames {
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
            self.times().to_vec(),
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

impl IdWorkspace {
    /// q (rad, m), q̇ and q̈ of the last solved frame, len nv each.
    pub fn state(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.q, &self.v, &self.a)
    }

    /// The external loads of the last solved frame, on their bodies.
    pub fn loads(&self) -> &[ExternalLoad] {
        &self.loads
    }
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

fn body_id(model: &LoadedModel, force: &AppliedForce, name: &str) -> Result<BodyId, IdTrialError> {
    model
        .model
        .body_id(name)
        .ok_or_else(|| IdTrialError::UnknownBody {
            force: force.name.to_string(),
            body: name.to_string(),
        })
}
