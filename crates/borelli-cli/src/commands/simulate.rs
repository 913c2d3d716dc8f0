//! `borelli simulate`: a motion through forward kinematics, written as a CSV table, plots and a
//! stick-figure animation. With no arguments: the NotesBook's FPK trajectory of the male arm (§4.2.1).

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_core::kinematics::inverse::{PlanarChain, PlanarTarget};
use borelli_core::kinematics::{forward_kinematics, muscle_angle, muscle_length, point_position};
use borelli_core::model::{Coordinate, CoordinateId, Data, Model, MuscleId, PointId};
use borelli_core::motion::{
    CartesianOffsets, JointSamples, JointTrajectory, MotionError, PlanarPose, ProfileKind,
    TrajectorySpec,
};
use clap::Args;
use serde_json::json;

use crate::animation::{self, Animation, Skeleton};
use crate::coordinates::{self, from_user, to_user, unit};
use crate::model_arg::{end_point, ModelArgs};
use crate::output::{csv_bytes, num, write_atomic, GlobalArgs, Report, Table};
use crate::plot::{self, LinePlot, Series};

/// Simulate a motion: trajectory.csv, plots (coordinates, end-point path, muscle lengths and angles vs
/// time) and animation.svg, written into the output directory; prints the files written.
///
/// Without --move every unlocked coordinate goes from its minimum to its maximum at once (the
/// NotesBook's FPK trajectory, §4.2.1); with --move only the named coordinates move and the others
/// stay at their defaults. --trajectory also takes a whole motion as KIND:COORD=FROM..TO[,…]:DURATION.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli simulate                                   # NotesBook §4.2.1 FPK sweep of the male arm
  borelli simulate notesbook-arm --subject female --output female-fpk
  borelli simulate notesbook-arm --trajectory cycloidal --move elbow_flexion=0..145 --duration 2
  borelli simulate notesbook-arm --trajectory cycloidal:elbow_flexion=10..145:2s
  borelli simulate notesbook-arm --subject female --trajectory ipk --output female-ipk
  borelli simulate whole-body --move knee_angle_r=0..90 --move hip_flexion_r=0..60")]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Time profile: linear, cycloidal or quintic; or a whole motion,
    /// KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION (degrees, metres, seconds); or ipk, the
    /// end point along Cartesian offsets solved by inverse kinematics (planar 3R chains, §4.2.2).
    #[arg(long, value_name = "PROFILE|SPEC|ipk", default_value = "linear", value_parser = parse_trajectory)]
    pub trajectory: TrajectoryArg,
    /// ipk: start pose of the end point, X,Y,PHI (m, m, deg) [default: 0.085,-0.426,0, NotesBook §4.2.2].
    #[arg(long, value_name = "X,Y,PHI", value_parser = parse_pose, allow_hyphen_values = true)]
    pub ipk_start: Option<[f64; 3]>,
    /// ipk: offset added at each step, DX,DY,DPHI (m, m, deg) [default: 0.010,0.005,0.5].
    #[arg(long, value_name = "DX,DY,DPHI", value_parser = parse_pose, allow_hyphen_values = true)]
    pub ipk_step: Option<[f64; 3]>,
    /// Move a coordinate: COORD=FROM..TO in degrees (metres for translations); repeat for more.
    #[arg(long = "move", value_name = "COORD=FROM..TO", value_parser = coordinates::parse_range)]
    pub moves: Vec<(String, f64, f64)>,
    /// Number of samples, first and last included [default: 60; ipk: 48, the NotesBook's steps].
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: Option<u32>,
    /// Duration of the motion, s [default: 3, the NotesBook's artificial FPK time; ipk: 2].
    #[arg(long, value_name = "S", value_parser = positive)]
    pub duration: Option<f64>,
    /// Directory the files are written into (created if missing).
    #[arg(long, short, value_name = "DIR", default_value = "borelli-output")]
    pub output: PathBuf,
    /// Point whose path is plotted and traced [default: hand_tip, tip, or the model's last landmark].
    #[arg(long, value_name = "POINT")]
    pub point: Option<String>,
}

/// The --trajectory argument: a profile for the --move coordinates, or a complete motion.
#[derive(Debug, Clone)]
pub enum TrajectoryArg {
    Profile(ProfileKind),
    Spec(TrajectorySpec),
    Ipk,
}

fn parse_trajectory(s: &str) -> Result<TrajectoryArg, String> {
    if s.trim().eq_ignore_ascii_case("ipk") {
        Ok(TrajectoryArg::Ipk)
    } else if s.contains(':') {
        s.parse()
            .map(TrajectoryArg::Spec)
            .map_err(|e| e.to_string())
    } else {
        s.parse().map(TrajectoryArg::Profile).map_err(|e| match e {
            MotionError::BadSpec { reason, .. } => format!("'{s}': {reason}"),
            other => other.to_string(),
        })
    }
}

fn parse_pose(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("'{s}' is not three numbers X,Y,PHI"))?;
    <[f64; 3]>::try_from(v).map_err(|_| format!("'{s}' is not three numbers X,Y,PHI"))
}

fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number of seconds")),
    }
}

/// The NotesBook's artificial time for the FPK sweep, s (§4.2.1, FPK.m: t from 0 to 3 s).
const DEFAULT_DURATION_S: f64 = 3.0;
/// The NotesBook's FPK samples (§4.2.1, N = 60).
const DEFAULT_SAMPLES: u32 = 60;

/// What `simulate` moves: a label, the coordinates that move, and the samples.
struct Motion {
    label: String,
    moving: Vec<CoordinateId>,
    samples: JointSamples,
    duration: f64,
}

/// The end point along Cartesian offsets, each step solved in closed form, keeping the branch nearest
/// the previous step (the first step takes an admissible branch if there is one). Stops at the first
/// step out of reach.
fn ipk_motion(
    model: &Model,
    end: Option<PointId>,
    args: &SimulateArgs,
    global: &GlobalArgs,
) -> Result<Motion> {
    if !args.moves.is_empty() {
        bail!("--trajectory ipk moves the end point; drop --move");
    }
    let Some(end) = end else {
        bail!(
            "model '{}' has no end point for --trajectory ipk; name one with --point",
            model.name()
        );
    };
    let book = CartesianOffsets::notesbook_ipk();
    let start = args.ipk_start.map_or(book.start(), |[x, y, phi]| {
        PlanarPose::new(x, y, phi.to_radians())
    });
    let step = args.ipk_step.map_or(book.offset(), |[x, y, phi]| {
        PlanarPose::new(x, y, phi.to_radians())
    });
    let steps = args.samples.map_or(book.steps(), |n| n as usize);
    let duration = args.duration.unwrap_or(book.duration());
    let offsets = CartesianOffsets::new(start, step, steps, duration)?;
    let point = model.point(end);
    let mut data = Data::new(model);
    let reference = model.default_configuration();
    let chain = PlanarChain::new(model, &mut data, point.body, &point.location, &reference)
        .map_err(|e| {
            anyhow::anyhow!(
                "--trajectory ipk needs a planar 3R chain to {}: {e}",
                point.name
            )
        })?;
    if chain.coordinates.len() != 3 {
        bail!(
            "--trajectory ipk needs a planar 3R chain to {}; model '{}' has {} free revolute coordinates on it",
            point.name,
            model.name(),
            chain.coordinates.len()
        );
    }
    let mut samples = JointSamples::default();
    let mut previous: Option<Vec<f64>> = None;
    let mut inadmissible = Vec::new();
    for (k, (t, pose)) in offsets.step_poses().into_iter().enumerate() {
        let target = PlanarTarget::Pose {
            x: pose.x,
            y: pose.y,
            phi: pose.phi,
        };
        let result = chain.solve(model, &mut data, &target)?;
        let chosen = match &previous {
            None => result
                .admissible()
                .next()
                .or_else(|| result.branches.first()),
            Some(prev) => result.branches.iter().min_by(|a, b| {
                angle_distance(&a.angles, prev).total_cmp(&angle_distance(&b.angles, prev))
            }),
        };
        let Some(branch) = chosen else {
            global.note(format!(
                "step {} of {steps} (t = {t:.3} s) is out of reach and the motion stops there: {}",
                k + 1,
                result.reachability
            ));
            break;
        };
        if !branch.admissible {
            inadmissible.push(k + 1);
        }
        previous = Some(branch.angles.clone());
        samples.times.push(t);
        samples.q.push(branch.q.clone());
    }
    if !inadmissible.is_empty() {
        global.note(format!(
            "{} step(s) outside a joint range (first: step {})",
            inadmissible.len(),
            inadmissible[0]
        ));
    }
    if samples.times.len() < 2 {
        bail!("the IPK trajectory's first steps are out of reach; nothing to simulate");
    }
    Ok(Motion {
        label: "ipk".into(),
        moving: chain.coordinates.clone(),
        duration: samples.times.last().copied().unwrap_or(duration),
        samples,
    })
}

/// Sum of squared angle differences, each wrapped to (−π, π].
fn angle_distance(a: &[f64], b: &[f64]) -> f64 {
    let tau = std::f64::consts::TAU;
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI;
            d * d
        })
        .sum()
}

/// The motion to simulate, checked against the model: every name exists (else an error listing the
/// valid ones), and values outside a range are noted.
fn trajectory(
    model: &Model,
    args: &SimulateArgs,
    global: &GlobalArgs,
) -> Result<(ProfileKind, JointTrajectory)> {
    let (kind, ranges, duration): (ProfileKind, Vec<(String, f64, f64)>, f64) = match &args
        .trajectory
    {
        TrajectoryArg::Ipk => {
            bail!("--trajectory ipk is solved by inverse kinematics, not sampled")
        }
        TrajectoryArg::Spec(spec) => {
            if !args.moves.is_empty() || args.duration.is_some() {
                bail!(
                        "--trajectory {spec} gives the coordinates and duration; drop --move and --duration"
                    );
            }
            let ranges = spec
                .coordinates
                .iter()
                .map(|c| (c.name.clone(), c.start, c.end))
                .collect();
            (spec.kind, ranges, spec.duration)
        }
        TrajectoryArg::Profile(kind) => {
            let duration = args.duration.unwrap_or(DEFAULT_DURATION_S);
            if args.moves.is_empty() {
                (*kind, full_range_sweep(model, global)?, duration)
            } else {
                (*kind, args.moves.clone(), duration)
            }
        }
    };
    let mut motions = Vec::with_capacity(ranges.len());
    for (name, from, to) in &ranges {
        let id = coordinates::find(model, name)?;
        coordinates::q_index(model, id)?;
        let c = model.coordinate(id);
        for v in [*from, *to] {
            if let Some(w) = coordinates::range_warning(c, from_user(c, v)) {
                global.note(w);
            }
        }
        if c.locked {
            global.note(format!(
                "{name} is locked in model '{}'; moved anyway",
                model.name()
            ));
        }
        let profile = kind.build(from_user(c, *from), from_user(c, *to), duration)?;
        motions.push((name.clone(), profile));
    }
    Ok((kind, JointTrajectory::new(model, motions)?))
}

/// Every unlocked coordinate from its minimum to its maximum (user units), as NotesBook §4.2.1.
fn full_range_sweep(model: &Model, global: &GlobalArgs) -> Result<Vec<(String, f64, f64)>> {
    let mut out = Vec::new();
    let mut unbounded = Vec::new();
    for c in model.coordinates().iter().filter(|c| !c.locked) {
        if c.q_index.is_none() || !(c.range[0].is_finite() && c.range[1].is_finite()) {
            unbounded.push(c.name.as_str());
            continue;
        }
        out.push((
            c.name.clone(),
            to_user(c, c.range[0]),
            to_user(c, c.range[1]),
        ));
    }
    if !unbounded.is_empty() {
        global.note(format!(
            "coordinates without a finite range stay at their defaults: {}",
            unbounded.join(", ")
        ));
    }
    if out.is_empty() {
        bail!(
            "model '{}' has no unlocked coordinate with a finite range to sweep; name one with --move COORD=FROM..TO",
            model.name()
        );
    }
    Ok(out)
}

/// What the simulation computes at every sample.
struct Results {
    time: Vec<f64>,
    q: Vec<Vec<f64>>,
    /// Point positions per sample, in `model.points()` order.
    points: Vec<Vec<nalgebra::Vector3<f64>>>,
    /// Muscle lengths (m) and angles (rad) per sample.
    muscle_length: Vec<Vec<f64>>,
    muscle_angle: Vec<Vec<f64>>,
    frames: Vec<Vec<nalgebra::Vector3<f64>>>,
}

fn evaluate(model: &Model, skeleton: &Skeleton, t: JointSamples) -> Result<Results> {
    let mut data = Data::new(model);
    let n = t.times.len();
    let mut r = Results {
        time: t.times,
        q: Vec::with_capacity(n),
        points: Vec::with_capacity(n),
        muscle_length: Vec::with_capacity(n),
        muscle_angle: Vec::with_capacity(n),
        frames: Vec::with_capacity(n),
    };
    for q in t.q {
        forward_kinematics(model, &mut data, &q)?;
        r.points.push(
            model
                .points()
                .iter()
                .map(|p| point_position(&data, p.body, &p.location))
                .collect(),
        );
        let ids = (0..model.muscles().len()).map(MuscleId);
        r.muscle_length.push(
            ids.clone()
                .map(|m| muscle_length(model, &mut data, m))
                .collect(),
        );
        r.muscle_angle.push(
            ids.map(|m| muscle_angle(model, &mut data, m).unwrap_or(f64::NAN))
                .collect(),
        );
        r.frames.push(skeleton.positions(model, &data));
        r.q.push(q);
    }
    Ok(r)
}

/// Makes each muscle's angle history continuous for plotting (no jumps of 360° where atan2 wraps at
/// ±180°); the CSV keeps the library's (−180°, 180°].
fn unwrap_angles(rows: &mut [Vec<f64>]) {
    let tau = std::f64::consts::TAU;
    for k in 0..rows.first().map_or(0, Vec::len) {
        let mut previous: Option<f64> = None;
        for row in rows.iter_mut() {
            let v = row[k];
            if !v.is_finite() {
                continue;
            }
            if let Some(p) = previous {
                row[k] = v + tau * ((p - v) / tau).round();
            }
            previous = Some(row[k]);
        }
    }
}

fn trajectory_csv(model: &Model, r: &Results) -> Result<Vec<u8>> {
    let mut headers = vec!["time_s".to_string()];
    headers.extend(
        model
            .coordinates()
            .iter()
            .filter(|c| c.q_index.is_some())
            .map(coordinates::key),
    );
    for p in model.points() {
        for axis in ["x", "y", "z"] {
            headers.push(format!("{}_{axis}_m", p.name));
        }
    }
    for m in model.muscles() {
        headers.push(format!("{}_length_m", m.name));
        headers.push(format!("{}_angle_deg", m.name));
    }
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.6}")
        } else {
            String::new()
        }
    };
    let rows: Vec<Vec<String>> = (0..r.time.len())
        .map(|i| {
            let mut row = vec![f(r.time[i])];
            row.extend(
                model
                    .coordinates()
                    .iter()
                    .filter_map(|c| c.q_index.map(|k| f(to_user(c, r.q[i][k])))),
            );
            for p in &r.points[i] {
                row.extend([f(p.x), f(p.y), f(p.z)]);
            }
            for m in 0..model.muscles().len() {
                row.push(f(r.muscle_length[i][m]));
                row.push(f(r.muscle_angle[i][m].to_degrees()));
            }
            row
        })
        .collect();
    Ok(csv_bytes(&headers, &rows)?)
}

fn series_over_time(r: &Results, label: &str, value: impl Fn(usize) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: (0..r.time.len()).map(|i| (r.time[i], value(i))).collect(),
    }
}

pub fn run(args: &SimulateArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let end = end_point(&model, args.point.as_deref())?;
    if !matches!(args.trajectory, TrajectoryArg::Ipk)
        && (args.ipk_start.is_some() || args.ipk_step.is_some())
    {
        bail!("--ipk-start and --ipk-step apply to --trajectory ipk only");
    }
    let motion = match &args.trajectory {
        TrajectoryArg::Ipk => ipk_motion(&model, end, args, global)?,
        _ => {
            let (kind, trajectory) = trajectory(&model, args, global)?;
            Motion {
                label: kind.name().into(),
                moving: trajectory.motions().iter().map(|m| m.coordinate).collect(),
                samples: trajectory.sample(args.samples.unwrap_or(DEFAULT_SAMPLES) as usize)?,
                duration: trajectory.duration(),
            }
        }
    };
    let skeleton = Skeleton::of(&model, end);
    let r = evaluate(&model, &skeleton, motion.samples)?;

    let dir = &args.output;
    fs::create_dir_all(dir)
        .with_context(|| format!("cannot create directory {}", dir.display()))?;
    let mut written: Vec<(PathBuf, String)> = Vec::new();
    let mut write = |name: &str, bytes: &[u8], content: String| -> Result<()> {
        let path = dir.join(name);
        write_atomic(&path, bytes)?;
        written.push((path, content));
        Ok(())
    };
    let study = format!("{}, {}", model.name(), motion.label);

    write(
        "trajectory.csv",
        &trajectory_csv(&model, &r)?,
        "time, coordinates, point positions, muscle lengths and angles".into(),
    )?;

    let moving = motion.moving;
    let moves = |c: &&Coordinate| {
        model
            .coordinate_id(&c.name)
            .is_some_and(|id| moving.contains(&id))
    };
    let coordinate_series: Vec<Series> = model
        .coordinates()
        .iter()
        .filter(moves)
        .map(|c| {
            let k = c.q_index.unwrap_or_default();
            series_over_time(&r, &c.name, |i| to_user(c, r.q[i][k]))
        })
        .collect();
    let units: Vec<&str> = model.coordinates().iter().filter(moves).map(unit).collect();
    let y_unit = if units.iter().all(|u| *u == "deg") {
        "angle (deg)"
    } else if units.iter().all(|u| *u == "m") {
        "position (m)"
    } else {
        "value (deg or m)"
    };
    write(
        "coordinates.svg",
        plot::render_svg(&LinePlot {
            title: format!("Coordinates — {study}"),
            x_label: "time (s)".into(),
            y_label: y_unit.into(),
            series: coordinate_series,
            equal_aspect: false,
        })?
        .as_bytes(),
        "coordinates vs time".into(),
    )?;

    if let Some(p) = end {
        let name = &model.point(p).name;
        let file = if name == "hand_tip" {
            "hand_path.svg".to_string()
        } else {
            format!("{name}_path.svg")
        };
        write(
            &file,
            plot::render_svg(&LinePlot {
                title: format!("Path of {name} — {study}"),
                x_label: "x (m)".into(),
                y_label: "y (m)".into(),
                series: vec![Series {
                    label: name.clone(),
                    points: r
                        .points
                        .iter()
                        .map(|pts| (pts[p.0].x, pts[p.0].y))
                        .collect(),
                }],
                equal_aspect: true,
            })?
            .as_bytes(),
            format!("path of {name}, x–y"),
        )?;
    }

    if !model.muscles().is_empty() {
        let lengths = model
            .muscles()
            .iter()
            .enumerate()
            .map(|(m, muscle)| series_over_time(&r, &muscle.name, |i| r.muscle_length[i][m]))
            .collect();
        write(
            "muscle_lengths.svg",
            plot::render_svg(&LinePlot {
                title: format!("Muscle lengths — {study}"),
                x_label: "time (s)".into(),
                y_label: "length (m)".into(),
                series: lengths,
                equal_aspect: false,
            })?
            .as_bytes(),
            "muscle lengths vs time".into(),
        )?;
        let mut unwrapped = r.muscle_angle.clone();
        unwrap_angles(&mut unwrapped);
        let angles = model
            .muscles()
            .iter()
            .enumerate()
            .map(|(m, muscle)| series_over_time(&r, &muscle.name, |i| unwrapped[i][m].to_degrees()))
            .collect();
        write(
            "muscle_angles.svg",
            plot::render_svg(&LinePlot {
                title: format!("Muscle angles — {study}"),
                x_label: "time (s)".into(),
                y_label: "angle in the x–y plane (deg)".into(),
                series: angles,
                equal_aspect: false,
            })?
            .as_bytes(),
            "muscle line-of-action angles vs time".into(),
        )?;
    }

    let animation = animation::render_svg(&Animation {
        title: format!(
            "{study}, {} samples, {} s",
            r.time.len(),
            num(motion.duration, 2)
        ),
        skeleton: &skeleton,
        time: r.time.clone(),
        frames: r.frames,
        planar: model.is_planar(),
    });
    write(
        "animation.svg",
        animation.as_bytes(),
        "stick-figure animation (animated SVG)".into(),
    )?;

    files_report(dir, &written).print(global.format)
}

fn files_report(dir: &Path, written: &[(PathBuf, String)]) -> Report {
    let mut t = Table::new(
        format!("files written to {}", dir.display()),
        &["file", "content"],
    );
    let mut list = Vec::new();
    for (path, content) in written {
        t.push(vec![path.display().to_string(), content.clone()]);
        list.push(json!({"path": path.display().to_string(), "content": content}));
    }
    Report {
        json: serde_json::Value::Array(list),
        tables: vec![t],
    }
}
