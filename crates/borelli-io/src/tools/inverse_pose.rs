//! Inverse pose kinematics by names (NotesBook §4.2.2): the coordinates that put named points at
//! targets (and a segment at an angle), by every closed-form branch of a planar 2R/3R chain, or
//! numerically (Levenberg–Marquardt) for any model, each solution judged against the joint
//! ranges, with its residual and whether it is singular.

use borelli_core::kinematics::inverse::{
    inverse_kinematics, planar_ik, IkSettings, IkStatus, IkTarget, IkWorkspace, PlanarIkResult,
    PlanarTarget,
};
use borelli_core::kinematics::KinematicsError;
use borelli_core::model::{BodyId, Data, Model, PointId, RangeViolation};
use borelli_core::spatial::Vec3;
use serde::Serialize;

use super::coordinates::name_list;
use super::units::{degrees, degrees_option, CoordinateValue, CoordinateValues};
use super::{Note, ToolError};

/// How the pose is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PoseMethod {
    /// Closed form where the model allows it, else numerical.
    #[default]
    Auto,
    /// Every branch of a planar 2R or 3R chain.
    ClosedForm,
    /// Levenberg–Marquardt from the start configuration.
    Numerical,
}

/// What the pose must meet.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoseTargets {
    /// Points and where they should be, m in ground.
    pub points: Vec<(String, Vec3)>,
    /// A segment and the angle of its X axis about ground +Z, rad (planar models).
    pub orientation: Option<(String, f64)>,
}

/// A coordinate outside its range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// The coordinate.
    pub coordinate: String,
    /// Its value and range, rad or m (serialized in degrees or metres).
    #[serde(flatten)]
    value: ViolationValues,
}

#[derive(Debug, Clone, PartialEq)]
struct ViolationValues(CoordinateValue, [f64; 2]);

impl Serialize for ViolationValues {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let unit = super::units::unit(self.0.kind);
        let user = |v| super::units::to_user(self.0.kind, v);
        let mut map = s.serialize_map(Some(2))?;
        map.serialize_entry(&format!("value_{unit}"), &self.0.user_value())?;
        map.serialize_entry(
            &format!("range_{unit}"),
            &[user(self.1[0]), user(self.1[1])],
        )?;
        map.end()
    }
}

impl Violation {
    fn of(model: &Model, r: &RangeViolation) -> Self {
        let c = model.coordinate(r.coordinate);
        Violation {
            coordinate: c.name.clone(),
            value: ViolationValues(CoordinateValue::of(c, r.value), r.range),
        }
    }

    /// The value, rad or m, and the range.
    pub fn value_and_range(&self) -> (&CoordinateValue, [f64; 2]) {
        (&self.value.0, self.value.1)
    }
}

/// The values of every coordinate with a configuration entry, in the model's order.
fn coordinate_values(model: &Model, q: &[f64]) -> CoordinateValues {
    CoordinateValues(
        model
            .coordinates()
            .iter()
            .filter_map(|c| c.q_index.map(|i| CoordinateValue::of(c, q[i])))
            .collect(),
    )
}

/// One closed-form branch.
#[derive(Debug, Clone, Serialize)]
pub struct ClosedFormBranch {
    /// `elbow down`, `elbow up`, `straight`, `folded`.
    pub branch: &'static str,
    /// Every coordinate's value.
    pub coordinates: CoordinateValues,
    /// No coordinate outside its range.
    pub admissible: bool,
    /// The coordinates outside their ranges.
    pub violations: Vec<Violation>,
    /// Distance between the point reached and the target, m.
    pub position_residual_m: f64,
    /// Angle between the segment's angle reached and the target, rad.
    #[serde(rename = "angle_residual_deg", serialize_with = "degrees")]
    pub angle_residual: f64,
    /// Geometric angle from link 1 to link 2, rad.
    #[serde(rename = "elbow_angle_deg", serialize_with = "degrees")]
    pub elbow_angle: f64,
    /// At the elbow singularity or with a rank-deficient task Jacobian.
    pub singular: bool,
    /// σ_max / σ_min of the task Jacobian.
    pub condition_number: f64,
    /// Its singular values, largest first.
    pub singular_values: Vec<f64>,
}

/// The target a closed-form solution was solved for.
#[derive(Debug, Clone, Serialize)]
pub struct PlanarPoseTarget {
    /// x, y in ground, m.
    pub position_m: [f64; 2],
    /// The segment's angle, rad.
    #[serde(rename = "angle_deg", serialize_with = "degrees_option")]
    pub angle: Option<f64>,
}

/// Every closed-form solution of a planar target.
#[derive(Debug, Clone, Serialize)]
pub struct ClosedFormPose {
    /// The model's name.
    pub model: String,
    /// `closed-form`.
    pub method: &'static str,
    /// The point placed.
    pub point: String,
    /// The target.
    pub target: PlanarPoseTarget,
    /// Whether the target can be reached.
    pub reachable: bool,
    /// Why not, when it cannot.
    pub unreachable_reason: Option<String>,
    /// The point the positioning pair must reach (the tip for 2R, the wrist centre for 3R), m.
    pub wrist_m: [f64; 2],
    /// Its distance from the first joint centre, m.
    pub distance_m: f64,
    /// The positioning pair's reach `[|l₁ − l₂|, l₁ + l₂]`, m.
    pub reach_m: [f64; 2],
    /// The branches: two in general, one at a singularity, none out of reach.
    pub solutions: Vec<ClosedFormBranch>,
    /// The unlocked coordinates, in the model's order: the chain solved.
    #[serde(skip)]
    pub chain: Vec<String>,
}

/// A point target and its error.
#[derive(Debug, Clone, Serialize)]
pub struct PointTarget {
    /// The point.
    pub point: String,
    /// Where it should be, m in ground.
    pub position_m: [f64; 3],
    /// How far the solution leaves it, m.
    pub error_m: f64,
}

/// A segment's planar angle target.
#[derive(Debug, Clone, Serialize)]
pub struct AngleTarget {
    /// The segment.
    pub segment: String,
    /// The angle, rad.
    #[serde(rename = "angle_deg", serialize_with = "degrees")]
    pub angle: f64,
}

/// A numerical solution.
#[derive(Debug, Clone, Serialize)]
pub struct NumericalSolution {
    /// `numerical`.
    pub branch: &'static str,
    /// Every coordinate's value.
    pub coordinates: CoordinateValues,
    /// No coordinate outside its range.
    pub admissible: bool,
    /// The coordinates outside their ranges.
    pub violations: Vec<Violation>,
    /// Why the solver stopped, in words.
    pub status: &'static str,
    /// Reached a minimum (the targets, or the nearest the model can come).
    pub converged: bool,
    /// Solver iterations.
    pub iterations: usize,
    /// Root mean square of the target errors, m (rad for angle targets).
    #[serde(rename = "rms_error_m")]
    pub rms_error: f64,
    /// Largest target error, m (rad for angle targets).
    #[serde(rename = "max_error_m")]
    pub max_error: f64,
    /// The final Jacobian has lost rank.
    pub singular: bool,
    /// Its condition number.
    pub condition_number: f64,
}

/// A pose solved numerically.
#[derive(Debug, Clone, Serialize)]
pub struct NumericalPose {
    /// The model's name.
    pub model: String,
    /// `numerical`.
    pub method: &'static str,
    /// The point targets and their errors.
    pub targets: Vec<PointTarget>,
    /// The segment angle target.
    pub orientation: Option<AngleTarget>,
    /// The solution.
    pub solutions: [NumericalSolution; 1],
    /// Per coordinate with a configuration entry: locked or not, for tables.
    #[serde(skip)]
    pub locked: Vec<bool>,
}

/// A solved pose.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum InversePose {
    /// Every closed-form branch.
    ClosedForm(ClosedFormPose),
    /// The numerical solution.
    Numerical(NumericalPose),
}

impl InversePose {
    /// Whether a solution meets the targets: a closed-form branch, or a numerical solution that
    /// reached them.
    pub fn reached(&self) -> bool {
        match self {
            InversePose::ClosedForm(c) => !c.solutions.is_empty(),
            InversePose::Numerical(n) => n.solutions[0].status == status_words(IkStatus::Reached),
        }
    }
}

fn status_words(status: IkStatus) -> &'static str {
    match status {
        IkStatus::Reached => "reached",
        IkStatus::Stationary => "stationary (targets not all reached)",
        IkStatus::MaxIterations => "iteration limit",
    }
}

fn find_point(model: &Model, name: &str) -> Result<PointId, ToolError> {
    model.point_id(name).ok_or_else(|| {
        ToolError::Invalid(format!(
            "model '{}' has no point named '{name}'; its points are: {}",
            model.name(),
            name_list(model.points().iter().map(|p| p.name.as_str()))
        ))
    })
}

fn find_body(model: &Model, name: &str) -> Result<BodyId, ToolError> {
    model.body_id(name).ok_or_else(|| {
        ToolError::Invalid(format!(
            "model '{}' has no segment named '{name}'; its segments are: {}",
            model.name(),
            name_list(model.bodies().iter().skip(1).map(|b| b.name.as_str()))
        ))
    })
}

/// Solves `targets` on `model` by `method`, the numerical solution from `start` (len nq; also
/// the reference for the coordinates a closed form does not solve). Notes say when `Auto`
/// found no closed form.
pub fn solve_pose(
    model: &Model,
    targets: &PoseTargets,
    start: &[f64],
    method: PoseMethod,
) -> Result<(InversePose, Vec<Note>), ToolError> {
    if targets.points.is_empty() {
        return Err(ToolError::Invalid(
            "a pose needs at least one point target".into(),
        ));
    }
    let points: Vec<(PointId, Vec3)> = targets
        .points
        .iter()
        .map(|(n, p)| Ok((find_point(model, n)?, *p)))
        .collect::<Result<_, ToolError>>()?;
    let orientation = match &targets.orientation {
        Some((segment, angle)) => {
            if !model.is_planar() {
                return Err(ToolError::Invalid(format!(
                    "a segment angle is a planar target; model '{}' is not planar",
                    model.name()
                )));
            }
            Some((find_body(model, segment)?, *angle))
        }
        None => None,
    };
    let closed_form_possible = model.is_planar()
        && points.len() == 1
        && points[0].1.z.abs() < 1e-12
        && orientation.is_none_or(|(b, _)| b == model.point(points[0].0).body);
    let use_closed_form =
        match method {
            PoseMethod::Numerical => false,
            PoseMethod::ClosedForm if !closed_form_possible => return Err(ToolError::Invalid(
                "the closed form needs a planar model, one target point in the XY plane and an \
                 orientation (if any) of the segment carrying it"
                    .into(),
            )),
            PoseMethod::ClosedForm => true,
            PoseMethod::Auto => closed_form_possible,
        };
    let mut notes = Vec::new();
    if use_closed_form {
        let (pid, p) = points[0];
        let point = model.point(pid);
        let target = match orientation {
            Some((_, phi)) => PlanarTarget::Pose {
                x: p.x,
                y: p.y,
                phi,
            },
            None => PlanarTarget::Position { x: p.x, y: p.y },
        };
        let mut data = Data::new(model);
        match planar_ik(
            model,
            &mut data,
            point.body,
            &point.location,
            &target,
            start,
        ) {
            Ok(result) => {
                return Ok((
                    InversePose::ClosedForm(closed_form(model, &point.name, &result)),
                    notes,
                ))
            }
            Err(KinematicsError::Unsupported(why)) if method == PoseMethod::Auto => {
                notes.push(Note(format!("no closed form ({why}); solving numerically")));
            }
            Err(e) => return Err(ToolError::Invalid(e.to_string())),
        }
    }
    let mut ik_targets: Vec<IkTarget> = points
        .iter()
        .map(|(pid, p)| {
            let point = model.point(*pid);
            IkTarget::point(point.body, point.location, *p)
        })
        .collect();
    if let Some((body, phi)) = orientation {
        ik_targets.push(IkTarget::planar_angle(body, phi));
    }
    let pose = numerical(model, targets, &ik_targets, start)?;
    Ok((InversePose::Numerical(pose), notes))
}

fn closed_form(model: &Model, point: &str, r: &PlanarIkResult) -> ClosedFormPose {
    let [x, y] = r.target.position();
    let solutions = r
        .branches
        .iter()
        .map(|b| ClosedFormBranch {
            branch: b.label.name(),
            coordinates: coordinate_values(model, &b.q),
            admissible: b.admissible,
            violations: b
                .range_violations
                .iter()
                .map(|v| Violation::of(model, v))
                .collect(),
            position_residual_m: b.position_residual,
            angle_residual: b.angle_residual,
            elbow_angle: b.elbow_angle,
            singular: b.singular,
            condition_number: b.jacobian.condition_number,
            singular_values: b.jacobian.singular_values.clone(),
        })
        .collect();
    ClosedFormPose {
        model: model.name().to_string(),
        method: "closed-form",
        point: point.to_string(),
        target: PlanarPoseTarget {
            position_m: [x, y],
            angle: r.target.angle(),
        },
        reachable: r.is_reachable(),
        unreachable_reason: r.unreachable_reason(),
        wrist_m: r.wrist,
        distance_m: r.distance,
        reach_m: r.reach,
        solutions,
        chain: model
            .coordinates()
            .iter()
            .filter(|c| !c.locked)
            .map(|c| c.name.clone())
            .collect(),
    }
}

fn numerical(
    model: &Model,
    targets: &PoseTargets,
    ik_targets: &[IkTarget],
    start: &[f64],
) -> Result<NumericalPose, ToolError> {
    let mut ws = IkWorkspace::new(model, ik_targets.len());
    let r = inverse_kinematics(model, &mut ws, ik_targets, start, &IkSettings::default())
        .map_err(|e| ToolError::Invalid(e.to_string()))?;
    // The default settings ask for the final Jacobian's analysis.
    let jacobian = r
        .jacobian
        .ok_or_else(|| ToolError::Invalid("the solve did not analyse its final Jacobian".into()))?;
    let violations: Vec<Violation> = model
        .range_violations(r.q, 1e-9)
        .iter()
        .map(|v| Violation::of(model, v))
        .collect();
    Ok(NumericalPose {
        model: model.name().to_string(),
        method: "numerical",
        targets: targets
            .points
            .iter()
            .zip(r.target_errors)
            .map(|((name, p), e)| PointTarget {
                point: name.clone(),
                position_m: [p.x, p.y, p.z],
                error_m: *e,
            })
            .collect(),
        orientation: targets
            .orientation
            .as_ref()
            .map(|(segment, angle)| AngleTarget {
                segment: segment.clone(),
                angle: *angle,
            }),
        solutions: [NumericalSolution {
            branch: "numerical",
            coordinates: coordinate_values(model, r.q),
            admissible: violations.is_empty(),
            violations,
            status: status_words(r.status),
            converged: r.converged,
            iterations: r.iterations,
            rms_error: r.rms_error,
            max_error: r.max_error,
            singular: jacobian.singular,
            condition_number: jacobian.condition_number,
        }],
        locked: model
            .coordinates()
            .iter()
            .filter(|c| c.q_index.is_some())
            .map(|c| c.locked)
            .collect(),
    })
}
