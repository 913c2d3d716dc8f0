//! `borelli muscle analyze`: every muscle of a model over a motion — muscle–tendon length and
//! velocity, the moment arm about every coordinate it crosses, and, for muscles with Hill-type
//! parameters, the fibre length, pennation angle and tendon force at a given activation (and passive,
//! at none) from the muscle–tendon equilibrium — as a CSV and SVG plots; over a recorded motion
//! (`--motion`) or an OpenSim AnalyzeTool setup (`--setup`), also the `.sto` tables OpenSim's
//! MuscleAnalysis writes.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_core::kinematics::{forward_kinematics, moment_arms, muscle_length};
use borelli_core::model::{Coordinate, CoordinateId, Data, Model, MuscleId};
use borelli_core::motion::{CoordinateRange, ProfileKind, TrajectorySpec};
use borelli_core::muscle::{CurveSet, HillTypeMuscle, MuscleTendonEquilibrium};
use borelli_io::opensim::{
    read_analyze_setup_file, read_osim_file, read_storage_file, write_storage, IdTrial,
    IdTrialSettings, OsimModel,
};
use clap::Args;
use serde_json::{json, Value};

use super::{cell, parse_activation, set_key, CurvesArg, Files, TendonArg};
use crate::coordinates::{self, to_user, unit};
use crate::model_arg::ModelArgs;
use crate::output::{csv_bytes, json_num, num, range_and_peak, Format, GlobalArgs, Report, Table};
use crate::parse::parse_trajectory;
use crate::plot::{render_svg, LinePlot, Series};

/// Analyse every muscle of a model over a motion: muscle_analysis.csv and plots of lengths, moment
/// arms, pennation and tendon forces, written into the output directory.
///
/// Muscles whose model gives their physiology (the NotesBook arm's and elbow's biceps and triceps,
/// an OpenSim model's muscles, a model file's muscles with a [muscles.physiology] table) get their
/// fibre length, pennation angle and tendon force from the muscle–tendon equilibrium at the
/// motion's muscle–tendon velocity, with their own parameters and the --curves and --tendon asked
/// for (OpenSim's tables: with each muscle's own curves and tendon); the others get their geometry
/// only, and the summary says so.
///
/// The motion is a synthetic --trajectory, a recorded --motion (a .mot/.sto of coordinates, as IK
/// writes it, on an .osim MODEL), or the coordinates file of an OpenSim AnalyzeTool --setup with a
/// MuscleAnalysis. A recorded motion is prepared as OpenSim's tools prepare it (padded, optionally
/// low-pass filtered, splined for the speeds) and also written as OpenSim's MuscleAnalysis tables:
/// NAME_MuscleAnalysis_Length.sto, _FiberLength.sto, _TendonLength.sto and (always with --motion,
/// with compute_moments in a setup) _MomentArm_COORD.sto and _Moment_COORD.sto (tendon force ×
/// moment arm at --activation).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli muscle analyze notesbook-elbow --trajectory cycloidal:elbow_flexion=0..145:2
  borelli muscle analyze notesbook-elbow --trajectory linear:elbow_flexion=145..0:1 --activation 0.5 --tendon rigid
  borelli muscle analyze notesbook-arm --curves degroote2016 --output arm-muscles
  borelli muscle analyze subject01_simbody.osim --motion subject01_walk1_ik.mot --lowpass 6 --time-range 0.5 1.5
  borelli muscle analyze --setup Setup_Analyze.xml")]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The motion: KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION, KIND one of cycloidal, linear,
    /// quintic (degrees, metres, seconds) [default: every unlocked coordinate with a finite range
    /// from its minimum to its maximum, cycloidal, 2 s].
    #[arg(long, value_name = "SPEC", value_parser = parse_trajectory, conflicts_with_all = ["motion", "setup"])]
    pub trajectory: Option<TrajectorySpec>,
    /// A recorded motion (.mot/.sto of coordinates: rotational ones in degrees when its header says
    /// inDegrees=yes) on an .osim MODEL, analysed at its own time stamps.
    #[arg(long, value_name = "FILE.mot", conflicts_with = "setup")]
    pub motion: Option<PathBuf>,
    /// Low-pass cutoff for --motion's coordinates, Hz (OpenSim's padded, zero-phase third-order
    /// Butterworth filter) [default: not filtered].
    #[arg(long, value_name = "HZ", requires = "motion")]
    pub lowpass: Option<f64>,
    /// First and last times of --motion analysed, s [default: the whole motion].
    #[arg(long, num_args = 2, value_names = ["A", "B"], requires = "motion")]
    pub time_range: Option<Vec<f64>>,
    /// An OpenSim AnalyzeTool setup (.xml) with a MuscleAnalysis: its model, coordinates file, time
    /// range, low-pass cutoff, muscle and coordinate lists, paths relative to the setup file;
    /// written to its results_directory, or --output. MODEL is not used.
    #[arg(long, value_name = "SETUP.xml")]
    pub setup: Option<PathBuf>,
    /// Samples of a --trajectory, first and last included.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: u32,
    /// Directory the files are written into (created if missing) [default: muscle-analysis; with
    /// --setup, its results_directory].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Published curve sets of the Hill-type muscles.
    #[arg(long, value_enum, value_name = "SET", default_value_t = CurvesArg::Both)]
    pub curves: CurvesArg,
    /// How the tendons are modelled.
    #[arg(long, value_enum, default_value_t = TendonArg::Compliant)]
    pub tendon: TendonArg,
    /// Activation of every Hill-type muscle, 0 (passive) to 1 (maximal).
    #[arg(long, value_name = "A", default_value = "1", value_parser = parse_activation)]
    pub activation: f64,
}

/// Duration of the default sweep, s.
const DEFAULT_DURATION: f64 = 2.0;

/// Every unlocked coordinate with a finite range, from its minimum to its maximum (user units).
fn default_motion(model: &Model) -> Result<TrajectorySpec> {
    let coordinates: Vec<CoordinateRange> = model
        .coordinates()
        .iter()
        .filter(|c| !c.locked && c.q_index.is_some())
        .filter(|c| c.range[0].is_finite() && c.range[1].is_finite())
        .map(|c| CoordinateRange {
            name: c.name.clone(),
            start: to_user(c, c.range[0]),
            end: to_user(c, c.range[1]),
        })
        .collect();
    if coordinates.is_empty() {
        bail!(
            "model '{}' has no unlocked coordinate with a finite range to sweep; give the motion with --trajectory",
            model.name()
        );
    }
    Ok(TrajectorySpec {
        kind: ProfileKind::Cycloidal,
        coordinates,
        duration: DEFAULT_DURATION,
    })
}

/// One Hill-type muscle's state at one sample, for one curve set.
#[derive(Clone, Copy)]
struct FibreSample {
    /// m; NaN when the unit is slack (its fibre length is then not set by mechanics).
    fibre_length: f64,
    /// rad; NaN when slack.
    pennation: f64,
    /// N, at the requested activation.
    tendon_force: f64,
    /// N, at zero activation.
    passive_force: f64,
}

/// One muscle over the motion.
struct MuscleHistory {
    id: MuscleId,
    length: Vec<f64>,
    /// m/s, positive lengthening.
    velocity: Vec<f64>,
    /// Moment arms per sample, len nv.
    arms: Vec<Vec<f64>>,
    /// The coordinates it crosses: a nonzero moment arm somewhere along the motion.
    crossed: Vec<CoordinateId>,
    /// Per curve set, per sample; empty without Hill-type parameters.
    fibres: Vec<(CurveSet, Vec<FibreSample>)>,
}

fn fibre_sample(
    unit: &HillTypeMuscle,
    length: f64,
    velocity: f64,
    activation: f64,
) -> Result<FibreSample> {
    let active = unit.equilibrium(length, velocity, activation)?;
    let passive = unit.equilibrium(length, velocity, 0.0)?;
    let (fibre_length, pennation) = match active {
        MuscleTendonEquilibrium::Taut(s) => (s.fibre_length, s.pennation_angle),
        MuscleTendonEquilibrium::Slack => (f64::NAN, f64::NAN),
    };
    Ok(FibreSample {
        fibre_length,
        pennation,
        tendon_force: active.tendon_force(),
        passive_force: passive.tendon_force(),
    })
}

/// A moment arm counts as crossing above this magnitude, m.
const CROSSING_ARM: f64 = 1e-9;

/// The motion analysed: sample times (s), q (len nq) and q̇ (len nv) per sample, the coordinates
/// that move, and its description for titles.
struct Motion {
    times: Vec<f64>,
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    moving: Vec<CoordinateId>,
    description: String,
}

/// Where and how the OpenSim MuscleAnalysis tables are written.
struct OpenSimTables {
    /// `<tool name>_<analysis name>`, the start of every file name.
    prefix: String,
    /// The coordinates of the MomentArm_ and Moment_ tables.
    coordinates: Vec<CoordinateId>,
    /// Whether those tables are written (OpenSim 4 writes both or neither).
    compute_moments: bool,
}

pub fn run(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<()> {
    if let Some(setup) = &args.setup {
        return run_setup(setup, args, global);
    }
    if let Some(file) = &args.motion {
        let model = &args.model.model;
        if !model.to_ascii_lowercase().ends_with(".osim") {
            bail!("--motion needs an OpenSim model (.osim) as MODEL, found '{model}'");
        }
        let time_range = args.time_range.as_deref().map(|r| (r[0], r[1]));
        if let Some((a, b)) = time_range {
            if !(a.is_finite() && b.is_finite() && a <= b) {
                bail!("--time-range {a} {b}: the first time must be finite and not after the last");
            }
        }
        let settings = IdTrialSettings {
            lowpass_cutoff: args.lowpass,
            time_range,
        };
        let osim = &read_osim_file(model)?;
        let motion = recorded_motion(osim, file, settings)?;
        warn_model(osim, global);
        let name = osim.model.name().to_string();
        let tables = OpenSimTables {
            prefix: format!("{name}_MuscleAnalysis"),
            coordinates: (0..osim.model.coordinates().len())
                .map(CoordinateId)
                .collect(),
            compute_moments: true,
        };
        let muscles: Vec<MuscleId> = (0..osim.model.muscles().len()).map(MuscleId).collect();
        let dir = args.output.clone().unwrap_or_else(default_output);
        return analyse(
            &osim.model,
            &muscles,
            &motion,
            &dir,
            Some(&tables),
            args,
            global,
        );
    }
    let model = args.model.load()?;
    if model.muscles().is_empty() {
        bail!("model '{}' has no muscles to analyse", model.name());
    }
    let spec = match &args.trajectory {
        Some(spec) => spec.clone(),
        None => default_motion(&model)?,
    };
    let (trajectory, moving) = coordinates::resolve_trajectory(&model, &spec, global)?;
    let samples = trajectory.sample(args.samples as usize)?;
    let motion = Motion {
        times: samples.times,
        q: samples.q,
        v: samples.v,
        moving,
        description: spec.to_string(),
    };
    let muscles: Vec<MuscleId> = (0..model.muscles().len()).map(MuscleId).collect();
    let dir = args.output.clone().unwrap_or_else(default_output);
    analyse(&model, &muscles, &motion, &dir, None, args, global)
}

fn default_output() -> PathBuf {
    PathBuf::from("muscle-analysis")
}

/// The model's parts Borelli does not represent, on stderr.
fn warn_model(osim: &OsimModel, global: &GlobalArgs) {
    if !osim.warnings.is_empty() {
        global.note(format!(
            "{} parts of model '{}' are not represented (wrap surfaces, moving path points); muscle paths go through the fixed points only",
            osim.warnings.len(),
            osim.model.name()
        ));
    }
}

/// A recorded motion on `osim`: the coordinates file prepared as OpenSim's AnalyzeTool prepares
/// it — padded, resampled and low-pass filtered when a cutoff is given, rotational columns in
/// radians, quintic splines for q and q̇ — the same preparation as the InverseDynamicsTool's,
/// analysed at the file's own time stamps in the range.
fn recorded_motion(osim: &OsimModel, file: &Path, settings: IdTrialSettings) -> Result<Motion> {
    let table = read_storage_file(file)?;
    let origin = file.display().to_string();
    let trial = IdTrial::new(osim.clone().into(), &table, &origin, None, settings)?;
    let model = &trial.model().model;
    let times = trial.times().to_vec();
    let (mut q, mut v) = (
        Vec::with_capacity(times.len()),
        Vec::with_capacity(times.len()),
    );
    for &t in &times {
        let (qi, vi, _) = trial.state_at(t);
        q.push(qi);
        v.push(vi);
    }
    let moving = model
        .coordinates()
        .iter()
        .enumerate()
        .filter(|(_, c)| table.column(&c.name).is_some())
        .map(|(i, _)| CoordinateId(i))
        .collect();
    Ok(Motion {
        times,
        q,
        v,
        moving,
        description: origin,
    })
}

/// `--setup`: the AnalyzeTool's MuscleAnalysis, written to its results directory or --output.
fn run_setup(path: &Path, args: &AnalyzeArgs, global: &GlobalArgs) -> Result<()> {
    let setup = read_analyze_setup_file(path)?;
    let missing = |what: &str| anyhow::anyhow!("{}: the setup names no {what}", path.display());
    let model_file = setup
        .model_file
        .as_ref()
        .ok_or_else(|| missing("<model_file>"))?;
    let coordinates = setup
        .coordinates_file
        .as_ref()
        .ok_or_else(|| missing("<coordinates_file>"))?;
    if let Some((a, b)) = setup.time_range {
        if a > b {
            bail!(
                "{}: <initial_time> {a} is after <final_time> {b}",
                path.display()
            );
        }
    }
    let settings = IdTrialSettings {
        lowpass_cutoff: setup.lowpass_cutoff_frequency_for_coordinates,
        time_range: setup.time_range,
    };
    let osim = &read_osim_file(model_file)?;
    let motion = recorded_motion(osim, coordinates, settings)
        .with_context(|| format!("--setup {}", path.display()))?;
    warn_model(osim, global);
    let model = &osim.model;
    let analysis = &setup.muscle_analysis;
    // An empty list means every item, as in OpenSim's `all`.
    let listed = |list: &[String], tag: &str, find: &dyn Fn(&str) -> Option<usize>, all: usize| {
        if list.is_empty() {
            return Ok((0..all).collect::<Vec<_>>());
        }
        list.iter()
            .map(|name| {
                find(name).with_context(|| {
                    format!(
                        "{}: <{tag}> names '{name}', which model '{}' does not have",
                        path.display(),
                        model.name()
                    )
                })
            })
            .collect::<Result<Vec<_>>>()
    };
    let muscles: Vec<MuscleId> = listed(
        &analysis.muscles,
        "muscle_list",
        &|n| model.muscle_id(n).map(|m| m.0),
        model.muscles().len(),
    )?
    .into_iter()
    .map(MuscleId)
    .collect();
    let coordinates: Vec<CoordinateId> = listed(
        &analysis.moment_arm_coordinates,
        "moment_arm_coordinate_list",
        &|n| model.coordinate_id(n).map(|c| c.0),
        model.coordinates().len(),
    )?
    .into_iter()
    .map(CoordinateId)
    .collect();
    let tables = OpenSimTables {
        prefix: format!("{}_{}", setup.name, analysis.name),
        coordinates,
        compute_moments: analysis.compute_moments,
    };
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| setup.results_directory.clone());
    analyse(model, &muscles, &motion, &dir, Some(&tables), args, global)
}

/// Every muscle of `muscles` over `motion`: the CSV, the plots and the summary, and OpenSim's
/// tables when `tables` says how.
#[allow(clippy::too_many_arguments)]
fn analyse(
    model: &Model,
    muscles: &[MuscleId],
    motion: &Motion,
    dir: &Path,
    tables: Option<&OpenSimTables>,
    args: &AnalyzeArgs,
    global: &GlobalArgs,
) -> Result<()> {
    if muscles.is_empty() {
        bail!("model '{}' has no muscles to analyse", model.name());
    }
    let sets = args.curves.sets();
    let n = motion.times.len();
    let mut histories: Vec<MuscleHistory> = muscles
        .iter()
        .map(|&id| MuscleHistory {
            id,
            length: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            arms: Vec::with_capacity(n),
            crossed: Vec::new(),
            fibres: Vec::new(),
        })
        .collect();
    let mut data = Data::new(model);
    let mut arms = vec![0.0; model.nv()];
    let bar = crate::output::ProgressDisplay::new(global, "muscles", "samples");
    for i in 0..n {
        forward_kinematics(model, &mut data, &motion.q[i])?;
        for h in &mut histories {
            h.length.push(muscle_length(model, &mut data, h.id));
            moment_arms(model, &mut data, h.id, &mut arms)?;
            // dL/dt = Σ (∂L/∂q) q̇ = −Σ r q̇.
            let velocity: f64 = -arms
                .iter()
                .zip(&motion.v[i])
                .map(|(r, v)| r * v)
                .sum::<f64>();
            h.velocity.push(velocity);
            h.arms.push(arms.clone());
        }
        bar.update(i + 1, n);
    }
    drop(bar);
    for h in &mut histories {
        h.crossed = (0..model.coordinates().len())
            .map(CoordinateId)
            .filter(|&c| {
                let k = model.coordinate(c).v_index;
                h.arms.iter().any(|a| a[k].abs() > CROSSING_ARM)
            })
            .collect();
        let muscle = model.muscle(h.id);
        let name = &muscle.name;
        let Some(physiology) = &muscle.physiology else {
            continue;
        };
        for set in &sets {
            let unit = HillTypeMuscle {
                parameters: physiology.parameters,
                curves: *set,
                tendon: args.tendon.model(),
            };
            let fibres = fibre_history(&unit, h, &motion.times, args.activation, name, args)?;
            h.fibres.push((*set, fibres));
        }
    }
    let samples = motion;
    let moving = &motion.moving;
    let spec = &motion.description;

    // Along one coordinate the plots read against it (the book's joint-angle plots); else time.
    let along: Option<&Coordinate> = match moving.as_slice() {
        [only] => Some(model.coordinate(*only)),
        _ => None,
    };
    let x_values: Vec<f64> = match along {
        Some(c) => {
            let k = c.q_index.unwrap_or_default();
            samples.q.iter().map(|q| to_user(c, q[k])).collect()
        }
        None => samples.times.clone(),
    };
    let x_label = match along {
        Some(c) => format!("{} ({})", c.name, unit(c)),
        None => "time (s)".into(),
    };
    let series = |label: String, values: &dyn Fn(usize) -> f64| Series {
        label,
        points: (0..n).map(|i| (x_values[i], values(i))).collect(),
    };

    let mut files = Files::in_dir(dir)?;
    if let Some(tables) = tables {
        write_opensim_tables(&mut files, model, &histories, motion, tables, &sets, args)?;
    }
    files.write(
        "muscle_analysis.csv",
        &analysis_csv(model, moving, &samples.times, &samples.q, &histories)?,
        "per sample: coordinates; per muscle: length, velocity, moment arms; fibre length, \
         pennation, tendon and passive force where Hill-type parameters exist",
    )?;
    let study = format!("{}, {}", model.name(), spec);
    let mut lengths = Vec::new();
    let mut moment_arm_series = Vec::new();
    let mut pennation = Vec::new();
    let mut forces = Vec::new();
    for h in &histories {
        let name = &model.muscle(h.id).name;
        lengths.push(series(format!("{name} muscle–tendon"), &|i| h.length[i]));
        for &c in &h.crossed {
            let k = model.coordinate(c).v_index;
            moment_arm_series.push(series(
                format!("{name} about {}", model.coordinate(c).name),
                &|i| h.arms[i][k],
            ));
        }
        for (set, fibres) in &h.fibres {
            lengths.push(series(format!("{name} fibre, {}", set.name()), &|i| {
                fibres[i].fibre_length
            }));
            pennation.push(series(format!("{name}, {}", set.name()), &|i| {
                fibres[i].pennation.to_degrees()
            }));
            forces.push(series(
                format!("{name}, {}, a = {}", set.name(), num(args.activation, 2)),
                &|i| fibres[i].tendon_force,
            ));
            forces.push(series(format!("{name}, {}, passive", set.name()), &|i| {
                fibres[i].passive_force
            }));
        }
    }
    let plot = |title: &str, y_label: &str, series: Vec<Series>| LinePlot {
        title: format!("{title} — {study}"),
        x_label: x_label.clone(),
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    };
    files.write(
        "muscle_lengths.svg",
        render_svg(&plot(
            "Muscle–tendon and fibre lengths",
            "length (m)",
            lengths,
        ))?
        .as_bytes(),
        "muscle–tendon lengths and fibre lengths",
    )?;
    files.write(
        "moment_arms.svg",
        render_svg(&plot(
            "Moment arms",
            "moment arm −∂L/∂q (m)",
            moment_arm_series,
        ))?
        .as_bytes(),
        "moment arm of every muscle about every coordinate it crosses",
    )?;
    if !forces.is_empty() {
        files.write(
            "pennation.svg",
            render_svg(&plot(
                "Pennation angles",
                "pennation angle α (deg)",
                pennation,
            ))?
            .as_bytes(),
            "pennation angles of the Hill-type muscles",
        )?;
        files.write(
            "tendon_forces.svg",
            render_svg(&plot(
                &format!("Tendon forces ({} tendon)", args.tendon.name()),
                "tendon force (N)",
                forces,
            ))?
            .as_bytes(),
            "tendon forces at the activation and passive",
        )?;
    }

    let (summary, summary_json) = summary(model, &histories, args);
    if global.format != Format::Table {
        // The table shows its notes; other formats carry the facts in their fields.
        for note in &summary.notes {
            global.note(note);
        }
    }
    let (files_table, files_json) = files.report();
    Report {
        json: json!({
            "model": model.name(),
            "trajectory": spec,
            "samples": n,
            "activation": json_num(args.activation),
            "tendon": args.tendon.name(),
            "muscles": summary_json,
            "files": files_json,
        }),
        tables: vec![summary, files_table],
    }
    .print(global.format)
}

/// One Hill-type unit's fibre states over the motion.
fn fibre_history(
    unit: &HillTypeMuscle,
    h: &MuscleHistory,
    times: &[f64],
    activation: f64,
    name: &str,
    args: &AnalyzeArgs,
) -> Result<Vec<FibreSample>> {
    (0..times.len())
        .map(|i| {
            fibre_sample(unit, h.length[i], h.velocity[i], activation).with_context(|| {
                format!(
                    "{name} ({}, {} tendon) at t = {} s",
                    unit.curves.name(),
                    args.tendon.name(),
                    num(times[i], 4)
                )
            })
        })
        .collect()
}

/// OpenSim's MuscleAnalysis tables (OpenSim's `MuscleAnalysis` analysis, its storages `Length`,
/// `FiberLength`, `TendonLength` and, with compute_moments, `MomentArm_<coordinate>` and
/// `Moment_<coordinate>`), one column per muscle. Fibre and tendon lengths come from the equilibrium with the muscle's own curves
/// and tendon at --activation (the tendon length l_MT − l_M cos α; a slack unit's tendon at its
/// slack length, its fibre NaN); a moment is the tendon force times the moment arm.
#[allow(clippy::too_many_arguments)]
fn write_opensim_tables(
    files: &mut Files,
    model: &Model,
    histories: &[MuscleHistory],
    motion: &Motion,
    tables: &OpenSimTables,
    sets: &[CurveSet],
    args: &AnalyzeArgs,
) -> Result<()> {
    let labels: Vec<String> = histories
        .iter()
        .map(|h| model.muscle(h.id).name.clone())
        .collect();
    let n = motion.times.len();
    let mut fibre = Vec::with_capacity(histories.len());
    let mut tendon = Vec::with_capacity(histories.len());
    let mut force = Vec::with_capacity(histories.len());
    for h in histories {
        let muscle = model.muscle(h.id);
        let name = &muscle.name;
        // The muscle's own curves (the first of --curves when its source's are not Borelli's)
        // and tendon, as OpenSim computes the tables.
        match muscle.hill_type_muscle(sets[0]) {
            Some(unit) => {
                let parameters = unit.parameters;
                let states = fibre_history(&unit, h, &motion.times, args.activation, name, args)?;
                fibre.push(states.iter().map(|f| f.fibre_length).collect::<Vec<_>>());
                tendon.push(
                    states
                        .iter()
                        .zip(&h.length)
                        .map(|(f, length)| {
                            if f.fibre_length.is_nan() {
                                parameters.tendon_slack_length
                            } else {
                                length - f.fibre_length * f.pennation.cos()
                            }
                        })
                        .collect::<Vec<_>>(),
                );
                force.push(states.iter().map(|f| f.tendon_force).collect::<Vec<_>>());
            }
            None => {
                fibre.push(vec![f64::NAN; n]);
                tendon.push(vec![f64::NAN; n]);
                force.push(vec![f64::NAN; n]);
            }
        }
    }
    let mut write = |store: &str, columns: Vec<Vec<f64>>, content: String| -> Result<()> {
        let table = borelli_io::opensim::Table::new(
            store,
            labels.clone(),
            motion.times.clone(),
            columns,
            true,
        )?;
        files.write(
            &format!("{}_{store}.sto", tables.prefix),
            write_storage(&table, 8).as_bytes(),
            content,
        )
    };
    write(
        "Length",
        histories.iter().map(|h| h.length.clone()).collect(),
        "OpenSim MuscleAnalysis: muscle–tendon lengths (m)".into(),
    )?;
    write(
        "FiberLength",
        fibre,
        "OpenSim MuscleAnalysis: fibre lengths (m)".into(),
    )?;
    write(
        "TendonLength",
        tendon,
        "OpenSim MuscleAnalysis: tendon lengths (m)".into(),
    )?;
    // OpenSim 4 records moment arms, like moments, only with compute_moments.
    if !tables.compute_moments {
        return Ok(());
    }
    for &c in &tables.coordinates {
        let coordinate = model.coordinate(c);
        let k = coordinate.v_index;
        let arms: Vec<Vec<f64>> = histories
            .iter()
            .map(|h| h.arms.iter().map(|a| a[k]).collect())
            .collect();
        let moments = arms
            .iter()
            .zip(&force)
            .map(|(r, f)| r.iter().zip(f).map(|(r, f)| r * f).collect())
            .collect();
        write(
            &format!("Moment_{}", coordinate.name),
            moments,
            format!(
                "OpenSim MuscleAnalysis: moments about {} (N·m or N)",
                coordinate.name
            ),
        )?;
        write(
            &format!("MomentArm_{}", coordinate.name),
            arms,
            format!(
                "OpenSim MuscleAnalysis: moment arms about {} (m)",
                coordinate.name
            ),
        )?;
    }
    Ok(())
}

fn summary(model: &Model, histories: &[MuscleHistory], args: &AnalyzeArgs) -> (Table, Value) {
    let mut t = Table::new(
        format!(
            "muscles of {} (activation {}, {} tendon)",
            model.name(),
            num(args.activation, 2),
            args.tendon.name()
        ),
        &[
            "muscle",
            "length min (m)",
            "length max (m)",
            "crosses",
            "curves",
            "peak tendon force (N)",
            "peak passive force (N)",
        ],
    );
    let mut list = Vec::new();
    for h in histories {
        let name = &model.muscle(h.id).name;
        let (lo, hi, _) = range_and_peak(&h.length);
        let crossed: Vec<&str> = h
            .crossed
            .iter()
            .map(|&c| model.coordinate(c).name.as_str())
            .collect();
        let crosses = if crossed.is_empty() {
            "-".to_string()
        } else {
            crossed.join(" ")
        };
        let arms_json: Vec<Value> = h
            .crossed
            .iter()
            .map(|&c| {
                let k = model.coordinate(c).v_index;
                let (a, b, _) = range_and_peak(&h.arms.iter().map(|r| r[k]).collect::<Vec<_>>());
                json!({"coordinate": model.coordinate(c).name, "min_m": json_num(a), "max_m": json_num(b)})
            })
            .collect();
        if h.fibres.is_empty() {
            t.push(vec![
                name.clone(),
                num(lo, 4),
                num(hi, 4),
                crosses.clone(),
                "geometry only".into(),
                "-".into(),
                "-".into(),
            ]);
            t.notes.push(format!(
                "{name}: geometry only — this muscle of model '{}' carries no physiology (Hill-type \
                 parameters F₀, l_M0, l_s, α₀, v_max), so no fibre length, pennation or force",
                model.name()
            ));
        }
        let mut fibres_json = Vec::new();
        for (set, fibres) in &h.fibres {
            let (_, peak, _) =
                range_and_peak(&fibres.iter().map(|f| f.tendon_force).collect::<Vec<_>>());
            let (_, passive, _) =
                range_and_peak(&fibres.iter().map(|f| f.passive_force).collect::<Vec<_>>());
            let slack = fibres.iter().filter(|f| f.fibre_length.is_nan()).count();
            if slack > 0 {
                t.notes.push(format!(
                    "{name} ({}): slack at {slack} of {} samples (no fibre length there)",
                    set.name(),
                    fibres.len()
                ));
            }
            t.push(vec![
                name.clone(),
                num(lo, 4),
                num(hi, 4),
                crosses.clone(),
                set.name().into(),
                num(peak, 1),
                num(passive, 1),
            ]);
            fibres_json.push(json!({
                "curves": set_key(set),
                "peak_tendon_force_N": json_num(peak),
                "peak_passive_force_N": json_num(passive),
                "slack_samples": slack,
            }));
        }
        list.push(json!({
            "name": name,
            "hill_parameters": !h.fibres.is_empty(),
            "length_min_m": json_num(lo),
            "length_max_m": json_num(hi),
            "moment_arms": arms_json,
            "fibres": fibres_json,
        }));
    }
    (t, Value::Array(list))
}

fn analysis_csv(
    model: &Model,
    moving: &[CoordinateId],
    times: &[f64],
    q: &[Vec<f64>],
    histories: &[MuscleHistory],
) -> Result<Vec<u8>> {
    let mut headers = vec!["time_s".to_string()];
    headers.extend(
        moving
            .iter()
            .map(|&c| coordinates::key(model.coordinate(c))),
    );
    for h in histories {
        let name = &model.muscle(h.id).name;
        headers.push(format!("{name}_length_m"));
        headers.push(format!("{name}_velocity_m_per_s"));
        for &c in &h.crossed {
            headers.push(format!("{name}_moment_arm_{}_m", model.coordinate(c).name));
        }
        for (set, _) in &h.fibres {
            let k = set_key(set);
            headers.extend([
                format!("{name}_{k}_fibre_length_m"),
                format!("{name}_{k}_pennation_deg"),
                format!("{name}_{k}_tendon_force_N"),
                format!("{name}_{k}_passive_force_N"),
            ]);
        }
    }
    let rows: Vec<Vec<String>> = (0..times.len())
        .map(|i| {
            let mut row = vec![cell(times[i])];
            for &c in moving {
                let coordinate = model.coordinate(c);
                let k = coordinate.q_index.unwrap_or_default();
                row.push(cell(to_user(coordinate, q[i][k])));
            }
            for h in histories {
                row.push(cell(h.length[i]));
                row.push(cell(h.velocity[i]));
                for &c in &h.crossed {
                    row.push(cell(h.arms[i][model.coordinate(c).v_index]));
                }
                for (_, fibres) in &h.fibres {
                    let f = fibres[i];
                    row.extend([
                        cell(f.fibre_length),
                        cell(f.pennation.to_degrees()),
                        cell(f.tendon_force),
                        cell(f.passive_force),
                    ]);
                }
            }
            row
        })
        .collect();
    Ok(csv_bytes(&headers, &rows)?)
}
