//! `borelli muscle curves`: every curve of NotesBook chapter 3 as an SVG plot and a CSV of the same
//! samples — Hill's force–velocity curve with its power, fibre force–length, tendon force–strain,
//! tendon force against pennation and force against cross-sectional area, the activation step
//! response, the twitch and its summation, tetanus against stimulation frequency, motor-unit
//! recruitment, and a model muscle's moment–angle curve — with the key numbers on stdout.

use std::f64::consts::E;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use borelli_core::kinematics::{forward_kinematics, moment_arms};
use borelli_core::model::{CoordinateId, Data, Model, MuscleId};
use borelli_core::muscle::pennation::tendon_force_from_fibre_force;
use borelli_core::muscle::{
    fibre_force_from_pcsa, sample_muscle_moment, simulate_activation, ActivationSettings, CurveSet,
    Excitation, HillMuscle, HillTypeMuscle, MomentSample, MotorUnitPool, MotorUnitPoolSettings,
    MuscleTendonParameters, StimulusTrain, Thelen2003Curves, Twitch, FUSION_RIPPLE,
};
use borelli_core::notesbook::{NOTESBOOK_PCSA, NOTESBOOK_SUSTAINED_RATE};
use borelli_core::statics::ContractionType;
use clap::Args;
use serde_json::{json, Value};

use super::{activation_dynamics, cell, set_key, CurvesArg, Files, TendonArg};
use crate::coordinates::{self, to_user, unit};
use crate::model_arg::{names, ModelArgs, Subject};
use crate::output::{csv_bytes, json_num, num, GlobalArgs, Report, Table};
use crate::plot::{render_svg_with_markers, LinePlot, Marker, Series};

/// Plot every muscle curve of NotesBook chapter 3 into the output directory (an SVG and a CSV of
/// the same samples for each) and print the files and key numbers.
///
/// The curves are drawn for a generic muscle: F₀ = 900 N (the book's 10 cm² at 90 N/cm²), optimal
/// fibre length 0.10 m, tendon slack length 0.20 m, no pennation, v_max = 10 l_M0/s (so
/// v₀ = 1 m/s), Hill curvature a/F₀ = 0.25 (Thelen 2003) and eccentric plateau 1.8 F₀. The
/// moment–angle curve is drawn for a muscle of a model (default: the NotesBook elbow's biceps).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli muscle curves                              # everything into muscle-curves/
  borelli muscle curves --curves thelen2003 --output thelen
  borelli muscle curves --model notesbook-arm --muscle biceps --coordinate elbow_flexion --tendon rigid")]
pub struct CurvesArgs {
    /// Directory the files are written into (created if missing).
    #[arg(long, short, value_name = "DIR", default_value = "muscle-curves")]
    pub output: PathBuf,
    /// Published curve sets to draw.
    #[arg(long, value_enum, value_name = "SET", default_value_t = CurvesArg::Both)]
    pub curves: CurvesArg,
    /// Model of the moment–angle curve: a built-in name or a model file.
    #[arg(long, value_name = "MODEL", default_value = "notesbook-elbow")]
    pub model: String,
    /// Subject (sex) of a built-in model that has both [default: male].
    #[arg(long, visible_alias = "sex", value_enum)]
    pub subject: Option<Subject>,
    /// Muscle of the moment–angle curve (it needs Hill-type parameters).
    #[arg(long, value_name = "NAME", default_value = "biceps")]
    pub muscle: String,
    /// Coordinate the moment–angle curve sweeps over its range [default: the free coordinate about
    /// which the muscle has the largest moment arm at mid-range].
    #[arg(long, value_name = "COORD")]
    pub coordinate: Option<String>,
    /// Tendon of the moment–angle curve.
    #[arg(long, value_enum, default_value_t = TendonArg::Compliant)]
    pub tendon: TendonArg,
}

/// The generic muscle's optimal fibre length, m: the longest fibre the book gives (10–100 mm).
const GENERIC_OPTIMAL_FIBRE_LENGTH: f64 = 0.10;
/// The generic muscle's tendon slack length, m: twice its fibre.
const GENERIC_TENDON_SLACK_LENGTH: f64 = 0.20;
/// Maximum contraction velocity, optimal fibre lengths per second (Thelen 2003, OpenSim).
const GENERIC_MAX_CONTRACTION_VELOCITY: f64 = 10.0;

/// The generic muscle: F₀ from the book's 10 cm² at the maximal 90 N/cm².
fn generic_parameters() -> Result<MuscleTendonParameters> {
    let [f0, _] = fibre_force_from_pcsa(NOTESBOOK_PCSA, ContractionType::Maximal)?;
    let p = MuscleTendonParameters {
        max_isometric_force: f0,
        optimal_fibre_length: GENERIC_OPTIMAL_FIBRE_LENGTH,
        tendon_slack_length: GENERIC_TENDON_SLACK_LENGTH,
        pennation_at_optimum: 0.0,
        max_contraction_velocity: GENERIC_MAX_CONTRACTION_VELOCITY,
    };
    p.validate()?;
    Ok(p)
}

/// One figure: a plot with its markers and the CSV of the samples drawn.
struct Figure {
    name: &'static str,
    content: &'static str,
    plot: LinePlot,
    markers: Vec<Marker>,
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Figure {
    fn write(self, files: &mut Files) -> Result<()> {
        let svg = render_svg_with_markers(&self.plot, &self.markers)?;
        files.write(
            &format!("{}.svg", self.name),
            svg.as_bytes(),
            format!("{} (plot)", self.content),
        )?;
        files.write(
            &format!("{}.csv", self.name),
            &csv_bytes(&self.headers, &self.rows)?,
            format!("{} (samples)", self.content),
        )
    }
}

/// A key number of the summary: what, value, unit, decimals shown.
struct KeyNumber {
    name: String,
    value: f64,
    unit: &'static str,
    decimals: usize,
}

fn key(name: impl Into<String>, value: f64, unit: &'static str, decimals: usize) -> KeyNumber {
    KeyNumber {
        name: name.into(),
        value,
        unit,
        decimals,
    }
}

fn headers(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

fn plot(title: String, x_label: &str, y_label: &str, series: Vec<Series>) -> LinePlot {
    LinePlot {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    }
}

/// `n` evenly spaced values from `lo` to `hi`, both included (n ≥ 2).
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
}

fn force_velocity(hill: &HillMuscle, sets: &[CurveSet], keys: &mut Vec<KeyNumber>) -> Figure {
    let f0 = hill.max_isometric_force();
    let v0 = hill.max_shortening_velocity();
    let velocities: Vec<f64> = linspace(-v0, v0, 201).collect();
    let normalized = |v: f64| (v / v0, hill.force_at_velocity(v) / f0);
    let mut series = vec![
        Series {
            label: "concentric, Hill (1938) F/F₀".into(),
            points: velocities
                .iter()
                .filter(|&&v| v >= 0.0)
                .map(|&v| normalized(v))
                .collect(),
        },
        Series {
            label: "eccentric, Thelen (2003) F/F₀".into(),
            points: velocities
                .iter()
                .filter(|&&v| v <= 0.0)
                .map(|&v| normalized(v))
                .collect(),
        },
        Series {
            label: "power P/(F₀ v₀)".into(),
            points: velocities
                .iter()
                .map(|&v| (v / v0, hill.power_at_velocity(v) / (f0 * v0)))
                .collect(),
        },
    ];
    for set in sets {
        series.push(Series {
            label: format!("{} f_V", set.name()),
            points: velocities
                .iter()
                .map(|&v| (v / v0, set.force_velocity(-v / v0)))
                .collect(),
        });
    }
    let best = hill.maximum_power();
    let markers = vec![
        Marker {
            label: format!("isometric: F₀ = {} N", num(f0, 0)),
            x: 0.0,
            y: 1.0,
        },
        Marker {
            label: format!(
                "maximum power {} W at v = {} m/s",
                num(best.power, 1),
                num(best.shortening_velocity, 3)
            ),
            x: best.shortening_velocity / v0,
            y: best.power / (f0 * v0),
        },
        Marker {
            label: format!("v₀ = {} m/s, F = 0", num(v0, 2)),
            x: 1.0,
            y: 0.0,
        },
    ];
    keys.push(key(
        "velocity at maximum power",
        best.shortening_velocity,
        "m/s",
        3,
    ));
    keys.push(key(
        "velocity at maximum power / v₀",
        best.shortening_velocity / v0,
        "",
        3,
    ));
    keys.push(key("force at maximum power", best.force, "N", 1));
    keys.push(key("maximum power", best.power, "W", 1));
    let mut h = headers(&[
        "shortening_velocity_m_per_s",
        "v_over_v0",
        "branch",
        "hill_force_N",
        "hill_force_over_F0",
        "power_W",
        "power_over_F0_v0",
    ]);
    h.extend(
        sets.iter()
            .map(|s| format!("{}_force_velocity_multiplier", set_key(s))),
    );
    let rows = velocities
        .iter()
        .map(|&v| {
            let f = hill.force_at_velocity(v);
            let branch = if v > 0.0 {
                "concentric"
            } else if v < 0.0 {
                "eccentric"
            } else {
                "isometric"
            };
            let mut row = vec![
                cell(v),
                cell(v / v0),
                branch.into(),
                cell(f),
                cell(f / f0),
                cell(f * v),
                cell(f * v / (f0 * v0)),
            ];
            row.extend(sets.iter().map(|s| cell(s.force_velocity(-v / v0))));
            row
        })
        .collect();
    Figure {
        name: "force_velocity",
        content: "Hill force–velocity and power, maximum-power point",
        plot: plot(
            format!(
                "Force and power vs. velocity (F₀ = {} N, v₀ = {} m/s)",
                num(f0, 0),
                num(v0, 2)
            ),
            "shortening velocity v/v₀ (negative: lengthening, eccentric)",
            "F/F₀,  P/(F₀ v₀)",
            series,
        ),
        markers,
        headers: h,
        rows,
    }
}

fn force_length(sets: &[CurveSet], p: &MuscleTendonParameters) -> Figure {
    let lengths: Vec<f64> = linspace(0.3, 1.8, 151).collect();
    let mut series = Vec::new();
    let mut h = headers(&["normalized_fibre_length", "fibre_length_m"]);
    for set in sets {
        let curve = |label: &str, f: &dyn Fn(f64) -> f64| Series {
            label: format!("{} {label}", set.name()),
            points: lengths.iter().map(|&l| (l, f(l))).collect(),
        };
        series.push(curve("active f_L", &|l| set.active_force_length(l)));
        series.push(curve("passive f_PE", &|l| set.passive_force_length(l)));
        series.push(curve("total", &|l| {
            set.active_force_length(l) + set.passive_force_length(l)
        }));
        let k = set_key(set);
        h.extend([
            format!("{k}_active_over_F0"),
            format!("{k}_passive_over_F0"),
            format!("{k}_total_over_F0"),
        ]);
    }
    let rows = lengths
        .iter()
        .map(|&l| {
            let mut row = vec![cell(l), cell(l * p.optimal_fibre_length)];
            for set in sets {
                let (a, pe) = (set.active_force_length(l), set.passive_force_length(l));
                row.extend([cell(a), cell(pe), cell(a + pe)]);
            }
            row
        })
        .collect();
    Figure {
        name: "force_length",
        content: "active, passive and total fibre force–length",
        plot: plot(
            "Fibre force vs. length (full activation, isometric)".into(),
            &format!(
                "fibre length l_M/l_M0 (l_M0 = {} m)",
                num(p.optimal_fibre_length, 2)
            ),
            "fibre force / F₀",
            series,
        ),
        markers: vec![Marker {
            label: format!(
                "optimal fibre length l_M0 = {} m",
                num(p.optimal_fibre_length, 2)
            ),
            x: 1.0,
            y: 1.0,
        }],
        headers: h,
        rows,
    }
}

/// The strain at which a set's tendon carries F₀, by bisection (the curve rises monotonically);
/// `None` if it does not reach F₀ by 50 % strain.
fn strain_at_max_isometric_force(set: &CurveSet) -> Option<f64> {
    let (mut lo, mut hi) = (0.0, 0.5);
    if set.tendon_force_strain(hi) < 1.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if set.tendon_force_strain(mid) < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

fn tendon(sets: &[CurveSet], p: &MuscleTendonParameters, keys: &mut Vec<KeyNumber>) -> Figure {
    let strains: Vec<f64> = linspace(0.0, 0.08, 161).collect();
    let ls = p.tendon_slack_length;
    let f0 = p.max_isometric_force;
    let mut series = Vec::new();
    let mut markers = Vec::new();
    let mut h = headers(&["tendon_strain", "tendon_strain_percent", "tendon_length_m"]);
    for set in sets {
        series.push(Series {
            label: format!("{} f_T", set.name()),
            points: strains
                .iter()
                .map(|&e| (100.0 * e, set.tendon_force_strain(e)))
                .collect(),
        });
        if let Some(e) = strain_at_max_isometric_force(set) {
            markers.push(Marker {
                label: format!("{}: F₀ at ε = {} %", set.name(), num(100.0 * e, 2)),
                x: 100.0 * e,
                y: 1.0,
            });
            keys.push(key(
                format!("{} tendon strain at F₀", set.name()),
                100.0 * e,
                "%",
                2,
            ));
        }
        let k = set_key(set);
        h.extend([
            format!("{k}_tendon_force_over_F0"),
            format!("{k}_tendon_force_N"),
        ]);
    }
    let rows = strains
        .iter()
        .map(|&e| {
            let mut row = vec![cell(e), cell(100.0 * e), cell(ls * (1.0 + e))];
            for set in sets {
                let f = set.tendon_force_strain(e);
                row.extend([cell(f), cell(f * f0)]);
            }
            row
        })
        .collect();
    Figure {
        name: "tendon_force_strain",
        content: "tendon force–strain, ε = (l − l_s)/l_s",
        plot: plot(
            format!(
                "Tendon force vs. strain (l_s = {} m, F₀ = {} N)",
                num(ls, 2),
                num(f0, 0)
            ),
            "tendon strain ε = (l − l_s)/l_s (%)",
            "tendon force / F₀",
            series,
        ),
        markers,
        headers: h,
        rows,
    }
}

/// The NotesBook's contraction types, in its order, each with its specific tension range.
const CONTRACTIONS: [ContractionType; 4] = [
    ContractionType::Maximal,
    ContractionType::Eccentric,
    ContractionType::Isometric,
    ContractionType::Concentric,
];

/// One line per printed specific tension: (label, column key, σ in N/m²).
fn specific_tensions() -> Vec<(String, String, f64)> {
    let mut out = Vec::new();
    for c in CONTRACTIONS {
        let [lo, hi] = c.specific_tension();
        let mut push = |sigma: f64| {
            let per_cm2 = sigma * 1e-4;
            out.push((
                format!("{} {} N/cm²", c.name(), num(per_cm2, 0)),
                format!("{}_{}", c.name(), num(per_cm2, 0)),
                sigma,
            ));
        };
        push(lo);
        if hi != lo {
            push(hi);
        }
    }
    out
}

fn tendon_force_vs_pennation() -> Figure {
    let angles: Vec<f64> = linspace(0.0, 90.0, 91).collect();
    let tensions = specific_tensions();
    let series = tensions
        .iter()
        .map(|(label, _, sigma)| Series {
            label: label.clone(),
            points: angles
                .iter()
                .map(|&deg| {
                    let f = tendon_force_from_fibre_force(sigma * NOTESBOOK_PCSA, deg.to_radians());
                    (deg, f)
                })
                .collect(),
        })
        .collect();
    let mut h = headers(&["pennation_deg"]);
    h.extend(
        tensions
            .iter()
            .map(|(_, k, _)| format!("{k}_tendon_force_N")),
    );
    let rows = angles
        .iter()
        .map(|&deg| {
            let mut row = vec![cell(deg)];
            row.extend(tensions.iter().map(|(_, _, sigma)| {
                cell(tendon_force_from_fibre_force(
                    sigma * NOTESBOOK_PCSA,
                    deg.to_radians(),
                ))
            }));
            row
        })
        .collect();
    Figure {
        name: "tendon_force_pennation",
        content: "tendon force F_t = F_f cos α vs. pennation angle, A = 10 cm²",
        plot: plot(
            "Tendon force vs. pennation angle (A = 10 cm²)".into(),
            "pennation angle α (deg)",
            "tendon force F_t (N)",
            series,
        ),
        markers: vec![],
        headers: h,
        rows,
    }
}

fn force_vs_area() -> Figure {
    let areas_cm2: Vec<f64> = linspace(0.0, 20.0, 41).collect();
    let tensions = specific_tensions();
    let series = tensions
        .iter()
        .map(|(label, _, sigma)| Series {
            label: label.clone(),
            points: areas_cm2.iter().map(|&a| (a, sigma * a * 1e-4)).collect(),
        })
        .collect();
    let mut h = headers(&["area_cm2"]);
    h.extend(
        tensions
            .iter()
            .map(|(_, k, _)| format!("{k}_fibre_force_N")),
    );
    let rows = areas_cm2
        .iter()
        .map(|&a| {
            let mut row = vec![cell(a)];
            row.extend(tensions.iter().map(|(_, _, sigma)| cell(sigma * a * 1e-4)));
            row
        })
        .collect();
    Figure {
        name: "force_cross_section",
        content: "fibre force F_f = σ A vs. cross-sectional area",
        plot: plot(
            "Muscle force vs. cross-sectional area".into(),
            "cross-sectional area A (cm²)",
            "fibre force F_f (N)",
            series,
        ),
        markers: vec![],
        headers: h,
        rows,
    }
}

/// When `samples` (time, value) first cross `target` at or after `from` (rising or falling), by
/// linear interpolation between samples.
fn crossing(samples: &[(f64, f64)], from: f64, target: f64, rising: bool) -> Option<f64> {
    let beyond = |v: f64| if rising { v >= target } else { v <= target };
    samples.windows(2).find_map(|w| {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        (t1 >= from && !beyond(v0) && beyond(v1))
            .then(|| t0 + (t1 - t0) * (target - v0) / (v1 - v0))
    })
}

/// The excitation pulse of the step response: on at 50 ms, off at 300 ms, over 0.5 s.
const PULSE_ON: f64 = 0.05;
const PULSE_OFF: f64 = 0.30;
const RESPONSE_DURATION: f64 = 0.5;

fn activation(sets: &[CurveSet], keys: &mut Vec<KeyNumber>) -> Result<Figure> {
    let pulse = Excitation::pulse(PULSE_ON, PULSE_OFF, 1.0)?;
    let settings = ActivationSettings {
        step: 5e-4,
        duration: RESPONSE_DURATION,
        ..ActivationSettings::default()
    };
    let mut runs = Vec::new();
    for set in sets {
        let dynamics = activation_dynamics(set);
        let samples = simulate_activation(&dynamics, |t| pulse.value_at(t), &settings)?;
        runs.push((set, dynamics, samples));
    }
    let first = &runs
        .first()
        .ok_or_else(|| anyhow!("no curve set to draw"))?
        .2;
    let mut series = vec![Series {
        label: "excitation u(t)".into(),
        points: first.iter().map(|s| (s.time, s.excitation)).collect(),
    }];
    let mut markers = Vec::new();
    let rise_target = 1.0 - 1.0 / E;
    for (set, dynamics, samples) in &runs {
        let points: Vec<(f64, f64)> = samples.iter().map(|s| (s.time, s.activation)).collect();
        if let Some(t) = crossing(&points, PULSE_ON, rise_target, true) {
            let ms = 1e3 * (t - PULSE_ON);
            markers.push(Marker {
                label: format!(
                    "{}: 63 % after {} ms (τ_act = {} ms)",
                    set.name(),
                    num(ms, 1),
                    num(1e3 * dynamics.activation_time_constant(), 0)
                ),
                x: t,
                y: rise_target,
            });
            keys.push(key(
                format!("{} activation rise to 63 %", set.name()),
                ms,
                "ms",
                1,
            ));
        }
        let at_offset = points
            .iter()
            .find(|(t, _)| *t >= PULSE_OFF)
            .map_or(f64::NAN, |p| p.1);
        let fall_target = at_offset / E;
        if let Some(t) = crossing(&points, PULSE_OFF, fall_target, false) {
            let ms = 1e3 * (t - PULSE_OFF);
            markers.push(Marker {
                label: format!(
                    "{}: 37 % after {} ms (τ_deact = {} ms)",
                    set.name(),
                    num(ms, 1),
                    num(1e3 * dynamics.deactivation_time_constant(), 0)
                ),
                x: t,
                y: fall_target,
            });
            keys.push(key(
                format!("{} deactivation fall to 37 %", set.name()),
                ms,
                "ms",
                1,
            ));
        }
        series.push(Series {
            label: format!("{} activation a(t)", set.name()),
            points,
        });
    }
    let mut h = headers(&["time_s", "excitation"]);
    h.extend(sets.iter().map(|s| format!("{}_activation", set_key(s))));
    let rows = (0..first.len())
        .map(|i| {
            let mut row = vec![cell(first[i].time), cell(first[i].excitation)];
            row.extend(runs.iter().map(|(_, _, s)| cell(s[i].activation)));
            row
        })
        .collect();
    Ok(Figure {
        name: "activation",
        content: "activation step response, rise and fall, time constants marked",
        plot: plot(
            format!(
                "Activation: excitation pulse {}–{} ms",
                num(1e3 * PULSE_ON, 0),
                num(1e3 * PULSE_OFF, 0)
            ),
            "time (s)",
            "excitation u, activation a",
            series,
        ),
        markers,
        headers: h,
        rows,
    })
}

/// The unfused train of the twitch plot, Hz: below the slow unit's `1/T`.
const UNFUSED_RATE: f64 = 8.0;
const TWITCH_PLOT_DURATION: f64 = 0.6;

fn twitch() -> Result<Figure> {
    let slow = Twitch::slow(1.0)?;
    let fast = Twitch::fast(1.0)?;
    let single = StimulusTrain::from_times(vec![0.0])?;
    let step = 1e-3;
    let columns = [
        (
            format!(
                "slow twitch (T = {} ms)",
                num(1e3 * slow.contraction_time(), 0)
            ),
            slow.sample_train(&single, step, TWITCH_PLOT_DURATION)?,
        ),
        (
            format!(
                "fast twitch (T = {} ms)",
                num(1e3 * fast.contraction_time(), 0)
            ),
            fast.sample_train(&single, step, TWITCH_PLOT_DURATION)?,
        ),
        (
            format!("slow unit, {} Hz train", num(UNFUSED_RATE, 0)),
            slow.sample_train(
                &StimulusTrain::regular(UNFUSED_RATE, TWITCH_PLOT_DURATION)?,
                step,
                TWITCH_PLOT_DURATION,
            )?,
        ),
        (
            format!("slow unit, {} Hz train", num(NOTESBOOK_SUSTAINED_RATE, 0)),
            slow.sample_train(
                &StimulusTrain::regular(NOTESBOOK_SUSTAINED_RATE, TWITCH_PLOT_DURATION)?,
                step,
                TWITCH_PLOT_DURATION,
            )?,
        ),
    ];
    let series = columns
        .iter()
        .map(|(label, samples)| Series {
            label: label.clone(),
            points: samples.iter().map(|s| (s.time, s.force)).collect(),
        })
        .collect();
    let markers = [(&slow, "slow"), (&fast, "fast")]
        .into_iter()
        .map(|(t, name)| Marker {
            label: format!(
                "{name} twitch peak at {} ms",
                num(1e3 * t.contraction_time(), 0)
            ),
            x: t.contraction_time(),
            y: t.peak_force(),
        })
        .collect();
    let h = headers(&[
        "time_s",
        "slow_twitch_over_P",
        "fast_twitch_over_P",
        "slow_train_8hz_over_P",
        "slow_train_30hz_over_P",
    ]);
    let rows = (0..columns[0].1.len())
        .map(|i| {
            let mut row = vec![cell(columns[0].1[i].time)];
            row.extend(columns.iter().map(|(_, s)| cell(s[i].force)));
            row
        })
        .collect();
    Ok(Figure {
        name: "twitch",
        content: "slow and fast twitches, temporal summation of stimulus trains",
        plot: plot(
            "Twitch and temporal summation (Fuglevand et al. 1993)".into(),
            "time after the first stimulus (s)",
            "force / twitch peak P",
            series,
        ),
        markers,
        headers: h,
        rows,
    })
}

fn tetanus(keys: &mut Vec<KeyNumber>) -> Result<Figure> {
    let rates: Vec<f64> = linspace(1.0, 100.0, 199).collect();
    let units = [("slow", Twitch::slow(1.0)?), ("fast", Twitch::fast(1.0)?)];
    let mut series = Vec::new();
    let mut markers = Vec::new();
    let mut states = Vec::new();
    let mut h = headers(&["rate_hz"]);
    for (name, unit) in &units {
        let steady = unit.force_frequency(&rates)?;
        for (what, value) in [
            (
                "mean",
                (|s: &borelli_core::muscle::SteadyState| s.mean) as fn(&_) -> f64,
            ),
            ("peak", |s| s.peak),
            ("trough", |s| s.trough),
        ] {
            series.push(Series {
                label: format!(
                    "{name} (T = {} ms) {what}",
                    num(1e3 * unit.contraction_time(), 0)
                ),
                points: steady.iter().map(|s| (s.rate, value(s))).collect(),
            });
        }
        let fusion = unit.fusion_frequency(FUSION_RIPPLE)?;
        markers.push(Marker {
            label: format!(
                "{name}: fused at {} Hz (ripple {} %)",
                num(fusion, 1),
                num(100.0 * FUSION_RIPPLE, 0)
            ),
            x: fusion,
            y: unit.steady_state(fusion)?.mean,
        });
        keys.push(key(
            format!(
                "fusion frequency, {name} unit (T = {} ms)",
                num(1e3 * unit.contraction_time(), 0)
            ),
            fusion,
            "Hz",
            1,
        ));
        h.extend(
            ["mean", "peak", "trough", "ripple"]
                .iter()
                .map(|w| format!("{name}_{w}")),
        );
        states.push(steady);
    }
    let rows = rates
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            let mut row = vec![cell(f)];
            for s in &states {
                let s = &s[i];
                row.extend([cell(s.mean), cell(s.peak), cell(s.trough), cell(s.ripple)]);
            }
            row
        })
        .collect();
    Ok(Figure {
        name: "tetanus",
        content: "steady force vs. stimulation frequency, fusion frequency marked",
        plot: plot(
            "Tetanus: steady force vs. stimulation frequency".into(),
            "stimulation frequency (Hz)",
            "force / twitch peak P",
            series,
        ),
        markers,
        headers: h,
        rows,
    })
}

fn recruitment(keys: &mut Vec<KeyNumber>) -> Result<Figure> {
    let pool = MotorUnitPool::new(&MotorUnitPoolSettings::default())?;
    let n = pool.units().len();
    let full = pool.force(1.0);
    let excitations: Vec<f64> = linspace(0.0, 1.0, 201).collect();
    let series = vec![
        Series {
            label: "force / force at u = 1".into(),
            points: excitations
                .iter()
                .map(|&u| (u, pool.force(u) / full))
                .collect(),
        },
        Series {
            label: format!("recruited units / {n}"),
            points: excitations
                .iter()
                .map(|&u| (u, pool.recruited_units(u) as f64 / n as f64))
                .collect(),
        },
    ];
    let last = pool
        .units()
        .iter()
        .map(|u| u.recruitment_threshold)
        .fold(0.0, f64::max);
    keys.push(key("excitation recruiting every motor unit", last, "", 3));
    let rows = excitations
        .iter()
        .map(|&u| {
            let count = pool.recruited_units(u);
            let force = pool.force(u);
            vec![
                cell(u),
                count.to_string(),
                cell(count as f64 / n as f64),
                cell(force),
                cell(force / full),
            ]
        })
        .collect();
    Ok(Figure {
        name: "recruitment",
        content: "motor-unit recruitment: force and recruited count vs. excitation",
        plot: plot(
            format!("Motor-unit recruitment, size principle ({n} units, Fuglevand et al. 1993)"),
            "excitation u",
            "fraction of maximum",
            series,
        ),
        markers: vec![Marker {
            label: format!("all {n} units recruited at u = {}", num(last, 3)),
            x: last,
            y: 1.0,
        }],
        headers: headers(&[
            "excitation",
            "recruited_units",
            "recruited_fraction",
            "force_N",
            "force_fraction",
        ]),
        rows,
    })
}

/// The free coordinate (unlocked, a configuration entry, finite range) about which `muscle` has the
/// largest moment arm with that coordinate at mid-range and the others at their defaults.
fn default_coordinate(model: &Model, muscle: MuscleId) -> Result<CoordinateId> {
    let mut data = Data::new(model);
    let mut arms = vec![0.0; model.nv()];
    let mut best: Option<(f64, CoordinateId)> = None;
    for (i, c) in model.coordinates().iter().enumerate() {
        let Some(k) = c.q_index else { continue };
        if c.locked || !(c.range[0].is_finite() && c.range[1].is_finite()) {
            continue;
        }
        let mut q = model.default_configuration();
        q[k] = 0.5 * (c.range[0] + c.range[1]);
        forward_kinematics(model, &mut data, &q)?;
        moment_arms(model, &mut data, muscle, &mut arms)?;
        let r = arms[c.v_index].abs();
        let larger = match best {
            Some((b, _)) => r > b,
            None => r > 1e-9,
        };
        if larger {
            best = Some((r, CoordinateId(i)));
        }
    }
    best.map(|(_, id)| id).ok_or_else(|| {
        anyhow!(
            "muscle '{}' has no moment arm about any free coordinate of model '{}'; name one with --coordinate",
            model.muscle(muscle).name,
            model.name()
        )
    })
}

/// The sample where `value` is largest in magnitude.
fn argmax(samples: &[MomentSample], value: impl Fn(&MomentSample) -> f64) -> &MomentSample {
    samples
        .iter()
        .max_by(|a, b| value(a).abs().total_cmp(&value(b).abs()))
        .expect("sample_muscle_moment returns at least two samples")
}

fn moment_angle(
    args: &CurvesArgs,
    sets: &[CurveSet],
    keys: &mut Vec<KeyNumber>,
) -> Result<(Figure, Value)> {
    let model_args = ModelArgs::named(&args.model, args.subject);
    let model = model_args.load()?;
    let muscle = model.muscle_id(&args.muscle).ok_or_else(|| {
        anyhow!(
            "model '{}' has no muscle named '{}'; its muscles are: {}",
            model.name(),
            args.muscle,
            names(model.muscles().iter().map(|m| m.name.as_str()))
        )
    })?;
    let Some(physiology) = model.muscle(muscle).physiology else {
        bail!(
            "muscle '{}' of model '{}' carries no physiology (Hill-type parameters F₀, l_M0, l_s, \
             α₀, v_max), which the moment–angle curve needs; the NotesBook arm's and elbow's biceps \
             and triceps, OpenSim models' muscles and model-file muscles with a [muscles.physiology] \
             table carry it",
            args.muscle,
            model.name()
        );
    };
    let parameters = physiology.parameters;
    let coordinate = match &args.coordinate {
        Some(name) => coordinates::find(&model, name)?,
        None => default_coordinate(&model, muscle)?,
    };
    coordinates::q_index(&model, coordinate)?;
    let c = model.coordinate(coordinate);
    if !(c.range[0].is_finite() && c.range[1].is_finite()) {
        bail!(
            "coordinate '{}' has no finite range to sweep for the moment–angle curve",
            c.name
        );
    }
    let moment_unit = if unit(c) == "deg" { "N·m" } else { "N" };
    let runs = sets
        .iter()
        .map(|set| {
            let hill = HillTypeMuscle {
                parameters,
                curves: *set,
                tendon: args.tendon.model(),
            };
            let samples = sample_muscle_moment(&model, muscle, coordinate, &hill, 1.0, 291)?;
            Ok((set, samples))
        })
        .collect::<Result<Vec<_>>>()?;
    let geometry = &runs
        .first()
        .ok_or_else(|| anyhow!("no curve set to draw"))?
        .1;
    let x = |s: &MomentSample| to_user(c, s.coordinate_value);
    let arm_max = argmax(geometry, |s| s.moment_arm);
    let mut series = vec![Series {
        label: "moment arm r / r_max".into(),
        points: geometry
            .iter()
            .map(|s| (x(s), s.moment_arm / arm_max.moment_arm.abs()))
            .collect(),
    }];
    let mut markers = vec![Marker {
        label: format!(
            "max moment arm {} cm at {} {}",
            num(100.0 * arm_max.moment_arm, 2),
            num(x(arm_max), 1),
            unit(c)
        ),
        x: x(arm_max),
        y: arm_max.moment_arm.signum(),
    }];
    keys.push(key(
        format!("{} angle of maximum moment arm", args.muscle),
        x(arm_max),
        unit(c),
        1,
    ));
    let mut maxima = Vec::new();
    for (set, samples) in &runs {
        let force_max = argmax(samples, |s| s.tendon_force);
        let moment_max = argmax(samples, |s| s.moment);
        for (what, best, value, quantity, shown) in [
            (
                "tendon force F / F_max",
                force_max,
                (|s: &MomentSample| s.tendon_force) as fn(&MomentSample) -> f64,
                "force",
                format!("{} N", num(force_max.tendon_force, 0)),
            ),
            (
                "moment M / M_max",
                moment_max,
                |s| s.moment,
                "moment",
                format!("{} {moment_unit}", num(moment_max.moment, 1)),
            ),
        ] {
            let scale = value(best).abs();
            series.push(Series {
                label: format!("{} {what}", set.name()),
                points: samples.iter().map(|s| (x(s), value(s) / scale)).collect(),
            });
            markers.push(Marker {
                label: format!(
                    "{}: max {quantity} {shown} at {} {}",
                    set.name(),
                    num(x(best), 1),
                    unit(c)
                ),
                x: x(best),
                y: value(best).signum(),
            });
            keys.push(key(
                format!("{} {} angle of maximum {quantity}", args.muscle, set.name()),
                x(best),
                unit(c),
                1,
            ));
        }
        maxima.push(json!({
            "curves": set.name(),
            "max_force_N": json_num(force_max.tendon_force),
            "max_force_at": json_num(x(force_max)),
            "max_moment": json_num(moment_max.moment),
            "max_moment_at": json_num(x(moment_max)),
        }));
    }
    let mut h = headers(&[
        &format!("{}_{}", c.name, unit(c)),
        "muscle_tendon_length_m",
        "moment_arm_m",
    ]);
    for set in sets {
        let k = set_key(set);
        h.push(format!("{k}_tendon_force_N"));
        h.push(format!(
            "{k}_moment_{}",
            if moment_unit == "N" { "N" } else { "Nm" }
        ));
    }
    let rows = (0..geometry.len())
        .map(|i| {
            let g = &geometry[i];
            let mut row = vec![cell(x(g)), cell(g.muscle_tendon_length), cell(g.moment_arm)];
            for (_, s) in &runs {
                row.extend([cell(s[i].tendon_force), cell(s[i].moment)]);
            }
            row
        })
        .collect();
    let json = json!({
        "model": model.name(),
        "muscle": args.muscle,
        "coordinate": c.name,
        "tendon": args.tendon.name(),
        "max_moment_arm_m": json_num(arm_max.moment_arm),
        "max_moment_arm_at": json_num(x(arm_max)),
        "maxima": maxima,
    });
    Ok((
        Figure {
            name: "moment_angle",
            content: "muscle force, moment arm and moment vs. joint angle, maxima marked",
            plot: plot(
                format!(
                    "{}: force, moment arm, moment ({}, {} tendon, a = 1)",
                    args.muscle,
                    model.name(),
                    args.tendon.name()
                ),
                &format!("{} ({})", c.name, unit(c)),
                "normalized to its maximum",
                series,
            ),
            markers,
            headers: h,
            rows,
        },
        json,
    ))
}

pub fn run(args: &CurvesArgs, global: &GlobalArgs) -> Result<()> {
    let sets = args.curves.sets();
    let p = generic_parameters()?;
    let hill = HillMuscle::from_normalized(
        p.max_isometric_force,
        p.max_fibre_velocity(),
        Thelen2003Curves::default().force_velocity_curvature,
    )?;
    let mut keys = Vec::new();
    // The model is checked first: a misspelt muscle fails before any file is written.
    let (moment, moment_json) = moment_angle(args, &sets, &mut keys)?;
    let mut files = Files::in_dir(&args.output)?;
    force_velocity(&hill, &sets, &mut keys).write(&mut files)?;
    force_length(&sets, &p).write(&mut files)?;
    tendon(&sets, &p, &mut keys).write(&mut files)?;
    tendon_force_vs_pennation().write(&mut files)?;
    force_vs_area().write(&mut files)?;
    activation(&sets, &mut keys)?.write(&mut files)?;
    twitch()?.write(&mut files)?;
    tetanus(&mut keys)?.write(&mut files)?;
    recruitment(&mut keys)?.write(&mut files)?;
    moment.write(&mut files)?;

    let mut table = Table::new("key numbers", &["quantity", "value", "unit"]);
    let mut keys_json = Vec::new();
    for k in &keys {
        table.push(vec![
            k.name.clone(),
            num(k.value, k.decimals),
            k.unit.into(),
        ]);
        keys_json.push(json!({"name": k.name, "value": json_num(k.value), "unit": k.unit}));
    }
    table.notes.push(format!(
        "generic muscle: F₀ = {} N (10 cm² × 90 N/cm²), l_M0 = {} m, l_s = {} m, α₀ = {}°, \
         v_max = {} l_M0/s (v₀ = {} m/s), a/F₀ = {}, eccentric plateau {} F₀",
        num(p.max_isometric_force, 0),
        num(p.optimal_fibre_length, 2),
        num(p.tendon_slack_length, 2),
        num(p.pennation_at_optimum.to_degrees(), 0),
        num(p.max_contraction_velocity, 0),
        num(hill.max_shortening_velocity(), 2),
        num(hill.curvature(), 2),
        num(hill.lengthening_plateau(), 1),
    ));
    let (files_table, files_json) = files.report();
    Report {
        json: json!({
            "generic_muscle": {
                "max_isometric_force_N": json_num(p.max_isometric_force),
                "optimal_fibre_length_m": json_num(p.optimal_fibre_length),
                "tendon_slack_length_m": json_num(p.tendon_slack_length),
                "pennation_at_optimum_deg": json_num(p.pennation_at_optimum.to_degrees()),
                "max_contraction_velocity_per_s": json_num(p.max_contraction_velocity),
                "hill_curvature": json_num(hill.curvature()),
                "lengthening_plateau": json_num(hill.lengthening_plateau()),
            },
            "key_numbers": keys_json,
            "moment_angle": moment_json,
            "files": files_json,
        }),
        tables: vec![table, files_table],
    }
    .print(global.format)
}
