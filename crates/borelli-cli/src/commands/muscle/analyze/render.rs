//! `borelli muscle analyze`'s results as tables, JSON, CSV and plots.

use std::path::{Path, PathBuf};

use borelli_io::tools::muscle_analysis::{curve_set_key, MuscleSeries};
use borelli_io::tools::statics::range_and_peak;
use borelli_io::tools::units::{to_user, unit};
use borelli_io::tools::MuscleAnalysisResults;
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, num, Cell, CsvTable, Render, Table};
use crate::plot::{LinePlot, Series};

/// An analysis, with the files it wrote.
#[derive(Serialize)]
pub struct AnalyzeOutput<'a> {
    #[serde(flatten)]
    results: &'a MuscleAnalysisResults,
    /// Samples analysed.
    samples: usize,
    files: Vec<WrittenFile>,
    #[serde(skip)]
    dir: PathBuf,
}

impl<'a> AnalyzeOutput<'a> {
    /// `results`, whose files are `files` in `dir`.
    pub fn new(results: &'a MuscleAnalysisResults, files: Vec<WrittenFile>, dir: &Path) -> Self {
        AnalyzeOutput {
            results,
            samples: results.times.len(),
            files,
            dir: dir.to_path_buf(),
        }
    }

    /// What the summary table says beneath it: muscles with geometry only, slack samples.
    pub fn summary_notes(&self) -> Vec<String> {
        let r = self.results;
        let mut notes = Vec::new();
        for m in &r.muscles {
            if !m.physiology {
                notes.push(format!(
                    "{}: geometry only — this muscle of model '{}' carries no physiology (Hill-type \
                     parameters F₀, l_M0, l_s, α₀, v_max), so no fibre length, pennation or force",
                    m.name, r.model
                ));
            }
            for f in &m.fibres {
                if f.slack_samples > 0 {
                    notes.push(format!(
                        "{} ({}): slack at {} of {} samples (no fibre length there)",
                        m.name,
                        f.curves.name(),
                        f.slack_samples,
                        f.fibre_length.len()
                    ));
                }
            }
        }
        notes
    }
}

fn crosses(m: &MuscleSeries) -> String {
    if m.moment_arms.is_empty() {
        "-".to_string()
    } else {
        m.moment_arms
            .iter()
            .map(|a| a.coordinate.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }
}

impl Render for AnalyzeOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.results;
        let mut t = Table::new(
            format!(
                "muscles of {} (activation {}, {} tendon)",
                r.model,
                num(r.activation, 2),
                r.tendon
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
        for m in &r.muscles {
            let (lo, hi, _) = range_and_peak(&m.length);
            let crosses = crosses(m);
            if m.fibres.is_empty() {
                t.push(vec![
                    m.name.clone(),
                    num(lo, 4),
                    num(hi, 4),
                    crosses.clone(),
                    "geometry only".into(),
                    "-".into(),
                    "-".into(),
                ]);
            }
            for f in &m.fibres {
                let (_, peak, _) = range_and_peak(&f.tendon_force);
                let (_, passive, _) = range_and_peak(&f.passive_force);
                t.push(vec![
                    m.name.clone(),
                    num(lo, 4),
                    num(hi, 4),
                    crosses.clone(),
                    f.curves.name().into(),
                    num(peak, 1),
                    num(passive, 1),
                ]);
            }
        }
        t.notes = self.summary_notes();
        vec![
            t,
            files_table(
                format!("files written to {}", self.dir.display()),
                &self.files,
            ),
        ]
    }

    /// One row per sample: the moving coordinates; per muscle its length, velocity, moment arms
    /// and, per curve set, fibre length, pennation, tendon and passive force.
    fn csv(&self) -> CsvTable {
        let r = self.results;
        let mut headers = vec!["time_s".to_string()];
        headers.extend(
            r.coordinates
                .iter()
                .map(|c| format!("{}_{}", c.name, unit(c.kind))),
        );
        for m in &r.muscles {
            let name = &m.name;
            headers.push(format!("{name}_length_m"));
            headers.push(format!("{name}_velocity_m_per_s"));
            for a in &m.moment_arms {
                headers.push(format!("{name}_moment_arm_{}_m", a.coordinate));
            }
            for f in &m.fibres {
                let k = curve_set_key(&f.curves);
                headers.extend([
                    format!("{name}_{k}_fibre_length_m"),
                    format!("{name}_{k}_pennation_deg"),
                    format!("{name}_{k}_tendon_force_n"),
                    format!("{name}_{k}_passive_force_n"),
                ]);
            }
        }
        let mut t = CsvTable::new(headers);
        for (i, &time) in r.times.iter().enumerate() {
            let mut row: Vec<Cell> = vec![time.into()];
            for c in &r.coordinates {
                row.push(to_user(c.kind, c.values[i]).into());
            }
            for m in &r.muscles {
                row.push(m.length[i].into());
                row.push(m.velocity[i].into());
                for a in &m.moment_arms {
                    row.push(a.moment_arm[i].into());
                }
                for f in &m.fibres {
                    row.extend([
                        f.fibre_length[i].into(),
                        f.pennation[i].to_degrees().into(),
                        f.tendon_force[i].into(),
                        f.passive_force[i].into(),
                    ]);
                }
            }
            t.push(row);
        }
        t
    }
}

/// The plots of an analysis — lengths, moment arms and, with Hill-type muscles, pennation and
/// tendon forces — each with its file name and what it holds. Along one moving coordinate the
/// plots read against it (the book's joint-angle plots); else against time.
pub fn plots(r: &MuscleAnalysisResults) -> Vec<(&'static str, LinePlot, &'static str)> {
    let (x_values, x_label): (Vec<f64>, String) = match r.coordinates.as_slice() {
        [only] => (
            only.values.iter().map(|&v| to_user(only.kind, v)).collect(),
            format!("{} ({})", only.name, unit(only.kind)),
        ),
        _ => (r.times.clone(), "time (s)".into()),
    };
    let series = |label: String, values: &[f64]| Series {
        label,
        points: x_values
            .iter()
            .copied()
            .zip(values.iter().copied())
            .collect(),
    };
    let mut lengths = Vec::new();
    let mut moment_arms = Vec::new();
    let mut pennation = Vec::new();
    let mut forces = Vec::new();
    for m in &r.muscles {
        let name = &m.name;
        lengths.push(series(format!("{name} muscle–tendon"), &m.length));
        for a in &m.moment_arms {
            moment_arms.push(series(
                format!("{name} about {}", a.coordinate),
                &a.moment_arm,
            ));
        }
        for f in &m.fibres {
            let set = f.curves.name();
            lengths.push(series(format!("{name} fibre, {set}"), &f.fibre_length));
            let degrees: Vec<f64> = f.pennation.iter().map(|p| p.to_degrees()).collect();
            pennation.push(series(format!("{name}, {set}"), &degrees));
            forces.push(series(
                format!("{name}, {set}, a = {}", num(r.activation, 2)),
                &f.tendon_force,
            ));
            forces.push(series(format!("{name}, {set}, passive"), &f.passive_force));
        }
    }
    let study = format!("{}, {}", r.model, r.motion);
    let plot = |title: &str, y_label: &str, series: Vec<Series>| LinePlot {
        title: format!("{title} — {study}"),
        x_label: x_label.clone(),
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    };
    let mut out = vec![
        (
            "muscle_lengths.svg",
            plot("Muscle–tendon and fibre lengths", "length (m)", lengths),
            "muscle–tendon lengths and fibre lengths",
        ),
        (
            "moment_arms.svg",
            plot("Moment arms", "moment arm −∂L/∂q (m)", moment_arms),
            "moment arm of every muscle about every coordinate it crosses",
        ),
    ];
    if !forces.is_empty() {
        out.push((
            "pennation.svg",
            plot("Pennation angles", "pennation angle α (deg)", pennation),
            "pennation angles of the Hill-type muscles",
        ));
        out.push((
            "tendon_forces.svg",
            plot(
                &format!("Tendon forces ({} tendon)", r.tendon),
                "tendon force (N)",
                forces,
            ),
            "tendon forces at the activation and passive",
        ));
    }
    out
}
