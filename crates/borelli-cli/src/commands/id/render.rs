//! `borelli id`'s results in one state and along a motion as tables, JSON and CSV.

use std::path::Path;

use borelli_io::tools::dynamics::{
    CentredWrench, MotionDynamics, StateDynamics, ID_REACTION_CONVENTION,
};
use borelli_io::tools::units::{to_user, unit, Named};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::commands::shared::{reaction_cells, reaction_headers, torque_header};
use crate::output::{
    files_table, num, wrench_cells, wrench_headers, Cell, CsvTable, Render, Table,
};

/// Inverse dynamics in one state, and the file it was written to (with --output).
#[derive(Serialize)]
pub struct StateOutput<'a> {
    #[serde(flatten)]
    result: &'a StateDynamics,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    files: Vec<WrittenFile>,
}

impl<'a> StateOutput<'a> {
    pub fn new(result: &'a StateDynamics, files: Vec<WrittenFile>) -> Self {
        StateOutput { result, files }
    }
}

fn reaction_table(title: &str, planar: bool, wrenches: &Named<CentredWrench>) -> Table {
    let mut headers = vec!["joint".to_string()];
    headers.extend(wrench_headers(planar));
    headers.push("|F| (N)".into());
    let mut t = Table::with_headers(title, headers);
    for (name, w) in &wrenches.0 {
        let w = w.wrench();
        let mut row = vec![name.clone()];
        row.extend(wrench_cells(planar, &w));
        row.push(num(w.force.norm(), 1));
        t.push(row);
    }
    t.notes.push(ID_REACTION_CONVENTION.into());
    t
}

impl Render for StateOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.result;
        let mut state = Table::new(
            format!("inverse dynamics of {}", r.model),
            &[
                "coordinate",
                "value",
                "speed",
                "acceleration",
                "unit",
                "note",
            ],
        );
        for c in &r.coordinates.0 {
            let u = unit(c.kind);
            state.push(vec![
                c.name.clone(),
                num(to_user(c.kind, c.value), 2),
                num(to_user(c.kind, c.speed), 2),
                num(to_user(c.kind, c.acceleration), 2),
                format!("{u}, {u}/s, {u}/s²"),
                if c.locked {
                    "locked".into()
                } else {
                    String::new()
                },
            ]);
        }
        let mut torques = Table::new("joint torques", &["coordinate", "torque", "unit", "note"]);
        for t in &r.torques.0 {
            torques.push(vec![
                t.coordinate.clone(),
                num(t.torque, 3),
                t.unit.into(),
                if t.locked {
                    "locked: held by the joint".into()
                } else {
                    String::new()
                },
            ]);
        }
        let mut tables = vec![state, torques];
        match &r.muscles {
            None => tables.push(reaction_table(
                "joint reactions (the joint's actuator torque included in the moment)",
                r.planar,
                &r.joint_wrenches,
            )),
            Some(m) => {
                let mut tensions =
                    Table::new("muscle tensions", &["muscle", "tension (N)", "note"]);
                for (name, t) in &m.tensions_n.0 {
                    tensions.push(vec![
                        name.clone(),
                        num(*t, 1),
                        if m.pushing.contains(name) {
                            "pushes: physically impossible".into()
                        } else {
                            String::new()
                        },
                    ]);
                }
                tables.push(tensions);
                tables.push(reaction_table(
                    "joint reactions (the joint structure's, with the muscles pulling)",
                    r.planar,
                    &m.reactions,
                ));
                let mut issues = Table::new("issues", &["issue"]);
                for i in &m.issues {
                    issues.push(vec![i.clone()]);
                }
                if m.issues.is_empty() {
                    issues.push(vec![
                        "none: every tension pulls and every equation is met".into()
                    ]);
                }
                tables.push(issues);
            }
        }
        if !self.files.is_empty() {
            tables.push(files_table("files written", &self.files));
        }
        tables
    }

    fn csv(&self) -> CsvTable {
        let r = self.result;
        let mut csv = CsvTable::new([
            "coordinate",
            "value",
            "speed",
            "acceleration",
            "unit",
            "torque",
            "torque_unit",
        ]);
        for (c, t) in r.coordinates.0.iter().zip(&r.torques.0) {
            let u = unit(c.kind);
            csv.push(vec![
                c.name.as_str().into(),
                to_user(c.kind, c.value).into(),
                to_user(c.kind, c.speed).into(),
                to_user(c.kind, c.acceleration).into(),
                u.into(),
                t.torque.into(),
                t.unit.into(),
            ]);
        }
        csv
    }
}

/// Inverse dynamics along a motion and the files written.
#[derive(Serialize)]
pub struct MotionOutput<'a> {
    #[serde(flatten)]
    results: &'a MotionDynamics,
    files: Vec<WrittenFile>,
    #[serde(skip)]
    dir: &'a Path,
}

impl<'a> MotionOutput<'a> {
    pub fn new(results: &'a MotionDynamics, dir: &'a Path, files: Vec<WrittenFile>) -> Self {
        MotionOutput {
            results,
            files,
            dir,
        }
    }
}

impl Render for MotionOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.results;
        let mut header =
            Table::with_headers(format!("inverse dynamics of {}", r.model), Vec::new());
        header.push(vec![
            "motion".into(),
            format!("{} ({} samples)", r.trajectory, r.samples),
        ]);
        header.push(vec![
            "method".into(),
            match &r.method {
                borelli_io::tools::muscle_method::MuscleMethod::Torques => {
                    "joint torques (no muscles)".to_string()
                }
                m => m.short_name().to_string(),
            },
        ]);
        let mut peaks = Table::new("peaks", &["quantity", "min", "max", "unit", "at max (s)"]);
        for (label, p) in &r.peaks.0 {
            peaks.push(vec![
                label.clone(),
                num(p.min, 2),
                num(p.max, 2),
                p.unit.into(),
                num(p.time_of_max_s, 3),
            ]);
        }
        if r.pushing_samples > 0 {
            peaks.notes.push(format!(
                "{} of {} samples need a muscle to push: physically impossible with this method",
                r.pushing_samples, r.samples
            ));
        }
        let mut tables = vec![header];
        if !r.events.is_empty() {
            let mut events = Table::new("events", &["event"]);
            for e in &r.events {
                events.push(vec![e.message().to_string()]);
            }
            tables.push(events);
        }
        tables.push(peaks);
        tables.push(files_table(
            format!("files written to {}", self.dir.display()),
            &self.files,
        ));
        tables
    }

    fn csv(&self) -> CsvTable {
        motion_csv(self.results)
    }
}

/// Every sample at full precision: time, each coordinate's value, speed and acceleration, every
/// coordinate's torque, the tensions with a muscle method, every joint's reaction.
pub fn motion_csv(r: &MotionDynamics) -> CsvTable {
    let s = &r.series;
    // A quaternion's parts have no angle of their own: only their speeds and accelerations.
    let shown: Vec<usize> = (0..s.coordinates.len())
        .filter(|&k| s.states.first().is_none_or(|st| st[k][0].is_finite()))
        .collect();
    let mut headers = vec!["time_s".to_string()];
    for &k in &shown {
        let c = &s.coordinates[k];
        let u = c.unit();
        headers.push(format!("{}_{u}", c.name));
        headers.push(format!("{}_speed_{u}_s", c.name));
        headers.push(format!("{}_acceleration_{u}_s2", c.name));
    }
    headers.extend(s.coordinates.iter().map(torque_header));
    if let Some((names, _)) = &s.tensions {
        headers.extend(names.iter().map(|m| format!("{m}_tension_n")));
    }
    headers.extend(reaction_headers(&s.joints, r.planar));
    let mut csv = CsvTable::new(headers);
    for i in 0..s.time.len() {
        let mut row: Vec<Cell> = vec![s.time[i].into()];
        for &k in &shown {
            let kind = s.coordinates[k].kind;
            row.extend(
                s.states[i][k]
                    .iter()
                    .map(|v| Cell::Number(to_user(kind, *v))),
            );
        }
        row.extend(s.torques[i].iter().map(|t| Cell::Number(*t)));
        if let Some((_, t)) = &s.tensions {
            row.extend(t[i].iter().map(|v| Cell::Number(*v)));
        }
        row.extend(reaction_cells(&s.reactions[i], r.planar));
        csv.push(row);
    }
    csv
}
