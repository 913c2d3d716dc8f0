//! `borelli ik`'s results as tables, JSON and CSV.

use borelli_core::kinematics::inverse::IkStatus;
use borelli_io::tools::inverse_pose::{ClosedFormPose, InversePose, NumericalPose, Violation};
use borelli_io::tools::units::unit;
use borelli_io::tools::IkResults;
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{num, Cell, CsvTable, Render, Table};

/// A solved pose.
#[derive(Serialize)]
#[serde(transparent)]
pub struct PoseOutput<'a>(pub &'a InversePose);

impl Render for PoseOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        match self.0 {
            InversePose::ClosedForm(c) => closed_form_tables(c),
            InversePose::Numerical(n) => numerical_tables(n),
        }
    }

    fn csv(&self) -> CsvTable {
        match self.0 {
            InversePose::ClosedForm(c) => {
                let mut headers = vec!["branch".to_string()];
                headers.extend(c.chain.iter().map(|n| format!("{n}_deg")));
                headers.extend(
                    [
                        "admissible",
                        "position_residual_m",
                        "singular",
                        "condition_number",
                    ]
                    .map(String::from),
                );
                let mut t = CsvTable::new(headers);
                for b in &c.solutions {
                    let mut row: Vec<Cell> = vec![b.branch.into()];
                    row.extend(c.chain.iter().map(|name| {
                        b.coordinates
                            .0
                            .iter()
                            .find(|v| &v.name == name)
                            .map_or(Cell::Number(f64::NAN), |v| v.user_value().into())
                    }));
                    row.extend([
                        b.admissible.into(),
                        b.position_residual_m.into(),
                        b.singular.into(),
                        b.condition_number.into(),
                    ]);
                    t.push(row);
                }
                t
            }
            InversePose::Numerical(n) => {
                let mut t = CsvTable::new(["coordinate", "value", "unit", "locked"]);
                for (v, locked) in n.solutions[0].coordinates.0.iter().zip(&n.locked) {
                    t.push(vec![
                        v.name.as_str().into(),
                        v.user_value().into(),
                        unit(v.kind).into(),
                        (*locked).into(),
                    ]);
                }
                t
            }
        }
    }
}

fn violations_text(violations: &[Violation]) -> String {
    violations
        .iter()
        .map(|v| {
            let (value, range) = v.value_and_range();
            let user = |x| borelli_io::tools::units::to_user(value.kind, x);
            format!(
                "{} {} outside [{}, {}]",
                v.coordinate,
                num(value.user_value(), 1),
                num(user(range[0]), 1),
                num(user(range[1]), 1)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn closed_form_tables(c: &ClosedFormPose) -> Vec<Table> {
    let mut target = Table::new(
        format!("target of {} (closed form, planar)", c.point),
        &["quantity", "value"],
    );
    target.push(vec!["x (m)".into(), num(c.target.position_m[0], 4)]);
    target.push(vec!["y (m)".into(), num(c.target.position_m[1], 4)]);
    if let Some(phi) = c.target.angle {
        target.push(vec!["φ (deg)".into(), num(phi.to_degrees(), 2)]);
    }
    target.push(vec![
        "reachability".into(),
        c.unreachable_reason
            .clone()
            .unwrap_or_else(|| "reachable".into()),
    ]);
    let chain: &[String] = if c.solutions.is_empty() {
        &[]
    } else {
        &c.chain
    };
    let mut headers = vec!["branch".to_string()];
    headers.extend(chain.iter().map(|name| format!("{name} (deg)")));
    headers.extend(
        [
            "admissible",
            "residual (m)",
            "singular",
            "condition",
            "violations",
        ]
        .map(String::from),
    );
    let mut solutions = Table::with_headers("solutions", headers);
    for b in &c.solutions {
        let mut row = vec![b.branch.to_string()];
        row.extend(chain.iter().map(|name| {
            b.coordinates
                .0
                .iter()
                .find(|v| &v.name == name)
                .map(|v| num(v.user_value(), 2))
                .unwrap_or_default()
        }));
        row.push(if b.admissible { "yes" } else { "NO (OUCH)" }.into());
        row.push(format!("{:.1e}", b.position_residual_m));
        row.push(b.singular.to_string());
        row.push(num(b.condition_number, 2));
        row.push(violations_text(&b.violations));
        solutions.push(row);
    }
    if c.solutions.is_empty() {
        solutions.notes.push(format!(
            "no solution: {}",
            c.unreachable_reason.clone().unwrap_or_default()
        ));
    }
    vec![target, solutions]
}

fn numerical_tables(n: &NumericalPose) -> Vec<Table> {
    let s = &n.solutions[0];
    let mut summary = Table::new(
        "numerical solution (Levenberg–Marquardt)",
        &["quantity", "value"],
    );
    summary.push(vec!["status".into(), s.status.into()]);
    summary.push(vec!["iterations".into(), s.iterations.to_string()]);
    summary.push(vec!["rms error (m)".into(), error_text(s.rms_error)]);
    summary.push(vec!["max error (m)".into(), error_text(s.max_error)]);
    summary.push(vec!["admissible".into(), s.admissible.to_string()]);
    summary.push(vec!["singular".into(), s.singular.to_string()]);
    summary.push(vec!["condition number".into(), num(s.condition_number, 2)]);
    if !s.violations.is_empty() {
        summary
            .notes
            .push(format!("outside range: {}", violations_text(&s.violations)));
    }
    let mut coords = Table::new("coordinates", &["name", "value", "unit", "locked"]);
    for (v, locked) in s.coordinates.0.iter().zip(&n.locked) {
        coords.push(vec![
            v.name.clone(),
            num(v.user_value(), 3),
            unit(v.kind).into(),
            if *locked { "locked" } else { "" }.into(),
        ]);
    }
    vec![summary, coords]
}

/// A solved marker trial, the files it wrote and how long it took.
#[derive(Serialize)]
pub struct TrialOutput<'a> {
    #[serde(flatten)]
    results: &'a IkResults,
    /// Frames solved.
    frame_count: usize,
    /// Solve time per frame, ms.
    ms_per_frame: f64,
    /// The whole run (files read to files written) per frame, ms.
    run_ms_per_frame: f64,
    files: Vec<WrittenFile>,
}

impl<'a> TrialOutput<'a> {
    pub fn new(results: &'a IkResults, files: Vec<WrittenFile>, run_seconds: f64) -> Self {
        let frames = results.frames.len().max(1) as f64;
        TrialOutput {
            results,
            frame_count: results.frames.len(),
            ms_per_frame: 1e3 * results.solve_seconds / frames,
            run_ms_per_frame: 1e3 * run_seconds / frames,
            files,
        }
    }
}

impl Render for TrialOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.results;
        let source = r
            .marker_file
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        let mut summary = Table::new(
            format!("inverse kinematics of {source}"),
            &["quantity", "value"],
        );
        summary.push(vec!["model".into(), r.model.clone()]);
        summary.push(vec!["markers used".into(), r.markers.len().to_string()]);
        summary.push(vec!["frames".into(), self.frame_count.to_string()]);
        summary.push(vec!["ms per frame".into(), num(self.ms_per_frame, 2)]);
        summary.push(vec![
            "whole run, ms per frame".into(),
            num(self.run_ms_per_frame, 2),
        ]);
        summary.push(vec![
            "rms marker error (mm)".into(),
            num(1e3 * r.rms_marker_error_m, 2),
        ]);
        summary.push(vec![
            "max marker error (mm)".into(),
            num(1e3 * r.max_marker_error_m, 2),
        ]);
        if let Some(w) = r.worst_frame() {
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
        for (label, f) in ["motion", "marker errors"].iter().zip(&self.files) {
            let replaced = if f.replaced { " (replaced)" } else { "" };
            summary.push(vec![
                label.to_string(),
                format!("{}{replaced}", f.path.display()),
            ]);
        }
        let unconverged: Vec<f64> = r
            .frames
            .iter()
            .filter(|f| f.status == IkStatus::MaxIterations)
            .map(|f| f.time)
            .collect();
        if let Some(first) = unconverged.first() {
            summary.notes.push(format!(
                "{} frames stopped at the iteration limit (first at t = {} s)",
                unconverged.len(),
                num(*first, 3)
            ));
        }
        vec![summary]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "time_s",
            "markers_used",
            "total_squared_error_m2",
            "rms_error_m",
            "max_error_m",
            "iterations",
            "status",
        ]);
        for f in &self.results.frames {
            t.push(vec![
                f.time.into(),
                f.markers_used.into(),
                f.total_squared_error.into(),
                f.rms_error.into(),
                f.max_error.into(),
                f.iterations.into(),
                format!("{:?}", f.status).to_lowercase().into(),
            ]);
        }
        t
    }
}

/// A residual in metres for reading: to the tenth of a millimetre when it is that large, else in
/// scientific notation (a reached target's 1e-12 m).
fn error_text(metres: f64) -> String {
    if metres.abs() >= 1e-4 {
        format!("{metres:.4}")
    } else {
        format!("{metres:.2e}")
    }
}
