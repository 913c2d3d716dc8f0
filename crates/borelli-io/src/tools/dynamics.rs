//! Inverse dynamics of a model in a state or along a synthetic motion (NotesBook §6.2): the joint
//! torques and every joint's wrench that produce the motion under gravity and loads, by recursive
//! Newton–Euler; with a muscle method, the muscle tensions and the joints' structural reactions
//! instead, the d'Alembert inertial loads `−(I a + v ×* I v)` added to the statics equilibrium
//! equations. For a measured trial see [`super::InverseDynamicsTool`].
//!
//! Inputs are SI with coordinates and load points by name; results are typed and serialize with
//! angles in degrees under `_deg` names; what a user should know comes back as [`Note`]s.

use borelli_core::dynamics::{dynamic_muscle_forces, joint_wrench, rnea, InertialLoads};
use borelli_core::kinematics::forward_kinematics;
use borelli_core::loads::{ExternalLoad, Wrench};
use borelli_core::model::{CoordinateKind, Data, JointId, Model, MuscleId};
use borelli_core::motion::TrajectorySpec;
use borelli_core::statics::{
    pseudostatics, ContractionType, EquilibriumOptions, MuscleForceMethod, MuscleForceSolution,
    StaticsIssue,
};
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::coordinates::{resolve_trajectory, set_coordinates, set_rates};
use super::loads::{resolve_loads, LoadSummary, PointLoad};
use super::muscle_method::MuscleMethod;
use super::statics::{
    motion_event, named_columns, range_and_peak, reaction_series, torque_unit, CoordinateRef,
    CoordinateTorque, CoordinateTorques, MotionEvent, SampleProgress,
};
use super::units::{fixed, to_user, unit, Named};
use super::{Note, Progress, ToolError};

/// The sign convention of inverse dynamics' joint wrenches and reactions.
pub const ID_REACTION_CONVENTION: &str = "reactions: force and moment each joint applies to the segments it carries, ground axes, moment about the joint centre";

/// What inverse dynamics is given besides the state or motion.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsSetup {
    /// External loads at named points.
    pub loads: Vec<PointLoad>,
    /// Joint torques, or how the muscles share the load.
    pub method: MuscleMethod,
    /// The contraction whose specific tension sets each muscle's capacity (NotesBook §3.2).
    pub contraction: ContractionType,
}

/// A state by coordinate names: values (rad or m), speeds (per s) and accelerations (per s²);
/// coordinates not named are at their defaults, at rest.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NamedState {
    /// Values, rad or m.
    pub values: Vec<(String, f64)>,
    /// Speeds, rad/s or m/s.
    pub speeds: Vec<(String, f64)>,
    /// Accelerations, rad/s² or m/s².
    pub accelerations: Vec<(String, f64)>,
}

/// A coordinate's state.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateMotion {
    /// The coordinate.
    pub name: String,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// rad or m (NaN for a quaternion part).
    pub value: f64,
    /// rad/s or m/s.
    pub speed: f64,
    /// rad/s² or m/s².
    pub acceleration: f64,
    /// Whether the model locks it (at rest).
    pub locked: bool,
}

/// Every coordinate's state, serialized as `{"elbow_flexion": {"value_deg", "speed_deg_s",
/// "acceleration_deg_s2", "locked"}}`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StateCoordinates(pub Vec<CoordinateMotion>);

impl Serialize for StateCoordinates {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        struct Entry<'a>(&'a CoordinateMotion);
        impl Serialize for Entry<'_> {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let c = self.0;
                let u = unit(c.kind);
                let mut map = s.serialize_map(Some(4))?;
                map.serialize_entry(&format!("value_{u}"), &to_user(c.kind, c.value))?;
                map.serialize_entry(&format!("speed_{u}_s"), &to_user(c.kind, c.speed))?;
                map.serialize_entry(
                    &format!("acceleration_{u}_s2"),
                    &to_user(c.kind, c.acceleration),
                )?;
                map.serialize_entry("locked", &c.locked)?;
                map.end()
            }
        }
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for c in &self.0 {
            map.serialize_entry(&c.name, &Entry(c))?;
        }
        map.end()
    }
}

/// A wrench about a joint centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CentredWrench {
    /// The joint centre in ground, m.
    pub centre_m: [f64; 3],
    /// N, ground axes.
    pub force_n: [f64; 3],
    /// N·m, about the centre.
    pub moment_nm: [f64; 3],
}

impl CentredWrench {
    fn new(centre: &borelli_core::spatial::Vec3, w: &Wrench) -> Self {
        CentredWrench {
            centre_m: (*centre).into(),
            force_n: w.force.into(),
            moment_nm: w.moment.into(),
        }
    }

    /// As a core wrench.
    pub fn wrench(&self) -> Wrench {
        Wrench {
            force: self.force_n.into(),
            moment: self.moment_nm.into(),
        }
    }
}

/// Inverse dynamics in one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateDynamics {
    /// The model's display name.
    pub model: String,
    /// The method.
    pub method: MuscleMethod,
    /// The model's gravity, m/s², ground axes.
    pub gravity_m_s2: [f64; 3],
    /// The loads as applied.
    pub loads: Vec<LoadSummary>,
    /// The state.
    pub coordinates: StateCoordinates,
    /// Generalized forces an actuator at each coordinate supplies (RNEA).
    pub torques: CoordinateTorques,
    /// Every joint's wrench on the subtree it carries, its actuators' torque included.
    pub joint_wrenches: Named<CentredWrench>,
    /// [`ID_REACTION_CONVENTION`].
    pub sign_convention: &'static str,
    /// The muscle solution, with a muscle method.
    #[serde(flatten)]
    pub muscles: Option<StateMuscles>,
    /// No muscles: the joint wrenches again as the reactions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reactions: Option<Named<CentredWrench>>,
    /// Whether the model is planar (reactions shown as Fx, Fy, Mz).
    #[serde(skip)]
    pub planar: bool,
    /// Values outside ranges, locked coordinates set or moved.
    #[serde(skip)]
    pub notes: Vec<Note>,
}

/// The muscles' share of a state's inverse dynamics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateMuscles {
    /// Every muscle's tension, N.
    pub tensions_n: Named<f64>,
    /// The joints' structural reactions with the muscles pulling.
    pub reactions: Named<CentredWrench>,
    /// The pre-tension method's agonists.
    pub agonists: Vec<String>,
    /// `‖A x − b‖`, N and N·m together.
    pub residual: f64,
    /// No pushing muscle, no unmet equation, not singular.
    pub physical: bool,
    /// What the user must know, in words.
    pub issues: Vec<String>,
    /// The muscles that would have to push.
    #[serde(skip)]
    pub pushing: Vec<String>,
}

/// τ, the joint wrenches about their centres and the muscle solution in one state.
struct Solved {
    tau: Vec<f64>,
    wrenches: Vec<(borelli_core::spatial::Vec3, Wrench)>,
    muscles: Option<MuscleForceSolution>,
}

fn solve(
    model: &Model,
    data: &mut Data,
    (q, v, a): (&[f64], &[f64], &[f64]),
    loads: &[ExternalLoad],
    method: Option<&MuscleForceMethod>,
    contraction: ContractionType,
) -> Result<Solved, ToolError> {
    let tau = rnea(model, data, q, v, a, loads)?.to_vec();
    let joint_wrenches: Vec<Wrench> = (0..model.joints().len())
        .map(|j| joint_wrench(model, data, JointId(j)))
        .collect();
    // RNEA works in body frames: place the bodies for the joint centres.
    forward_kinematics(model, data, q)?;
    let wrenches = joint_wrenches
        .into_iter()
        .zip(model.joints())
        .map(|(w, joint)| {
            let centre = data
                .body_pose(joint.child)
                .transform_point(&joint.child_offset.translation);
            (centre, w)
        })
        .collect();
    let muscles = match method {
        Some(m) => Some(dynamic_muscle_forces(
            model,
            data,
            q,
            v,
            a,
            loads,
            m,
            &EquilibriumOptions::default(),
            contraction,
        )?),
        None => None,
    };
    Ok(Solved {
        tau,
        wrenches,
        muscles,
    })
}

fn issue_words(model: &Model, issue: &StaticsIssue) -> String {
    match issue {
        StaticsIssue::NegativeTension { muscle, tension } => format!(
            "{} would have to push ({} N): physically impossible",
            model.muscle(*muscle).name,
            fixed(*tension, 1)
        ),
        StaticsIssue::AboveCapacity {
            muscle,
            tension,
            capacity,
        } => format!(
            "{} pulls {} N, above its capacity of {} N",
            model.muscle(*muscle).name,
            fixed(*tension, 1),
            fixed(*capacity, 1)
        ),
        StaticsIssue::Singular {
            smallest_singular_value,
        } => format!(
            "singular state: a muscle's moment arm vanishes (smallest singular value {smallest_singular_value:.2e})"
        ),
        StaticsIssue::Unmet { equation, residual } => format!(
            "the equation {equation} cannot be met by the chosen muscles ({} left unbalanced)",
            fixed(*residual, 3)
        ),
        StaticsIssue::NoRoleAssignment => {
            "no choice of agonists keeps every muscle at or above the pre-tension".into()
        }
        #[allow(unreachable_patterns)]
        other => format!("{other:?}"),
    }
}

/// Inverse dynamics of `model` in `state` under `setup` (NotesBook §6.2): τ by recursive
/// Newton–Euler and every joint's wrench; with a muscle method, the tensions and structural
/// reactions that produce the accelerations. Locked coordinates stay at rest.
pub fn inverse_dynamics_state(
    model: &Model,
    state: &NamedState,
    setup: &DynamicsSetup,
) -> Result<StateDynamics, ToolError> {
    let loads = resolve_loads(model, &setup.loads)?;
    let method = setup.method.resolve(model)?;
    let mut q = model.default_configuration();
    let mut notes = set_coordinates(model, &mut q, &state.values)?;
    let (mut v, mut a) = (vec![0.0; model.nv()], vec![0.0; model.nv()]);
    notes.extend(set_rates(model, &mut v, &state.speeds, "speed")?);
    notes.extend(set_rates(
        model,
        &mut a,
        &state.accelerations,
        "acceleration",
    )?);
    for c in model.coordinates().iter().filter(|c| c.locked) {
        v[c.v_index] = 0.0;
        a[c.v_index] = 0.0;
    }
    let mut data = Data::new(model);
    let s = solve(
        model,
        &mut data,
        (&q, &v, &a),
        &loads,
        method.as_ref(),
        setup.contraction,
    )?;
    let coordinates = StateCoordinates(
        model
            .coordinates()
            .iter()
            .map(|c| CoordinateMotion {
                name: c.name.clone(),
                kind: c.kind,
                value: c.q_index.map_or(f64::NAN, |i| q[i]),
                speed: v[c.v_index],
                acceleration: a[c.v_index],
                locked: c.locked,
            })
            .collect(),
    );
    let joint_wrenches = Named(
        s.wrenches
            .iter()
            .zip(model.joints())
            .map(|((centre, w), j)| (j.name.clone(), CentredWrench::new(centre, w)))
            .collect(),
    );
    let muscles = s.muscles.as_ref().map(|sol| StateMuscles {
        tensions_n: Named(
            model
                .muscles()
                .iter()
                .zip(&sol.tensions)
                .map(|(m, t)| (m.name.clone(), *t))
                .collect(),
        ),
        reactions: Named(
            sol.reactions
                .iter()
                .map(|r| {
                    (
                        model.joints()[r.joint.0].name.clone(),
                        CentredWrench::new(&r.centre, &r.reaction),
                    )
                })
                .collect(),
        ),
        agonists: sol
            .agonists
            .iter()
            .map(|m| model.muscle(*m).name.clone())
            .collect(),
        residual: sol.residual,
        physical: sol.is_physical(),
        issues: sol.issues.iter().map(|i| issue_words(model, i)).collect(),
        pushing: (0..model.muscles().len())
            .filter(|&m| {
                sol.issues.iter().any(|i| {
                    matches!(i, StaticsIssue::NegativeTension { muscle, .. } if *muscle == MuscleId(m))
                })
            })
            .map(|m| model.muscles()[m].name.clone())
            .collect(),
    });
    Ok(StateDynamics {
        model: model.name().to_string(),
        method: setup.method.clone(),
        gravity_m_s2: model.gravity().into(),
        loads: loads.iter().map(LoadSummary::of).collect(),
        coordinates,
        torques: CoordinateTorques(
            model
                .coordinates()
                .iter()
                .map(|c| CoordinateTorque::of(c, s.tau[c.v_index]))
                .collect(),
        ),
        reactions: muscles.is_none().then(|| joint_wrenches.clone()),
        joint_wrenches,
        sign_convention: ID_REACTION_CONVENTION,
        muscles,
        planar: model.is_planar(),
        notes,
    })
}

/// The range of a quantity over a motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsPeak {
    /// Smallest finite value.
    pub min: f64,
    /// Largest finite value.
    pub max: f64,
    /// `N`, `N·m`.
    pub unit: &'static str,
    /// When the largest is reached, s.
    pub time_of_max_s: f64,
}

/// Every sample of an inverse-dynamics motion.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DynamicsSeries {
    /// s.
    pub time: Vec<f64>,
    /// Every coordinate of the model, in model order (locked ones at rest).
    pub coordinates: Vec<CoordinateRef>,
    /// Per sample, per coordinate: value (NaN for a quaternion part), speed, acceleration (rad
    /// or m, per s, per s²).
    pub states: Vec<Vec<[f64; 3]>>,
    /// Per sample, per coordinate: τ, N·m or N.
    pub torques: Vec<Vec<f64>>,
    /// With a muscle method: the muscles' names and per sample their tensions, N.
    pub tensions: Option<(Vec<String>, Vec<Vec<f64>>)>,
    /// Every joint's name, in model order.
    pub joints: Vec<String>,
    /// Per sample, per joint: the structure's reaction with muscles, the joint wrench without.
    pub reactions: Vec<Vec<Wrench>>,
}

impl Serialize for DynamicsSeries {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("time_s", &self.time)?;
        let names: Vec<String> = self.coordinates.iter().map(|c| c.name.clone()).collect();
        map.serialize_entry("torques", &named_columns(&names, &self.torques))?;
        if let Some((names, t)) = &self.tensions {
            map.serialize_entry("tensions_n", &named_columns(names, t))?;
        }
        map.serialize_entry("reactions", &reaction_series(&self.joints, &self.reactions))?;
        map.end()
    }
}

/// Inverse dynamics along a motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionDynamics {
    /// The model's display name.
    pub model: String,
    /// The method.
    pub method: MuscleMethod,
    /// The trajectory as written.
    pub trajectory: String,
    /// Samples, first and last included.
    pub samples: usize,
    /// With a muscle method: a muscle that would push, a role switch, a singular state, located
    /// between samples.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<MotionEvent>,
    /// The range of every free coordinate's torque, tension and moving joint's reaction.
    pub peaks: Named<DynamicsPeak>,
    /// Samples at which a muscle would have to push.
    pub pushing_samples: usize,
    /// Every sample.
    pub series: DynamicsSeries,
    /// [`ID_REACTION_CONVENTION`].
    pub sign_convention: &'static str,
    /// The unlocked coordinates (their torques are plotted).
    #[serde(skip)]
    pub free: Vec<usize>,
    /// The joints with an unlocked coordinate (their reactions are plotted).
    #[serde(skip)]
    pub moving_joints: Vec<usize>,
    /// Whether the model is planar.
    #[serde(skip)]
    pub planar: bool,
    /// Trajectory ends outside ranges, locked coordinates moved.
    #[serde(skip)]
    pub notes: Vec<Note>,
}

/// Inverse dynamics of `model` at `samples` (≥ 2) evenly spaced instants of the motion `spec`
/// (coordinates it does not drive at their defaults, at rest) under `setup`: τ and the joint
/// wrenches by Newton–Euler at every sample; with a muscle method, core's dynamic muscle forces
/// over the motion (pseudostatics with the motion's inertial loads at every instant,
/// [`borelli_core::dynamics::dynamic_muscle_forces_over_motion`]) with its events located between
/// samples. `progress` is told after each sample.
pub fn inverse_dynamics_motion(
    model: &Model,
    spec: &TrajectorySpec,
    samples: usize,
    setup: &DynamicsSetup,
    progress: &mut dyn FnMut(Progress),
) -> Result<MotionDynamics, ToolError> {
    let loads = resolve_loads(model, &setup.loads)?;
    let method = setup.method.resolve(model)?;
    let (trajectory, _, notes) = resolve_trajectory(model, spec)?;
    let sampled = trajectory.sample(samples)?;
    let n = sampled.times.len();
    let steps = if method.is_some() { 2 * n } else { n };
    let mut data = Data::new(model);
    let mut series = DynamicsSeries {
        coordinates: model
            .coordinates()
            .iter()
            .map(|c| CoordinateRef {
                name: c.name.clone(),
                kind: c.kind,
            })
            .collect(),
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        time: sampled.times.clone(),
        ..DynamicsSeries::default()
    };
    for i in 0..n {
        let (q, v, a) = (&sampled.q[i], &sampled.v[i], &sampled.a[i]);
        let s = solve(model, &mut data, (q, v, a), &loads, None, setup.contraction)
            .map_err(|e| ToolError::Invalid(format!("at t = {:.4} s: {e}", sampled.times[i])))?;
        series.states.push(
            model
                .coordinates()
                .iter()
                .map(|c| {
                    [
                        c.q_index.map_or(f64::NAN, |k| q[k]),
                        v[c.v_index],
                        a[c.v_index],
                    ]
                })
                .collect(),
        );
        series.torques.push(
            model
                .coordinates()
                .iter()
                .map(|c| s.tau[c.v_index])
                .collect(),
        );
        series
            .reactions
            .push(s.wrenches.iter().map(|(_, w)| *w).collect());
        progress(Progress {
            done: i + 1,
            total: steps,
        });
    }
    let mut events = Vec::new();
    let mut pushing_samples = 0;
    if let Some(method) = &method {
        let mut inertial = SampleProgress {
            samples: n,
            offset: n,
            total: steps,
            inertial: Some(InertialLoads),
            progress: &mut *progress,
        };
        let run = pseudostatics(
            model,
            &trajectory,
            n,
            &loads,
            Some(&mut inertial),
            method,
            &EquilibriumOptions::default(),
            setup.contraction,
        )?;
        let mut tensions = Vec::with_capacity(n);
        for (i, s) in run.samples.iter().enumerate() {
            series.reactions[i] = s.solution.reactions.iter().map(|r| r.reaction).collect();
            tensions.push(s.solution.tensions.clone());
            if s.solution
                .issues
                .iter()
                .any(|i| matches!(i, StaticsIssue::NegativeTension { .. }))
            {
                pushing_samples += 1;
            }
        }
        series.tensions = Some((
            model.muscles().iter().map(|m| m.name.clone()).collect(),
            tensions,
        ));
        events = run
            .events
            .iter()
            .map(|e| motion_event(model, e, setup.method.antagonist_tension()))
            .collect();
    }
    let free: Vec<usize> = model
        .coordinates()
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.locked)
        .map(|(k, _)| k)
        .collect();
    let moving_joints: Vec<usize> = (0..model.joints().len())
        .filter(|&j| {
            model.joints()[j]
                .v_range()
                .any(|k| !model.coordinates()[k].locked)
        })
        .collect();
    let mut peaks = Vec::new();
    let mut peak = |label: String, unit: &'static str, values: Vec<f64>| {
        let (min, max, at) = range_and_peak(&values);
        peaks.push((
            label,
            DynamicsPeak {
                min,
                max,
                unit,
                time_of_max_s: series.time[at],
            },
        ));
    };
    for &k in &free {
        let c = &series.coordinates[k];
        peak(
            format!("{} torque", c.name),
            torque_unit(c.kind),
            series.torques.iter().map(|t| t[k]).collect(),
        );
    }
    if let Some((names, t)) = &series.tensions {
        for (m, name) in names.iter().enumerate() {
            peak(
                format!("{name} tension"),
                "N",
                t.iter().map(|r| r[m]).collect(),
            );
        }
    }
    for &j in &moving_joints {
        peak(
            format!("{} reaction |F|", series.joints[j]),
            "N",
            series.reactions.iter().map(|r| r[j].force.norm()).collect(),
        );
    }
    Ok(MotionDynamics {
        model: model.name().to_string(),
        method: setup.method.clone(),
        trajectory: spec.to_string(),
        samples: n,
        events,
        peaks: Named(peaks),
        pushing_samples,
        series,
        sign_convention: ID_REACTION_CONVENTION,
        free,
        moving_joints,
        planar: model.is_planar(),
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
    use borelli_core::spatial::Vec3;

    fn setup(method: MuscleMethod) -> DynamicsSetup {
        DynamicsSetup {
            loads: vec![PointLoad::force("hand_tip", Vec3::new(0.0, -22.24, 0.0))],
            method,
            contraction: ContractionType::Isometric,
        }
    }

    /// NotesBook §6.2's biceps-only snapshot at the book's own sample (θ₂ = 30.97°, ω₂ = 361.5
    /// deg/s, α₂ = 3192.3 deg/s²): t_B = 658.5 N and F_E = (630.8, 109.0) N as printed.
    #[test]
    fn biceps_only_snapshot_reproduces_the_notesbook() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let state = NamedState {
            values: vec![("elbow_flexion".into(), 30.9746f64.to_radians())],
            speeds: vec![("elbow_flexion".into(), 361.5f64.to_radians())],
            accelerations: vec![("elbow_flexion".into(), 3192.3f64.to_radians())],
        };
        let r = inverse_dynamics_state(
            &model,
            &state,
            &setup(MuscleMethod::Single {
                muscle: "biceps".into(),
            }),
        )
        .unwrap();
        let m = r.muscles.as_ref().unwrap();
        let biceps = *m.tensions_n.get("biceps").unwrap();
        assert!((biceps - 658.5).abs() < 0.05, "{biceps}");
        let fe = m.reactions.get("elbow").unwrap().force_n;
        assert!((fe[0] - 630.8).abs() < 0.05, "{fe:?}");
        assert!((fe[1] - 109.0).abs() < 0.05, "{fe:?}");
        assert!(m.physical);
        let json = serde_json::to_value(&r).unwrap();
        assert!(json["tensions_n"]["biceps"].is_number());
        assert!(json.get("joint_wrenches").is_some());
    }

    /// At rest inverse dynamics gives the statics joint torque at the elbow at 30° (Newton–Euler
    /// with no motion is static equilibrium).
    #[test]
    fn at_rest_the_elbow_torque_is_the_statics_torque() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let state = NamedState {
            values: vec![("elbow_flexion".into(), 30f64.to_radians())],
            ..NamedState::default()
        };
        let r = inverse_dynamics_state(&model, &state, &setup(MuscleMethod::Torques)).unwrap();
        let elbow = r
            .torques
            .0
            .iter()
            .find(|t| t.coordinate == "elbow_flexion")
            .unwrap();
        let statics = crate::tools::statics::statics_in_pose(
            &model,
            &state.values,
            &crate::tools::statics::StaticsSetup {
                loads: setup(MuscleMethod::Torques).loads,
                gravity: true,
                method: MuscleMethod::Torques,
                contraction: ContractionType::Isometric,
            },
        )
        .unwrap();
        let crate::tools::statics::PoseStatics::Torques(t) = statics else {
            panic!("no method gives torques");
        };
        let held = t.joints.get("elbow").unwrap().torques.0[0].torque;
        assert!(held > 1.0, "{held}");
        assert!(
            (elbow.torque - held).abs() < 1e-9 * held,
            "{} vs {held}",
            elbow.torque
        );
        assert!(r.muscles.is_none() && r.reactions.is_some());
    }

    /// Along the NotesBook §6.2 motion with pre-tension 80 N, both muscles hold at least 80 N at
    /// every sample, the roles switch once, and the progress counts both passes.
    #[test]
    fn pretension_along_the_motion_keeps_both_muscles_at_their_pretension() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let spec: TrajectorySpec = "cycloidal:elbow_flexion=10..145:0.5s".parse().unwrap();
        let mut last = Progress { done: 0, total: 0 };
        let r = inverse_dynamics_motion(
            &model,
            &spec,
            61,
            &setup(MuscleMethod::Pretension {
                antagonist_tension: 80.0,
            }),
            &mut |p| last = p,
        )
        .unwrap();
        assert_eq!(
            last,
            Progress {
                done: 122,
                total: 122
            }
        );
        let (_, tensions) = r.series.tensions.as_ref().unwrap();
        assert!(tensions.iter().flatten().all(|t| *t >= 80.0 - 1e-6));
        assert_eq!(r.samples, 61);
        assert!(r
            .events
            .iter()
            .any(|e| matches!(e, MotionEvent::RoleSwitch { .. })));
    }
}
