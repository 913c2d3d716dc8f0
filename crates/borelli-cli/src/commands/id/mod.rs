//! `borelli id`: inverse dynamics (NotesBook §6.2). The joint torques and every joint's reaction that
//! produce a motion (q, q̇, q̈) under gravity and loads, by recursive Newton–Euler; with --method, the
//! muscle tensions and structural reactions instead, the d'Alembert inertial loads added to the
//! statics equilibrium equations. In one state or along a trajectory.

mod trial;

use std::fs;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use borelli_core::dynamics::{dynamic_muscle_forces, joint_wrench, rnea};
use borelli_core::kinematics::forward_kinematics;
use borelli_core::loads::{ExternalLoad, Wrench};
use borelli_core::model::{Coordinate, Data, JointId, Model, MuscleId};
use borelli_core::motion::TrajectorySpec;
use borelli_core::spatial::Vec3;
use borelli_core::statics::{
    ContractionType, EquilibriumOptions, MuscleForceMethod, MuscleForceSolution, StaticsIssue,
};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use crate::c3d_arg::C3dArgs;
use crate::coordinates::{self, from_user, to_user, unit};
use crate::model_arg::{names, ModelArgs};
use crate::output::{csv_bytes, json_num, num, write_atomic, GlobalArgs, Report, Table};
use crate::output::{json_vec3, range_and_peak, wrench_cells, wrench_headers};
use crate::parse::{parse_load, parse_trajectory};
use crate::plot::{self, LinePlot, Series};

/// Inverse dynamics: the joint torques and joint reactions that produce a motion (NotesBook §6.2).
///
/// The state is given by --set (angle, deg), --speed (deg/s) and --acceleration (deg/s²); metres,
/// m/s and m/s² for translations. Coordinates not named are at their default value, at rest.
/// Torques are the generalized forces an actuator at each joint supplies, reactions the force and
/// moment each joint applies to the segments it carries, ground axes, about the joint centre.
///
/// With --method the muscles replace the actuators: the inertial loads −(I a + v × I v) join
/// gravity and the loads in the statics equilibrium equations, solved by single (--muscle), pinv,
/// nnls, pretension (--antagonist-tension) or static-opt (--exponent); the reactions are then the
/// joint structure's (the NotesBook's F_E).
///
/// Along --trajectory KIND:COORD=FROM..TO:DURATION the same at every sample, written as id.csv and
/// plots of torques (or tensions) and reactions against time.
///
/// For a measured trial, --setup runs OpenSim's InverseDynamicsTool setup, or an .osim MODEL with
/// --coordinates, --external-loads and --lowpass: the residual generalized forces at every frame,
/// written as OpenSim's .sto, with a summary of the largest |τ| per coordinate.
#[derive(Debug, Args)]
#[command(mut_arg("model", |a| a.default_value("notesbook-elbow")))]
#[command(after_help = "Examples:
  borelli id notesbook-elbow --set elbow_flexion=31 --speed elbow_flexion=361.5 --acceleration elbow_flexion=3192 --load hand_tip=0,-22.24
  borelli id notesbook-elbow --set elbow_flexion=31 --speed elbow_flexion=361.5 --acceleration elbow_flexion=3192 --load hand_tip=0,-22.24 --method single --muscle biceps
  borelli id --trajectory cycloidal:elbow_flexion=10..145:0.5s --load hand_tip=0,-22.24 --method pretension --antagonist-tension 80
  borelli id two-link-arm --set shoulder_flexion=30 --acceleration elbow_flexion=100 --format json
  borelli id --setup subject01_Setup_InverseDynamics.xml --coordinates OutputReference/subject01_walk1_ik.mot
  borelli id subject01_simbody.osim --coordinates walk1_ik.mot --external-loads subject01_walk1_grf.xml --lowpass 6 --output id.sto")]
pub struct IdArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Set a coordinate: COORD=VALUE in degrees (metres for translations); repeat for more.
    #[arg(long = "set", value_name = "COORD=DEG", value_parser = coordinates::parse_set)]
    pub set: Vec<(String, f64)>,
    /// A coordinate's speed: COORD=VALUE in deg/s (m/s for translations); repeat for more.
    #[arg(long = "speed", value_name = "COORD=DEG/S", value_parser = coordinates::parse_set, allow_hyphen_values = true)]
    pub speed: Vec<(String, f64)>,
    /// A coordinate's acceleration: COORD=VALUE in deg/s² (m/s² for translations); repeat for more.
    #[arg(long = "acceleration", value_name = "COORD=DEG/S²", value_parser = coordinates::parse_set, allow_hyphen_values = true)]
    pub acceleration: Vec<(String, f64)>,
    /// An external force at a point of the model, ground axes: POINT=FX,FY[,FZ] in N; repeat for more.
    #[arg(long = "load", value_name = "POINT=FX,FY[,FZ]", value_parser = parse_load, allow_hyphen_values = true)]
    pub loads: Vec<(String, [f64; 3])>,
    /// How the muscles share the load [default: joint torques, no muscles].
    #[arg(long, value_enum, value_name = "METHOD")]
    pub method: Option<IdMethod>,
    /// single: the muscle that pulls.
    #[arg(long, value_name = "NAME")]
    pub muscle: Option<String>,
    /// pretension: tension every antagonist holds, N.
    #[arg(long, value_name = "N")]
    pub antagonist_tension: Option<f64>,
    /// static-opt: the exponent p of Σ (t/Fmax)^p, p ≥ 1 [default: 2].
    #[arg(long, value_name = "P")]
    pub exponent: Option<f64>,
    /// Along a motion: KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION, KIND one of cycloidal,
    /// linear, quintic (degrees, metres, seconds).
    #[arg(long, value_name = "SPEC", value_parser = parse_trajectory)]
    pub trajectory: Option<TrajectorySpec>,
    /// Samples of the motion, first and last included [default: 101].
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: Option<u32>,
    /// Directory the files are written into (created if missing) [default: borelli-output along a
    /// motion; in one state nothing is written unless given, then id.json]. For a measured trial
    /// (--setup, --coordinates): the .sto file of generalized forces [default: the setup's
    /// results_directory/output_gen_force_file; without --setup nothing is written].
    #[arg(long, short, value_name = "DIR|FILE.sto")]
    pub output: Option<PathBuf>,
    /// Run an OpenSim InverseDynamicsTool setup (.xml) as OpenSim 4 does: its model, coordinates,
    /// external loads, low-pass cutoff and time range, paths relative to the setup file.
    #[arg(long, value_name = "SETUP.xml", conflicts_with_all = STATE_FLAGS)]
    pub setup: Option<PathBuf>,
    /// A measured trial's coordinates (.mot, IK output), with an .osim MODEL or replacing the
    /// setup's coordinates_file.
    #[arg(long, value_name = "FILE.mot", conflicts_with_all = STATE_FLAGS)]
    pub coordinates: Option<PathBuf>,
    /// With --coordinates and an .osim MODEL: the ExternalLoads XML (ground reaction forces; its
    /// datafile a .mot or a .c3d, see --c3d-axes).
    #[arg(
        long,
        value_name = "FILE.xml",
        requires = "coordinates",
        conflicts_with = "setup"
    )]
    pub external_loads: Option<PathBuf>,
    /// With --coordinates and an .osim MODEL: low-pass cutoff for the coordinates, Hz (OpenSim's
    /// padded, zero-phase third-order Butterworth filter) [default: not filtered].
    #[arg(
        long,
        value_name = "HZ",
        requires = "coordinates",
        conflicts_with = "setup"
    )]
    pub lowpass: Option<f64>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

/// The flags of one state or a synthetic motion, which a measured trial does not take.
const STATE_FLAGS: [&str; 9] = [
    "set",
    "speed",
    "acceleration",
    "loads",
    "method",
    "muscle",
    "antagonist_tension",
    "exponent",
    "trajectory",
];

/// The muscle-force methods (NotesBook §6.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IdMethod {
    /// One muscle (--muscle) pulls; the others are slack.
    Single,
    /// Minimum norm of tensions and reactions; muscles may push.
    Pinv,
    /// Non-negative least squares on the tensions.
    Nnls,
    /// Antagonists at --antagonist-tension, agonists solved.
    Pretension,
    /// Minimum Σ (t/Fmax)^p within 0 ≤ t ≤ Fmax (--exponent, default 2).
    #[value(name = "static-opt")]
    StaticOpt,
}

/// The loads the flags name, in ground axes at points of the model.
pub(crate) fn resolve_loads(
    model: &Model,
    specs: &[(String, [f64; 3])],
) -> Result<Vec<ExternalLoad>> {
    specs
        .iter()
        .map(|(point, [fx, fy, fz])| {
            ExternalLoad::at_point(model, point, Vec3::new(*fx, *fy, *fz))
                .with_context(|| format!("--load {point}={fx},{fy},{fz}"))
        })
        .collect()
}

/// Writes `COORD=VALUE` speeds or accelerations (user units per s or s²) into `out` (len nv).
pub(crate) fn apply_rates(
    model: &Model,
    out: &mut [f64],
    rates: &[(String, f64)],
    flag: &str,
    global: &GlobalArgs,
) -> Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    for (name, value) in rates {
        if seen.contains(&name.as_str()) {
            bail!("{flag}: coordinate '{name}' is given more than once");
        }
        seen.push(name);
        let id =
            coordinates::find(model, name).with_context(|| format!("{flag} {name}={value}"))?;
        let c = model.coordinate(id);
        if c.locked {
            global.note(format!(
                "{name} is locked in model '{}'; {flag} {name}={value} is ignored there",
                model.name()
            ));
        }
        out[c.v_index] = from_user(c, *value);
    }
    Ok(())
}

fn method(model: &Model, args: &IdArgs) -> Result<Option<MuscleForceMethod>> {
    let m = args.method;
    if args.muscle.is_some() && m != Some(IdMethod::Single) {
        bail!("--muscle applies to --method single only");
    }
    if args.antagonist_tension.is_some() && m != Some(IdMethod::Pretension) {
        bail!("--antagonist-tension applies to --method pretension only");
    }
    if args.exponent.is_some() && m != Some(IdMethod::StaticOpt) {
        bail!("--exponent applies to --method static-opt only");
    }
    let Some(m) = m else { return Ok(None) };
    let muscles = names(model.muscles().iter().map(|m| m.name.as_str()));
    if model.muscles().is_empty() {
        bail!(
            "model '{}' has no muscles; leave out --method for the joint torques",
            model.name()
        );
    }
    Ok(Some(match m {
        IdMethod::Single => {
            let Some(name) = &args.muscle else {
                bail!(
                    "--method single needs --muscle NAME; the muscles of model '{}' are: {muscles}",
                    model.name()
                );
            };
            let Some(muscle) = model.muscle_id(name) else {
                bail!(
                    "model '{}' has no muscle named '{name}'; its muscles are: {muscles}",
                    model.name()
                );
            };
            MuscleForceMethod::Single { muscle }
        }
        IdMethod::Pinv => MuscleForceMethod::Pseudoinverse,
        IdMethod::Nnls => MuscleForceMethod::Nnls,
        IdMethod::Pretension => {
            let Some(p) = args.antagonist_tension else {
                bail!("--method pretension needs --antagonist-tension N (the NotesBook uses 80 N for the male arm, 60 N for the female)");
            };
            if !(p.is_finite() && p >= 0.0) {
                bail!("--antagonist-tension {p} must be a non-negative number of newtons");
            }
            MuscleForceMethod::Pretension {
                antagonist_tension: p,
            }
        }
        IdMethod::StaticOpt => {
            let p = args.exponent.unwrap_or(2.0);
            if !(p.is_finite() && p >= 1.0) {
                bail!("--exponent {p} must be a number of at least 1");
            }
            MuscleForceMethod::StaticOptimization { exponent: p }
        }
    }))
}

fn method_json(model: &Model, m: &Option<MuscleForceMethod>) -> Value {
    match m {
        None => json!({"name": "torques"}),
        Some(m @ MuscleForceMethod::Single { muscle }) => {
            json!({"name": m.name(), "muscle": model.muscle(*muscle).name})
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

/// What inverse dynamics gives in one state.
struct Solved {
    /// Generalized forces, len nv.
    tau: Vec<f64>,
    /// Every joint's wrench on the subtree it carries (actuators included), from RNEA.
    wrenches: Vec<(JointId, Vec3, Wrench)>,
    /// The muscle solution, with a method.
    muscles: Option<MuscleForceSolution>,
}

fn solve(
    model: &Model,
    data: &mut Data,
    (q, v, a): (&[f64], &[f64], &[f64]),
    loads: &[ExternalLoad],
    method: &Option<MuscleForceMethod>,
) -> Result<Solved> {
    let tau = rnea(model, data, q, v, a, loads)?.to_vec();
    let joint_wrenches: Vec<Wrench> = (0..model.joints().len())
        .map(|j| joint_wrench(model, data, JointId(j)))
        .collect();
    // RNEA works in body frames: place the bodies for the joint centres.
    forward_kinematics(model, data, q)?;
    let wrenches = joint_wrenches
        .into_iter()
        .enumerate()
        .map(|(j, w)| {
            let joint = &model.joints()[j];
            let centre = data
                .body_pose(joint.child)
                .transform_point(&joint.child_offset.translation);
            (JointId(j), centre, w)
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
            ContractionType::Isometric,
        )?),
        None => None,
    };
    Ok(Solved {
        tau,
        wrenches,
        muscles,
    })
}

fn torque_unit(c: &Coordinate) -> &'static str {
    if unit(c) == "deg" {
        "N·m"
    } else {
        "N"
    }
}

fn issue_words(model: &Model, issue: &StaticsIssue) -> String {
    match issue {
        StaticsIssue::NegativeTension { muscle, tension } => format!(
            "{} would have to push ({} N): physically impossible",
            model.muscle(*muscle).name,
            num(*tension, 1)
        ),
        StaticsIssue::AboveCapacity {
            muscle,
            tension,
            capacity,
        } => format!(
            "{} pulls {} N, above its capacity of {} N",
            model.muscle(*muscle).name,
            num(*tension, 1),
            num(*capacity, 1)
        ),
        StaticsIssue::Singular {
            smallest_singular_value,
        } => format!(
            "singular state: a muscle's moment arm vanishes (smallest singular value {smallest_singular_value:.2e})"
        ),
        StaticsIssue::Unmet { equation, residual } => format!(
            "the equation {equation} cannot be met by the chosen muscles ({} left unbalanced)",
            num(*residual, 3)
        ),
        StaticsIssue::NoRoleAssignment => {
            "no choice of agonists keeps every muscle at or above the pre-tension".into()
        }
        #[allow(unreachable_patterns)]
        other => format!("{other:?}"),
    }
}

const REACTION_CONVENTION: &str = "reactions: force and moment each joint applies to the segments it carries, ground axes, moment about the joint centre";

pub fn run(args: &IdArgs, global: &GlobalArgs) -> Result<()> {
    if args.setup.is_some() || args.coordinates.is_some() {
        if args.samples.is_some() {
            bail!("--samples applies to a motion (--trajectory) only");
        }
        return trial::run(args, global);
    }
    let model = args.model.load()?;
    let loads = resolve_loads(&model, &args.loads)?;
    let method = method(&model, args)?;
    match &args.trajectory {
        Some(spec) => run_motion(args, global, &model, &loads, &method, spec),
        None => {
            if args.samples.is_some() {
                bail!("--samples applies to a motion (--trajectory) only");
            }
            run_state(args, global, &model, &loads, &method)
        }
    }
}

fn run_state(
    args: &IdArgs,
    global: &GlobalArgs,
    model: &Model,
    loads: &[ExternalLoad],
    method: &Option<MuscleForceMethod>,
) -> Result<()> {
    let mut q = model.default_configuration();
    for w in coordinates::apply(model, &mut q, &args.set)? {
        global.note(w);
    }
    let (mut v, mut a) = (vec![0.0; model.nv()], vec![0.0; model.nv()]);
    apply_rates(model, &mut v, &args.speed, "--speed", global)?;
    apply_rates(model, &mut a, &args.acceleration, "--acceleration", global)?;
    for c in model.coordinates().iter().filter(|c| c.locked) {
        v[c.v_index] = 0.0;
        a[c.v_index] = 0.0;
    }
    let mut data = Data::new(model);
    let s = solve(model, &mut data, (&q, &v, &a), loads, method)?;
    let planar = model.is_planar();

    let mut state = Table::new(
        format!("inverse dynamics of {}", model.name()),
        &[
            "coordinate",
            "value",
            "speed",
            "acceleration",
            "unit",
            "note",
        ],
    );
    let mut coords_json = Map::new();
    for c in model.coordinates() {
        let k = c.v_index;
        let value = c.q_index.map_or(f64::NAN, |i| to_user(c, q[i]));
        let u = unit(c);
        state.push(vec![
            c.name.clone(),
            num(value, 2),
            num(to_user(c, v[k]), 2),
            num(to_user(c, a[k]), 2),
            format!("{u}, {u}/s, {u}/s²"),
            if c.locked {
                "locked".into()
            } else {
                String::new()
            },
        ]);
        coords_json.insert(
            c.name.clone(),
            json!({
                format!("value_{u}"): json_num(value),
                format!("speed_{u}_s"): json_num(to_user(c, v[k])),
                format!("acceleration_{u}_s2"): json_num(to_user(c, a[k])),
                "locked": c.locked,
            }),
        );
    }
    let mut torques = Table::new("joint torques", &["coordinate", "torque", "unit", "note"]);
    let mut torques_json = Map::new();
    for c in model.coordinates() {
        torques.push(vec![
            c.name.clone(),
            num(s.tau[c.v_index], 3),
            torque_unit(c).into(),
            if c.locked {
                "locked: held by the joint".into()
            } else {
                String::new()
            },
        ]);
        torques_json.insert(c.name.clone(), json_num(s.tau[c.v_index]));
    }
    let mut headers = vec!["joint".to_string()];
    headers.extend(wrench_headers(planar));
    headers.push("|F| (N)".into());
    let reaction_rows = |title: &str, rows: &mut dyn Iterator<Item = (String, Wrench)>| {
        let mut t = Table::with_headers(title.to_string(), headers.clone());
        for (name, w) in rows {
            let mut row = vec![name];
            row.extend(wrench_cells(planar, &w));
            row.push(num(w.force.norm(), 1));
            t.push(row);
        }
        t.notes.push(REACTION_CONVENTION.into());
        t
    };
    let wrench_json = |centre: &Vec3, w: &Wrench| json!({"centre_m": json_vec3(centre), "force_n": json_vec3(&w.force), "moment_nm": json_vec3(&w.moment)});
    let mut wrenches_json = Map::new();
    for (j, centre, w) in &s.wrenches {
        wrenches_json.insert(model.joints()[j.0].name.clone(), wrench_json(centre, w));
    }
    let mut tables = vec![state, torques];
    let mut json = json!({
        "model": model.name(),
        "method": method_json(model, method),
        "gravity_m_s2": json_vec3(&model.gravity()),
        "loads": loads.iter().map(|l| json!({"label": l.label, "force_n": json_vec3(&l.force)})).collect::<Vec<_>>(),
        "coordinates": Value::Object(coords_json),
        "torques": Value::Object(torques_json),
        "joint_wrenches": Value::Object(wrenches_json.clone()),
        "sign_convention": REACTION_CONVENTION,
    });
    match &s.muscles {
        None => {
            tables.push(reaction_rows(
                "joint reactions (the joint's actuator torque included in the moment)",
                &mut s
                    .wrenches
                    .iter()
                    .map(|(j, _, w)| (model.joints()[j.0].name.clone(), *w)),
            ));
            json["reactions"] = Value::Object(wrenches_json);
        }
        Some(sol) => {
            let mut tensions = Table::new("muscle tensions", &["muscle", "tension (N)", "note"]);
            let mut tensions_json = Map::new();
            for (m, muscle) in model.muscles().iter().enumerate() {
                let t = sol.tensions[m];
                let pushes = sol.issues.iter().any(|i| {
                    matches!(i, StaticsIssue::NegativeTension { muscle, .. } if *muscle == MuscleId(m))
                });
                tensions.push(vec![
                    muscle.name.clone(),
                    num(t, 1),
                    if pushes {
                        "pushes: physically impossible".into()
                    } else {
                        String::new()
                    },
                ]);
                tensions_json.insert(muscle.name.clone(), json_num(t));
            }
            tables.push(tensions);
            let mut reactions_json = Map::new();
            for r in &sol.reactions {
                reactions_json.insert(
                    model.joints()[r.joint.0].name.clone(),
                    wrench_json(&r.centre, &r.reaction),
                );
            }
            tables.push(reaction_rows(
                "joint reactions (the joint structure's, with the muscles pulling)",
                &mut sol
                    .reactions
                    .iter()
                    .map(|r| (model.joints()[r.joint.0].name.clone(), r.reaction)),
            ));
            let issues: Vec<String> = sol.issues.iter().map(|i| issue_words(model, i)).collect();
            let mut issues_table = Table::new("issues", &["issue"]);
            for i in &issues {
                issues_table.push(vec![i.clone()]);
            }
            if issues.is_empty() {
                issues_table.push(vec![
                    "none: every tension pulls and every equation is met".into()
                ]);
            }
            tables.push(issues_table);
            json["tensions_n"] = Value::Object(tensions_json);
            json["reactions"] = Value::Object(reactions_json);
            json["agonists"] = json!(sol
                .agonists
                .iter()
                .map(|m| model.muscle(*m).name.clone())
                .collect::<Vec<_>>());
            json["residual"] = json_num(sol.residual);
            json["physical"] = json!(sol.is_physical());
            json["issues"] = json!(issues);
        }
    }
    let report = Report { json, tables };
    if let Some(dir) = &args.output {
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create directory {}", dir.display()))?;
        let path = dir.join("id.json");
        let mut bytes = serde_json::to_vec_pretty(&report.json)?;
        bytes.push(b'\n');
        write_atomic(&path, &bytes)?;
        global.note(format!("wrote {}", path.display()));
    }
    report.print(global.format)
}

/// The NotesBook's §6.2 plots are smooth at this many samples.
const DEFAULT_SAMPLES: u32 = 101;

fn run_motion(
    args: &IdArgs,
    global: &GlobalArgs,
    model: &Model,
    loads: &[ExternalLoad],
    method: &Option<MuscleForceMethod>,
    spec: &TrajectorySpec,
) -> Result<()> {
    if !(args.set.is_empty() && args.speed.is_empty() && args.acceleration.is_empty()) {
        bail!("--set, --speed and --acceleration give one state; along a --trajectory the coordinates it does not drive stay at their defaults, at rest");
    }
    let (trajectory, _) = coordinates::resolve_trajectory(model, spec, global)?;
    let samples = trajectory.sample(args.samples.unwrap_or(DEFAULT_SAMPLES) as usize)?;
    let mut data = Data::new(model);
    let mut solved = Vec::with_capacity(samples.times.len());
    for i in 0..samples.times.len() {
        let s = solve(
            model,
            &mut data,
            (&samples.q[i], &samples.v[i], &samples.a[i]),
            loads,
            method,
        )
        .with_context(|| format!("at t = {} s", num(samples.times[i], 4)))?;
        solved.push(s);
    }
    let planar = model.is_planar();
    // The reactions shown: the structure's with muscles, the joint wrench without.
    let reaction = |s: &Solved, j: usize| -> Wrench {
        match &s.muscles {
            Some(sol) => sol.reactions[j].reaction,
            None => s.wrenches[j].2,
        }
    };
    let free: Vec<&Coordinate> = model.coordinates().iter().filter(|c| !c.locked).collect();
    let shown: Vec<&Coordinate> = model
        .coordinates()
        .iter()
        .filter(|c| c.q_index.is_some())
        .collect();

    // CSV.
    let mut headers = vec!["time_s".to_string()];
    for c in &shown {
        let u = unit(c);
        headers.push(coordinates::key(c));
        headers.push(format!("{}_speed_{u}_s", c.name));
        headers.push(format!("{}_acceleration_{u}_s2", c.name));
    }
    for c in model.coordinates() {
        let u = if unit(c) == "deg" { "nm" } else { "n" };
        headers.push(format!("{}_torque_{u}", c.name));
    }
    if method.is_some() {
        headers.extend(
            model
                .muscles()
                .iter()
                .map(|m| format!("{}_tension_n", m.name)),
        );
    }
    let comps: &[(usize, &str, &str)] = if planar {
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
    };
    for j in model.joints() {
        for (_, comp, u) in comps {
            headers.push(format!("{}_reaction_{comp}_{u}", j.name));
        }
        headers.push(format!("{}_reaction_force_n", j.name));
    }
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.6}")
        } else {
            String::new()
        }
    };
    let rows: Vec<Vec<String>> = (0..samples.times.len())
        .map(|i| {
            let s = &solved[i];
            let mut row = vec![f(samples.times[i])];
            for c in &shown {
                let k = c.v_index;
                row.push(f(c
                    .q_index
                    .map_or(f64::NAN, |qi| to_user(c, samples.q[i][qi]))));
                row.push(f(to_user(c, samples.v[i][k])));
                row.push(f(to_user(c, samples.a[i][k])));
            }
            row.extend(s.tau.iter().map(|t| f(*t)));
            if let Some(sol) = &s.muscles {
                row.extend(sol.tensions.iter().map(|t| f(*t)));
            }
            for j in 0..model.joints().len() {
                let w = reaction(s, j);
                let c = w.components();
                row.extend(comps.iter().map(|(k, _, _)| f(c[*k])));
                row.push(f(w.force.norm()));
            }
            row
        })
        .collect();

    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("borelli-output"));
    fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create directory {}", dir.display()))?;
    let mut written: Vec<(PathBuf, String)> = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: &str| -> Result<()> {
        let path = dir.join(name);
        write_atomic(&path, bytes)?;
        written.push((path, content.to_string()));
        Ok(())
    };
    write(
        "id.csv",
        &csv_bytes(&headers, &rows)?,
        "time, coordinates, speeds, accelerations, joint torques, muscle tensions, joint reactions",
    )?;
    let time = &samples.times;
    let series = |label: String, value: &dyn Fn(usize) -> f64| Series {
        label,
        points: (0..time.len()).map(|i| (time[i], value(i))).collect(),
    };
    let title = format!("{}, {spec}", model.name());
    write(
        "torques.svg",
        plot::render_svg(&LinePlot {
            title: format!("Joint torques — {title}"),
            x_label: "time (s)".into(),
            y_label: "torque (N·m or N)".into(),
            series: free
                .iter()
                .map(|c| series(c.name.clone(), &|i| solved[i].tau[c.v_index]))
                .collect(),
            equal_aspect: false,
        })?
        .as_bytes(),
        "joint torques vs time",
    )?;
    if method.is_some() {
        write(
            "tensions.svg",
            plot::render_svg(&LinePlot {
                title: format!("Muscle tensions — {title}"),
                x_label: "time (s)".into(),
                y_label: "tension (N)".into(),
                series: model
                    .muscles()
                    .iter()
                    .enumerate()
                    .map(|(m, muscle)| {
                        series(muscle.name.clone(), &|i| {
                            solved[i]
                                .muscles
                                .as_ref()
                                .map_or(f64::NAN, |s| s.tensions[m])
                        })
                    })
                    .collect(),
                equal_aspect: false,
            })?
            .as_bytes(),
            "muscle tensions vs time",
        )?;
    }
    // Reactions of the joints that move (a locked joint's is the same story told again).
    let moving: Vec<usize> = (0..model.joints().len())
        .filter(|&j| {
            model.joints()[j]
                .v_range()
                .any(|k| !model.coordinates()[k].locked)
        })
        .collect();
    let mut reaction_series = Vec::new();
    for &j in &moving {
        let name = &model.joints()[j].name;
        let n = if planar { 2 } else { 3 };
        for (c, label) in ["Fx", "Fy", "Fz"].iter().enumerate().take(n) {
            reaction_series.push(series(format!("{name} {label}"), &|i| {
                reaction(&solved[i], j).force[c]
            }));
        }
        reaction_series.push(series(format!("{name} |F|"), &|i| {
            reaction(&solved[i], j).force.norm()
        }));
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
        "joint reaction forces vs time",
    )?;

    // Peaks for stdout.
    let mut peaks = Table::new("peaks", &["quantity", "min", "max", "unit", "at max (s)"]);
    let mut peaks_json = Map::new();
    let mut peak = |label: String, unit: &str, values: Vec<f64>| {
        let (lo, hi, at) = range_and_peak(&values);
        peaks.push(vec![
            label.clone(),
            num(lo, 2),
            num(hi, 2),
            unit.into(),
            num(time[at], 3),
        ]);
        peaks_json.insert(
            label,
            json!({"min": json_num(lo), "max": json_num(hi), "unit": unit, "time_of_max_s": json_num(time[at])}),
        );
    };
    for c in &free {
        peak(
            format!("{} torque", c.name),
            torque_unit(c),
            solved.iter().map(|s| s.tau[c.v_index]).collect(),
        );
    }
    if method.is_some() {
        for (m, muscle) in model.muscles().iter().enumerate() {
            peak(
                format!("{} tension", muscle.name),
                "N",
                solved
                    .iter()
                    .map(|s| s.muscles.as_ref().map_or(f64::NAN, |x| x.tensions[m]))
                    .collect(),
            );
        }
    }
    for &j in &moving {
        peak(
            format!("{} reaction |F|", model.joints()[j].name),
            "N",
            solved.iter().map(|s| reaction(s, j).force.norm()).collect(),
        );
    }
    let pushing: usize = solved
        .iter()
        .filter(|s| {
            s.muscles.as_ref().is_some_and(|m| {
                m.issues
                    .iter()
                    .any(|i| matches!(i, StaticsIssue::NegativeTension { .. }))
            })
        })
        .count();
    if pushing > 0 {
        peaks.notes.push(format!(
            "{pushing} of {} samples need a muscle to push: physically impossible with this method",
            time.len()
        ));
    }

    let mut series_json = Map::new();
    series_json.insert(
        "time_s".into(),
        json!(time.iter().map(|t| json_num(*t)).collect::<Vec<_>>()),
    );
    let mut torques_json = Map::new();
    for c in model.coordinates() {
        torques_json.insert(
            c.name.clone(),
            json!(solved
                .iter()
                .map(|s| json_num(s.tau[c.v_index]))
                .collect::<Vec<_>>()),
        );
    }
    series_json.insert("torques".into(), Value::Object(torques_json));
    if method.is_some() {
        let mut t = Map::new();
        for (m, muscle) in model.muscles().iter().enumerate() {
            t.insert(
                muscle.name.clone(),
                json!(solved
                    .iter()
                    .map(|s| s
                        .muscles
                        .as_ref()
                        .map_or(Value::Null, |x| json_num(x.tensions[m])))
                    .collect::<Vec<_>>()),
            );
        }
        series_json.insert("tensions_n".into(), Value::Object(t));
    }
    let mut reactions_json = Map::new();
    for (j, joint) in model.joints().iter().enumerate() {
        reactions_json.insert(
            joint.name.clone(),
            json!({
                "force_n": solved.iter().map(|s| json_vec3(&reaction(s, j).force)).collect::<Vec<_>>(),
                "moment_nm": solved.iter().map(|s| json_vec3(&reaction(s, j).moment)).collect::<Vec<_>>(),
            }),
        );
    }
    series_json.insert("reactions".into(), Value::Object(reactions_json));
    let mut header =
        Table::with_headers(format!("inverse dynamics of {}", model.name()), Vec::new());
    header.push(vec![
        "motion".into(),
        format!("{spec} ({} samples)", time.len()),
    ]);
    header.push(vec![
        "method".into(),
        method
            .as_ref()
            .map_or("joint torques (no muscles)".to_string(), |m| {
                m.name().to_string()
            }),
    ]);
    let mut files = Table::new(
        format!("files written to {}", dir.display()),
        &["file", "content"],
    );
    for (p, c) in &written {
        files.push(vec![p.display().to_string(), c.clone()]);
    }
    let json = json!({
        "model": model.name(),
        "method": method_json(model, method),
        "trajectory": spec.to_string(),
        "samples": time.len(),
        "peaks": Value::Object(peaks_json),
        "series": Value::Object(series_json),
        "sign_convention": REACTION_CONVENTION,
        "files": written.iter().map(|(p, c)| json!({"path": p.display().to_string(), "content": c})).collect::<Vec<_>>(),
    });
    Report {
        json,
        tables: vec![header, peaks, files],
    }
    .print(global.format)
}
