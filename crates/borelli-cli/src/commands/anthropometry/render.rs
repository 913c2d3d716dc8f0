//! `borelli anthropometry`'s results as tables, JSON and CSV.

use borelli_io::tools::anthropometry::SubjectSegments;

use crate::output::{num, Cell, CsvTable, Render, Table};

impl Render for SubjectSegments {
    fn tables(&self) -> Vec<Table> {
        let mut t = Table::new(
            format!(
                "{} segments, {} {} m {} kg ({})",
                if self.one_segment {
                    "one of the"
                } else {
                    "body"
                },
                self.sex,
                self.height_m,
                self.mass_kg,
                self.table
            ),
            &[
                "segment",
                "from",
                "to",
                "length (m)",
                "mass (kg)",
                "weight (N)",
                "com from proximal (m)",
                "com (% length)",
                "I sagittal (kg·m²)",
                "I transverse (kg·m²)",
                "I longitudinal (kg·m²)",
            ],
        );
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| num(x, 5));
        for s in &self.segments {
            t.push(vec![
                s.segment.into(),
                s.proximal.into(),
                s.distal.into(),
                num(s.length_m, 4),
                num(s.mass_kg, 3),
                num(s.weight_n, 2),
                num(s.centre_of_mass_from_proximal_m, 4),
                num(100.0 * s.centre_of_mass_from_proximal_m / s.length_m, 1),
                opt(s.inertia_sagittal_kg_m2),
                opt(s.inertia_transverse_kg_m2),
                opt(s.inertia_longitudinal_kg_m2),
            ]);
        }
        t.notes.push(
            "weight with g = 9.80665 m/s²; moments of inertia about the centre of mass".to_string(),
        );
        vec![t]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "segment",
            "proximal",
            "distal",
            "count_in_body",
            "length_m",
            "mass_kg",
            "weight_n",
            "centre_of_mass_from_proximal_m",
            "inertia_sagittal_kg_m2",
            "inertia_transverse_kg_m2",
            "inertia_longitudinal_kg_m2",
        ]);
        let opt = |v: Option<f64>| Cell::Number(v.unwrap_or(f64::NAN));
        for s in &self.segments {
            t.push(vec![
                s.segment.into(),
                s.proximal.into(),
                s.distal.into(),
                Cell::Number(f64::from(s.count_in_body)),
                s.length_m.into(),
                s.mass_kg.into(),
                s.weight_n.into(),
                s.centre_of_mass_from_proximal_m.into(),
                opt(s.inertia_sagittal_kg_m2),
                opt(s.inertia_transverse_kg_m2),
                opt(s.inertia_longitudinal_kg_m2),
            ]);
        }
        t
    }
}
