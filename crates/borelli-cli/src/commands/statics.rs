//! `borelli statics`: muscle tensions and joint reactions that hold a pose (NotesBook §5.2), in one
//! pose or along a trajectory (pseudostatics), by the method the user picks; with no method, the
//! joint torques and reactions with no muscles.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_core::kinematics::{forward_kinematics, moment_arms, muscle_angle};
use borelli_core::loads::{ExternalLoad, LoadFrame, Wrench};
use borelli_core::model::{CoordinateId, Data, JointId, Model, MuscleId};
use borelli_core::models::notesbook_arm::NotesbookSubject;
use borelli_core::motion::{CoordinateRange, JointTrajectory, ProfileKind, TrajectorySpec};
use borelli_core::notesbook::arm_statics;
use borelli_core::spatial::Vec3;
use borelli_core::statics::{
    equilibrium, joint_loads, muscle_capacity, pseudostatics, solve_muscle_forces, ContractionType,
    EquilibriumOptions, JointLoad, MuscleForceMethod, MuscleForceSolution, PseudostaticsEvent,
    StaticsIssue,
};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use crate::coordinates::{self, to_user, unit};
use crate::model_arg::{names, ModelArgs, Subject};
use crate::output::{csv_bytes, json_num, num, write_atomic, GlobalArgs, Report, Table};
use crate::output::{json_vec3, range_and_peak, wrench_cells, wrench_headers};
use crate::parse::{parse_load, parse_trajectory};
use crate::plot::{self, LinePlot, Series};

/// Statics: the muscle tensions and joint reactions that hold a pose against gravity and loads
/// (NotesBook §5.2).
///
/// With --method the equilibrium equations are solved for muscle tensions and joint reactions:
/// single (one muscle pulls, --muscle), pinv (minimum norm of all unknowns; muscles may push),
/// nnls (least squares with non-negative tensions and free reactions), pretension (antagonists held at
/// --antagonist-tension, the NotesBook's acceptable method) or static-opt (minimum Σ (t/Fmax)^p within
/// each muscle's capacity, --exponent p). Without
/// --method (or with torques) the joint torques an actuator at each joint would supply are printed,
/// with the reactions, and no muscles.
///
/// Reactions are the force and moment on the child segment from the parent, in ground axes, the
/// moment about the joint centre. A negative tension means the muscle would have to push, which is
/// physically impossible; it is flagged.
#[derive(Debug, Args)]
#[command(mut_arg("model", |a| a.default_value("notesbook-elbow")))]
#[command(after_help = "Examples:
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method pinv
  borelli statics notesbook-elbow --set elbow_flexion=30 --load hand_tip=0,-22.24 --method static-opt --exponent 3
  borelli statics notesbook-elbow --set elbow_flexion=100 --load hand_tip=0,-22.24   # joint torques
  borelli statics notesbook-arm --set shoulder_flexion=-90 --set elbow_flexion=90 --no-gravity --load hand_tip=10,0
  borelli statics --trajectory cycloidal:elbow_flexion=10..145:10s --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli statics --study notesbook-elbow                 # NotesBook §5.2: pre-tension 80 N over the motion
  borelli statics --study notesbook-elbow --subject female --method pinv --output female-pinv")]
pub struct StaticsArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Set a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    #[arg(long = "set", value_name = "COORD=VALUE", value_parser = coordinates::parse_set)]
    pub set: Vec<(String, f64)>,
    /// An external force at a point of the model, ground axes: POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub loads: Vec<(String, [f64; 3])>,
    /// A force at a point in the axes of the segment the point is on (it turns with the segment):
    /// POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "local-load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub local_loads: Vec<(String, [f64; 3])>,
    /// A couple on the segment a point is on, ground axes: POINT=MZ or POINT=MX,MY,MZ in N·m; repeat for more.
    #[arg(long = "couple", value_name = "POINT=MZ|MX,MY,MZ", value_parser = parse_couple, allow_hyphen_values = true)]
    pub couples: Vec<(String, [f64; 3])>,
    /// Leave out the weight of the segments.
    #[arg(long)]
    pub no_gravity: bool,
    /// How the load is shared among the muscles [default: torques, no muscles].
    #[arg(long, value_enum, value_name = "METHOD")]
    pub method: Option<MethodArg>,
    /// single: the muscle that pulls.
    #[arg(long, value_name = "NAME")]
    pub muscle: Option<String>,
    /// pretension: tension every antagonist holds, N.
    #[arg(long, value_name = "N", value_parser = non_negative)]
    pub antagonist_tension: Option<f64>,
    /// static-opt: the exponent p of Σ (t/Fmax)^p, p ≥ 1 [default: 2].
    #[arg(long, value_name = "P")]
    pub exponent: Option<f64>,
    /// Contraction whose specific tension sets each muscle's capacity (NotesBook §3.2).
    #[arg(long, value_enum, default_value_t = ContractionArg::Isometric)]
    pub contraction: ContractionArg,
    /// Solve along a motion (pseudostatics): KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION, KIND one of
    /// cycloidal, linear, quintic (degrees, metres, seconds); coordinates not listed stay at their defaults.
    #[arg(long, value_name = "SPEC", value_parser = parse_trajectory)]
    pub trajectory: Option<TrajectorySpec>,
    /// Samples of the motion, first and last included.
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: Option<u32>,
    /// A built-in study: its model, motion, load and method; flags given as well override them.
    #[arg(long, value_enum, conflicts_with_all = ["model", "trajectory", "set"])]
    pub study: Option<StudyArg>,
    /// Directory the files are written into (created if missing) [default: borelli-output with a
    /// motion; in one pose nothing is written unless given, then statics.json].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

/// The built-in studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StudyArg {
    /// NotesBook §5.2: the elbow from 10° to 145° (cycloidal, 10 s), 22.24 N at the hand tip,
    /// antagonist pre-tension 80 N (male) or 60 N (female).
    NotesbookElbow,
}

/// What a study fills in where the flags are silent.
struct Study {
    name: &'static str,
    model: &'static str,
    trajectory: TrajectorySpec,
    load: (String, [f64; 3]),
    method: MethodArg,
    antagonist_tension: f64,
}

impl StudyArg {
    fn study(self, subject: Subject) -> Study {
        match self {
            StudyArg::NotesbookElbow => {
                let [from, to] = arm_statics::ELBOW_MOTION_DEG;
                Study {
                    name: "notesbook-elbow",
                    model: "notesbook-elbow",
                    trajectory: TrajectorySpec {
                        kind: ProfileKind::Cycloidal,
                        coordinates: vec![CoordinateRange {
                            name: "elbow_flexion".into(),
                            start: from,
                            end: to,
                        }],
                        duration: arm_statics::ELBOW_MOTION_DURATION,
                    },
                    load: ("hand_tip".into(), [0.0, -arm_statics::END_LOAD, 0.0]),
                    method: MethodArg::Pretension,
                    antagonist_tension: arm_statics::antagonist_pretension(match subject {
                        Subject::Male => NotesbookSubject::AdultMale,
                        Subject::Female => NotesbookSubject::AdultFemale,
                    }),
                }
            }
        }
    }
}

/// The methods of sharing a load among muscles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Joint torques and reactions, no muscles.
    Torques,
    /// One muscle (--muscle) pulls; the others are slack.
    Single,
    /// Minimum norm of tensions and reactions (the NotesBook's pinv); muscles may push.
    Pinv,
    /// Antagonists at --antagonist-tension, agonists solved, roles switched as needed.
    Pretension,
    /// Non-negative least squares on the tensions; reactions keep their sign freedom.
    Nnls,
    /// Static optimization: minimum Σ (t/Fmax)^p within 0 ≤ t ≤ Fmax (--exponent, default 2).
    #[value(name = "static-opt")]
    StaticOpt,
}

/// `--contraction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ContractionArg {
    /// 30 N/cm².
    Isometric,
    /// 20–24 N/cm².
    Concentric,
    /// 40–48 N/cm².
    Eccentric,
    /// 90 N/cm².
    Maximal,
}

impl ContractionArg {
    fn core(self) -> ContractionType {
        match self {
            ContractionArg::Isometric => ContractionType::Isometric,
            ContractionArg::Concentric => ContractionType::Concentric,
            ContractionArg::Eccentric => ContractionType::Eccentric,
            ContractionArg::Maximal => ContractionType::Maximal,
        }
    }
}

/// Parses `POINT=FX,FY[,FZ]` (clap value parser).
fn parse_couple(s: &str) -> Result<(String, [f64; 3]), String> {
    let usage = || format!("'{s}' is not POINT=MZ or POINT=MX,MY,MZ in N·m (e.g. hand_tip=-2.5)");
    let (point, value) = s.split_once('=').ok_or_else(usage)?;
    let parts: Vec<&str> = value.split(',').collect();
    let numbers: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(usage)?;
    match numbers.as_slice() {
        [mz] if !point.trim().is_empty() => Ok((point.trim().to_string(), [0.0, 0.0, *mz])),
        [mx, my, mz] if !point.trim().is_empty() => Ok((point.trim().to_string(), [*mx, *my, *mz])),
        _ => Err(usage()),
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a non-negative number of newtons")),
    }
}

/// What every statics computation of one run shares.
struct Problem {
    model: Model,
    loads: Vec<ExternalLoad>,
    /// `(point, force)` as given, for reports.
    /// `None`: joint torques, no muscles.
    method: Option<MuscleForceMethod>,
    options: EquilibriumOptions,
    contraction: ContractionType,
}

impl Problem {
    fn from_args(args: &StaticsArgs, study: Option<&Study>) -> Result<Problem> {
        let model = match study {
            Some(s) => {
                let mut study_model = args.model.clone();
                study_model.model = s.model.into();
                study_model.load()?
            }
            None => args.model.load()?,
        };
        let load_specs = match study {
            Some(s) if args.loads.is_empty() => vec![s.load.clone()],
            _ => args.loads.clone(),
        };
        let mut loads = Vec::with_capacity(load_specs.len());
        for (point, [fx, fy, fz]) in &load_specs {
            let load = ExternalLoad::at_point(&model, point, Vec3::new(*fx, *fy, *fz))
                .with_context(|| format!("--load {point}={fx},{fy},{fz}"))?;
            loads.push(load);
        }
        for (point, [fx, fy, fz]) in &args.local_loads {
            let mut load = ExternalLoad::at_point(&model, point, Vec3::new(*fx, *fy, *fz))
                .with_context(|| format!("--local-load {point}={fx},{fy},{fz}"))?;
            load.frame = LoadFrame::Body;
            load.label = format!("segment-axes load at {point}");
            loads.push(load);
        }
        for (point, [mx, my, mz]) in &args.couples {
            let mut load = ExternalLoad::at_point(&model, point, Vec3::zeros())
                .with_context(|| format!("--couple {point}={mx},{my},{mz}"))?;
            load.torque = Vec3::new(*mx, *my, *mz);
            load.label = format!("couple at {point}");
            loads.push(load);
        }
        let method = resolve_method(&model, args, study)?;
        Ok(Problem {
            model,
            loads,
            method,
            options: EquilibriumOptions {
                gravity: !args.no_gravity,
                joints: None,
            },
            contraction: args.contraction.core(),
        })
    }

    fn method_json(&self) -> Value {
        match &self.method {
            None => json!({"name": "torques"}),
            Some(m @ MuscleForceMethod::Single { muscle }) => {
                json!({"name": m.name(), "muscle": self.model.muscle(*muscle).name})
            }
            Some(m @ MuscleForceMethod::Pretension { antagonist_tension }) => {
                json!({"name": m.name(), "antagonist_tension_n": antagonist_tension})
            }
            Some(m @ MuscleForceMethod::StaticOptimization { exponent }) => {
                json!({"name": m.name(), "exponent": exponent})
            }
            Some(m) => json!({"name": m.name()}),
        }
    }

    fn method_label(&self) -> String {
        match &self.method {
            None => "joint torques (no muscles)".into(),
            Some(MuscleForceMethod::Single { muscle }) => {
                format!("single muscle: {} only", self.model.muscle(*muscle).name)
            }
            Some(MuscleForceMethod::Pseudoinverse) => {
                "pinv: minimum norm of tensions and reactions".into()
            }
            Some(MuscleForceMethod::Pretension { antagonist_tension }) => format!(
                "pretension: antagonists at {} N, agonists solved",
                num(*antagonist_tension, 1)
            ),
            Some(MuscleForceMethod::Nnls) => {
                "nnls: least squares, tensions non-negative, reactions free".into()
            }
            Some(MuscleForceMethod::StaticOptimization { exponent }) => format!(
                "static optimization: minimum Σ (t/Fmax)^{} within capacity",
                num(*exponent, 1)
            ),
            #[allow(unreachable_patterns)]
            Some(m) => m.name().into(),
        }
    }

    /// A few words for plot titles: `biceps only`, `pre-tension 80 N`.
    fn method_short(&self) -> String {
        match &self.method {
            None => "joint torques".into(),
            Some(MuscleForceMethod::Single { muscle }) => {
                format!("{} only", self.model.muscle(*muscle).name)
            }
            Some(MuscleForceMethod::Pretension { antagonist_tension }) => {
                format!("pre-tension {} N", num(*antagonist_tension, 0))
            }
            Some(m) => m.name().into(),
        }
    }

    fn loads_json(&self) -> Value {
        Value::Array(
            self.loads
                .iter()
                .map(|l| {
                    json!({
                        "label": l.label,
                        "force_n": [json_num(l.force.x), json_num(l.force.y), json_num(l.force.z)],
                        "couple_nm": [json_num(l.torque.x), json_num(l.torque.y), json_num(l.torque.z)],
                        "axes": match l.frame { LoadFrame::World | LoadFrame::GroundPoint => "ground", LoadFrame::Body => "segment" },
                    })
                })
                .collect(),
        )
    }
}

/// The method the flags name, with the flags that belong to other methods rejected.
fn resolve_method(
    model: &Model,
    args: &StaticsArgs,
    study: Option<&Study>,
) -> Result<Option<MuscleForceMethod>> {
    let method = args
        .method
        .or(study.map(|s| s.method))
        .unwrap_or(MethodArg::Torques);
    if args.muscle.is_some() && method != MethodArg::Single {
        bail!("--muscle applies to --method single only");
    }
    if args.antagonist_tension.is_some() && method != MethodArg::Pretension {
        bail!("--antagonist-tension applies to --method pretension only");
    }
    if args.exponent.is_some() && method != MethodArg::StaticOpt {
        bail!("--exponent applies to --method static-opt only");
    }
    let needs_muscles = method != MethodArg::Torques;
    if needs_muscles && model.muscles().is_empty() {
        bail!(
            "model '{}' has no muscles; use --method torques for the joint torques",
            model.name()
        );
    }
    Ok(match method {
        MethodArg::Torques => None,
        MethodArg::Single => {
            let Some(name) = &args.muscle else {
                bail!(
                    "--method single needs --muscle NAME; the muscles of model '{}' are: {}",
                    model.name(),
                    muscle_names(model)
                );
            };
            let Some(muscle) = model.muscle_id(name) else {
                bail!(
                    "model '{}' has no muscle named '{name}'; its muscles are: {}",
                    model.name(),
                    muscle_names(model)
                );
            };
            Some(MuscleForceMethod::Single { muscle })
        }
        MethodArg::Pinv => Some(MuscleForceMethod::Pseudoinverse),
        MethodArg::Nnls => Some(MuscleForceMethod::Nnls),
        MethodArg::StaticOpt => {
            let p = args.exponent.unwrap_or(2.0);
            if !(p.is_finite() && p >= 1.0) {
                bail!("--exponent {p} must be a number of at least 1");
            }
            Some(MuscleForceMethod::StaticOptimization { exponent: p })
        }
        MethodArg::Pretension => {
            let Some(p) = args
                .antagonist_tension
                .or(study.map(|s| s.antagonist_tension))
            else {
                bail!("--method pretension needs --antagonist-tension N (the NotesBook uses 80 N for the male arm, 60 N for the female)");
            };
            Some(MuscleForceMethod::Pretension {
                antagonist_tension: p,
            })
        }
    })
}

fn muscle_names(model: &Model) -> String {
    names(model.muscles().iter().map(|m| m.name.as_str()))
}

/// The muscles a method puts tension in (for naming a vanishing moment arm).
fn used_muscles(model: &Model, method: &MuscleForceMethod) -> Vec<MuscleId> {
    match method {
        MuscleForceMethod::Single { muscle } => vec![*muscle],
        _ => (0..model.muscles().len()).map(MuscleId).collect(),
    }
}

/// The muscles whose moment arm about every unlocked coordinate vanishes at the pose in `data`.
fn vanishing_moment_arms(
    model: &Model,
    data: &mut Data,
    muscles: &[MuscleId],
) -> Result<Vec<MuscleId>> {
    let mut arms = vec![0.0; model.nv()];
    let free: Vec<usize> = model
        .coordinates()
        .iter()
        .filter(|c| !c.locked)
        .map(|c| c.v_index)
        .collect();
    let mut out = Vec::new();
    for &m in muscles {
        moment_arms(model, data, m, &mut arms)?;
        // A micrometre is nothing beside the centimetres of a real moment arm.
        if free.iter().all(|&k| arms[k].abs() < 1e-6) {
            out.push(m);
        }
    }
    Ok(out)
}

/// `elbow_flexion = 30.0°, …`: the unlocked coordinates of a pose.
fn pose_words(model: &Model, q: &[f64]) -> String {
    let parts: Vec<String> = model
        .coordinates()
        .iter()
        .filter(|c| !c.locked)
        .filter_map(|c| {
            c.q_index.map(|k| {
                let u = if unit(c) == "deg" { "°" } else { " m" };
                format!("{} = {}{u}", c.name, coordinates::show(c, q[k]))
            })
        })
        .collect();
    parts.join(", ")
}

/// An issue in words. `vanishing`: the muscles whose moment arms vanish at the pose.
fn issue_words(
    model: &Model,
    issue: &StaticsIssue,
    pose: &str,
    vanishing: &[MuscleId],
    antagonist_tension: Option<f64>,
) -> (&'static str, String) {
    let name = |m: &MuscleId| model.muscle(*m).name.clone();
    match issue {
        StaticsIssue::NegativeTension { muscle, tension } => (
            "negative_tension",
            format!(
                "{} would have to push ({} N): physically impossible",
                name(muscle),
                num(*tension, 1)
            ),
        ),
        StaticsIssue::AboveCapacity {
            muscle,
            tension,
            capacity,
        } => (
            "above_capacity",
            format!(
                "{} pulls {} N, above its capacity of {} N",
                name(muscle),
                num(*tension, 1),
                num(*capacity, 1)
            ),
        ),
        StaticsIssue::Singular {
            smallest_singular_value,
        } => {
            let text = if vanishing.is_empty() {
                format!(
                    "singular pose at {pose}: the equations are rank deficient (smallest singular value {:.2e}); the solution is the minimum-norm one",
                    smallest_singular_value
                )
            } else {
                let list: Vec<String> = vanishing.iter().map(name).collect();
                let (whose, line) = if list.len() == 1 {
                    (
                        format!("the moment arm of {} vanishes", list[0]),
                        "its line of action passes",
                    )
                } else {
                    (
                        format!("the moment arms of {} vanish", list.join(" and ")),
                        "each line of action passes",
                    )
                };
                format!(
                    "singular pose at {pose}: {whose} ({line} through the joint centre, as at θ₂ = 0 for the NotesBook elbow), so no finite tension can balance the joint torque"
                )
            };
            ("singular", text)
        }
        StaticsIssue::Unmet { equation, residual } => {
            let u = if equation
                .rsplit(' ')
                .next()
                .is_some_and(|c| c.starts_with('M'))
            {
                "N·m"
            } else {
                "N"
            };
            (
                "unmet_equation",
                format!(
                    "the equation {equation} cannot be met by the chosen muscles: {} {u} left unbalanced",
                    num(*residual, 3)
                ),
            )
        }
        StaticsIssue::NoRoleAssignment => (
            "no_role_assignment",
            match antagonist_tension {
                Some(p) => format!(
                    "no choice of agonists keeps every muscle at or above the pre-tension of {} N; the minimum-norm tensions are shown",
                    num(p, 1)
                ),
                None => "no choice of agonists keeps every muscle at or above the pre-tension".into(),
            },
        ),
        #[allow(unreachable_patterns)]
        other => ("other", format!("{other:?}")),
    }
}

/// A planar model's reactions are shown as Fx, Fy, Mz; others with all six components.
const SIGN_CONVENTION: &str = "reactions: force and moment on the child segment from the parent, ground axes, moment about the joint centre";
const TORQUE_CONVENTION: &str = "torques: generalized force an actuator at the joint supplies on the child segment, positive in the coordinate's direction (N·m for angles, N for lengths)";

pub fn run(args: &StaticsArgs, global: &GlobalArgs) -> Result<()> {
    let study = args
        .study
        .map(|s| s.study(args.model.subject.unwrap_or(Subject::Male)));
    let problem = Problem::from_args(args, study.as_ref())?;
    let spec = args
        .trajectory
        .clone()
        .or(study.as_ref().map(|s| s.trajectory.clone()));
    match spec {
        Some(spec) => run_motion(args, global, &problem, &spec, study.as_ref()),
        None => {
            if args.samples.is_some() {
                bail!("--samples applies to a motion (--trajectory or --study) only");
            }
            run_pose(args, global, &problem)
        }
    }
}

/// Statics in one pose.
fn run_pose(args: &StaticsArgs, global: &GlobalArgs, problem: &Problem) -> Result<()> {
    let model = &problem.model;
    let mut q = model.default_configuration();
    let warnings = coordinates::apply(model, &mut q, &args.set)?;
    for w in &warnings {
        global.note(w);
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q)?;
    let report = match &problem.method {
        None => torques_report(problem, &data, &q, &warnings)?,
        Some(method) => {
            let eq = equilibrium(model, &data, &problem.loads, &problem.options)?;
            let solution = solve_muscle_forces(model, &eq, method, problem.contraction)?;
            snapshot_report(problem, &mut data, &q, &solution, &warnings)?
        }
    };
    if let Some(dir) = &args.output {
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create directory {}", dir.display()))?;
        let path = dir.join("statics.json");
        let mut bytes = serde_json::to_vec_pretty(&report.json)?;
        bytes.push(b'\n');
        write_atomic(&path, &bytes)?;
        global.note(format!("wrote {}", path.display()));
    }
    report.print(global.format)
}

fn coordinates_json(model: &Model, q: &[f64]) -> Value {
    let mut m = Map::new();
    for c in model.coordinates() {
        if let Some(k) = c.q_index {
            m.insert(
                c.name.clone(),
                json!({format!("value_{}", unit(c)): json_num(to_user(c, q[k])), "locked": c.locked}),
            );
        }
    }
    Value::Object(m)
}

fn header_table(problem: &Problem, q: &[f64]) -> Table {
    let model = &problem.model;
    let mut t = Table::with_headers(format!("statics of {}", model.name()), Vec::new());
    t.push(vec!["method".into(), problem.method_label()]);
    t.push(vec!["pose".into(), pose_words(model, q)]);
    let loads: Vec<String> = problem
        .loads
        .iter()
        .map(|l| {
            let f: Vec<String> = l.force.iter().map(|v| num(*v, 2)).collect();
            let m: Vec<String> = l.torque.iter().map(|v| num(*v, 2)).collect();
            let axes = match l.frame {
                LoadFrame::World => "",
                LoadFrame::Body => " (segment axes)",
                LoadFrame::GroundPoint => " (at a point fixed in ground)",
            };
            if l.torque == Vec3::zeros() {
                format!("{}: ({}) N{axes}", l.label, f.join(", "))
            } else {
                format!(
                    "{}: ({}) N, ({}) N·m{axes}",
                    l.label,
                    f.join(", "),
                    m.join(", ")
                )
            }
        })
        .collect();
    t.push(vec![
        "loads".into(),
        if loads.is_empty() {
            "none".into()
        } else {
            loads.join("; ")
        },
    ]);
    t.push(vec![
        "gravity".into(),
        if problem.options.gravity {
            format!(
                "segment weights included (g = {} m/s²)",
                num(model.gravity().norm(), 2)
            )
        } else {
            "left out (--no-gravity)".into()
        },
    ]);
    if problem.method.is_some() {
        t.push(vec![
            "contraction".into(),
            problem.contraction.name().into(),
        ]);
    }
    t
}

fn snapshot_report(
    problem: &Problem,
    data: &mut Data,
    q: &[f64],
    solution: &MuscleForceSolution,
    warnings: &[String],
) -> Result<Report> {
    let model = &problem.model;
    let planar = model.is_planar();
    let method = problem.method.as_ref().expect("a muscle method");
    let vanishing = if solution
        .issues
        .iter()
        .any(|i| matches!(i, StaticsIssue::Singular { .. }))
    {
        vanishing_moment_arms(model, data, &used_muscles(model, method))?
    } else {
        Vec::new()
    };
    let pose = pose_words(model, q);
    let antagonist = match method {
        MuscleForceMethod::Pretension { antagonist_tension } => Some(*antagonist_tension),
        _ => None,
    };

    let mut muscles_json = Map::new();
    let mut headers = vec!["muscle", "tension (N)", "capacity (N)"];
    if planar {
        headers.push("angle (deg)");
    }
    if antagonist.is_some() {
        headers.push("role");
    }
    headers.push("note");
    let mut muscles_table = Table::new("muscle tensions", &headers);
    for (m, muscle) in model.muscles().iter().enumerate() {
        let id = MuscleId(m);
        let t = solution.tensions[m];
        let capacity = muscle_capacity(muscle, problem.contraction);
        let pushes = solution
            .issues
            .iter()
            .any(|i| matches!(i, StaticsIssue::NegativeTension { muscle, .. } if *muscle == id));
        let above = solution
            .issues
            .iter()
            .any(|i| matches!(i, StaticsIssue::AboveCapacity { muscle, .. } if *muscle == id));
        let slack = matches!(method, MuscleForceMethod::Single { muscle } if *muscle != id);
        let mut notes = Vec::new();
        if pushes {
            notes.push("pushes: physically impossible".to_string());
        }
        if above {
            notes.push("above capacity".to_string());
        }
        if slack {
            notes.push("slack (not used by the method)".to_string());
        }
        let role = antagonist.map(|_| {
            if solution.agonists.contains(&id) {
                "agonist"
            } else {
                "antagonist"
            }
        });
        let angle = muscle_angle(model, data, id);
        let mut row = vec![
            muscle.name.clone(),
            num(t, 1),
            capacity.map_or("-".into(), |[lo, hi]| {
                if (hi - lo).abs() < 1e-9 {
                    num(hi, 1)
                } else {
                    format!("{}–{}", num(lo, 1), num(hi, 1))
                }
            }),
        ];
        if planar {
            row.push(angle.map_or("-".into(), |a| num(a.to_degrees(), 1)));
        }
        if let Some(r) = role {
            row.push(r.into());
        }
        row.push(notes.join("; "));
        muscles_table.push(row);
        let mut entry = Map::new();
        entry.insert("tension_n".into(), json_num(t));
        entry.insert(
            "capacity_n".into(),
            capacity.map_or(Value::Null, |[_, hi]| json_num(hi)),
        );
        entry.insert(
            "capacity_range_n".into(),
            capacity.map_or(Value::Null, |[lo, hi]| json!([json_num(lo), json_num(hi)])),
        );
        if planar {
            entry.insert(
                "angle_deg".into(),
                angle.map_or(Value::Null, |a| json_num(a.to_degrees())),
            );
        }
        entry.insert("pushes".into(), json!(pushes));
        entry.insert("above_capacity".into(), json!(above));
        entry.insert("slack".into(), json!(slack));
        if let Some(r) = role {
            entry.insert("role".into(), json!(r));
        }
        entry.insert("flags".into(), json!(notes));
        muscles_json.insert(muscle.name.clone(), Value::Object(entry));
    }

    let analysed: Vec<JointId> = analysed_joints(model, &problem.options);
    let mut reaction_headers = vec!["joint".to_string()];
    reaction_headers.extend(wrench_headers(planar));
    reaction_headers.push("|F| (N)".into());
    reaction_headers.push("note".into());
    let mut reactions_table = Table::with_headers(
        "joint reactions (force on the child segment from the parent, ground axes, about the joint centre)",
        reaction_headers,
    );
    let mut reactions_json = Map::new();
    for r in &solution.reactions {
        let joint = &model.joints()[r.joint.0];
        let is_analysed = analysed.contains(&r.joint);
        let mut note = Vec::new();
        if !is_analysed {
            note.push("locked: carries the torque of its coordinates too".to_string());
        }
        if !r.unbalanced.is_empty() {
            let comps: Vec<String> = r.unbalanced.iter().map(|v| num(*v, 3)).collect();
            note.push(format!("unbalanced: {}", comps.join(", ")));
        }
        let mut row = vec![joint.name.clone()];
        row.extend(wrench_cells(planar, &r.reaction));
        row.push(num(r.reaction.force.norm(), 1));
        row.push(note.join("; "));
        reactions_table.push(row);
        reactions_json.insert(
            joint.name.clone(),
            json!({
                "centre_m": json_vec3(&r.centre),
                "force_n": json_vec3(&r.reaction.force),
                "moment_nm": json_vec3(&r.reaction.moment),
                "force_magnitude_n": json_num(r.reaction.force.norm()),
                "analysed": is_analysed,
                "unbalanced": r.unbalanced.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
            }),
        );
    }
    reactions_table.notes.push(SIGN_CONVENTION.into());

    let issues: Vec<(&str, String)> = solution
        .issues
        .iter()
        .map(|i| issue_words(model, i, &pose, &vanishing, antagonist))
        .collect();
    let mut issues_table = Table::new("issues", &["issue"]);
    for (_, text) in &issues {
        issues_table.push(vec![text.clone()]);
    }
    if issues.is_empty() {
        issues_table.push(vec![
            "none: every tension pulls, within capacity, and every equation is met".into(),
        ]);
    }
    issues_table
        .notes
        .push(format!("residual ‖A x − b‖ = {:.3e}", solution.residual));

    let mut tables = vec![
        header_table(problem, q),
        muscles_table,
        reactions_table,
        issues_table,
    ];
    if !warnings.is_empty() {
        let mut t = Table::new("warnings", &["warning"]);
        for w in warnings {
            t.push(vec![w.clone()]);
        }
        tables.push(t);
    }
    let json = json!({
        "model": model.name(),
        "method": problem.method_json(),
        "contraction": problem.contraction.name(),
        "gravity": problem.options.gravity,
        "loads": problem.loads_json(),
        "coordinates": coordinates_json(model, q),
        "muscles": Value::Object(muscles_json),
        "agonists": solution.agonists.iter().map(|m| model.muscle(*m).name.clone()).collect::<Vec<_>>(),
        "reactions": Value::Object(reactions_json),
        "sign_convention": SIGN_CONVENTION,
        "residual": json_num(solution.residual),
        "physical": solution.is_physical(),
        "issues": issues.iter().map(|(k, t)| json!({"kind": k, "message": t})).collect::<Vec<_>>(),
        "warnings": warnings,
    });
    Ok(Report { json, tables })
}

/// The joints whose equations are written: those with an unlocked coordinate, unless listed.
fn analysed_joints(model: &Model, options: &EquilibriumOptions) -> Vec<JointId> {
    match &options.joints {
        Some(list) => list.clone(),
        None => model
            .joints()
            .iter()
            .enumerate()
            .filter(|(_, j)| j.v_range().any(|k| !model.coordinates()[k].locked))
            .map(|(i, _)| JointId(i))
            .collect(),
    }
}

fn torques_report(
    problem: &Problem,
    data: &Data,
    q: &[f64],
    warnings: &[String],
) -> Result<Report> {
    let model = &problem.model;
    let planar = model.is_planar();
    let loads: Vec<JointLoad> = joint_loads(model, data, &problem.loads, problem.options.gravity)?;
    let mut torques_table = Table::new(
        "joint torques",
        &["joint", "coordinate", "torque", "unit", "note"],
    );
    let mut reaction_headers = vec!["joint".to_string()];
    reaction_headers.extend(wrench_headers(planar));
    reaction_headers.push("|F| (N)".into());
    let mut reactions_table = Table::with_headers(
        "joint reactions (force on the child segment from the parent, ground axes, about the joint centre)",
        reaction_headers,
    );
    let mut joints_json = Map::new();
    for l in &loads {
        let joint = &model.joints()[l.joint.0];
        let mut torques_json = Map::new();
        for (c, tau) in &l.torques {
            let coord = model.coordinate(*c);
            let u = if unit(coord) == "deg" { "N·m" } else { "N" };
            torques_table.push(vec![
                joint.name.clone(),
                coord.name.clone(),
                num(*tau, 3),
                u.into(),
                if coord.locked {
                    "locked: held by the joint".into()
                } else {
                    String::new()
                },
            ]);
            torques_json.insert(coord.name.clone(), json_num(*tau));
        }
        let mut row = vec![joint.name.clone()];
        row.extend(wrench_cells(planar, &l.reaction));
        row.push(num(l.reaction.force.norm(), 1));
        reactions_table.push(row);
        joints_json.insert(
            joint.name.clone(),
            json!({
                "centre_m": json_vec3(&l.centre),
                "torques": Value::Object(torques_json),
                "reaction": {
                    "force_n": json_vec3(&l.reaction.force),
                    "moment_nm": json_vec3(&l.reaction.moment),
                },
                "wrench": {
                    "force_n": json_vec3(&l.wrench.force),
                    "moment_nm": json_vec3(&l.wrench.moment),
                },
            }),
        );
    }
    torques_table.notes.push(TORQUE_CONVENTION.into());
    reactions_table.notes.push(SIGN_CONVENTION.into());
    let mut tables = vec![header_table(problem, q), torques_table, reactions_table];
    if !warnings.is_empty() {
        let mut t = Table::new("warnings", &["warning"]);
        for w in warnings {
            t.push(vec![w.clone()]);
        }
        tables.push(t);
    }
    let json = json!({
        "model": model.name(),
        "method": problem.method_json(),
        "gravity": problem.options.gravity,
        "loads": problem.loads_json(),
        "coordinates": coordinates_json(model, q),
        "joints": Value::Object(joints_json),
        "sign_convention": {"torques": TORQUE_CONVENTION, "reactions": SIGN_CONVENTION},
        "warnings": warnings,
    });
    Ok(Report { json, tables })
}

/// The NotesBook's §5.2 plots are smooth at this many samples (0.1 s apart over its 10 s).
const DEFAULT_SAMPLES: u32 = 101;

/// Every sample of a motion: what the CSV, the plots and the JSON are made of.
struct History {
    time: Vec<f64>,
    q: Vec<Vec<f64>>,
    /// Per sample, per muscle, N (muscle methods).
    tensions: Option<Vec<Vec<f64>>>,
    /// The free coordinates and, per sample, their torques (no muscles).
    torques: Option<(Vec<CoordinateId>, Vec<Vec<f64>>)>,
    /// The analysed joints and, per sample, their reactions.
    joints: Vec<JointId>,
    reactions: Vec<Vec<Wrench>>,
    /// Per sample: the issues in short words (muscle methods).
    issues: Vec<Vec<String>>,
    events: Vec<PseudostaticsEvent>,
}

fn history(problem: &Problem, trajectory: &JointTrajectory, samples: usize) -> Result<History> {
    let model = &problem.model;
    let joints = analysed_joints(model, &problem.options);
    match &problem.method {
        Some(method) => {
            let run = pseudostatics(
                model,
                trajectory,
                samples,
                &problem.loads,
                None,
                method,
                &problem.options,
                problem.contraction,
            )?;
            let mut h = History {
                time: Vec::with_capacity(samples),
                q: Vec::with_capacity(samples),
                tensions: Some(Vec::with_capacity(samples)),
                torques: None,
                joints: joints.clone(),
                reactions: Vec::with_capacity(samples),
                issues: Vec::with_capacity(samples),
                events: run.events,
            };
            for s in run.samples {
                h.time.push(s.time);
                h.reactions.push(
                    joints
                        .iter()
                        .map(|j| s.solution.reactions[j.0].reaction)
                        .collect(),
                );
                h.issues.push(
                    s.solution
                        .issues
                        .iter()
                        .map(|i| short_issue(model, i))
                        .collect(),
                );
                if let Some(t) = h.tensions.as_mut() {
                    t.push(s.solution.tensions);
                }
                h.q.push(s.q);
            }
            Ok(h)
        }
        None => {
            let free: Vec<CoordinateId> = (0..model.coordinates().len())
                .map(CoordinateId)
                .filter(|&c| !model.coordinate(c).locked)
                .collect();
            let sampled = trajectory.sample(samples)?;
            let mut data = Data::new(model);
            let mut torques = Vec::with_capacity(samples);
            let mut reactions = Vec::with_capacity(samples);
            for q in &sampled.q {
                forward_kinematics(model, &mut data, q)?;
                let loads = joint_loads(model, &data, &problem.loads, problem.options.gravity)?;
                torques.push(
                    free.iter()
                        .map(|c| {
                            loads
                                .iter()
                                .flat_map(|l| l.torques.iter())
                                .find(|(id, _)| id == c)
                                .map_or(f64::NAN, |(_, t)| *t)
                        })
                        .collect(),
                );
                reactions.push(joints.iter().map(|j| loads[j.0].reaction).collect());
            }
            Ok(History {
                issues: vec![Vec::new(); sampled.times.len()],
                time: sampled.times,
                q: sampled.q,
                tensions: None,
                torques: Some((free, torques)),
                joints,
                reactions,
                events: Vec::new(),
            })
        }
    }
}

/// An issue in a few words, for the CSV.
fn short_issue(model: &Model, issue: &StaticsIssue) -> String {
    match issue {
        StaticsIssue::NegativeTension { muscle, .. } => {
            format!("{} pushes", model.muscle(*muscle).name)
        }
        StaticsIssue::AboveCapacity { muscle, .. } => {
            format!("{} above capacity", model.muscle(*muscle).name)
        }
        StaticsIssue::Singular { .. } => "singular".into(),
        StaticsIssue::Unmet { equation, .. } => format!("{equation} unmet"),
        StaticsIssue::NoRoleAssignment => "no role assignment".into(),
        #[allow(unreachable_patterns)]
        other => format!("{other:?}"),
    }
}

/// Reaction component names and values of a wrench: Fx, Fy, Mz for a planar model, all six otherwise.
fn components(planar: bool) -> &'static [(usize, &'static str, &'static str)] {
    if planar {
        &[(0, "fx", "n"), (1, "fy", "n"), (5, "mz", "nm")]
    } else {
        &[
            (0, "fx", "n"),
            (1, "fy", "n"),
            (2, "fz", "n"),
            (3, "mx", "nm"),
            (4, "my", "nm"),
            (5, "mz", "nm"),
        ]
    }
}

fn motion_csv(model: &Model, h: &History) -> Result<Vec<u8>> {
    let planar = model.is_planar();
    let mut headers = vec!["time_s".to_string()];
    let shown: Vec<_> = model
        .coordinates()
        .iter()
        .filter(|c| c.q_index.is_some())
        .collect();
    headers.extend(shown.iter().map(|c| coordinates::key(c)));
    if h.tensions.is_some() {
        headers.extend(
            model
                .muscles()
                .iter()
                .map(|m| format!("{}_tension_n", m.name)),
        );
    }
    if let Some((free, _)) = &h.torques {
        headers.extend(free.iter().map(|c| {
            let coord = model.coordinate(*c);
            let u = if unit(coord) == "deg" { "nm" } else { "n" };
            format!("{}_torque_{u}", coord.name)
        }));
    }
    for j in &h.joints {
        let name = &model.joints()[j.0].name;
        for (_, comp, u) in components(planar) {
            headers.push(format!("{name}_reaction_{comp}_{u}"));
        }
        headers.push(format!("{name}_reaction_force_n"));
    }
    if h.tensions.is_some() {
        headers.push("issues".into());
    }
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.6}")
        } else {
            String::new()
        }
    };
    let rows: Vec<Vec<String>> = (0..h.time.len())
        .map(|i| {
            let mut row = vec![f(h.time[i])];
            row.extend(
                shown
                    .iter()
                    .filter_map(|c| c.q_index.map(|k| f(to_user(c, h.q[i][k])))),
            );
            if let Some(t) = &h.tensions {
                row.extend(t[i].iter().map(|v| f(*v)));
            }
            if let Some((_, t)) = &h.torques {
                row.extend(t[i].iter().map(|v| f(*v)));
            }
            for w in &h.reactions[i] {
                let c = w.components();
                row.extend(components(planar).iter().map(|(k, _, _)| f(c[*k])));
                row.push(f(w.force.norm()));
            }
            if h.tensions.is_some() {
                row.push(h.issues[i].join("; "));
            }
            row
        })
        .collect();
    Ok(csv_bytes(&headers, &rows)?)
}

/// The first moving coordinate's value in user units at `q`, and its axis label.
fn angle_of(model: &Model, moving: CoordinateId, q: &[f64]) -> f64 {
    let c = model.coordinate(moving);
    c.q_index.map_or(f64::NAN, |k| to_user(c, q[k]))
}

fn event_json(model: &Model, e: &PseudostaticsEvent, words: &str) -> Value {
    let muscle = |m: &MuscleId| model.muscle(*m).name.clone();
    let list = |ms: &[MuscleId]| ms.iter().map(muscle).collect::<Vec<_>>();
    match e {
        PseudostaticsEvent::NegativeTension {
            muscle: m,
            start_time,
            start_q,
            end_time,
            end_q,
        } => json!({
            "kind": "negative_tension",
            "muscle": muscle(m),
            "start_time_s": json_num(*start_time),
            "start_coordinates": pose_json(model, start_q),
            "end_time_s": end_time.map(json_num),
            "end_coordinates": end_q.as_ref().map(|q| pose_json(model, q)),
            "message": words,
        }),
        PseudostaticsEvent::RoleSwitch {
            time,
            q,
            before,
            after,
        } => json!({
            "kind": "role_switch",
            "time_s": json_num(*time),
            "coordinates": pose_json(model, q),
            "agonists_before": list(before),
            "agonists_after": list(after),
            "message": words,
        }),
        PseudostaticsEvent::Singular { time, q } => json!({
            "kind": "singular",
            "time_s": json_num(*time),
            "coordinates": pose_json(model, q),
            "message": words,
        }),
        #[allow(unreachable_patterns)]
        other => json!({"kind": "other", "message": format!("{other:?}")}),
    }
}

/// The unlocked coordinates of a pose as `{NAME_deg: value}`.
fn pose_json(model: &Model, q: &[f64]) -> Value {
    let mut m = Map::new();
    for c in model.coordinates().iter().filter(|c| !c.locked) {
        if let Some(k) = c.q_index {
            m.insert(coordinates::key(c), json_num(to_user(c, q[k])));
        }
    }
    Value::Object(m)
}

/// An event in words, and its table row.
fn event_row(
    model: &Model,
    moving: CoordinateId,
    e: &PseudostaticsEvent,
    antagonist_tension: Option<f64>,
) -> (String, Vec<String>) {
    let muscle = |m: &MuscleId| model.muscle(*m).name.clone();
    let list = |ms: &[MuscleId]| {
        if ms.is_empty() {
            "none".to_string()
        } else {
            ms.iter().map(muscle).collect::<Vec<_>>().join(", ")
        }
    };
    let coord = model.coordinate(moving);
    let at = |t: f64, q: &[f64]| format!("t = {} s ({})", num(t, 2), pose_words(model, q));
    let show = |q: &[f64]| {
        coord
            .q_index
            .map_or("-".into(), |k| coordinates::show(coord, q[k]))
    };
    match e {
        PseudostaticsEvent::NegativeTension {
            muscle: m,
            start_time,
            start_q,
            end_time,
            end_q,
        } => {
            let until = match (end_time, end_q) {
                (Some(t), Some(q)) => format!("until {}", at(*t, q)),
                _ => "to the end of the motion".into(),
            };
            let words = format!(
                "{} would have to push (negative tension) from {} {until}: physically impossible",
                muscle(m),
                at(*start_time, start_q)
            );
            let row = vec![
                "negative tension".into(),
                muscle(m),
                num(*start_time, 2),
                show(start_q),
                end_time.map_or("end".into(), |t| num(t, 2)),
                end_q.as_ref().map_or("-".into(), |q| show(q)),
                words.clone(),
            ];
            (words, row)
        }
        PseudostaticsEvent::RoleSwitch {
            time,
            q,
            before,
            after,
        } => {
            let held = antagonist_tension
                .map(|p| format!(", the antagonist held at {} N", num(p, 1)))
                .unwrap_or_default();
            let words = format!(
                "roles switch at {}: agonist {} → {}{held}",
                at(*time, q),
                list(before),
                list(after)
            );
            let row = vec![
                "role switch".into(),
                format!("{} → {}", list(before), list(after)),
                num(*time, 2),
                show(q),
                num(*time, 2),
                show(q),
                words.clone(),
            ];
            (words, row)
        }
        PseudostaticsEvent::Singular { time, q } => {
            let words = format!(
                "singular pose at {}: a muscle's moment arm vanishes and the equations cannot be solved for it",
                at(*time, q)
            );
            let row = vec![
                "singular".into(),
                "-".into(),
                num(*time, 2),
                show(q),
                num(*time, 2),
                show(q),
                words.clone(),
            ];
            (words, row)
        }
        #[allow(unreachable_patterns)]
        other => {
            let words = format!("{other:?}");
            (words.clone(), vec!["other".into(), words])
        }
    }
}

/// One plotted quantity as a function of the sample index.
type ValueOf<'a> = Box<dyn Fn(usize) -> f64 + 'a>;

/// Statics along a motion: the CSV, the plots, and the events.
fn run_motion(
    args: &StaticsArgs,
    global: &GlobalArgs,
    problem: &Problem,
    spec: &TrajectorySpec,
    study: Option<&Study>,
) -> Result<()> {
    let model = &problem.model;
    if !args.set.is_empty() {
        bail!("--set fixes one pose; along a --trajectory the coordinates it does not drive stay at their defaults");
    }
    let (trajectory, moving) = coordinates::resolve_trajectory(model, spec, global)?;
    let samples = args.samples.unwrap_or(DEFAULT_SAMPLES) as usize;
    let h = history(problem, &trajectory, samples)?;
    let planar = model.is_planar();
    let first = moving[0];
    let first_coord = model.coordinate(first);
    let angle_label = format!(
        "{} ({})",
        first_coord.name,
        if unit(first_coord) == "deg" {
            "deg"
        } else {
            "m"
        }
    );
    let antagonist = match &problem.method {
        Some(MuscleForceMethod::Pretension { antagonist_tension }) => Some(*antagonist_tension),
        _ => None,
    };

    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("borelli-output"));
    fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create directory {}", dir.display()))?;
    let mut written: Vec<(PathBuf, String)> = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: String| -> Result<()> {
        let path = dir.join(name);
        write_atomic(&path, bytes)?;
        written.push((path, content));
        Ok(())
    };
    let title = format!("{}, {}", model.name(), problem.method_short());
    write(
        "statics.csv",
        &motion_csv(model, &h)?,
        match h.tensions {
            Some(_) => "time, coordinates, muscle tensions, joint reactions, issues".into(),
            None => "time, coordinates, joint torques, joint reactions".into(),
        },
    )?;
    let over = |values: &dyn Fn(usize) -> f64, x: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..h.time.len()).map(|i| (x(i), values(i))).collect()
    };
    let by_time = |i: usize| h.time[i];
    let by_angle = |i: usize| angle_of(model, first, &h.q[i]);
    let (kind, y_label, series_of): (&str, &str, Vec<(String, ValueOf<'_>)>) =
        match (&h.tensions, &h.torques) {
            (Some(t), _) => (
                "tensions",
                "tension (N)",
                model
                    .muscles()
                    .iter()
                    .enumerate()
                    .map(|(m, muscle)| {
                        let f: Box<dyn Fn(usize) -> f64> = Box::new(move |i| t[i][m]);
                        (muscle.name.clone(), f)
                    })
                    .collect(),
            ),
            (None, Some((free, t))) => (
                "torques",
                "torque (N·m or N)",
                free.iter()
                    .enumerate()
                    .map(|(k, c)| {
                        let f: Box<dyn Fn(usize) -> f64> = Box::new(move |i| t[i][k]);
                        (model.coordinate(*c).name.clone(), f)
                    })
                    .collect(),
            ),
            (None, None) => ("tensions", "", Vec::new()),
        };
    let plot_of = |x: &dyn Fn(usize) -> f64| -> Vec<Series> {
        series_of
            .iter()
            .map(|(label, f)| Series {
                label: label.clone(),
                points: over(f.as_ref(), x),
            })
            .collect()
    };
    let noun = if kind == "tensions" {
        "Muscle tensions"
    } else {
        "Joint torques"
    };
    write(
        &format!("{kind}.svg"),
        plot::render_svg(&LinePlot {
            title: format!("{noun} — {title}"),
            x_label: "time (s)".into(),
            y_label: y_label.into(),
            series: plot_of(&by_time),
            equal_aspect: false,
        })?
        .as_bytes(),
        format!("{} vs time", noun.to_lowercase()),
    )?;
    write(
        &format!("{kind}_vs_angle.svg"),
        plot::render_svg(&LinePlot {
            title: format!("{noun} — {title}"),
            x_label: angle_label.clone(),
            y_label: y_label.into(),
            series: plot_of(&by_angle),
            equal_aspect: false,
        })?
        .as_bytes(),
        format!("{} vs {}", noun.to_lowercase(), first_coord.name),
    )?;
    let mut reaction_series = Vec::new();
    for (k, j) in h.joints.iter().enumerate() {
        let name = &model.joints()[j.0].name;
        let force_comps: &[(usize, &str)] = if planar {
            &[(0, "Fx"), (1, "Fy")]
        } else {
            &[(0, "Fx"), (1, "Fy"), (2, "Fz")]
        };
        for (c, label) in force_comps {
            reaction_series.push(Series {
                label: format!("{name} {label}"),
                points: over(&|i| h.reactions[i][k].components()[*c], &by_time),
            });
        }
        reaction_series.push(Series {
            label: format!("{name} |F|"),
            points: over(&|i| h.reactions[i][k].force.norm(), &by_time),
        });
    }
    write(
        "reactions.svg",
        plot::render_svg(&LinePlot {
            title: format!("Joint reaction forces — {title}"),
            x_label: "time (s)".into(),
            y_label: "force, ground axes (N)".into(),
            series: reaction_series,
            equal_aspect: false,
        })?
        .as_bytes(),
        "joint reaction forces vs time (on the child from the parent, ground axes)".into(),
    )?;

    // Events, peaks and files, for stdout.
    let mut events_table = Table::new(
        "events",
        &[
            "event",
            "muscle",
            "from (s)",
            &format!("from {angle_label}"),
            "to (s)",
            &format!("to {angle_label}"),
            "description",
        ],
    );
    let mut events_json = Vec::new();
    for e in &h.events {
        let (words, row) = event_row(model, first, e, antagonist);
        events_json.push(event_json(model, e, &words));
        events_table.push(row);
    }
    // Capacity is a limit of the muscle, not a solver event: located to the sample.
    let mut over_capacity = 0;
    if let Some(t) = &h.tensions {
        for (m, muscle) in model.muscles().iter().enumerate() {
            let Some([_, cap]) = muscle_capacity(muscle, problem.contraction) else {
                continue;
            };
            let mut i = 0;
            while i < t.len() {
                if t[i][m] <= cap {
                    i += 1;
                    continue;
                }
                let start = i;
                while i + 1 < t.len() && t[i + 1][m] > cap {
                    i += 1;
                }
                let (a, b) = (start, i);
                let until = if b + 1 == t.len() {
                    "to the end of the motion".to_string()
                } else {
                    format!(
                        "until t = {} s ({})",
                        num(h.time[b], 2),
                        pose_words(model, &h.q[b])
                    )
                };
                let words = format!(
                    "{} pulls more than its {} capacity of {} N from t = {} s ({}) {until} (to the sample)",
                    muscle.name,
                    problem.contraction.name(),
                    num(cap, 1),
                    num(h.time[a], 2),
                    pose_words(model, &h.q[a]),
                );
                events_table.push(vec![
                    "above capacity".into(),
                    muscle.name.clone(),
                    num(h.time[a], 2),
                    num(by_angle(a), 1),
                    num(h.time[b], 2),
                    num(by_angle(b), 1),
                    words.clone(),
                ]);
                events_json.push(json!({
                    "kind": "above_capacity",
                    "muscle": muscle.name,
                    "capacity_n": json_num(cap),
                    "start_time_s": json_num(h.time[a]),
                    "start_coordinates": pose_json(model, &h.q[a]),
                    "end_time_s": json_num(h.time[b]),
                    "end_coordinates": pose_json(model, &h.q[b]),
                    "message": words,
                }));
                over_capacity += 1;
                i += 1;
            }
        }
    }
    if h.events.is_empty() && over_capacity == 0 {
        events_table.push(vec![
            "none".into(),
            "-".into(),
            "-".into(),
            "-".into(),
            "-".into(),
            "-".into(),
            if h.tensions.is_some() {
                "every muscle pulls over the whole motion and no pose is singular".into()
            } else {
                "joint torques have no events".into()
            },
        ]);
    }

    let mut peaks = Table::new(
        "peaks",
        &[
            "quantity",
            "min",
            "max",
            "unit",
            "at max (s)",
            &format!("at max {angle_label}"),
        ],
    );
    let mut peaks_json = Map::new();
    let mut peak = |label: String, unit: &str, values: Vec<f64>| {
        let (lo, hi, at) = range_and_peak(&values);
        peaks.push(vec![
            label.clone(),
            num(lo, 1),
            num(hi, 1),
            unit.into(),
            num(h.time[at], 2),
            num(by_angle(at), 1),
        ]);
        peaks_json.insert(
            label,
            json!({"min": json_num(lo), "max": json_num(hi), "unit": unit,
                   "time_of_max_s": json_num(h.time[at]), "coordinates_at_max": pose_json(model, &h.q[at])}),
        );
    };
    if let Some(t) = &h.tensions {
        for (m, muscle) in model.muscles().iter().enumerate() {
            peak(
                format!("{} tension", muscle.name),
                "N",
                t.iter().map(|r| r[m]).collect(),
            );
        }
    }
    if let Some((free, t)) = &h.torques {
        for (k, c) in free.iter().enumerate() {
            let coord = model.coordinate(*c);
            let u = if unit(coord) == "deg" { "N·m" } else { "N" };
            peak(
                format!("{} torque", coord.name),
                u,
                t.iter().map(|r| r[k]).collect(),
            );
        }
    }
    for (k, j) in h.joints.iter().enumerate() {
        peak(
            format!("{} reaction |F|", model.joints()[j.0].name),
            "N",
            h.reactions.iter().map(|r| r[k].force.norm()).collect(),
        );
    }

    let mut header = header_table(problem, &h.q[0]);
    header.rows.retain(|r| r[0] != "pose");
    header.rows.insert(
        1,
        vec![
            "motion".into(),
            format!(
                "{spec} ({} samples{})",
                h.time.len(),
                study.map_or(String::new(), |s| format!(", study {}", s.name))
            ),
        ],
    );
    let files = files_table(&dir, &written);
    let report = Report {
        json: motion_json(problem, spec, study, &h, events_json, peaks_json, &written),
        tables: vec![header, events_table, peaks, files],
    };
    report.print(global.format)
}

fn files_table(dir: &Path, written: &[(PathBuf, String)]) -> Table {
    let mut t = Table::new(
        format!("files written to {}", dir.display()),
        &["file", "content"],
    );
    for (path, content) in written {
        t.push(vec![path.display().to_string(), content.clone()]);
    }
    t
}

fn motion_json(
    problem: &Problem,
    spec: &TrajectorySpec,
    study: Option<&Study>,
    h: &History,
    events: Vec<Value>,
    peaks: Map<String, Value>,
    written: &[(PathBuf, String)],
) -> Value {
    let model = &problem.model;
    let mut coords = Map::new();
    for c in model.coordinates() {
        if let Some(k) = c.q_index {
            coords.insert(
                coordinates::key(c),
                json!(h
                    .q
                    .iter()
                    .map(|q| json_num(to_user(c, q[k])))
                    .collect::<Vec<_>>()),
            );
        }
    }
    let mut series = Map::new();
    series.insert(
        "time_s".into(),
        json!(h.time.iter().map(|t| json_num(*t)).collect::<Vec<_>>()),
    );
    series.insert("coordinates".into(), Value::Object(coords));
    if let Some(t) = &h.tensions {
        let mut m = Map::new();
        for (k, muscle) in model.muscles().iter().enumerate() {
            m.insert(
                muscle.name.clone(),
                json!(t.iter().map(|r| json_num(r[k])).collect::<Vec<_>>()),
            );
        }
        series.insert("tensions_n".into(), Value::Object(m));
        series.insert("issues".into(), json!(h.issues));
    }
    if let Some((free, t)) = &h.torques {
        let mut m = Map::new();
        for (k, c) in free.iter().enumerate() {
            m.insert(
                model.coordinate(*c).name.clone(),
                json!(t.iter().map(|r| json_num(r[k])).collect::<Vec<_>>()),
            );
        }
        series.insert("torques".into(), Value::Object(m));
    }
    let mut reactions = Map::new();
    for (k, j) in h.joints.iter().enumerate() {
        reactions.insert(
            model.joints()[j.0].name.clone(),
            json!({
                "force_n": h.reactions.iter().map(|r| json_vec3(&r[k].force)).collect::<Vec<_>>(),
                "moment_nm": h.reactions.iter().map(|r| json_vec3(&r[k].moment)).collect::<Vec<_>>(),
            }),
        );
    }
    series.insert("reactions".into(), Value::Object(reactions));
    json!({
        "model": model.name(),
        "study": study.map(|s| s.name),
        "method": problem.method_json(),
        "contraction": problem.contraction.name(),
        "gravity": problem.options.gravity,
        "loads": problem.loads_json(),
        "trajectory": spec.to_string(),
        "samples": h.time.len(),
        "events": events,
        "peaks": Value::Object(peaks),
        "series": Value::Object(series),
        "sign_convention": SIGN_CONVENTION,
        "files": written.iter().map(|(p, c)| json!({"path": p.display().to_string(), "content": c})).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loads_parse_two_or_three_components() {
        assert_eq!(
            parse_load("hand_tip=0,-22.24"),
            Ok(("hand_tip".into(), [0.0, -22.24, 0.0]))
        );
        assert_eq!(
            parse_load("hand_tip=1,2,3"),
            Ok(("hand_tip".into(), [1.0, 2.0, 3.0]))
        );
        assert!(parse_load("hand_tip=1").unwrap_err().contains("hand_tip=1"));
        assert!(parse_load("hand_tip=1,x").unwrap_err().contains("'x'"));
        assert!(parse_load("=1,2").is_err());
    }
}
