//! `borelli fd`'s result as tables, JSON and CSV: the summary, the final state, the driven
//! muscles, the peak accelerations, the files written, and the whole time series.

use std::path::Path;

use borelli_core::dynamics::Integrator;
use borelli_io::tools::forward_dynamics::{ChoiceSource, DrivenMuscleSummary, ForwardDynamicsRun};
use borelli_io::tools::units::{to_user, unit};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, num, Cell, CsvTable, Render, Table};

/// A forward-dynamics run and the files it was written to.
#[derive(Serialize)]
pub struct FdOutput<'a> {
    #[serde(flatten)]
    pub run: &'a ForwardDynamicsRun,
    /// The output folder.
    #[serde(skip)]
    pub output: &'a Path,
    pub files: Vec<WrittenFile>,
}

impl Render for FdOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let run = self.run;
        let mut tables = vec![summary_table(run), final_state_table(run)];
        if run.drives_muscles() {
            tables.push(muscle_table(run));
        }
        tables.push(peak_table(run));
        tables.push(files_table(
            format!("files written to {}", self.output.display()),
            &self.files,
        ));
        tables
    }

    fn csv(&self) -> CsvTable {
        series_table(self.run)
    }
}

/// `model`, or the flag that replaced the model's choice.
fn source(from: ChoiceSource, flag: &'static str) -> &'static str {
    match from {
        ChoiceSource::Model => "model",
        ChoiceSource::Override => flag,
    }
}

/// `Thelen2003 curves (model), rigid tendon (--tendon), Thelen2003 activation, τ_act 0.015 s,
/// τ_deact 0.05 s (model)`.
fn describe(d: &DrivenMuscleSummary) -> String {
    let activation = if d.activation == "Linear" {
        format!("linear activation, τ {} s", d.activation_time_constant_s)
    } else {
        format!(
            "{} activation, τ_act {} s, τ_deact {} s",
            d.activation, d.activation_time_constant_s, d.deactivation_time_constant_s
        )
    };
    format!(
        "{} curves ({}), {} tendon ({}), {activation} ({})",
        d.curves,
        source(d.curves_from, "--curves"),
        d.tendon,
        source(d.tendon_from, "--tendon"),
        source(d.activation_from, "--activation")
    )
}

fn summary_table(run: &ForwardDynamicsRun) -> Table {
    let settings = &run.settings;
    let r = &run.simulation;
    let n = r.times.len();
    let mut summary = Table::with_headers(format!("forward dynamics of {}", run.model), Vec::new());
    let step_words = match settings.integrator {
        Integrator::Rk4(s) => format!("rk4, step {} s", s.step),
        Integrator::DormandPrince(s) => format!(
            "dopri5, rtol {:e}, atol {:e}, largest step {} s",
            s.relative_tolerance, s.absolute_tolerance, s.max_step
        ),
    };
    summary.push(vec!["integrator".into(), step_words]);
    summary.push(vec![
        "duration".into(),
        format!(
            "{} s, {n} samples every {} s",
            num(settings.duration, 3),
            settings.output_interval
        ),
    ]);
    summary.push(vec![
        "steps".into(),
        format!(
            "{} accepted, {} rejected, {} evaluations",
            r.stats.steps, r.stats.rejected_steps, r.stats.evaluations
        ),
    ]);
    summary.push(vec![
        "limit springs".into(),
        if settings.limits.enabled {
            format!(
                "{} N·m/rad, {} N·m·s/rad beyond each range",
                settings.limits.rotational_stiffness, settings.limits.rotational_damping
            )
        } else {
            "none (--no-limits)".into()
        },
    ]);
    // One row when every driven muscle is simulated alike, else one per kind of muscle.
    let mut kinds: Vec<(String, Vec<&str>)> = Vec::new();
    for d in &run.muscles {
        let description = describe(d);
        match kinds.iter_mut().find(|(k, _)| *k == description) {
            Some((_, names)) => names.push(&d.muscle),
            None => kinds.push((description, vec![&d.muscle])),
        }
    }
    let single = kinds.len() == 1;
    for (description, names) in kinds {
        let label = if single {
            "muscles".to_string()
        } else {
            format!("muscles {}", names.join(", "))
        };
        summary.push(vec![label, description]);
    }
    let drift = &run.energy_drift;
    summary.push(vec![
        "energy drift".into(),
        format!(
            "{:.3e} J/s ({:.3e} of {} J per second); largest deviation {:.3e} J",
            drift.per_second,
            drift.relative_per_second,
            num(drift.scale, 3),
            drift.max_deviation
        ),
    ]);
    summary
}

fn final_state_table(run: &ForwardDynamicsRun) -> Table {
    let r = &run.simulation;
    let n = r.times.len();
    let mut finals = Table::new(
        "final state",
        &[
            "coordinate",
            "start",
            "end",
            "min",
            "max",
            "speed at end",
            "unit",
        ],
    );
    for c in run.moving() {
        let k = c.q_index.unwrap_or_default();
        let values: Vec<f64> = r.q.iter().map(|q| to_user(c.kind, q[k])).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        finals.push(vec![
            c.name.clone(),
            num(values[0], 2),
            num(values[n - 1], 2),
            num(lo, 2),
            num(hi, 2),
            num(to_user(c.kind, r.v[n - 1][c.v_index]), 2),
            format!("{u}, {u}/s", u = unit(c.kind)),
        ]);
    }
    finals
}

fn muscle_table(run: &ForwardDynamicsRun) -> Table {
    let r = &run.simulation;
    let n = r.times.len();
    let mut table = Table::new(
        "driven muscles",
        &[
            "muscle",
            "excitation",
            "peak activation",
            "peak tendon force (N)",
            "fibre length start, end (mm)",
        ],
    );
    for (k, (d, m)) in run.muscles.iter().zip(&r.driven_muscles).enumerate() {
        let peak = |x: &dyn Fn(usize) -> f64| (0..n).map(x).fold(f64::NEG_INFINITY, f64::max);
        let fibre_mm = |i: usize| 1e3 * r.fibre_lengths[i][k];
        table.push(vec![
            d.muscle.clone(),
            d.pattern.clone(),
            num(peak(&|i| r.activations[i][k]), 3),
            num(peak(&|i| r.tensions[i][m.0]), 1),
            format!("{}, {}", num(fibre_mm(0), 1), num(fibre_mm(n - 1), 1)),
        ]);
    }
    table
}

/// Every landmark's (and every marker's) peak acceleration over the motion, in g, set against the
/// NotesBook's table of accelerations in human activities (§4.1.5, Norton 2008).
fn peak_table(run: &ForwardDynamicsRun) -> Table {
    let mut t = Table::new(
        "peak accelerations (NotesBook §4.1.5 table)",
        &["point", "peak (g)", "at time (s)", "exceeds"],
    );
    for p in &run.peak_accelerations {
        let words = if p.exceeds_all {
            "every activity in the table".to_string()
        } else if p.exceeds.is_empty() {
            "none".to_string()
        } else {
            p.exceeds.join(", ")
        };
        t.push(vec![
            p.point.clone(),
            num(p.peak_g, 2),
            num(p.time_s, 3),
            words,
        ]);
    }
    t.notes.push(
        "accelerations relative to the ground, gravity not included; g = 9.80665 m/s²".into(),
    );
    t
}

/// The time series at full precision, one row per sample: `time_s`, every coordinate
/// (`NAME_deg` or `NAME_m`), every speed (`NAME_speed_deg_s` or `NAME_speed_m_s`), every driven
/// muscle's `NAME_excitation`, `NAME_activation`, `NAME_tendon_force_n`, `NAME_fibre_length_m`,
/// then the energies and works, J, and the energy balance `T + V − W`, J.
pub fn series_table(run: &ForwardDynamicsRun) -> CsvTable {
    let r = &run.simulation;
    let mut headers = vec!["time_s".to_string()];
    headers.extend(run.shown().map(|c| format!("{}_{}", c.name, unit(c.kind))));
    headers.extend(
        run.coordinates
            .iter()
            .map(|c| format!("{}_speed_{}_s", c.name, unit(c.kind))),
    );
    for d in &run.muscles {
        for quantity in [
            "excitation",
            "activation",
            "tendon_force_n",
            "fibre_length_m",
        ] {
            headers.push(format!("{}_{quantity}", d.muscle));
        }
    }
    headers.extend(
        [
            "kinetic_energy_j",
            "potential_energy_j",
            "total_energy_j",
            "applied_work_j",
            "limit_work_j",
        ]
        .map(String::from),
    );
    if run.drives_muscles() {
        headers.push("muscle_work_j".into());
    }
    headers.push("energy_balance_j".into());
    let mut t = CsvTable::new(headers);
    for i in 0..r.times.len() {
        let mut row: Vec<Cell> = vec![r.times[i].into()];
        row.extend(
            run.shown()
                .map(|c| to_user(c.kind, r.q[i][c.q_index.unwrap_or_default()]).into()),
        );
        row.extend(
            run.coordinates
                .iter()
                .map(|c| to_user(c.kind, r.v[i][c.v_index]).into()),
        );
        for (k, m) in r.driven_muscles.iter().enumerate() {
            row.extend([
                r.excitations[i][k].into(),
                r.activations[i][k].into(),
                r.tensions[i][m.0].into(),
                r.fibre_lengths[i][k].into(),
            ]);
        }
        row.extend([
            r.kinetic_energy[i].into(),
            r.potential_energy[i].into(),
            r.total_energy[i].into(),
            r.applied_work[i].into(),
            r.limit_work[i].into(),
        ]);
        if run.drives_muscles() {
            row.push(r.muscle_work[i].into());
        }
        row.push(run.energy_balance[i].into());
        t.push(row);
    }
    t
}
