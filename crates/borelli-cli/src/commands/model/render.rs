//! `borelli model`'s results as tables, JSON and CSV.

use borelli_core::model::CoordinateKind;
use borelli_io::tools::model_info::{BuiltInModels, CoordinateInfo, ModelInfo, ModelMobility};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, num, Cell, CsvTable, Render, Table};

/// A value of `c` (rad or m) as the tables show it: degrees to 0.1, metres to 1 mm.
fn show(c: &CoordinateInfo, value: f64) -> String {
    match c.kind {
        CoordinateKind::Rotational => num(value.to_degrees(), 1),
        CoordinateKind::Translational => num(value, 3),
    }
}

impl Render for ModelInfo {
    fn tables(&self) -> Vec<Table> {
        let mut summary = Table::new(self.name.clone(), &["quantity", "value"]);
        summary.push(vec!["nq".into(), self.nq.to_string()]);
        summary.push(vec!["nv".into(), self.nv.to_string()]);
        summary.push(vec!["planar".into(), self.planar.to_string()]);
        summary.push(vec!["total mass (kg)".into(), num(self.total_mass_kg, 3)]);

        let mut bodies = Table::new(
            "bodies",
            &["name", "mass (kg)", "com x (m)", "com y (m)", "com z (m)"],
        );
        for b in &self.bodies {
            let c = &b.centre_of_mass_m;
            bodies.push(vec![
                b.name.clone(),
                num(b.mass_kg, 3),
                num(c[0], 4),
                num(c[1], 4),
                num(c[2], 4),
            ]);
        }

        let mut joints = Table::new(
            "joints",
            &["name", "type", "parent", "child", "coordinates"],
        );
        for j in &self.joints {
            joints.push(vec![
                j.name.clone(),
                j.kind.into(),
                j.parent.clone(),
                j.child.clone(),
                j.coordinates.join(", "),
            ]);
        }

        let mut coords = Table::new(
            "coordinates",
            &["name", "joint", "unit", "min", "max", "default", "locked"],
        );
        for c in &self.coordinates {
            coords.push(vec![
                c.name.clone(),
                c.joint.clone(),
                c.unit().into(),
                show(c, c.range[0]),
                show(c, c.range[1]),
                show(c, c.default_value),
                if c.locked { "locked" } else { "" }.into(),
            ]);
        }

        let mut tables = vec![summary, bodies, joints, coords];
        if !self.couplers.is_empty() {
            let mut couplers = Table::new(
                "coordinate couplers",
                &["name", "dependent", "follows", "function"],
            );
            for c in &self.couplers {
                couplers.push(vec![
                    c.name.clone(),
                    c.dependent.clone(),
                    c.independent.clone(),
                    c.function.into(),
                ]);
            }
            tables.push(couplers);
        }
        if !self.points.is_empty() {
            let mut points = Table::new(
                "points (body frame)",
                &["name", "body", "kind", "x (m)", "y (m)", "z (m)"],
            );
            for p in &self.points {
                let l = &p.location_m;
                points.push(vec![
                    p.name.clone(),
                    p.body.clone(),
                    p.kind.into(),
                    num(l[0], 4),
                    num(l[1], 4),
                    num(l[2], 4),
                ]);
            }
            tables.push(points);
        }
        if !self.muscles.is_empty() {
            let mut muscles = Table::new("muscles", &["name", "path"]);
            for m in &self.muscles {
                let shown: Vec<String> = m
                    .path
                    .iter()
                    .zip(&m.point_kinds)
                    .zip(&m.active_while)
                    .map(|((name, kind), active)| match (active, *kind) {
                        (Some((coordinate, range)), _) => format!(
                            "{name} (while {coordinate} in [{}, {}])",
                            num(range[0], 4),
                            num(range[1], 4)
                        ),
                        (None, "moving") => format!("{name} (moving)"),
                        _ => name.clone(),
                    })
                    .collect();
                let mut row = shown.join(" → ");
                if !m.wraps.is_empty() {
                    row.push_str(&format!(" (wraps over {})", m.wraps.join(", ")));
                }
                muscles.push(vec![m.name.clone(), row]);
            }
            tables.push(muscles);
        }
        tables
    }

    /// The coordinates: the table a setup or a motion is written against.
    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["name", "joint", "unit", "min", "max", "default", "locked"]);
        for c in &self.coordinates {
            t.push(vec![
                c.name.as_str().into(),
                c.joint.as_str().into(),
                c.unit().into(),
                c.user_value(c.range[0]).into(),
                c.user_value(c.range[1]).into(),
                c.user_value(c.default_value).into(),
                c.locked.into(),
            ]);
        }
        t
    }
}

impl Render for ModelMobility {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(
            format!("mobility of {}", self.model),
            &["quantity", "value"],
        );
        t.push(vec![
            "N (links, ground included)".into(),
            self.links.to_string(),
        ]);
        for (f, count) in self.joints_by_dof.iter().enumerate() {
            if *count > 0 {
                t.push(vec![format!("J{f} ({f}-dof joints)"), count.to_string()]);
            }
        }
        t.push(vec!["equation".into(), self.formula.to_string()]);
        t.push(vec!["mobility (dof)".into(), self.mobility.to_string()]);
        t.notes.push(self.equation.clone());
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut headers = vec!["model".to_string(), "links".to_string()];
        headers.extend((0..self.joints_by_dof.len()).map(|f| format!("joints_{f}_dof")));
        headers.extend(["formula", "equation", "mobility"].map(String::from));
        let mut t = CsvTable::new(headers);
        let mut row: Vec<Cell> = vec![self.model.as_str().into(), self.links.into()];
        row.extend(self.joints_by_dof.iter().map(|&n| Cell::from(n)));
        row.extend([
            self.formula.to_string().into(),
            self.equation.as_str().into(),
            Cell::Number(self.mobility as f64),
        ]);
        t.push(row);
        t
    }
}

impl Render for BuiltInModels {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new("built-in models", &["name", "subjects", "description"]);
        for m in &self.models {
            t.push(vec![
                m.name.to_string(),
                m.subjects.join(", "),
                m.description.to_string(),
            ]);
        }
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["name", "subjects", "scaled", "description"]);
        for m in &self.models {
            t.push(vec![
                m.name.into(),
                m.subjects.join(" ").into(),
                m.scaled.into(),
                m.description.into(),
            ]);
        }
        t
    }
}

/// A model file written by `borelli model export --output`.
#[derive(Serialize)]
pub struct ExportedFiles {
    /// The name the file gives the model.
    pub model: String,
    /// The file written.
    pub files: Vec<WrittenFile>,
}

impl Render for ExportedFiles {
    fn tables(&self) -> Vec<Table> {
        vec![files_table("files written", &self.files)]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["file", "content", "replaced"]);
        for f in &self.files {
            t.push(vec![
                f.path.display().to_string().into(),
                f.content.as_str().into(),
                f.replaced.into(),
            ]);
        }
        t
    }
}
