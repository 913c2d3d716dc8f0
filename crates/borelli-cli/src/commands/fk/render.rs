//! `borelli fk`'s result as tables, JSON and CSV.

use borelli_io::tools::forward_kinematics::PoseKinematics;
use borelli_io::tools::units::unit;
use serde::Serialize;

use crate::output::{num, Cell, CsvTable, Render, Table};

/// Forward kinematics in one pose.
#[derive(Serialize)]
#[serde(transparent)]
pub struct FkOutput<'a>(pub &'a PoseKinematics);

fn xyz(p: &[f64; 3]) -> [String; 3] {
    p.map(|v| num(v, 4))
}

impl Render for FkOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let fk = self.0;
        let mut coords = Table::new(
            "coordinates",
            &["name", "value", "unit", "min", "max", "note"],
        );
        for (name, c) in &fk.coordinates {
            let user = |v| borelli_io::tools::units::to_user(c.value.kind, v);
            let mut note = Vec::new();
            if !c.set {
                note.push("default");
            }
            if c.locked {
                note.push("locked");
            }
            if !c.within_range {
                note.push("OUTSIDE RANGE");
            }
            coords.push(vec![
                name.clone(),
                num(c.value.user_value(), 2),
                unit(c.value.kind).into(),
                num(user(c.range[0]), 1),
                num(user(c.range[1]), 1),
                note.join(", "),
            ]);
        }
        let mut points = Table::new("points (m)", &["name", "body", "x", "y", "z"]);
        for (name, p) in &fk.points {
            let mut row = vec![name.clone(), p.body.clone()];
            row.extend(xyz(&p.position_m));
            points.push(row);
        }
        let mut body_headers = vec!["name", "origin x", "origin y", "origin z"];
        if fk.planar {
            body_headers.push("angle (deg)");
        }
        body_headers.extend(["com x", "com y", "com z"]);
        let mut bodies = Table::new("bodies (m)", &body_headers);
        for (name, b) in &fk.bodies {
            let mut row = vec![name.clone()];
            row.extend(xyz(&b.origin_m));
            if let Some(angle) = b.angle {
                row.push(num(angle.to_degrees(), 2));
            }
            row.extend(xyz(&b.centre_of_mass_m));
            bodies.push(row);
        }
        let mut tables = vec![coords, points, bodies];
        if let Some(com) = &fk.centre_of_mass {
            let mut t = Table::new("centre of mass (m)", &["x", "y", "z"]);
            t.push(xyz(com).to_vec());
            tables.push(t);
        }
        if let Some((_, first)) = fk.muscles.first() {
            let mut headers = vec![
                "name".to_string(),
                "length (m)".into(),
                "angle (deg)".into(),
            ];
            headers.extend(first.moment_arms.iter().map(|(n, _)| format!("r {n} (m)")));
            let mut muscles = Table::with_headers("muscles", headers);
            for (name, m) in &fk.muscles {
                let mut row = vec![
                    name.clone(),
                    num(m.length_m, 4),
                    num(m.angle.map_or(f64::NAN, f64::to_degrees), 2),
                ];
                row.extend(m.moment_arms.iter().map(|(_, r)| num(*r, 4)));
                muscles.push(row);
            }
            tables.push(muscles);
        }
        if let Some(j) = &fk.jacobian {
            let mut t = Table::with_headers(
                format!("Jacobian of {} (m/rad; rad/rad for angles)", j.point),
                std::iter::once("row".to_string())
                    .chain(j.columns.iter().cloned())
                    .collect(),
            );
            for (name, values) in j.rows.iter().zip(&j.matrix) {
                let mut row = vec![name.to_string()];
                row.extend(values.iter().map(|v| num(*v, 4)));
                t.push(row);
            }
            tables.push(t);
            let mut s = Table::new(
                format!("Jacobian analysis of {}", j.point),
                &["quantity", "value"],
            );
            let sv: Vec<String> = j.singular_values.iter().map(|v| num(*v, 4)).collect();
            s.push(vec!["singular values".into(), sv.join(" ")]);
            s.push(vec!["rank".into(), j.rank.to_string()]);
            s.push(vec!["condition number".into(), num(j.condition_number, 3)]);
            s.push(vec!["manipulability".into(), num(j.manipulability, 6)]);
            s.push(vec!["singular".into(), j.singular.to_string()]);
            tables.push(s);
        }
        if !fk.warnings.is_empty() {
            let mut t = Table::new("warnings", &["warning"]);
            for w in &fk.warnings {
                t.push(vec![w.to_string()]);
            }
            tables.push(t);
        }
        tables
    }

    /// Every point's position in ground: the pose's principal result.
    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["point", "body", "x_m", "y_m", "z_m"]);
        for (name, p) in &self.0.points {
            let [x, y, z] = p.position_m;
            t.push(vec![
                Cell::from(name.as_str()),
                p.body.as_str().into(),
                x.into(),
                y.into(),
                z.into(),
            ]);
        }
        t
    }
}
