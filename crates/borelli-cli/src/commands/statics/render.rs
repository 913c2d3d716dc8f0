//! `borelli statics`'s results as tables, JSON and CSV.

use std::path::Path;

use borelli_core::loads::Wrench;
use borelli_core::model::CoordinateKind;
use borelli_core::spatial::Vec3;
use borelli_io::tools::loads::LoadAxes;
use borelli_io::tools::muscle_method::MuscleMethod;
use borelli_io::tools::statics::{
    CoordinateRef, MotionEvent, MotionStatics, PoseStatics, PoseTensions, PoseTorques,
    StaticsHeader, REACTION_CONVENTION, TORQUE_CONVENTION,
};
use borelli_io::tools::units::{to_user, CoordinateValues};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::commands::shared::{reaction_cells, reaction_headers, torque_header};
use crate::output::{
    files_table, num, wrench_cells, wrench_headers, Cell, CsvTable, Render, Table,
};

/// The statics of one pose, and the file it was written to (with --output).
#[derive(Serialize)]
pub struct PoseOutput<'a> {
    #[serde(flatten)]
    result: &'a PoseStatics,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    files: Vec<WrittenFile>,
}

impl<'a> PoseOutput<'a> {
    pub fn new(result: &'a PoseStatics, files: Vec<WrittenFile>) -> Self {
        PoseOutput { result, files }
    }
}

impl Render for PoseOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let mut header = header_table(self.result.header());
        header
            .rows
            .insert(1, vec!["pose".into(), self.result.coordinates().words()]);
        let mut tables = vec![header];
        match self.result {
            PoseStatics::Torques(t) => tables.extend(torque_tables(t)),
            PoseStatics::Tensions(t) => tables.extend(tension_tables(t)),
        }
        let warnings = self.result.warnings();
        if !warnings.is_empty() {
            let mut t = Table::new("warnings", &["warning"]);
            for w in warnings {
                t.push(vec![w.to_string()]);
            }
            tables.push(t);
        }
        if !self.files.is_empty() {
            tables.push(files_table("files written", &self.files));
        }
        tables
    }

    fn csv(&self) -> CsvTable {
        match self.result {
            PoseStatics::Torques(t) => {
                let mut csv = CsvTable::new(["joint", "coordinate", "torque", "unit"]);
                for (joint, j) in &t.joints.0 {
                    for c in &j.torques.0 {
                        csv.push(vec![
                            joint.as_str().into(),
                            c.coordinate.as_str().into(),
                            c.torque.into(),
                            c.unit.into(),
                        ]);
                    }
                }
                csv
            }
            PoseStatics::Tensions(t) => {
                let mut csv = CsvTable::new([
                    "muscle",
                    "tension_n",
                    "capacity_n",
                    "angle_deg",
                    "role",
                    "pushes",
                    "above_capacity",
                    "slack",
                ]);
                for (name, m) in &t.muscles.0 {
                    csv.push(vec![
                        name.as_str().into(),
                        m.tension_n.into(),
                        m.capacity_n.unwrap_or(f64::NAN).into(),
                        m.angle.flatten().map_or(f64::NAN, f64::to_degrees).into(),
                        m.role.unwrap_or("").into(),
                        m.pushes.into(),
                        m.above_capacity.into(),
                        m.slack.into(),
                    ]);
                }
                csv
            }
        }
    }
}

/// `statics of MODEL`: method, loads, gravity, contraction.
fn header_table(h: &StaticsHeader) -> Table {
    let mut t = Table::with_headers(format!("statics of {}", h.model), Vec::new());
    t.push(vec!["method".into(), h.method.label()]);
    let loads: Vec<String> = h
        .loads
        .iter()
        .map(|l| {
            let f: Vec<String> = l.force_n.iter().map(|v| num(*v, 2)).collect();
            let m: Vec<String> = l.couple_nm.iter().map(|v| num(*v, 2)).collect();
            let axes = match l.axes {
                LoadAxes::Ground => "",
                LoadAxes::Segment => " (segment axes)",
            };
            if l.couple_nm == [0.0; 3] {
                format!("{}: ({}) N{axes}", l.label, f.join(", "))
            } else {
                format!(
                    "{}: ({}) N, ({}) N·m{axes}",
                    l.label,
                    f.join(", "),
                    m.join(", ")
                )
            }
        })
        .collect();
    t.push(vec![
        "loads".into(),
        if loads.is_empty() {
            "none".into()
        } else {
            loads.join("; ")
        },
    ]);
    t.push(vec![
        "gravity".into(),
        if h.gravity {
            format!(
                "segment weights included (g = {} m/s²)",
                num(h.gravity_acceleration, 2)
            )
        } else {
            "left out (--no-gravity)".into()
        },
    ]);
    if let Some(c) = h.contraction {
        t.push(vec!["contraction".into(), c.into()]);
    }
    t
}

fn wrench(force: [f64; 3], moment: [f64; 3]) -> Wrench {
    Wrench {
        force: Vec3::from(force),
        moment: Vec3::from(moment),
    }
}

fn reaction_table(planar: bool, note_column: bool) -> Table {
    let mut headers = vec!["joint".to_string()];
    headers.extend(wrench_headers(planar));
    headers.push("|F| (N)".into());
    if note_column {
        headers.push("note".into());
    }
    let mut t = Table::with_headers(
        "joint reactions (force on the child segment from the parent, ground axes, about the joint centre)",
        headers,
    );
    t.notes.push(REACTION_CONVENTION.into());
    t
}

fn torque_tables(r: &PoseTorques) -> Vec<Table> {
    let planar = r.header.planar;
    let mut torques = Table::new(
        "joint torques",
        &["joint", "coordinate", "torque", "unit", "note"],
    );
    let mut reactions = reaction_table(planar, false);
    for (joint, j) in &r.joints.0 {
        for c in &j.torques.0 {
            torques.push(vec![
                joint.clone(),
                c.coordinate.clone(),
                num(c.torque, 3),
                c.unit.into(),
                if c.locked {
                    "locked: held by the joint".into()
                } else {
                    String::new()
                },
            ]);
        }
        let w = wrench(j.reaction.force_n, j.reaction.moment_nm);
        let mut row = vec![joint.clone()];
        row.extend(wrench_cells(planar, &w));
        row.push(num(w.force.norm(), 1));
        reactions.push(row);
    }
    torques.notes.push(TORQUE_CONVENTION.into());
    vec![torques, reactions]
}

fn tension_tables(r: &PoseTensions) -> Vec<Table> {
    let planar = r.header.planar;
    let pretension = matches!(r.header.method, MuscleMethod::Pretension { .. });
    let mut headers = vec!["muscle", "tension (N)", "capacity (N)"];
    if planar {
        headers.push("angle (deg)");
    }
    if pretension {
        headers.push("role");
    }
    headers.push("note");
    let mut muscles = Table::new("muscle tensions", &headers);
    for (name, m) in &r.muscles.0 {
        let mut row = vec![
            name.clone(),
            num(m.tension_n, 1),
            m.capacity_range_n.map_or("-".into(), |[lo, hi]| {
                if (hi - lo).abs() < 1e-9 {
                    num(hi, 1)
                } else {
                    format!("{}–{}", num(lo, 1), num(hi, 1))
                }
            }),
        ];
        if planar {
            row.push(
                m.angle
                    .flatten()
                    .map_or("-".into(), |a| num(a.to_degrees(), 1)),
            );
        }
        if let Some(role) = m.role {
            row.push(role.into());
        }
        row.push(m.flags.join("; "));
        muscles.push(row);
    }
    let mut reactions = reaction_table(planar, true);
    for (joint, j) in &r.reactions.0 {
        let mut note = Vec::new();
        if !j.analysed {
            note.push("locked: carries the torque of its coordinates too".to_string());
        }
        if !j.unbalanced.is_empty() {
            let comps: Vec<String> = j.unbalanced.iter().map(|v| num(*v, 3)).collect();
            note.push(format!("unbalanced: {}", comps.join(", ")));
        }
        let w = wrench(j.force_n, j.moment_nm);
        let mut row = vec![joint.clone()];
        row.extend(wrench_cells(planar, &w));
        row.push(num(j.force_magnitude_n, 1));
        row.push(note.join("; "));
        reactions.push(row);
    }
    let mut issues = Table::new("issues", &["issue"]);
    for i in &r.issues {
        issues.push(vec![i.message.clone()]);
    }
    if r.issues.is_empty() {
        issues.push(vec![
            "none: every tension pulls, within capacity, and every equation is met".into(),
        ]);
    }
    issues
        .notes
        .push(format!("residual ‖A x − b‖ = {:.3e}", r.residual));
    vec![muscles, reactions, issues]
}

/// The statics of a motion and the files written.
#[derive(Serialize)]
pub struct MotionOutput<'a> {
    #[serde(flatten)]
    results: &'a MotionStatics,
    files: Vec<WrittenFile>,
    #[serde(skip)]
    dir: &'a Path,
}

impl<'a> MotionOutput<'a> {
    pub fn new(results: &'a MotionStatics, dir: &'a Path, files: Vec<WrittenFile>) -> Self {
        MotionOutput {
            results,
            files,
            dir,
        }
    }
}

/// A coordinate's value for a table: degrees to 0.1°, metres to the millimetre.
fn shown(c: &CoordinateRef, user_value: f64) -> String {
    match c.kind {
        CoordinateKind::Rotational => num(user_value, 1),
        CoordinateKind::Translational => num(user_value, 3),
    }
}

impl Render for MotionOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.results;
        let moving = &r.moving;
        let angle_label = format!("{} ({})", moving.name, moving.unit());
        let at = |values: &CoordinateValues| shown(moving, moving.value_in(values));
        let mut header = header_table(&r.header);
        header.rows.insert(
            1,
            vec![
                "motion".into(),
                format!(
                    "{} ({} samples{})",
                    r.trajectory,
                    r.samples,
                    r.header
                        .study
                        .map_or(String::new(), |s| format!(", study {s}"))
                ),
            ],
        );
        let mut events = Table::new(
            "events",
            &[
                "event",
                "muscle",
                "from (s)",
                &format!("from {angle_label}"),
                "to (s)",
                &format!("to {angle_label}"),
                "description",
            ],
        );
        let list = |names: &[String]| {
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        };
        for e in &r.events {
            events.push(match e {
                MotionEvent::NegativeTension {
                    muscle,
                    start_time_s,
                    start_coordinates,
                    end_time_s,
                    end_coordinates,
                    message,
                } => vec![
                    "negative tension".into(),
                    muscle.clone(),
                    num(*start_time_s, 2),
                    at(start_coordinates),
                    end_time_s.map_or("end".into(), |t| num(t, 2)),
                    end_coordinates.as_ref().map_or("-".into(), at),
                    message.clone(),
                ],
                MotionEvent::RoleSwitch {
                    time_s,
                    coordinates,
                    agonists_before,
                    agonists_after,
                    message,
                } => vec![
                    "role switch".into(),
                    format!("{} → {}", list(agonists_before), list(agonists_after)),
                    num(*time_s, 2),
                    at(coordinates),
                    num(*time_s, 2),
                    at(coordinates),
                    message.clone(),
                ],
                MotionEvent::Singular {
                    time_s,
                    coordinates,
                    message,
                } => vec![
                    "singular".into(),
                    "-".into(),
                    num(*time_s, 2),
                    at(coordinates),
                    num(*time_s, 2),
                    at(coordinates),
                    message.clone(),
                ],
                MotionEvent::AboveCapacity {
                    muscle,
                    start_time_s,
                    start_coordinates,
                    end_time_s,
                    end_coordinates,
                    message,
                    ..
                } => vec![
                    "above capacity".into(),
                    muscle.clone(),
                    num(*start_time_s, 2),
                    at(start_coordinates),
                    num(*end_time_s, 2),
                    at(end_coordinates),
                    message.clone(),
                ],
            });
        }
        if r.events.is_empty() {
            let mut row = vec!["none".to_string()];
            row.extend(std::iter::repeat_n("-".to_string(), 5));
            row.push(if r.series.tensions.is_some() {
                "every muscle pulls over the whole motion and no pose is singular".into()
            } else {
                "joint torques have no events".into()
            });
            events.push(row);
        }
        let mut peaks = Table::new(
            "peaks",
            &[
                "quantity",
                "min",
                "max",
                "unit",
                "at max (s)",
                &format!("at max {angle_label}"),
            ],
        );
        for (label, p) in &r.peaks.0 {
            peaks.push(vec![
                label.clone(),
                num(p.min, 1),
                num(p.max, 1),
                p.unit.into(),
                num(p.time_of_max_s, 2),
                num(moving.value_in(&p.coordinates_at_max), 1),
            ]);
        }
        let files = files_table(
            format!("files written to {}", self.dir.display()),
            &self.files,
        );
        vec![header, events, peaks, files]
    }

    fn csv(&self) -> CsvTable {
        motion_csv(self.results)
    }
}

/// Every sample of a motion at full precision: time, coordinates, tensions or torques, the
/// analysed joints' reactions, and (muscle methods) each sample's issues.
pub fn motion_csv(r: &MotionStatics) -> CsvTable {
    let s = &r.series;
    let planar = r.header.planar;
    let mut headers = vec!["time_s".to_string()];
    headers.extend(
        s.coordinates
            .iter()
            .map(|c| format!("{}_{}", c.name, c.unit())),
    );
    if let Some((names, _)) = &s.tensions {
        headers.extend(names.iter().map(|m| format!("{m}_tension_n")));
    }
    if let Some((coords, _)) = &s.torques {
        headers.extend(coords.iter().map(torque_header));
    }
    headers.extend(reaction_headers(&s.joints, planar));
    if s.tensions.is_some() {
        headers.push("issues".into());
    }
    let mut csv = CsvTable::new(headers);
    for i in 0..s.time.len() {
        let mut row: Vec<Cell> = vec![s.time[i].into()];
        row.extend(
            s.coordinates
                .iter()
                .zip(&s.values[i])
                .map(|(c, v)| Cell::Number(to_user(c.kind, *v))),
        );
        if let Some((_, t)) = &s.tensions {
            row.extend(t[i].iter().map(|v| Cell::Number(*v)));
        }
        if let Some((_, t)) = &s.torques {
            row.extend(t[i].iter().map(|v| Cell::Number(*v)));
        }
        row.extend(reaction_cells(&s.reactions[i], planar));
        if s.tensions.is_some() {
            row.push(s.issues[i].join("; ").into());
        }
        csv.push(row);
    }
    csv
}
