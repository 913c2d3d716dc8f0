//! `borelli muscle analyze`: every muscle of a model over a motion — muscle–tendon length and
//! velocity, the moment arm about every coordinate it crosses, and, for muscles with Hill-type
//! parameters, the fibre length, pennation angle and tendon force at a given activation (and passive,
//! at none) from the muscle–tendon equilibrium — as a CSV and SVG plots.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use borelli_core::kinematics::{forward_kinematics, moment_arms, muscle_length};
use borelli_core::model::{Coordinate, CoordinateId, Data, Model, MuscleId};
use borelli_core::motion::{CoordinateRange, ProfileKind, TrajectorySpec};
use borelli_core::muscle::{CurveSet, HillTypeMuscle, MuscleTendonEquilibrium};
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
/// Muscles with Hill-type parameters (the NotesBook arm's and elbow's biceps) get their fibre
/// length, pennation angle and tendon force from the muscle–tendon equilibrium at the motion's
/// muscle–tendon velocity; the others get their geometry only, and the summary says so.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli muscle analyze notesbook-elbow --trajectory cycloidal:elbow_flexion=0..145:2
  borelli muscle analyze notesbook-elbow --trajectory linear:elbow_flexion=145..0:1 --activation 0.5 --tendon rigid
  borelli muscle analyze notesbook-arm --curves degroote2016 --output arm-muscles")]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The motion: KIND:COORD=FROM..TO[,COORD=FROM..TO…]:DURATION, KIND one of cycloidal, linear,
    /// quintic (degrees, metres, seconds) [default: every unlocked coordinate with a finite range
    /// from its minimum to its maximum, cycloidal, 2 s].
    #[arg(long, value_name = "SPEC", value_parser = parse_trajectory)]
    pub trajectory: Option<TrajectorySpec>,
    /// Samples of the motion, first and last included.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub samples: u32,
    /// Directory the files are written into (created if missing).
    #[arg(long, short, value_name = "DIR", default_value = "muscle-analysis")]
    pub output: PathBuf,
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

pub fn run(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<()> {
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
    let sets = args.curves.sets();
    let n = samples.times.len();

    let mut histories: Vec<MuscleHistory> = (0..model.muscles().len())
        .map(|m| MuscleHistory {
            id: MuscleId(m),
            length: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            arms: Vec::with_capacity(n),
            crossed: Vec::new(),
            fibres: Vec::new(),
        })
        .collect();
    let mut data = Data::new(&model);
    let mut arms = vec![0.0; model.nv()];
    for i in 0..n {
        forward_kinematics(&model, &mut data, &samples.q[i])?;
        for h in &mut histories {
            h.length.push(muscle_length(&model, &mut data, h.id));
            moment_arms(&model, &mut data, h.id, &mut arms)?;
            // dL/dt = Σ (∂L/∂q) q̇ = −Σ r q̇.
            let velocity: f64 = -arms
                .iter()
                .zip(&samples.v[i])
                .map(|(r, v)| r * v)
                .sum::<f64>();
            h.velocity.push(velocity);
            h.arms.push(arms.clone());
        }
    }
    for h in &mut histories {
        h.crossed = (0..model.coordinates().len())
            .map(CoordinateId)
            .filter(|&c| {
                let k = model.coordinate(c).v_index;
                h.arms.iter().any(|a| a[k].abs() > CROSSING_ARM)
            })
            .collect();
        let name = &model.muscle(h.id).name;
        let Some(parameters) = args.model.hill_parameters(name) else {
            continue;
        };
        for set in &sets {
            let unit = HillTypeMuscle {
                parameters,
                curves: *set,
                tendon: args.tendon.model(),
            };
            let fibres = (0..n)
                .map(|i| {
                    fibre_sample(&unit, h.length[i], h.velocity[i], args.activation).with_context(
                        || {
                            format!(
                                "{name} ({}, {} tendon) at t = {} s",
                                set.name(),
                                args.tendon.name(),
                                num(samples.times[i], 4)
                            )
                        },
                    )
                })
                .collect::<Result<Vec<_>>>()?;
            h.fibres.push((*set, fibres));
        }
    }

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

    let mut files = Files::in_dir(&args.output)?;
    files.write(
        "muscle_analysis.csv",
        &analysis_csv(&model, &moving, &samples.times, &samples.q, &histories)?,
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

    let (summary, summary_json) = summary(&model, &histories, args);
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
            "trajectory": spec.to_string(),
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
                "{name}: geometry only — Borelli has no Hill-type parameters (F₀, l_M0, l_s, α₀, v_max) \
                 for this muscle of model '{}', so no fibre length, pennation or force",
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
