//! `borelli muscle curves`' results: the figures (plot, markers and samples) of every curve, the
//! key numbers as a table, JSON and CSV.

use std::path::{Path, PathBuf};

use borelli_core::model::CoordinateKind;
use borelli_io::tools::muscle_analysis::curve_set_key;
use borelli_io::tools::muscle_curves::{
    ActivationResponse, ForceCrossSection, ForceLength, ForceVelocity, MomentAngle, MuscleCurves,
    Recruitment, SpecificTension, TendonForcePennation, TendonForceStrain, Tetanus, Twitches,
};
use borelli_io::tools::units::{to_user, unit};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, num, Cell, CsvTable, Render, Table};
use crate::plot::{LinePlot, Marker, Series};

/// A key number of the summary.
#[derive(Serialize)]
pub struct KeyNumber {
    name: String,
    value: f64,
    unit: &'static str,
    #[serde(skip)]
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

/// The curves, their key numbers and the files written.
#[derive(Serialize)]
pub struct CurvesOutput<'a> {
    #[serde(flatten)]
    curves: &'a MuscleCurves,
    key_numbers: Vec<KeyNumber>,
    files: Vec<WrittenFile>,
    #[serde(skip)]
    dir: PathBuf,
}

impl<'a> CurvesOutput<'a> {
    /// `curves`, whose figures are `files` in `dir`.
    pub fn new(curves: &'a MuscleCurves, files: Vec<WrittenFile>, dir: &Path) -> Self {
        CurvesOutput {
            curves,
            key_numbers: key_numbers(curves),
            files,
            dir: dir.to_path_buf(),
        }
    }
}

impl Render for CurvesOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let mut table = Table::new("key numbers", &["quantity", "value", "unit"]);
        for k in &self.key_numbers {
            table.push(vec![
                k.name.clone(),
                num(k.value, k.decimals),
                k.unit.into(),
            ]);
        }
        let g = &self.curves.generic_muscle;
        table.notes.push(format!(
            "generic muscle: F₀ = {} N (10 cm² × 90 N/cm²), l_M0 = {} m, l_s = {} m, α₀ = {}°, \
             v_max = {} l_M0/s (v₀ = {} m/s), a/F₀ = {}, eccentric plateau {} F₀",
            num(g.max_isometric_force, 0),
            num(g.optimal_fibre_length, 2),
            num(g.tendon_slack_length, 2),
            num(g.pennation_at_optimum.to_degrees(), 0),
            num(g.max_contraction_velocity, 0),
            num(g.max_shortening_velocity, 2),
            num(g.hill_curvature, 2),
            num(g.lengthening_plateau, 1),
        ));
        vec![
            table,
            files_table(
                format!("files written to {}", self.dir.display()),
                &self.files,
            ),
        ]
    }

    /// The key numbers at full precision.
    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["quantity", "value", "unit"]);
        for k in &self.key_numbers {
            t.push(vec![k.name.as_str().into(), k.value.into(), k.unit.into()]);
        }
        t
    }
}

/// The index of the largest |value|.
fn argmax(values: &[f64]) -> usize {
    (0..values.len())
        .max_by(|&a, &b| values[a].abs().total_cmp(&values[b].abs()))
        .unwrap_or_default()
}

/// The moment–angle curve's coordinate values as shown (deg or m).
fn shown_angles(m: &MomentAngle) -> Vec<f64> {
    let c = &m.coordinate;
    c.values.iter().map(|&v| to_user(c.kind, v)).collect()
}

fn key_numbers(c: &MuscleCurves) -> Vec<KeyNumber> {
    let mut keys = Vec::new();
    let m = &c.moment_angle;
    let x = shown_angles(m);
    let u = unit(m.coordinate.kind);
    keys.push(key(
        format!("{} angle of maximum moment arm", m.muscle),
        x[argmax(&m.moment_arm)],
        u,
        1,
    ));
    for run in &m.runs {
        for (quantity, values) in [("force", &run.tendon_force), ("moment", &run.moment)] {
            keys.push(key(
                format!(
                    "{} {} angle of maximum {quantity}",
                    m.muscle,
                    run.curves.name()
                ),
                x[argmax(values)],
                u,
                1,
            ));
        }
    }
    let fv = &c.force_velocity;
    let v0 = c.generic_muscle.max_shortening_velocity;
    keys.push(key(
        "velocity at maximum power",
        fv.maximum_power_velocity,
        "m/s",
        3,
    ));
    keys.push(key(
        "velocity at maximum power / v₀",
        fv.maximum_power_velocity / v0,
        "",
        3,
    ));
    keys.push(key(
        "force at maximum power",
        fv.maximum_power_force,
        "N",
        1,
    ));
    keys.push(key("maximum power", fv.maximum_power, "W", 1));
    for (set, strain) in c
        .tendon
        .force
        .iter()
        .zip(&c.tendon.strain_at_max_isometric_force)
    {
        if let Some(e) = strain {
            keys.push(key(
                format!("{} tendon strain at F₀", set.curves.name()),
                100.0 * e,
                "%",
                2,
            ));
        }
    }
    for run in &c.activation.runs {
        if let Some(t) = run.rise_time {
            keys.push(key(
                format!("{} activation rise to 63 %", run.curves.name()),
                1e3 * t,
                "ms",
                1,
            ));
        }
        if let Some(t) = run.fall_time {
            keys.push(key(
                format!("{} deactivation fall to 37 %", run.curves.name()),
                1e3 * t,
                "ms",
                1,
            ));
        }
    }
    for unit in &c.tetanus.units {
        keys.push(key(
            format!(
                "fusion frequency, {} unit (T = {} ms)",
                unit.name,
                num(1e3 * unit.contraction_time, 0)
            ),
            unit.fusion_frequency,
            "Hz",
            1,
        ));
    }
    keys.push(key(
        "excitation recruiting every motor unit",
        c.recruitment.full_recruitment_excitation,
        "",
        3,
    ));
    keys
}

/// One figure: a plot with its markers and the samples drawn.
pub struct Figure {
    pub name: &'static str,
    pub content: &'static str,
    pub plot: LinePlot,
    pub markers: Vec<Marker>,
    pub samples: CsvTable,
}

/// Every figure, in the order the files are written.
pub fn figures(c: &MuscleCurves) -> Vec<Figure> {
    vec![
        force_velocity(
            &c.force_velocity,
            c.generic_muscle.max_isometric_force,
            c.generic_muscle.max_shortening_velocity,
        ),
        force_length(&c.force_length, c.generic_muscle.optimal_fibre_length),
        tendon(
            &c.tendon,
            c.generic_muscle.tendon_slack_length,
            c.generic_muscle.max_isometric_force,
        ),
        pennation(&c.pennation, &c.specific_tensions),
        cross_section(&c.cross_section, &c.specific_tensions),
        activation(&c.activation),
        twitch(&c.twitch),
        tetanus(&c.tetanus),
        recruitment(&c.recruitment),
        moment_angle(&c.moment_angle),
    ]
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

fn series(label: String, x: &[f64], y: impl Fn(usize) -> f64) -> Series {
    Series {
        label,
        points: (0..x.len()).map(|i| (x[i], y(i))).collect(),
    }
}

fn force_velocity(fv: &ForceVelocity, f0: f64, v0: f64) -> Figure {
    let v = &fv.shortening_velocity;
    let x: Vec<f64> = v.iter().map(|v| v / v0).collect();
    let branch = |keep: &dyn Fn(f64) -> bool, label: &str| Series {
        label: label.into(),
        points: (0..v.len())
            .filter(|&i| keep(v[i]))
            .map(|i| (x[i], fv.force[i] / f0))
            .collect(),
    };
    let mut plotted = vec![
        branch(&|v| v >= 0.0, "concentric, Hill (1938) F/F₀"),
        branch(&|v| v <= 0.0, "eccentric, Thelen (2003) F/F₀"),
        series("power P/(F₀ v₀)".into(), &x, |i| {
            fv.power[i] / (f0 * v0)
        }),
    ];
    for m in &fv.multipliers {
        plotted.push(series(format!("{} f_V", m.curves.name()), &x, |i| {
            m.values[i]
        }));
    }
    let markers = vec![
        Marker {
            label: format!("isometric: F₀ = {} N", num(f0, 0)),
            x: 0.0,
            y: 1.0,
        },
        Marker {
            label: format!(
                "maximum power {} W at v = {} m/s",
                num(fv.maximum_power, 1),
                num(fv.maximum_power_velocity, 3)
            ),
            x: fv.maximum_power_velocity / v0,
            y: fv.maximum_power / (f0 * v0),
        },
        Marker {
            label: format!("v₀ = {} m/s, F = 0", num(v0, 2)),
            x: 1.0,
            y: 0.0,
        },
    ];
    let mut headers: Vec<String> = [
        "shortening_velocity_m_per_s",
        "v_over_v0",
        "branch",
        "hill_force_n",
        "hill_force_over_f0",
        "power_w",
        "power_over_f0_v0",
    ]
    .map(String::from)
    .to_vec();
    headers.extend(
        fv.multipliers
            .iter()
            .map(|m| format!("{}_force_velocity_multiplier", curve_set_key(&m.curves))),
    );
    let mut samples = CsvTable::new(headers);
    for i in 0..v.len() {
        let branch = if v[i] > 0.0 {
            "concentric"
        } else if v[i] < 0.0 {
            "eccentric"
        } else {
            "isometric"
        };
        let mut row: Vec<Cell> = vec![
            v[i].into(),
            x[i].into(),
            branch.into(),
            fv.force[i].into(),
            (fv.force[i] / f0).into(),
            fv.power[i].into(),
            (fv.power[i] / (f0 * v0)).into(),
        ];
        row.extend(fv.multipliers.iter().map(|m| Cell::from(m.values[i])));
        samples.push(row);
    }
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
            plotted,
        ),
        markers,
        samples,
    }
}

fn force_length(fl: &ForceLength, optimal: f64) -> Figure {
    let l = &fl.normalized_fibre_length;
    let mut plotted = Vec::new();
    let mut headers = vec![
        "normalized_fibre_length".to_string(),
        "fibre_length_m".to_string(),
    ];
    for (a, p) in fl.active.iter().zip(&fl.passive) {
        let name = a.curves.name();
        plotted.push(series(format!("{name} active f_L"), l, |i| a.values[i]));
        plotted.push(series(format!("{name} passive f_PE"), l, |i| p.values[i]));
        plotted.push(series(format!("{name} total"), l, |i| {
            a.values[i] + p.values[i]
        }));
        let k = curve_set_key(&a.curves);
        headers.extend([
            format!("{k}_active_over_f0"),
            format!("{k}_passive_over_f0"),
            format!("{k}_total_over_f0"),
        ]);
    }
    let mut samples = CsvTable::new(headers);
    for (i, &length) in l.iter().enumerate() {
        let mut row: Vec<Cell> = vec![length.into(), (length * optimal).into()];
        for (a, p) in fl.active.iter().zip(&fl.passive) {
            row.extend([
                a.values[i].into(),
                p.values[i].into(),
                (a.values[i] + p.values[i]).into(),
            ]);
        }
        samples.push(row);
    }
    Figure {
        name: "force_length",
        content: "active, passive and total fibre force–length",
        plot: plot(
            "Fibre force vs. length (full activation, isometric)".into(),
            &format!("fibre length l_M/l_M0 (l_M0 = {} m)", num(optimal, 2)),
            "fibre force / F₀",
            plotted,
        ),
        markers: vec![Marker {
            label: format!("optimal fibre length l_M0 = {} m", num(optimal, 2)),
            x: 1.0,
            y: 1.0,
        }],
        samples,
    }
}

fn tendon(t: &TendonForceStrain, slack: f64, f0: f64) -> Figure {
    let percent: Vec<f64> = t.strain.iter().map(|e| 100.0 * e).collect();
    let mut plotted = Vec::new();
    let mut markers = Vec::new();
    let mut headers: Vec<String> = ["tendon_strain", "tendon_strain_percent", "tendon_length_m"]
        .map(String::from)
        .to_vec();
    for (f, strain) in t.force.iter().zip(&t.strain_at_max_isometric_force) {
        let name = f.curves.name();
        plotted.push(series(format!("{name} f_T"), &percent, |i| f.values[i]));
        if let Some(e) = strain {
            markers.push(Marker {
                label: format!("{name}: F₀ at ε = {} %", num(100.0 * e, 2)),
                x: 100.0 * e,
                y: 1.0,
            });
        }
        let k = curve_set_key(&f.curves);
        headers.extend([
            format!("{k}_tendon_force_over_f0"),
            format!("{k}_tendon_force_n"),
        ]);
    }
    let mut samples = CsvTable::new(headers);
    for (i, &e) in t.strain.iter().enumerate() {
        let mut row: Vec<Cell> = vec![e.into(), (100.0 * e).into(), (slack * (1.0 + e)).into()];
        for f in &t.force {
            row.extend([f.values[i].into(), (f.values[i] * f0).into()]);
        }
        samples.push(row);
    }
    Figure {
        name: "tendon_force_strain",
        content: "tendon force–strain, ε = (l − l_s)/l_s",
        plot: plot(
            format!(
                "Tendon force vs. strain (l_s = {} m, F₀ = {} N)",
                num(slack, 2),
                num(f0, 0)
            ),
            "tendon strain ε = (l − l_s)/l_s (%)",
            "tendon force / F₀",
            plotted,
        ),
        markers,
        samples,
    }
}

/// A specific tension as labelled (`maximal 90 N/cm²`) and as a column key (`maximal_90`).
fn tension_label(t: &SpecificTension) -> (String, String) {
    let per_cm2 = num(t.stress * 1e-4, 0);
    (
        format!("{} {per_cm2} N/cm²", t.contraction),
        format!("{}_{per_cm2}", t.contraction),
    )
}

fn pennation(p: &TendonForcePennation, tensions: &[SpecificTension]) -> Figure {
    let degrees: Vec<f64> = p.pennation.iter().map(|a| a.to_degrees()).collect();
    let labels: Vec<(String, String)> = tensions.iter().map(tension_label).collect();
    let plotted = labels
        .iter()
        .zip(&p.tendon_force)
        .map(|((label, _), f)| series(label.clone(), &degrees, |i| f[i]))
        .collect();
    let mut headers = vec!["pennation_deg".to_string()];
    headers.extend(labels.iter().map(|(_, k)| format!("{k}_tendon_force_n")));
    let mut samples = CsvTable::new(headers);
    for (i, &d) in degrees.iter().enumerate() {
        let mut row: Vec<Cell> = vec![d.into()];
        row.extend(p.tendon_force.iter().map(|f| Cell::from(f[i])));
        samples.push(row);
    }
    Figure {
        name: "tendon_force_pennation",
        content: "tendon force F_t = F_f cos α vs. pennation angle, A = 10 cm²",
        plot: plot(
            "Tendon force vs. pennation angle (A = 10 cm²)".into(),
            "pennation angle α (deg)",
            "tendon force F_t (N)",
            plotted,
        ),
        markers: vec![],
        samples,
    }
}

fn cross_section(c: &ForceCrossSection, tensions: &[SpecificTension]) -> Figure {
    let cm2: Vec<f64> = c.area.iter().map(|a| a * 1e4).collect();
    let labels: Vec<(String, String)> = tensions.iter().map(tension_label).collect();
    let plotted = labels
        .iter()
        .zip(&c.fibre_force)
        .map(|((label, _), f)| series(label.clone(), &cm2, |i| f[i]))
        .collect();
    let mut headers = vec!["area_cm2".to_string()];
    headers.extend(labels.iter().map(|(_, k)| format!("{k}_fibre_force_n")));
    let mut samples = CsvTable::new(headers);
    for (i, &a) in cm2.iter().enumerate() {
        let mut row: Vec<Cell> = vec![a.into()];
        row.extend(c.fibre_force.iter().map(|f| Cell::from(f[i])));
        samples.push(row);
    }
    Figure {
        name: "force_cross_section",
        content: "fibre force F_f = σ A vs. cross-sectional area",
        plot: plot(
            "Muscle force vs. cross-sectional area".into(),
            "cross-sectional area A (cm²)",
            "fibre force F_f (N)",
            plotted,
        ),
        markers: vec![],
        samples,
    }
}

fn activation(a: &ActivationResponse) -> Figure {
    let t = &a.time;
    let [on, off] = a.pulse;
    let mut plotted = vec![series("excitation u(t)".into(), t, |i| a.excitation[i])];
    let mut markers = Vec::new();
    for run in &a.runs {
        let name = run.curves.name();
        if let Some(rise) = run.rise_time {
            markers.push(Marker {
                label: format!(
                    "{name}: 63 % after {} ms (τ_act = {} ms)",
                    num(1e3 * rise, 1),
                    num(1e3 * run.activation_time_constant, 0)
                ),
                x: on + rise,
                y: 1.0 - 1.0 / std::f64::consts::E,
            });
        }
        if let Some(fall) = run.fall_time {
            let at_offset = t
                .iter()
                .position(|&t| t >= off)
                .map_or(f64::NAN, |i| run.activation[i]);
            markers.push(Marker {
                label: format!(
                    "{name}: 37 % after {} ms (τ_deact = {} ms)",
                    num(1e3 * fall, 1),
                    num(1e3 * run.deactivation_time_constant, 0)
                ),
                x: off + fall,
                y: at_offset / std::f64::consts::E,
            });
        }
        plotted.push(series(format!("{name} activation a(t)"), t, |i| {
            run.activation[i]
        }));
    }
    let mut headers = vec!["time_s".to_string(), "excitation".to_string()];
    headers.extend(
        a.runs
            .iter()
            .map(|r| format!("{}_activation", curve_set_key(&r.curves))),
    );
    let mut samples = CsvTable::new(headers);
    for (i, &time) in t.iter().enumerate() {
        let mut row: Vec<Cell> = vec![time.into(), a.excitation[i].into()];
        row.extend(a.runs.iter().map(|r| Cell::from(r.activation[i])));
        samples.push(row);
    }
    Figure {
        name: "activation",
        content: "activation step response, rise and fall, time constants marked",
        plot: plot(
            format!(
                "Activation: excitation pulse {}–{} ms",
                num(1e3 * on, 0),
                num(1e3 * off, 0)
            ),
            "time (s)",
            "excitation u, activation a",
            plotted,
        ),
        markers,
        samples,
    }
}

fn twitch(w: &Twitches) -> Figure {
    let t = &w.time;
    let [slow_t, fast_t] = w.contraction_times;
    let columns = [
        (
            format!("slow twitch (T = {} ms)", num(1e3 * slow_t, 0)),
            &w.slow,
        ),
        (
            format!("fast twitch (T = {} ms)", num(1e3 * fast_t, 0)),
            &w.fast,
        ),
        (
            format!("slow unit, {} Hz train", num(w.train_rates[0], 0)),
            &w.slow_unfused_train,
        ),
        (
            format!("slow unit, {} Hz train", num(w.train_rates[1], 0)),
            &w.slow_sustained_train,
        ),
    ];
    let plotted = columns
        .iter()
        .map(|(label, f)| series(label.clone(), t, |i| f[i]))
        .collect();
    let markers = [("slow", slow_t, w.peaks[0]), ("fast", fast_t, w.peaks[1])]
        .into_iter()
        .map(|(name, time, peak)| Marker {
            label: format!("{name} twitch peak at {} ms", num(1e3 * time, 0)),
            x: time,
            y: peak,
        })
        .collect();
    let mut samples = CsvTable::new([
        "time_s",
        "slow_twitch_over_p",
        "fast_twitch_over_p",
        "slow_train_8hz_over_p",
        "slow_train_30hz_over_p",
    ]);
    for i in 0..t.len() {
        let mut row: Vec<Cell> = vec![t[i].into()];
        row.extend(columns.iter().map(|(_, f)| Cell::from(f[i])));
        samples.push(row);
    }
    Figure {
        name: "twitch",
        content: "slow and fast twitches, temporal summation of stimulus trains",
        plot: plot(
            "Twitch and temporal summation (Fuglevand et al. 1993)".into(),
            "time after the first stimulus (s)",
            "force / twitch peak P",
            plotted,
        ),
        markers,
        samples,
    }
}

fn tetanus(t: &Tetanus) -> Figure {
    let rates = &t.rate;
    let mut plotted = Vec::new();
    let mut markers = Vec::new();
    let mut headers = vec!["rate_hz".to_string()];
    for unit in &t.units {
        let time = num(1e3 * unit.contraction_time, 0);
        for (what, values) in [
            ("mean", &unit.mean),
            ("peak", &unit.peak),
            ("trough", &unit.trough),
        ] {
            plotted.push(series(
                format!("{} (T = {time} ms) {what}", unit.name),
                rates,
                |i| values[i],
            ));
        }
        markers.push(Marker {
            label: format!(
                "{}: fused at {} Hz (ripple {} %)",
                unit.name,
                num(unit.fusion_frequency, 1),
                num(100.0 * t.fusion_ripple, 0)
            ),
            x: unit.fusion_frequency,
            y: unit.mean_at_fusion,
        });
        headers.extend(
            ["mean", "peak", "trough", "ripple"]
                .iter()
                .map(|w| format!("{}_{w}", unit.name)),
        );
    }
    let mut samples = CsvTable::new(headers);
    for (i, &f) in rates.iter().enumerate() {
        let mut row: Vec<Cell> = vec![f.into()];
        for u in &t.units {
            row.extend([
                u.mean[i].into(),
                u.peak[i].into(),
                u.trough[i].into(),
                u.ripple[i].into(),
            ]);
        }
        samples.push(row);
    }
    Figure {
        name: "tetanus",
        content: "steady force vs. stimulation frequency, fusion frequency marked",
        plot: plot(
            "Tetanus: steady force vs. stimulation frequency".into(),
            "stimulation frequency (Hz)",
            "force / twitch peak P",
            plotted,
        ),
        markers,
        samples,
    }
}

fn recruitment(r: &Recruitment) -> Figure {
    let u = &r.excitation;
    let n = r.unit_count;
    let full = r.force_at_full_excitation;
    let plotted = vec![
        series("force / force at u = 1".into(), u, |i| r.force[i] / full),
        series(format!("recruited units / {n}"), u, |i| {
            r.recruited_units[i] as f64 / n as f64
        }),
    ];
    let mut samples = CsvTable::new([
        "excitation",
        "recruited_units",
        "recruited_fraction",
        "force",
        "force_fraction",
    ]);
    for (i, &excitation) in u.iter().enumerate() {
        samples.push(vec![
            excitation.into(),
            r.recruited_units[i].into(),
            (r.recruited_units[i] as f64 / n as f64).into(),
            r.force[i].into(),
            (r.force[i] / full).into(),
        ]);
    }
    let last = r.full_recruitment_excitation;
    Figure {
        name: "recruitment",
        content: "motor-unit recruitment: force and recruited count vs. excitation",
        plot: plot(
            format!("Motor-unit recruitment, size principle ({n} units, Fuglevand et al. 1993)"),
            "excitation u",
            "fraction of maximum",
            plotted,
        ),
        markers: vec![Marker {
            label: format!("all {n} units recruited at u = {}", num(last, 3)),
            x: last,
            y: 1.0,
        }],
        samples,
    }
}

fn moment_angle(m: &MomentAngle) -> Figure {
    let x = shown_angles(m);
    let u = unit(m.coordinate.kind);
    let moment_unit = match m.coordinate.kind {
        CoordinateKind::Rotational => "N·m",
        CoordinateKind::Translational => "N",
    };
    let k = argmax(&m.moment_arm);
    let arm_max = m.moment_arm[k];
    let mut plotted = vec![series("moment arm r / r_max".into(), &x, |i| {
        m.moment_arm[i] / arm_max.abs()
    })];
    let mut markers = vec![Marker {
        label: format!(
            "max moment arm {} cm at {} {u}",
            num(100.0 * arm_max, 2),
            num(x[k], 1)
        ),
        x: x[k],
        y: arm_max.signum(),
    }];
    for run in &m.runs {
        let name = run.curves.name();
        for (what, values, quantity, shown_unit) in [
            ("tendon force F / F_max", &run.tendon_force, "force", "N"),
            ("moment M / M_max", &run.moment, "moment", moment_unit),
        ] {
            let best = argmax(values);
            let scale = values[best].abs();
            plotted.push(series(format!("{name} {what}"), &x, |i| values[i] / scale));
            let decimals = if quantity == "force" { 0 } else { 1 };
            markers.push(Marker {
                label: format!(
                    "{name}: max {quantity} {} {shown_unit} at {} {u}",
                    num(values[best], decimals),
                    num(x[best], 1)
                ),
                x: x[best],
                y: values[best].signum(),
            });
        }
    }
    let moment_suffix = match m.coordinate.kind {
        CoordinateKind::Rotational => "n_m",
        CoordinateKind::Translational => "n",
    };
    let mut headers = vec![
        format!("{}_{u}", m.coordinate.name),
        "muscle_tendon_length_m".to_string(),
        "moment_arm_m".to_string(),
    ];
    for run in &m.runs {
        let k = curve_set_key(&run.curves);
        headers.push(format!("{k}_tendon_force_n"));
        headers.push(format!("{k}_moment_{moment_suffix}"));
    }
    let mut samples = CsvTable::new(headers);
    for (i, &value) in x.iter().enumerate() {
        let mut row: Vec<Cell> = vec![
            value.into(),
            m.muscle_tendon_length[i].into(),
            m.moment_arm[i].into(),
        ];
        for run in &m.runs {
            row.extend([run.tendon_force[i].into(), run.moment[i].into()]);
        }
        samples.push(row);
    }
    Figure {
        name: "moment_angle",
        content: "muscle force, moment arm and moment vs. joint angle, maxima marked",
        plot: plot(
            format!(
                "{}: force, moment arm, moment ({}, {} tendon, a = 1)",
                m.muscle, m.model, m.tendon
            ),
            &format!("{} ({u})", m.coordinate.name),
            "normalized to its maximum",
            plotted,
        ),
        markers,
        samples,
    }
}
