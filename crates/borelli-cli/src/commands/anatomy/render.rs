//! `borelli anatomy`'s results as tables, JSON and CSV.

use borelli_io::tools::anatomy::{
    Accelerations, Classification, JointDetail, JointMuscles, Joints, MuscleActions, RangesOfMotion,
};

use crate::output::{num, Cell, CsvTable, Render, Table};

/// A movement's identifier as written in prose (`internal rotation`).
fn prose(id: &str) -> String {
    id.replace('_', " ")
}

impl Render for Joints {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(
            "main joints of the human body",
            &["joint", "bones", "type", "engineering", "dof", "movements"],
        );
        for j in &self.joints {
            t.push(vec![
                j.id.into(),
                j.bones.join(", "),
                j.class.into(),
                j.engineering_joint.into(),
                j.dof.to_string(),
                j.movements.join(", "),
            ]);
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "joint",
            "name",
            "bones",
            "type",
            "structural_class",
            "engineering",
            "dof",
            "movements",
        ]);
        for j in &self.joints {
            t.push(vec![
                j.id.into(),
                j.name.into(),
                j.bones.join(", ").into(),
                j.class.into(),
                j.structural_class.into(),
                j.engineering_joint.into(),
                j.dof.into(),
                j.movements.join(", ").into(),
            ]);
        }
        t
    }
}

impl Render for JointDetail {
    fn tables(&self) -> Vec<Table> {
        let j = &self.joint;
        let mut about = Table::new(j.name, &["property", "value"]);
        about.push(vec!["bones".into(), j.bones.join(", ")]);
        about.push(vec!["anatomical type".into(), j.class.into()]);
        about.push(vec!["structural class".into(), j.structural_class.into()]);
        about.push(vec!["engineering joint".into(), j.engineering_joint.into()]);
        about.push(vec!["dof".into(), j.dof.to_string()]);
        if !j.note.is_empty() {
            about.notes.push(format!("note: {}", j.note));
        }
        let mut motion = Table::new(
            "movements: normal range and agonists",
            &["movement", "range (deg)", "source", "muscles"],
        );
        for m in &self.by_movement {
            let rom = m.range_of_motion.as_ref();
            motion.push(vec![
                prose(m.movement),
                rom.map_or("-".into(), |r| num(r.excursion_deg, 0)),
                rom.map_or("".into(), |r| r.source.into()),
                m.muscles
                    .iter()
                    .map(|x| x.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            ]);
        }
        vec![about, motion]
    }

    /// The movements table.
    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["movement", "range_deg", "source", "muscles"]);
        for m in &self.by_movement {
            let rom = m.range_of_motion.as_ref();
            t.push(vec![
                m.movement.into(),
                Cell::Number(rom.map_or(f64::NAN, |r| r.excursion_deg)),
                rom.map_or("", |r| r.source).into(),
                m.muscles
                    .iter()
                    .map(|x| x.id)
                    .collect::<Vec<_>>()
                    .join(", ")
                    .into(),
            ]);
        }
        t
    }
}

impl Render for RangesOfMotion {
    fn tables(&self) -> Vec<Table> {
        let title = match self.joint_name {
            Some(name) => format!("normal range of motion: {name}"),
            None => "normal ranges of motion".into(),
        };
        let mut t = Table::new(
            title,
            &["joint", "movement", "excursion (deg)", "source", "note"],
        );
        let mut sources: Vec<(&str, &str)> = Vec::new();
        for r in &self.ranges {
            t.push(vec![
                r.joint.into(),
                prose(r.movement),
                num(r.excursion_deg, 0),
                r.source.into(),
                r.note.into(),
            ]);
            if !sources.contains(&(r.source, r.citation)) {
                sources.push((r.source, r.citation));
            }
        }
        t.notes.push(
            "excursions are from the anatomical position (0°) in the direction named".to_string(),
        );
        for (source, citation) in sources {
            t.notes.push(format!("{source}: {citation}"));
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "joint",
            "movement",
            "excursion_deg",
            "source",
            "citation",
            "note",
        ]);
        for r in &self.ranges {
            t.push(vec![
                r.joint.into(),
                r.movement.into(),
                r.excursion_deg.into(),
                r.source.into(),
                r.citation.into(),
                r.note.into(),
            ]);
        }
        t
    }
}

impl Render for JointMuscles {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(
            format!("muscles that move the {}", self.joint_name),
            &["movement", "muscle", "members"],
        );
        for m in &self.movements {
            for x in &m.muscles {
                t.push(vec![
                    prose(m.movement),
                    x.name.clone(),
                    x.members.join(", "),
                ]);
            }
            if m.muscles.is_empty() {
                t.push(vec![prose(m.movement), "-".into(), String::new()]);
            }
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["joint", "movement", "muscle", "name", "members"]);
        for m in &self.movements {
            for x in &m.muscles {
                t.push(vec![
                    self.joint.into(),
                    m.movement.into(),
                    x.id.into(),
                    x.name.as_str().into(),
                    x.members.join(", ").into(),
                ]);
            }
        }
        t
    }
}

impl Render for MuscleActions {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(format!("actions of {}", self.name), &["joint", "movement"]);
        for a in &self.actions {
            t.push(vec![a.joint.into(), prose(a.movement)]);
        }
        if !self.members.is_empty() {
            t.notes
                .push(format!("group of: {}", self.members.join(", ")));
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["muscle", "joint", "movement"]);
        for a in &self.actions {
            t.push(vec![self.muscle.into(), a.joint.into(), a.movement.into()]);
        }
        t
    }
}

impl Render for Classification {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(
            "classification of joints",
            &[
                "type",
                "structural",
                "axes",
                "engineering",
                "dof",
                "examples",
            ],
        );
        for c in &self.types {
            t.push(vec![
                c.id.into(),
                c.structural_class.into(),
                c.axial_class.clone().unwrap_or_default(),
                c.engineering_joint.into(),
                c.dof.to_string(),
                c.examples.join(", "),
            ]);
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "type",
            "structural_class",
            "tissue",
            "axial_class",
            "engineering_joint",
            "dof",
            "examples",
        ]);
        for c in &self.types {
            t.push(vec![
                c.id.into(),
                c.structural_class.into(),
                c.tissue.into(),
                c.axial_class.clone().unwrap_or_default().into(),
                c.engineering_joint.into(),
                c.dof.into(),
                c.examples.join(", ").into(),
            ]);
        }
        t
    }
}

impl Render for Accelerations {
    fn tables(&self) -> Vec<Table> {
        let mut headers = vec!["activity", "acceleration (g)"];
        if self.placed.is_some() {
            headers.push("comparison");
        }
        let mut t = Table::new(
            "typical accelerations in human activities (Norton 2008)",
            &headers,
        );
        for a in &self.activities {
            let mut row = vec![a.activity.to_string(), a.printed.to_string()];
            if let Some(c) = a.comparison {
                row.push(c.into());
            }
            t.push(row);
        }
        t.notes.push(format!(
            "roller-coaster design limit: {} g",
            self.roller_coaster_limit_g
        ));
        if let Some(p) = &self.placed {
            t.notes.push(format!(
                "{} g = {} m/s²: {}",
                num(p.g, 2),
                num(p.m_s2, 1),
                if p.exceeds_every_activity {
                    "above every activity in the table".to_string()
                } else if p.exceeded.is_empty() {
                    "exceeds none of them".to_string()
                } else {
                    format!("exceeds {}", p.exceeded.join(", "))
                }
            ));
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut headers = vec!["activity", "printed_g", "peak_g"];
        if self.placed.is_some() {
            headers.push("comparison");
        }
        let mut t = CsvTable::new(headers);
        for a in &self.activities {
            let mut row: Vec<Cell> = vec![a.activity.into(), a.printed.into(), a.peak_g.into()];
            if let Some(c) = a.comparison {
                row.push(c.into());
            }
            t.push(row);
        }
        t
    }
}
