//! `borelli ik`: inverse pose kinematics: every closed-form branch of a planar 2R/3R chain, or the
//! numerical (Levenberg–Marquardt) solution for any model (NotesBook §4.2.2); and marker trials
//! (`.trc` or `.c3d`) solved frame by frame as OpenSim's IK tool solves them, from its setup file
//! or flags.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use borelli_core::kinematics::inverse::{
    inverse_kinematics, planar_ik, IkSettings, IkStatus, IkTarget, IkWorkspace, PlanarIkResult,
    PlanarTarget,
};
use borelli_core::kinematics::KinematicsError;
use borelli_core::model::{BodyId, Data, Model, PointId, RangeViolation};
use borelli_core::spatial::Vec3;
use borelli_io::opensim::{
    ik_tool_settings, marker_tasks_for_all, read_ik_setup_file, read_marker_file,
    read_osim_file_parts, solve_ik_setup, solve_ik_trial, write_storage, IkTrial, IkTrialTasks,
    OsimModel, OsimParts,
};
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use crate::c3d_arg::C3dArgs;
use crate::coordinates::{self, to_user, unit};
use crate::model_arg::{names, ModelArgs};
use crate::output::{json_num, num, progress_bar, write_atomic, GlobalArgs, Report, Table};

/// Inverse pose kinematics: the coordinates that put a point at a target (and a segment at an
/// angle), with every solution branch, its admissibility against the joint ranges, its residual and
/// whether it is singular.
///
/// A planar model whose chain to the point has 2 or 3 free revolute joints is solved in closed form
/// (every branch: elbow down and elbow up); other models numerically from --start.
///
/// With --setup or --markers, a marker trial: every frame solved as OpenSim's IK tool solves it
/// (weighted mean squared marker error plus coordinate tasks, the ranges of clamped coordinates as
/// bounds, locked coordinates held, each frame from the previous and solved to the setup's
/// accuracy), written as a .mot in degrees with a marker-errors .sto.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli ik notesbook-arm --target hand_tip=0.085,-0.426 --orientation hand=0
  borelli ik notesbook-arm --subject female --target hand_tip=0.085,-0.426 --orientation hand=0 --format json
  borelli ik two-link-arm --target tip=0.3,-0.4
  borelli ik whole-body --target hand_tip_r=0.3,1.2,0.25
  borelli ik --setup subject01_Setup_IK.xml
  borelli ik arm26.osim --markers arm26_elbow_flex.trc --weights r_acromion=10 --output elbow.mot")]
pub struct IkArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Where a point should be: POINT=x,y (planar) or POINT=x,y,z, m in ground; repeat for more
    /// (numerical solution).
    #[arg(long = "target", value_name = "POINT=X,Y[,Z]", required_unless_present_any = ["setup", "markers"], value_parser = parse_target)]
    pub targets: Vec<(String, Vec3)>,
    /// An OpenSim IK setup (.xml): solve its marker trial with its model, tasks and time range (paths
    /// relative to the setup's folder) and write its output_motion_file, or --output. MODEL is not used.
    #[arg(long, value_name = "FILE.xml", conflicts_with_all = ["targets", "markers"])]
    pub setup: Option<PathBuf>,
    /// A marker trial (.trc or .c3d) to solve on MODEL (an .osim), every marker the model also has
    /// at weight 1.
    #[arg(
        long,
        value_name = "FILE.trc|FILE.c3d",
        conflicts_with = "targets",
        requires = "output"
    )]
    pub markers: Option<PathBuf>,
    /// Marker weights for --markers, relative to each other: NAME=W,... (a marker of weight 0 is
    /// reported in the marker errors but not fitted).
    #[arg(long, value_name = "NAME=W,...", value_delimiter = ',', requires = "markers", value_parser = parse_weight)]
    pub weights: Vec<(String, f64)>,
    /// First and last times of the --markers trial, s (inclusive) [default: every frame].
    #[arg(long, num_args = 2, value_names = ["A", "B"], requires = "markers")]
    pub time_range: Option<Vec<f64>>,
    /// The motion file (.mot) a marker trial writes; the marker errors go beside it.
    #[arg(long, value_name = "FILE.mot")]
    pub output: Option<PathBuf>,
    /// Angle of a segment's X axis about ground +Z, SEGMENT=DEG (planar models).
    #[arg(long, value_name = "SEGMENT=DEG", value_parser = coordinates::parse_set)]
    pub orientation: Option<(String, f64)>,
    /// Solution method.
    #[arg(long, value_enum, default_value_t = Method::Auto)]
    pub method: Method,
    /// Starting guess of the numerical solution: COORD=VALUE (degrees or metres); others at their defaults.
    #[arg(long, value_name = "COORD=VALUE", value_parser = coordinates::parse_set)]
    pub start: Vec<(String, f64)>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Closed form where the model allows it, else numerical.
    Auto,
    /// Every branch of a planar 2R or 3R chain.
    ClosedForm,
    /// Levenberg–Marquardt from --start.
    Numerical,
}

fn parse_target(s: &str) -> Result<(String, Vec3), String> {
    let (name, xyz) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not POINT=X,Y[,Z] (e.g. hand_tip=0.085,-0.426)"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("'{s}' names no point before '='"));
    }
    let values: Vec<f64> = xyz
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("'{s}': '{}' is not a finite number", v.trim()))
        })
        .collect::<Result<_, _>>()?;
    match values.as_slice() {
        [x, y] => Ok((name.to_string(), Vec3::new(*x, *y, 0.0))),
        [x, y, z] => Ok((name.to_string(), Vec3::new(*x, *y, *z))),
        _ => Err(format!("'{s}' needs 2 or 3 coordinates, x,y[,z] in m")),
    }
}

fn parse_weight(s: &str) -> Result<(String, f64), String> {
    let (name, weight) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not NAME=W (e.g. R.ASIS=10)"))?;
    let weight: f64 = weight
        .trim()
        .parse()
        .ok()
        .filter(|w: &f64| w.is_finite() && *w >= 0.0)
        .ok_or_else(|| format!("'{s}': the weight must be a number ≥ 0"))?;
    Ok((name.trim().to_string(), weight))
}

fn find_point(model: &Model, name: &str) -> Result<PointId> {
    model.point_id(name).ok_or_else(|| {
        anyhow::anyhow!(
            "model '{}' has no point named '{name}'; its points are: {}",
            model.name(),
            names(model.points().iter().map(|p| p.name.as_str()))
        )
    })
}

fn find_body(model: &Model, name: &str) -> Result<BodyId> {
    model.body_id(name).ok_or_else(|| {
        anyhow::anyhow!(
            "model '{}' has no segment named '{name}'; its segments are: {}",
            model.name(),
            names(model.bodies().iter().skip(1).map(|b| b.name.as_str()))
        )
    })
}

pub fn run(args: &IkArgs, global: &GlobalArgs) -> Result<()> {
    if let Some(setup) = &args.setup {
        return run_setup(setup, args.output.as_deref(), &args.c3d, global);
    }
    if let Some(markers) = &args.markers {
        return run_markers(markers, args, global);
    }
    if args.output.is_some() {
        bail!("--output writes a marker trial's motion; give --setup or --markers");
    }
    let model = args.model.load()?;
    let points: Vec<(PointId, Vec3)> = args
        .targets
        .iter()
        .map(|(n, p)| Ok((find_point(&model, n)?, *p)))
        .collect::<Result<_>>()?;
    let orientation = match &args.orientation {
        Some((segment, deg)) => {
            if !model.is_planar() {
                bail!(
                    "--orientation sets a planar angle; model '{}' is not planar",
                    model.name()
                );
            }
            Some((find_body(&model, segment)?, deg.to_radians()))
        }
        None => None,
    };
    let mut start = model.default_configuration();
    let start_warnings = coordinates::apply(&model, &mut start, &args.start)?;
    for w in start_warnings {
        global.note(w);
    }

    let closed_form_possible = model.is_planar()
        && points.len() == 1
        && points[0].1.z.abs() < 1e-12
        && orientation.is_none_or(|(b, _)| b == model.point(points[0].0).body);
    let use_closed_form = match args.method {
        Method::Numerical => false,
        Method::ClosedForm => {
            if !closed_form_possible {
                bail!(
                    "the closed form needs a planar model, one target point in the XY plane and an \
                     orientation (if any) of the segment carrying it"
                );
            }
            true
        }
        Method::Auto => closed_form_possible,
    };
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
        let mut data = Data::new(&model);
        match planar_ik(
            &model,
            &mut data,
            point.body,
            &point.location,
            &target,
            &start,
        ) {
            Ok(result) => return closed_form_report(&model, pid, &result).print(global.format),
            Err(KinematicsError::Unsupported(why)) if args.method == Method::Auto => {
                global.note(format!("no closed form ({why}); solving numerically"));
            }
            Err(e) => return Err(e.into()),
        }
    }
    let mut targets: Vec<IkTarget> = points
        .iter()
        .map(|(pid, p)| {
            let point = model.point(*pid);
            IkTarget::point(point.body, point.location, *p)
        })
        .collect();
    if let Some((body, phi)) = orientation {
        targets.push(IkTarget::planar_angle(body, phi));
    }
    numerical_report(&model, &targets, &start, args)?.print(global.format)
}

fn coordinates_json(model: &Model, q: &[f64]) -> Value {
    let mut m = Map::new();
    for c in model.coordinates() {
        if let Some(i) = c.q_index {
            m.insert(coordinates::key(c), json_num(to_user(c, q[i])));
        }
    }
    Value::Object(m)
}

fn violations_json(model: &Model, v: &[RangeViolation]) -> Value {
    Value::Array(
        v.iter()
            .map(|r| {
                let c = model.coordinate(r.coordinate);
                let u = unit(c);
                let mut m = Map::new();
                m.insert("coordinate".into(), json!(c.name));
                m.insert(format!("value_{u}"), json_num(to_user(c, r.value)));
                m.insert(
                    format!("range_{u}"),
                    json!([
                        json_num(to_user(c, r.range[0])),
                        json_num(to_user(c, r.range[1]))
                    ]),
                );
                Value::Object(m)
            })
            .collect(),
    )
}

fn violations_text(model: &Model, v: &[RangeViolation]) -> String {
    v.iter()
        .map(|r| {
            let c = model.coordinate(r.coordinate);
            format!(
                "{} {} outside [{}, {}]",
                c.name,
                num(to_user(c, r.value), 1),
                num(to_user(c, r.range[0]), 1),
                num(to_user(c, r.range[1]), 1)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn closed_form_report(model: &Model, point: PointId, r: &PlanarIkResult) -> Report {
    let [x, y] = r.target.position();
    let point_name = &model.point(point).name;
    let mut target = Table::new(
        format!("target of {point_name} (closed form, planar)"),
        &["quantity", "value"],
    );
    target.push(vec!["x (m)".into(), num(x, 4)]);
    target.push(vec!["y (m)".into(), num(y, 4)]);
    if let Some(phi) = r.target.angle() {
        target.push(vec!["φ (deg)".into(), num(phi.to_degrees(), 2)]);
    }
    target.push(vec!["reachability".into(), r.reachability.to_string()]);

    let chain_coords: Vec<&str> = r
        .branches
        .first()
        .map(|_| {
            model
                .coordinates()
                .iter()
                .filter(|c| !c.locked)
                .map(|c| c.name.as_str())
                .collect()
        })
        .unwrap_or_default();
    let mut headers = vec!["branch".to_string()];
    headers.extend(chain_coords.iter().map(|c| format!("{c} (deg)")));
    headers.extend(
        [
            "admissible",
            "residual (m)",
            "singular",
            "condition",
            "violations",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let mut solutions = Table::with_headers("solutions", headers);
    let mut out = Vec::new();
    for b in &r.branches {
        let mut row = vec![b.label.name().to_string()];
        row.extend(chain_coords.iter().map(|name| {
            model
                .coordinate_id(name)
                .and_then(|id| {
                    let c = model.coordinate(id);
                    c.q_index.map(|i| num(to_user(c, b.q[i]), 2))
                })
                .unwrap_or_default()
        }));
        row.push(if b.admissible { "yes" } else { "NO (OUCH)" }.into());
        row.push(format!("{:.1e}", b.position_residual));
        row.push(b.singular.to_string());
        row.push(num(b.jacobian.condition_number, 2));
        row.push(violations_text(model, &b.range_violations));
        solutions.push(row);
        out.push(json!({
            "branch": b.label.name(),
            "coordinates": coordinates_json(model, &b.q),
            "admissible": b.admissible,
            "violations": violations_json(model, &b.range_violations),
            "position_residual_m": json_num(b.position_residual),
            "angle_residual_deg": json_num(b.angle_residual.to_degrees()),
            "elbow_angle_deg": json_num(b.elbow_angle.to_degrees()),
            "singular": b.singular,
            "condition_number": json_num(b.jacobian.condition_number),
            "singular_values": b.jacobian.singular_values.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
        }));
    }
    if r.branches.is_empty() {
        solutions
            .notes
            .push(format!("no solution: {}", r.reachability));
    }
    Report {
        json: json!({
            "model": model.name(),
            "method": "closed-form",
            "point": point_name,
            "target": {
                "position_m": [json_num(x), json_num(y)],
                "angle_deg": r.target.angle().map_or(Value::Null, |a| json_num(a.to_degrees())),
            },
            "reachable": r.is_reachable(),
            "unreachable_reason": r.unreachable_reason(),
            "wrist_m": [json_num(r.wrist[0]), json_num(r.wrist[1])],
            "distance_m": json_num(r.distance),
            "reach_m": [json_num(r.reach[0]), json_num(r.reach[1])],
            "solutions": out,
        }),
        tables: vec![target, solutions],
    }
}

fn numerical_report(
    model: &Model,
    targets: &[IkTarget],
    start: &[f64],
    args: &IkArgs,
) -> Result<Report> {
    let mut ws = IkWorkspace::new(model, targets.len());
    let r = inverse_kinematics(model, &mut ws, targets, start, &IkSettings::default())?;
    // The default settings ask for the final Jacobian's analysis.
    let jacobian = r
        .jacobian
        .context("the solve did not analyse its final Jacobian")?;
    let status = match r.status {
        IkStatus::Reached => "reached",
        IkStatus::Stationary => "stationary (targets not all reached)",
        IkStatus::MaxIterations => "iteration limit",
        #[allow(unreachable_patterns)]
        _ => "other",
    };
    let violations = model.range_violations(r.q, 1e-9);
    let mut summary = Table::new(
        "numerical solution (Levenberg–Marquardt)",
        &["quantity", "value"],
    );
    summary.push(vec!["status".into(), status.into()]);
    summary.push(vec!["iterations".into(), r.iterations.to_string()]);
    summary.push(vec!["rms error".into(), format!("{:.2e}", r.rms_error)]);
    summary.push(vec!["max error".into(), format!("{:.2e}", r.max_error)]);
    summary.push(vec!["admissible".into(), violations.is_empty().to_string()]);
    summary.push(vec!["singular".into(), jacobian.singular.to_string()]);
    summary.push(vec![
        "condition number".into(),
        num(jacobian.condition_number, 2),
    ]);
    if !violations.is_empty() {
        summary.notes.push(format!(
            "outside range: {}",
            violations_text(model, &violations)
        ));
    }
    let mut coords = Table::new("coordinates", &["name", "value", "unit", "locked"]);
    for c in model.coordinates() {
        if let Some(i) = c.q_index {
            coords.push(vec![
                c.name.clone(),
                num(to_user(c, r.q[i]), 3),
                unit(c).into(),
                if c.locked { "locked" } else { "" }.into(),
            ]);
        }
    }
    let target_json: Vec<Value> = args
        .targets
        .iter()
        .zip(r.target_errors)
        .map(|((name, p), e)| json!({"point": name, "position_m": [p.x, p.y, p.z], "error_m": json_num(*e)}))
        .collect();
    let solution = json!({
        "branch": "numerical",
        "coordinates": coordinates_json(model, r.q),
        "admissible": violations.is_empty(),
        "violations": violations_json(model, &violations),
        "status": status,
        "converged": r.converged,
        "iterations": r.iterations,
        "rms_error": json_num(r.rms_error),
        "max_error": json_num(r.max_error),
        "singular": jacobian.singular,
        "condition_number": json_num(jacobian.condition_number),
    });
    Ok(Report {
        json: json!({
            "model": model.name(),
            "method": "numerical",
            "targets": target_json,
            "orientation": args.orientation.as_ref().map(|(s, d)| json!({"segment": s, "angle_deg": d})),
            "solutions": [solution],
        }),
        tables: vec![summary, coords],
    })
}

/// `--setup`: the setup's trial, written where the setup says or to `output`.
fn run_setup(
    setup_path: &Path,
    output: Option<&Path>,
    c3d: &C3dArgs,
    global: &GlobalArgs,
) -> Result<()> {
    let run_start = Instant::now();
    let setup = read_ik_setup_file(setup_path)?;
    let motion_path = output
        .map(Path::to_path_buf)
        .or_else(|| setup.output_motion_file.clone())
        .with_context(|| {
            format!(
                "{} names no output_motion_file; give --output",
                setup_path.display()
            )
        })?;
    let errors_path = beside(
        &motion_path,
        &format!("{}_ik_marker_errors.sto", setup.name),
    );
    let bar = progress_bar(global, "IK");
    let started = Instant::now();
    let run = solve_ik_setup(
        &setup,
        &ik_tool_settings(setup.accuracy),
        &c3d.settings(),
        |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    let elapsed = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    warn_model(&run.model, global);
    if setup.constraint_weight.is_finite() && !run.model.model.couplers().is_empty() {
        global.note(format!(
            "{} sets constraint_weight {}, a penalty; Borelli enforces the {} coordinate \
             coupler(s) of model '{}' exactly, as OpenSim does with an infinite weight",
            setup_path.display(),
            setup.constraint_weight,
            run.model.model.couplers().len(),
            run.model.model.name()
        ));
    }
    let source = setup
        .marker_file
        .as_deref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    finish(
        &run.model,
        &run.trial,
        &source,
        &motion_path,
        &errors_path,
        Timing {
            run_start,
            solve_s: elapsed,
        },
        global,
    )
}

/// `MODEL --markers`: the trial with flags, written to --output.
fn run_markers(markers_path: &Path, args: &IkArgs, global: &GlobalArgs) -> Result<()> {
    let run_start = Instant::now();
    let model_path = &args.model.model;
    if !model_path.to_ascii_lowercase().ends_with(".osim") {
        bail!("--markers needs an OpenSim model (.osim) for MODEL, not '{model_path}'");
    }
    let model = read_osim_file_parts(model_path, OsimParts::SKELETON)?;
    warn_model(&model, global);
    let markers = read_marker_file(markers_path, &args.c3d.settings())?;
    let mut tasks = IkTrialTasks {
        markers: marker_tasks_for_all(&model, &markers),
        time_range: args.time_range.as_deref().map(|r| (r[0], r[1])),
        ..IkTrialTasks::default()
    };
    let common = names(tasks.markers.iter().map(|t| t.name.as_str()));
    for (name, weight) in &args.weights {
        let task = tasks
            .markers
            .iter_mut()
            .find(|t| &t.name == name)
            .with_context(|| {
                format!(
                    "--weights: '{name}' is not a marker of both the model and {}; those are: {}",
                    markers_path.display(),
                    common
                )
            })?;
        task.weight = *weight;
    }
    // Required by clap whenever --markers is given.
    let motion_path = args.output.clone().unwrap_or_default();
    let stem = motion_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let errors_path = beside(&motion_path, &format!("{stem}_marker_errors.sto"));
    let bar = progress_bar(global, "IK");
    let started = Instant::now();
    let trial = solve_ik_trial(
        &model,
        &markers,
        &tasks,
        // OpenSim's default accuracy.
        &ik_tool_settings(1e-5),
        |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    let elapsed = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let source = markers_path.display().to_string();
    finish(
        &model,
        &trial,
        &source,
        &motion_path,
        &errors_path,
        Timing {
            run_start,
            solve_s: elapsed,
        },
        global,
    )
}

fn beside(path: &Path, name: &str) -> PathBuf {
    path.parent().unwrap_or(Path::new("")).join(name)
}

fn warn_model(model: &OsimModel, global: &GlobalArgs) {
    if !model.warnings.is_empty() {
        global.note(format!(
            "{} parts of model '{}' are not represented (wrap surfaces, conditional path points, …); \
             inverse kinematics uses only the skeleton and its markers",
            model.warnings.len(),
            model.model.name()
        ));
    }
}

/// When the subcommand was entered, so that the whole run, files read to files written, is timed
/// in process as bench/opensim_ik.py times OpenSim's tool; and how long the solve took (s).
struct Timing {
    run_start: Instant,
    solve_s: f64,
}

/// Writes the motion and the marker errors, and prints the summary.
fn finish(
    model: &OsimModel,
    trial: &IkTrial,
    source: &str,
    motion_path: &Path,
    errors_path: &Path,
    timing: Timing,
    global: &GlobalArgs,
) -> Result<()> {
    write_atomic(
        motion_path,
        write_storage(&trial.motion(model)?, 8).as_bytes(),
    )?;
    write_atomic(
        errors_path,
        write_storage(&trial.marker_errors()?, 8).as_bytes(),
    )?;
    let run_elapsed = timing.run_start.elapsed().as_secs_f64();
    let frames = trial.frames.len();
    let ms_per_frame = 1e3 * timing.solve_s / frames as f64;
    let run_ms_per_frame = 1e3 * run_elapsed / frames as f64;
    let max_error = trial.frames.iter().map(|f| f.max_error).fold(0.0, f64::max);
    let worst = trial.worst_frame();
    let unconverged: Vec<f64> = trial
        .frames
        .iter()
        .filter(|f| f.status == IkStatus::MaxIterations)
        .map(|f| f.time)
        .collect();
    let mut summary = Table::new(
        format!("inverse kinematics of {source}"),
        &["quantity", "value"],
    );
    summary.push(vec!["model".into(), model.model.name().to_string()]);
    summary.push(vec!["markers used".into(), trial.markers.len().to_string()]);
    summary.push(vec!["frames".into(), frames.to_string()]);
    summary.push(vec!["ms per frame".into(), num(ms_per_frame, 2)]);
    summary.push(vec![
        "whole run, ms per frame".into(),
        num(run_ms_per_frame, 2),
    ]);
    summary.push(vec![
        "rms marker error (mm)".into(),
        num(1e3 * trial.rms_error(), 2),
    ]);
    summary.push(vec![
        "max marker error (mm)".into(),
        num(1e3 * max_error, 2),
    ]);
    if let Some(w) = worst {
        summary.push(vec![
            "worst frame".into(),
            format!(
                "t = {} s: rms {} mm, max {} mm",
                num(w.time, 3),
                num(1e3 * w.rms_error, 2),
                num(1e3 * w.max_error, 2)
            ),
        ]);
    }
    summary.push(vec!["motion".into(), motion_path.display().to_string()]);
    summary.push(vec![
        "marker errors".into(),
        errors_path.display().to_string(),
    ]);
    if !unconverged.is_empty() {
        summary.notes.push(format!(
            "{} frames stopped at the iteration limit (first at t = {} s)",
            unconverged.len(),
            num(unconverged[0], 3)
        ));
    }
    Report {
        json: json!({
            "model": model.model.name(),
            "markers": trial.markers,
            "frames": frames,
            "ms_per_frame": json_num(ms_per_frame),
            "run_ms_per_frame": json_num(run_ms_per_frame),
            "rms_marker_error_m": json_num(trial.rms_error()),
            "max_marker_error_m": json_num(max_error),
            "worst_frame": worst.map(|w| json!({
                "time_s": json_num(w.time),
                "rms_error_m": json_num(w.rms_error),
                "max_error_m": json_num(w.max_error),
            })),
            "frames_at_iteration_limit": unconverged,
            "motion": motion_path.display().to_string(),
            "marker_errors": errors_path.display().to_string(),
        }),
        tables: vec![summary],
    }
    .print(global.format)
}
