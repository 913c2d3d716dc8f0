//! `borelli cg`'s result as tables, JSON and CSV.

use borelli_io::tools::centre_of_gravity::CentreOfGravity;
use serde::Serialize;

use crate::output::{num, CsvTable, Render, Table};

/// A centre of gravity and its segments.
#[derive(Serialize)]
#[serde(transparent)]
pub struct CgOutput<'a>(pub &'a CentreOfGravity);

impl Render for CgOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let cg = self.0;
        let xyz = |p: &[f64; 3]| p.map(|v| num(v, 4));
        let mut total = Table::new("centre of gravity", &["frame", "x (m)", "y (m)", "z (m)"]);
        let mut row = vec!["ground".to_string()];
        row.extend(xyz(&cg.centre_of_gravity_m));
        total.push(row);
        if let Some(f) = &cg.in_frame {
            let mut row = vec![format!("{} frame", f.segment)];
            row.extend(xyz(&f.centre_of_gravity_m));
            total.push(row);
        }
        total.notes.push(format!(
            "total mass {} kg; P_CG = Σ mᵢ pᵢ / Σ mᵢ (NotesBook §5.1)",
            num(cg.mass_kg, 3)
        ));
        let mut parts = Table::new(
            "segments",
            &["segment", "mass (kg)", "cg x (m)", "cg y (m)", "cg z (m)"],
        );
        for s in &cg.segments {
            let mut row = vec![s.segment.clone(), num(s.mass_kg, 3)];
            row.extend(xyz(&s.cg_m));
            parts.push(row);
        }
        vec![total, parts]
    }

    /// Every segment's mass and centre of mass, then the whole (`all`) in ground.
    fn csv(&self) -> CsvTable {
        let cg = self.0;
        let mut t = CsvTable::new(["segment", "mass_kg", "x_m", "y_m", "z_m"]);
        for s in &cg.segments {
            let [x, y, z] = s.cg_m;
            t.push(vec![
                s.segment.as_str().into(),
                s.mass_kg.into(),
                x.into(),
                y.into(),
                z.into(),
            ]);
        }
        let [x, y, z] = cg.centre_of_gravity_m;
        t.push(vec![
            "all".into(),
            cg.mass_kg.into(),
            x.into(),
            y.into(),
            z.into(),
        ]);
        t
    }
}
