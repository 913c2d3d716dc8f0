//! Numerical inverse kinematics of any model: Levenberg–Marquardt on weighted point, planar-angle,
//! orientation and coordinate targets, with coordinate ranges as bounds (every coordinate's by
//! default; [`IkWorkspace::set_bounded`] chooses, as OpenSim bounds only its clamped coordinates).
//!
//! Each iteration stacks the weighted residuals `e` (target − reached, `√wᵢ` per target) and their
//! Jacobian `J` (point and angular-velocity Jacobians in ground, a unit row for a coordinate target,
//! columns of free coordinates only) and
//! solves the damped normal equations
//!
//! `(JᵀJ + λ I) δ = Jᵀ e`
//!
//! (damped least squares: Wampler 1986, *IEEE Trans. SMC* 16:93; Nakamura & Hanafusa 1986, *ASME J.
//! Dyn. Syst. Meas. Control* 108:163; Levenberg 1944, Marquardt 1963), then moves `q ← q ⊕ δ` through
//! [`Model::integrate`] (so quaternion ball and free joints stay on their groups) and clamps every
//! bounded coordinate to its range. λ follows Nielsen's gain-ratio rule (Madsen, Nielsen & Tingleff 2004,
//! *Methods for non-linear least squares problems* §3.2): a step is kept only when it lowers
//! `½|e|²`. A coordinate at a bound whose gradient pushes outward is held for that iteration (a
//! projected active set), so a bound never stalls the others.
//!
//! The Jacobian's column for degree of freedom k is the joint's motion-subspace column carried to
//! ground, `(ωₖ, vₖ)`, once per pose; a point p on a body below the joint then has the column
//! `vₖ + ωₖ × p` (Featherstone 2008 §4.4; Pinocchio's `computeJointJacobians`).
//!
//! A coupled coordinate ([`crate::model::CoordinateCoupler`], `q_dep = f(q_ind)`) is enforced
//! exactly by elimination: it is not a variable, its column is carried to its root coordinate's
//! by the chain rule, `J_root += (d q_dep / d q_root) J_dep`, and every trial configuration sets
//! it from the coordinate it follows ([`Model::enforce_couplers`]), as OpenSim's IK enforces a
//! `CoordinateCouplerConstraint` with an infinite `constraint_weight`.
//!
//! Every buffer lives in an [`IkWorkspace`]: a solve allocates nothing, for marker IK over many frames.

use nalgebra::{DMatrix, DVector, Rotation3, UnitQuaternion};
use serde::Deserialize;

use super::super::{check_input, forward_kinematics, KinematicsError};
use crate::model::{BodyId, CoordinateId, Data, Model, RangeViolation};
use crate::spatial::{Mat3, Motion, Vec3};

/// One thing the model should reach. Errors are measured in ground; weights are dimensionless
/// multipliers of the squared error (so a weight trades m² against rad² for mixed targets).
#[derive(Debug, Clone, PartialEq)]
pub enum IkTarget {
    /// The point `local` (m, body frame) on `body` at `position` (m, ground): a marker or landmark.
    Point {
        /// The body carrying the point.
        body: BodyId,
        /// The point in the body frame, m.
        local: Vec3,
        /// Where it should be, in ground, m.
        position: Vec3,
        /// Weight, ≥ 0.
        weight: f64,
    },
    /// The angle of `body`'s X axis about ground +Z (rad), for planar models only.
    PlanarAngle {
        /// The body.
        body: BodyId,
        /// The angle, rad.
        angle: f64,
        /// Weight, ≥ 0.
        weight: f64,
    },
    /// The orientation of `body` in ground (a rotation matrix, orthonormal with det +1).
    Orientation {
        /// The body.
        body: BodyId,
        /// `0_R_body`.
        rotation: Mat3,
        /// Weight, ≥ 0.
        weight: f64,
    },
    /// A coordinate near `value` (rad or m): a penalty `weight·(value − q)²` in the objective, as
    /// OpenSim's IK coordinate tasks hold a joint near a value without locking it. The coordinate
    /// must be a configuration entry (not a quaternion ball joint's rotation).
    Coordinate {
        /// The coordinate.
        coordinate: CoordinateId,
        /// Its target value, rad or m.
        value: f64,
        /// Weight, ≥ 0.
        weight: f64,
    },
}

impl IkTarget {
    /// A point target of weight 1.
    pub fn point(body: BodyId, local: Vec3, position: Vec3) -> Self {
        IkTarget::Point {
            body,
            local,
            position,
            weight: 1.0,
        }
    }

    /// A planar-angle target of weight 1.
    pub fn planar_angle(body: BodyId, angle: f64) -> Self {
        IkTarget::PlanarAngle {
            body,
            angle,
            weight: 1.0,
        }
    }

    /// An orientation target of weight 1.
    pub fn orientation(body: BodyId, rotation: Mat3) -> Self {
        IkTarget::Orientation {
            body,
            rotation,
            weight: 1.0,
        }
    }

    /// A coordinate target of weight 1.
    pub fn coordinate(coordinate: CoordinateId, value: f64) -> Self {
        IkTarget::Coordinate {
            coordinate,
            value,
            weight: 1.0,
        }
    }

    /// The same target with another weight.
    pub fn with_weight(mut self, w: f64) -> Self {
        match &mut self {
            IkTarget::Point { weight, .. }
            | IkTarget::PlanarAngle { weight, .. }
            | IkTarget::Orientation { weight, .. }
            | IkTarget::Coordinate { weight, .. } => *weight = w,
        }
        self
    }

    /// The body the target is on; `None` for a coordinate target.
    pub fn body(&self) -> Option<BodyId> {
        match self {
            IkTarget::Point { body, .. }
            | IkTarget::PlanarAngle { body, .. }
            | IkTarget::Orientation { body, .. } => Some(*body),
            IkTarget::Coordinate { .. } => None,
        }
    }

    /// The target's weight.
    pub fn weight(&self) -> f64 {
        match self {
            IkTarget::Point { weight, .. }
            | IkTarget::PlanarAngle { weight, .. }
            | IkTarget::Orientation { weight, .. }
            | IkTarget::Coordinate { weight, .. } => *weight,
        }
    }

    /// Residual rows: 3 for points and orientations, 1 for planar angles and coordinates.
    fn rows(&self) -> usize {
        match self {
            IkTarget::PlanarAngle { .. } | IkTarget::Coordinate { .. } => 1,
            _ => 3,
        }
    }
}

/// Settings of [`inverse_kinematics`]; deserializes from TOML (`[ik]` tables) with these defaults.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IkSettings {
    /// Targets are reached when every target's error is below this, m or rad. Default 1e-10.
    pub tolerance: f64,
    /// A least-squares minimum is declared when the largest entry of the projected gradient `JᵀWe`
    /// is below this (m² or rad² per unit coordinate). Default 1e-14.
    pub gradient_tolerance: f64,
    /// A least-squares minimum is declared when the step is shorter than this times (|q| + this),
    /// rad or m: the relative accuracy of the solution. Default 1e-12.
    pub step_tolerance: f64,
    /// Largest number of iterations (linear solves). Default 200.
    pub max_iterations: usize,
    /// Initial damping λ relative to the largest diagonal entry of `JᵀWJ` (τ of Madsen et al.);
    /// larger is safer far from the solution, smaller faster near it. Default 1e-3.
    pub damping: f64,
    /// Relative singular-value tolerance for the final Jacobian's rank. Default 1e-9.
    pub rank_tolerance: f64,
    /// Tolerance of the range-violation report, rad or m. Default 1e-9.
    pub range_tolerance: f64,
    /// Whether the report carries the final Jacobian's rank and singular values
    /// ([`IkReport::jacobian`]); their SVD costs more than a whole solve of a warm-started marker
    /// frame. Default true.
    pub jacobian_analysis: bool,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            tolerance: 1e-10,
            gradient_tolerance: 1e-14,
            step_tolerance: 1e-12,
            max_iterations: 200,
            damping: 1e-3,
            rank_tolerance: 1e-9,
            range_tolerance: 1e-9,
            jacobian_analysis: true,
        }
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IkStatus {
    /// Every target within [`IkSettings::tolerance`].
    Reached,
    /// A (possibly bounded) least-squares minimum with targets left unreached: noisy markers,
    /// targets out of reach or beyond a coordinate range.
    Stationary,
    /// [`IkSettings::max_iterations`] ran out first.
    MaxIterations,
}

/// Rank and conditioning of the final weighted task Jacobian over the free coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkJacobian {
    /// `min(residual rows, free coordinates)`.
    pub task_dimension: usize,
    /// Singular values above `rank_tolerance × largest`.
    pub rank: usize,
    /// `σ_max / σ_min` over the task dimension; infinite when rank-deficient.
    pub condition_number: f64,
    /// True when the rank is below the task dimension: a singular pose (a direction the targets do
    /// not fix, or cannot move in).
    pub singular: bool,
}

/// The outcome of one solve; slices borrow the workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct IkReport<'a> {
    /// The configuration found (len nq), rad and m.
    pub q: &'a [f64],
    /// Why it stopped.
    pub status: IkStatus,
    /// True for [`IkStatus::Reached`] and [`IkStatus::Stationary`].
    pub converged: bool,
    /// Iterations used.
    pub iterations: usize,
    /// Unweighted error per target, in target order: m for points, rad for angles and orientations
    /// (the rotation angle of `R_target R_reachedᵀ`), rad or m for coordinates (`|value − q|`).
    pub target_errors: &'a [f64],
    /// Root mean square of `target_errors`.
    pub rms_error: f64,
    /// Largest of `target_errors`.
    pub max_error: f64,
    /// Coordinates of `q` outside their ranges: locked coordinates held where the start put them,
    /// and unbounded ones (see [`IkWorkspace::set_bounded`]).
    pub range_violations: &'a [RangeViolation],
    /// The final Jacobian's rank and conditioning; `None` unless
    /// [`IkSettings::jacobian_analysis`].
    pub jacobian: Option<IkJacobian>,
    /// Its singular values, largest first (len `task_dimension`; empty without the analysis).
    pub singular_values: &'a [f64],
}

/// Every buffer of [`inverse_kinematics`] for one model and up to `n_targets` targets, allocated once.
#[derive(Debug, Clone)]
pub struct IkWorkspace {
    data: Data,
    nq: usize,
    nv: usize,
    bodies: usize,
    max_targets: usize,
    q: Vec<f64>,
    q_trial: Vec<f64>,
    residual: DVector<f64>,
    residual_trial: DVector<f64>,
    errors: Vec<f64>,
    errors_trial: Vec<f64>,
    jacobian: DMatrix<f64>,
    normal: DMatrix<f64>,
    gradient: DVector<f64>,
    factor: DMatrix<f64>,
    rhs: Vec<f64>,
    step: Vec<f64>,
    free: Vec<usize>,
    moving: Vec<bool>,
    bounded: Vec<bool>,
    held: Vec<bool>,
    /// Each degree of freedom's motion-subspace column in ground at the current pose.
    twists: Vec<Motion>,
    /// The moving degrees of freedom each target's rows depend on, target after target
    /// (`dof_ranges[i]` indexes them): `JᵀJ` sums over these blocks only.
    dofs: Vec<usize>,
    dof_ranges: Vec<(usize, usize)>,
    svd: DMatrix<f64>,
    singular_values: Vec<f64>,
    violations: Vec<RangeViolation>,
    /// `d q_dep / d q_root` of each coupler at the current pose.
    coupler_slopes: Vec<f64>,
}

impl IkWorkspace {
    /// Buffers for `model` and up to `n_targets` targets: a [`Data`], configurations of len nq, a
    /// stacked `3·n_targets × nv` Jacobian, `nv × nv` normal-equation and factor matrices.
    pub fn new(model: &Model, n_targets: usize) -> Self {
        let (nq, nv) = (model.nq(), model.nv());
        let m = 3 * n_targets;
        IkWorkspace {
            data: Data::new(model),
            nq,
            nv,
            bodies: model.bodies().len(),
            max_targets: n_targets,
            q: vec![0.0; nq],
            q_trial: vec![0.0; nq],
            residual: DVector::zeros(m),
            residual_trial: DVector::zeros(m),
            errors: vec![0.0; n_targets],
            errors_trial: vec![0.0; n_targets],
            jacobian: DMatrix::zeros(m, nv),
            normal: DMatrix::zeros(nv, nv),
            gradient: DVector::zeros(nv),
            factor: DMatrix::zeros(nv, nv),
            rhs: vec![0.0; nv],
            step: vec![0.0; nv],
            free: Vec::with_capacity(nv),
            moving: vec![false; nv],
            bounded: vec![true; model.coordinates().len()],
            held: vec![false; model.coordinates().len()],
            twists: vec![Motion::zero(); nv],
            dofs: Vec::with_capacity(n_targets * nv),
            dof_ranges: Vec::with_capacity(n_targets),
            svd: DMatrix::zeros(m, nv),
            singular_values: vec![0.0; nv],
            violations: Vec::with_capacity(model.coordinates().len()),
            coupler_slopes: vec![0.0; model.couplers().len()],
        }
    }

    /// The largest number of targets one solve may have.
    pub fn max_targets(&self) -> usize {
        self.max_targets
    }

    /// Which coordinates the solves keep inside their ranges (len: the model's coordinates, in
    /// coordinate order); every one until this is called. OpenSim's IK bounds only its clamped
    /// coordinates. Errors when the length is not the number of coordinates.
    pub fn set_bounded(&mut self, bounded: &[bool]) -> Result<(), KinematicsError> {
        if bounded.len() != self.bounded.len() {
            return Err(KinematicsError::WrongLength {
                what: "bounded coordinates",
                expected: self.bounded.len(),
                found: bounded.len(),
            });
        }
        self.bounded.copy_from_slice(bounded);
        Ok(())
    }

    /// Which coordinates the solves hold at their start values, as if locked (len: the model's
    /// coordinates, in coordinate order; a coordinate coupled to a held one follows it); none
    /// until this is called. Solving a tree joint by joint outward from its root holds the joints
    /// not reached yet. Errors when the length is not the number of coordinates.
    pub fn set_held(&mut self, held: &[bool]) -> Result<(), KinematicsError> {
        if held.len() != self.held.len() {
            return Err(KinematicsError::WrongLength {
                what: "held coordinates",
                expected: self.held.len(),
                found: held.len(),
            });
        }
        self.held.copy_from_slice(held);
        Ok(())
    }

    /// Kinematics buffers at the last solve's result: body poses for drawing or marker positions.
    pub fn data(&self) -> &Data {
        &self.data
    }
}

/// Solves for the configuration that brings `targets` closest in the weighted least-squares sense
/// (minimizes `½ Σ wᵢ |eᵢ|²`),
/// starting from `q_start` (len nq; the warm start, e.g. the previous frame). Locked and held
/// ([`IkWorkspace::set_held`]) coordinates keep their `q_start` values; the bounded others are
/// kept inside their ranges. Returns the report, whose `q`
/// (len nq, rad and m) and slices live in `workspace`; allocates nothing.
///
/// Errors when sizes do not match the workspace, more targets are given than it was made for, an
/// input is not finite, a body or coordinate does not exist (or a coordinate target's coordinate
/// has no configuration entry), a weight is negative, or a planar-angle target is used on a model
/// that is not planar. Non-convergence and singular poses are reported, not errors.
///
/// ```
/// use borelli_core::kinematics::inverse::{inverse_kinematics, IkSettings, IkTarget, IkWorkspace};
/// use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
/// use borelli_core::spatial::Vec3;
/// let arm = notesbook_arm(NotesbookSubject::AdultMale);
/// let tip = arm.point(arm.point_id("hand_tip").unwrap());
/// let targets = [IkTarget::point(tip.body, tip.location, Vec3::new(0.085, -0.426, 0.0)),
///                IkTarget::planar_angle(tip.body, 0.0)];
/// let mut ws = IkWorkspace::new(&arm, targets.len());
/// let start = [-2.0, 1.0, 1.0];
/// let report = inverse_kinematics(&arm, &mut ws, &targets, &start, &IkSettings::default()).unwrap();
/// assert!(report.converged && report.max_error < 1e-9);
/// ```
pub fn inverse_kinematics<'w>(
    model: &Model,
    workspace: &'w mut IkWorkspace,
    targets: &[IkTarget],
    q_start: &[f64],
    settings: &IkSettings,
) -> Result<IkReport<'w>, KinematicsError> {
    let ws = workspace;
    check_input("q start", q_start, model.nq())?;
    if ws.nq != model.nq()
        || ws.nv != model.nv()
        || ws.bodies != model.bodies().len()
        || ws.coupler_slopes.len() != model.couplers().len()
    {
        return Err(KinematicsError::WrongLength {
            what: "IK workspace degrees of freedom (made for another model)",
            expected: model.nv(),
            found: ws.nv,
        });
    }
    if targets.len() > ws.max_targets {
        return Err(KinematicsError::WrongLength {
            what: "IK targets (more than the workspace holds)",
            expected: ws.max_targets,
            found: targets.len(),
        });
    }
    for (i, t) in targets.iter().enumerate() {
        check_target(model, i, t)?;
    }
    let n = targets.len();

    // Free coordinates move; locked ones, and all of them when there are no targets, stay;
    // coupled ones follow the coordinates they are coupled to.
    for (k, c) in model.coordinates().iter().enumerate() {
        ws.moving[k] =
            !c.locked && !ws.held[k] && n > 0 && model.coupler_of(CoordinateId(k)).is_none();
    }
    ws.q.copy_from_slice(q_start);
    project(model, &ws.moving, &ws.bounded, &mut ws.q);
    model.enforce_couplers(&mut ws.q);

    let mut cost = evaluate(
        model,
        &mut ws.data,
        targets,
        &ws.q,
        &mut ws.residual,
        &mut ws.errors[..n],
    )?;
    fill_jacobian(model, ws, targets);
    // Whether `data` and the Jacobian are at `ws.q` (not at a rejected trial).
    let mut at_q = true;

    let mut lambda = f64::NAN;
    let mut nu = 2.0;
    let mut iterations = 0;
    let status = loop {
        if ws.errors[..n].iter().all(|&e| e < settings.tolerance) {
            break IkStatus::Reached;
        }
        if iterations >= settings.max_iterations {
            break IkStatus::MaxIterations;
        }
        // Projected active set: hold a coordinate at a bound that the gradient pushes outward.
        ws.free.clear();
        let mut largest_gradient: f64 = 0.0;
        for (k, c) in model.coordinates().iter().enumerate() {
            if !ws.moving[k] {
                continue;
            }
            let g = ws.gradient[k];
            if let (true, Some(qi)) = (ws.bounded[k], c.q_index) {
                let at_lower = ws.q[qi] <= c.range[0] && g < 0.0;
                let at_upper = ws.q[qi] >= c.range[1] && g > 0.0;
                if at_lower || at_upper {
                    continue;
                }
            }
            largest_gradient = largest_gradient.max(g.abs());
            ws.free.push(k);
        }
        if ws.free.is_empty() || largest_gradient < settings.gradient_tolerance {
            break IkStatus::Stationary;
        }
        if lambda.is_nan() {
            let largest_diagonal = ws
                .free
                .iter()
                .map(|&k| ws.normal[(k, k)])
                .fold(0.0, f64::max);
            lambda = settings.damping
                * if largest_diagonal > 0.0 {
                    largest_diagonal
                } else {
                    1.0
                };
        }
        iterations += 1;
        if !solve_damped(ws, lambda) {
            lambda *= nu;
            nu *= 2.0;
            continue;
        }
        let step_norm = ws.step.iter().map(|s| s * s).sum::<f64>().sqrt();
        let q_norm = ws.q.iter().map(|s| s * s).sum::<f64>().sqrt();
        if step_norm <= settings.step_tolerance * (q_norm + settings.step_tolerance) {
            break IkStatus::Stationary;
        }
        // Predicted decrease of ½|e|² by the linear model: ½ δᵀ(λδ + g).
        let predicted: f64 = 0.5
            * ws.free
                .iter()
                .map(|&k| ws.step[k] * (lambda * ws.step[k] + ws.gradient[k]))
                .sum::<f64>();
        model.integrate(&ws.q, &ws.step, 1.0, &mut ws.q_trial);
        project(model, &ws.moving, &ws.bounded, &mut ws.q_trial);
        model.enforce_couplers(&mut ws.q_trial);
        let trial_cost = evaluate(
            model,
            &mut ws.data,
            targets,
            &ws.q_trial,
            &mut ws.residual_trial,
            &mut ws.errors_trial[..n],
        )?;
        at_q = trial_cost < cost;
        if at_q {
            let rho = if predicted > 0.0 {
                (cost - trial_cost) / predicted
            } else {
                1.0
            };
            std::mem::swap(&mut ws.q, &mut ws.q_trial);
            std::mem::swap(&mut ws.residual, &mut ws.residual_trial);
            std::mem::swap(&mut ws.errors, &mut ws.errors_trial);
            cost = trial_cost;
            // `data` holds the accepted pose: the Jacobian there.
            fill_jacobian(model, ws, targets);
            lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            lambda = lambda.max(f64::MIN_POSITIVE);
            nu = 2.0;
        } else {
            lambda *= nu;
            nu *= 2.0;
        }
    };
    // Leave the poses (and the Jacobian analysed) at the returned q.
    if !at_q {
        forward_kinematics(model, &mut ws.data, &ws.q)?;
    }
    let jacobian = if settings.jacobian_analysis {
        if !at_q {
            fill_jacobian(model, ws, targets);
        }
        Some(analyse(model, ws, targets, settings.rank_tolerance))
    } else {
        None
    };

    ws.violations.clear();
    for (k, c) in model.coordinates().iter().enumerate() {
        if let Some(qi) = c.q_index {
            let value = ws.q[qi];
            if value < c.range[0] - settings.range_tolerance
                || value > c.range[1] + settings.range_tolerance
            {
                ws.violations.push(RangeViolation {
                    coordinate: crate::model::CoordinateId(k),
                    value,
                    range: c.range,
                });
            }
        }
    }
    let errors = &ws.errors[..n];
    let max_error = errors.iter().copied().fold(0.0, f64::max);
    let rms_error = if n > 0 {
        (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt()
    } else {
        0.0
    };
    Ok(IkReport {
        q: &ws.q,
        status,
        converged: status != IkStatus::MaxIterations,
        iterations,
        target_errors: errors,
        rms_error,
        max_error,
        range_violations: &ws.violations,
        jacobian,
        singular_values: &ws.singular_values[..jacobian.map_or(0, |j| j.task_dimension)],
    })
}

fn check_target(model: &Model, index: usize, t: &IkTarget) -> Result<(), KinematicsError> {
    if let Some(body) = t.body() {
        if body.0 >= model.bodies().len() {
            return Err(KinematicsError::Unsupported(format!(
                "IK target {index} is on body index {}, the model has {} bodies",
                body.0,
                model.bodies().len()
            )));
        }
    }
    let w = t.weight();
    if !w.is_finite() || w < 0.0 {
        return Err(KinematicsError::Unsupported(format!(
            "IK target {index} has weight {w}; weights must be finite and ≥ 0"
        )));
    }
    match t {
        IkTarget::Point {
            local, position, ..
        } => {
            check_input("IK target point", local.as_slice(), 3)?;
            check_input("IK target position", position.as_slice(), 3)?;
        }
        IkTarget::PlanarAngle { angle, .. } => {
            check_input("IK target angle", &[*angle], 1)?;
            if !model.is_planar() {
                return Err(KinematicsError::Unsupported(format!(
                    "IK target {index} is a planar angle, but model '{}' is not planar; use an \
                     orientation target",
                    model.name()
                )));
            }
        }
        IkTarget::Orientation { rotation, .. } => {
            check_input("IK target rotation", rotation.as_slice(), 9)?;
            let orthonormal = (rotation.transpose() * rotation - Mat3::identity()).norm() < 1e-6
                && rotation.determinant() > 0.0;
            if !orthonormal {
                return Err(KinematicsError::Unsupported(format!(
                    "IK target {index}: the orientation is not a rotation matrix"
                )));
            }
        }
        IkTarget::Coordinate {
            coordinate, value, ..
        } => {
            check_input("IK target coordinate value", &[*value], 1)?;
            let has_entry = model
                .coordinates()
                .get(coordinate.0)
                .is_some_and(|c| c.q_index.is_some());
            if !has_entry {
                return Err(KinematicsError::Unsupported(format!(
                    "IK target {index} is on coordinate index {}, which model '{}' does not have \
                     as a configuration entry",
                    coordinate.0,
                    model.name()
                )));
            }
        }
    }
    Ok(())
}

/// Clamps every moving, bounded coordinate with a configuration entry into its range.
fn project(model: &Model, moving: &[bool], bounded: &[bool], q: &mut [f64]) {
    for (k, c) in model.coordinates().iter().enumerate() {
        if let (true, true, Some(qi)) = (moving[k], bounded[k], c.q_index) {
            q[qi] = q[qi].clamp(c.range[0], c.range[1]);
        }
    }
}

/// Forward kinematics at `q`, the weighted residual and per-target errors; returns ½|e|².
fn evaluate(
    model: &Model,
    data: &mut Data,
    targets: &[IkTarget],
    q: &[f64],
    residual: &mut DVector<f64>,
    errors: &mut [f64],
) -> Result<f64, KinematicsError> {
    forward_kinematics(model, data, q)?;
    residual.as_mut_slice().fill(0.0);
    for (i, t) in targets.iter().enumerate() {
        let sw = t.weight().sqrt();
        let r = 3 * i;
        match t {
            IkTarget::Point {
                body,
                local,
                position,
                ..
            } => {
                let e = position - data.body_pose(*body).transform_point(local);
                errors[i] = e.norm();
                for a in 0..3 {
                    residual[r + a] = sw * e[a];
                }
            }
            IkTarget::PlanarAngle { body, angle, .. } => {
                let m = data.body_pose(*body).rotation;
                let e = wrap(angle - m[(1, 0)].atan2(m[(0, 0)]));
                errors[i] = e.abs();
                residual[r] = sw * e;
            }
            IkTarget::Orientation { body, rotation, .. } => {
                let e = rotation_vector(&(rotation * data.body_pose(*body).rotation.transpose()));
                errors[i] = e.norm();
                for a in 0..3 {
                    residual[r + a] = sw * e[a];
                }
            }
            IkTarget::Coordinate {
                coordinate, value, ..
            } => {
                // Checked on entry: the coordinate has a configuration entry.
                let qi = model.coordinate(*coordinate).q_index.unwrap_or_default();
                let e = value - q[qi];
                errors[i] = e.abs();
                residual[r] = sw * e;
            }
        }
    }
    Ok(0.5 * residual.norm_squared())
}

/// The weighted task Jacobian at the poses in `ws.data` and the configuration `ws.q` (columns of
/// held coordinates zero; a coupled coordinate's column added, times its slope, to its root's), the
/// lower triangle of `JᵀJ` and the gradient `Jᵀe` at the residual in `ws.residual`. A marker's rows
/// depend only on the degrees of freedom between ground and its body, so `JᵀJ` is summed over
/// each target's own block.
fn fill_jacobian(model: &Model, ws: &mut IkWorkspace, targets: &[IkTarget]) {
    for joint in model.joints() {
        // Only joints with degrees of freedom have columns; the bodies they move are carriers,
        // whose poses are stored.
        for k in joint.v_range() {
            ws.twists[k] = ws.data.body_pose[joint.child.0].act(&ws.data.motion_subspace[k]);
        }
    }
    model.coupler_slopes(&ws.q, &mut ws.coupler_slopes);
    // As slices: a memset, where nalgebra's fill visits every entry through its iterator.
    ws.jacobian.as_mut_slice().fill(0.0);
    ws.dofs.clear();
    ws.dof_ranges.clear();
    for (i, t) in targets.iter().enumerate() {
        let sw = t.weight().sqrt();
        let r = 3 * i;
        let first = ws.dofs.len();
        let body = match t {
            IkTarget::Point { body, .. }
            | IkTarget::PlanarAngle { body, .. }
            | IkTarget::Orientation { body, .. } => *body,
            IkTarget::Coordinate { coordinate, .. } => {
                // ∂q/∂v is 1 for a coordinate that is its own configuration entry.
                let k = model.coordinate(*coordinate).v_index;
                if let Some((column, slope)) = column_of(model, ws, k) {
                    ws.jacobian[(r, column)] = sw * slope;
                    ws.dofs.push(column);
                }
                ws.dof_ranges.push((first, ws.dofs.len()));
                continue;
            }
        };
        let p = match t {
            IkTarget::Point { local, .. } => ws.data.body_pose(body).transform_point(local),
            _ => Vec3::zeros(),
        };
        let mut b = body;
        let mut coupled = false;
        while let Some(joint) = model.parent_joint(b) {
            for k in joint.v_range() {
                let Some((column, slope)) = column_of(model, ws, k) else {
                    continue;
                };
                coupled |= column != k;
                ws.dofs.push(column);
                let twist = &ws.twists[k];
                let s = sw * slope;
                // Accumulated: a coupled coordinate's column adds to its root's.
                match t {
                    IkTarget::Point { .. } => {
                        let v = twist.linear + twist.angular.cross(&p);
                        for a in 0..3 {
                            ws.jacobian[(r + a, column)] += s * v[a];
                        }
                    }
                    IkTarget::PlanarAngle { .. } => {
                        ws.jacobian[(r, column)] += s * twist.angular.z;
                    }
                    IkTarget::Orientation { .. } => {
                        for a in 0..3 {
                            ws.jacobian[(r + a, column)] += s * twist.angular[a];
                        }
                    }
                    IkTarget::Coordinate { .. } => {}
                }
            }
            b = joint.parent;
        }
        if coupled {
            // A root reached both directly and through the coordinates coupled to it is one
            // column: listed once, so that `JᵀJ` counts it once.
            ws.dofs[first..].sort_unstable();
            let mut kept = first;
            for i in first..ws.dofs.len() {
                if kept == first || ws.dofs[i] != ws.dofs[kept - 1] {
                    ws.dofs[kept] = ws.dofs[i];
                    kept += 1;
                }
            }
            ws.dofs.truncate(kept);
        }
        ws.dof_ranges.push((first, ws.dofs.len()));
    }
    ws.normal.as_mut_slice().fill(0.0);
    ws.gradient.as_mut_slice().fill(0.0);
    // Column-major: rows `r` of column k are `j[k * m + r]`, entry (a, b) of `JᵀJ` is
    // `normal[b * nv + a]`.
    let (j, m, nv) = (ws.jacobian.as_slice(), ws.jacobian.nrows(), ws.nv);
    let normal = ws.normal.as_mut_slice();
    for (i, t) in targets.iter().enumerate() {
        let (r, len) = (3 * i, t.rows());
        let (first, last) = ws.dof_ranges[i];
        // Ascending, so that the pairs b ≤ a of the lower triangle are a prefix.
        ws.dofs[first..last].sort_unstable();
        let dofs = &ws.dofs[first..last];
        let residual = &ws.residual.as_slice()[r..r + len];
        for (n, &a) in dofs.iter().enumerate() {
            let column_a = &j[a * m + r..a * m + r + len];
            ws.gradient[a] += dot(column_a, residual);
            for &b in &dofs[..=n] {
                normal[b * nv + a] += dot(column_a, &j[b * m + r..b * m + r + len]);
            }
        }
    }
}

/// The Jacobian column that degree of freedom `k` moves and the factor its column enters with:
/// its own with 1 when it moves, its root's with `d q_k / d q_root` when it is coupled to a
/// moving root; `None` when it is held.
fn column_of(model: &Model, ws: &IkWorkspace, k: usize) -> Option<(usize, f64)> {
    if ws.moving[k] {
        return Some((k, 1.0));
    }
    let c = model.coupler_of(CoordinateId(k))?;
    let root = model.couplers()[c].root.0;
    ws.moving[root].then(|| (root, ws.coupler_slopes[c]))
}

/// `a · b` of a target's rows: 3 for points and orientations, 1 for angles and coordinates.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    match (a, b) {
        ([a0, a1, a2], [b0, b1, b2]) => a0 * b0 + a1 * b1 + a2 * b2,
        _ => a.iter().zip(b).map(|(x, y)| x * y).sum(),
    }
}

/// Solves `(JᵀJ + λI)_FF δ_F = g_F` over the free set F by Cholesky in place (from the lower
/// triangle of `JᵀJ`); δ is zero elsewhere.
/// False when the matrix is not numerically positive definite.
fn solve_damped(ws: &mut IkWorkspace, lambda: f64) -> bool {
    let f = ws.free.len();
    for (a, &i) in ws.free.iter().enumerate() {
        for (b, &j) in ws.free.iter().enumerate().take(a + 1) {
            ws.factor[(a, b)] = ws.normal[(i, j)] + if a == b { lambda } else { 0.0 };
        }
        ws.rhs[a] = ws.gradient[i];
    }
    // Cholesky–Banachiewicz, lower triangle: A = L Lᵀ.
    for a in 0..f {
        for b in 0..=a {
            let mut s = ws.factor[(a, b)];
            for k in 0..b {
                s -= ws.factor[(a, k)] * ws.factor[(b, k)];
            }
            if a == b {
                if s <= 0.0 || !s.is_finite() {
                    return false;
                }
                ws.factor[(a, a)] = s.sqrt();
            } else {
                ws.factor[(a, b)] = s / ws.factor[(b, b)];
            }
        }
    }
    for a in 0..f {
        let mut s = ws.rhs[a];
        for k in 0..a {
            s -= ws.factor[(a, k)] * ws.rhs[k];
        }
        ws.rhs[a] = s / ws.factor[(a, a)];
    }
    for a in (0..f).rev() {
        let mut s = ws.rhs[a];
        for k in a + 1..f {
            s -= ws.factor[(k, a)] * ws.rhs[k];
        }
        ws.rhs[a] = s / ws.factor[(a, a)];
    }
    ws.step.fill(0.0);
    for (a, &i) in ws.free.iter().enumerate() {
        ws.step[i] = ws.rhs[a];
    }
    true
}

/// Singular values of the weighted Jacobian over the unlocked coordinates by one-sided Jacobi
/// rotations (Hestenes 1958; Demmel & Veselić 1992), in place, without allocating.
fn analyse(
    model: &Model,
    ws: &mut IkWorkspace,
    targets: &[IkTarget],
    tolerance: f64,
) -> IkJacobian {
    let rows = 3 * targets.len();
    let task_rows: usize = targets.iter().map(IkTarget::rows).sum();
    let mut n = 0;
    for k in 0..model.nv() {
        if !ws.moving[k] {
            continue;
        }
        for r in 0..rows {
            ws.svd[(r, n)] = ws.jacobian[(r, k)];
        }
        n += 1;
    }
    let dim = task_rows.min(n);
    if dim == 0 {
        return IkJacobian {
            task_dimension: 0,
            rank: 0,
            condition_number: f64::INFINITY,
            singular: true,
        };
    }
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for r in 0..rows {
                    let (x, y) = (ws.svd[(r, p)], ws.svd[(r, q)]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for r in 0..rows {
                    let (x, y) = (ws.svd[(r, p)], ws.svd[(r, q)]);
                    ws.svd[(r, p)] = c * x - s * y;
                    ws.svd[(r, q)] = s * x + c * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    for k in 0..n {
        ws.singular_values[k] = (0..rows)
            .map(|r| ws.svd[(r, k)].powi(2))
            .sum::<f64>()
            .sqrt();
    }
    ws.singular_values[..n].sort_unstable_by(|a, b| b.total_cmp(a));
    let sv = &ws.singular_values[..dim];
    let largest = sv[0];
    let rank = sv
        .iter()
        .filter(|&&s| s > tolerance * largest.max(f64::MIN_POSITIVE))
        .count();
    let smallest = sv[dim - 1];
    IkJacobian {
        task_dimension: dim,
        rank,
        condition_number: if rank == dim && largest > 0.0 {
            largest / smallest
        } else {
            f64::INFINITY
        },
        singular: rank < dim,
    }
}

/// The rotation vector (axis × angle, rad) of a rotation matrix, robust near π (through the
/// quaternion).
fn rotation_vector(m: &Mat3) -> Vec3 {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m)).scaled_axis()
}

fn wrap(a: f64) -> f64 {
    use std::f64::consts::PI;
    (a + PI).rem_euclid(2.0 * PI) - PI
}
