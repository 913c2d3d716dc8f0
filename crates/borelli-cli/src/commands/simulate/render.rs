//! `borelli simulate`'s result as tables, JSON and CSV: the files written, and the whole time
//! series.

use std::path::Path;

use borelli_io::tools::simulate::Simulation;
use borelli_io::tools::units::{to_user, unit};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, Cell, CsvTable, Render, Table};

/// A simulated motion and the files it was written to.
#[derive(Serialize)]
pub struct SimulateOutput<'a> {
    #[serde(flatten)]
    pub simulation: &'a Simulation,
    /// The output folder.
    #[serde(skip)]
    pub output: &'a Path,
    pub files: Vec<WrittenFile>,
}

impl Render for SimulateOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        vec![files_table(
            format!("files written to {}", self.output.display()),
            &self.files,
        )]
    }

    fn csv(&self) -> CsvTable {
        trajectory_table(self.simulation)
    }
}

/// The time series at full precision, one row per sample: `time_s`, every coordinate
/// (`NAME_deg` or `NAME_m`), every point's `NAME_x_m`, `NAME_y_m`, `NAME_z_m`, every muscle's
/// `NAME_length_m` and `NAME_angle_deg`.
pub fn trajectory_table(r: &Simulation) -> CsvTable {
    let mut headers = vec!["time_s".to_string()];
    headers.extend(
        r.coordinates
            .iter()
            .map(|(name, kind, _)| format!("{name}_{}", unit(*kind))),
    );
    for p in &r.points {
        headers.extend(["x", "y", "z"].map(|axis| format!("{p}_{axis}_m")));
    }
    for m in &r.muscles {
        headers.push(format!("{m}_length_m"));
        headers.push(format!("{m}_angle_deg"));
    }
    let mut t = CsvTable::new(headers);
    for i in 0..r.time.len() {
        let mut row: Vec<Cell> = vec![r.time[i].into()];
        row.extend(
            r.coordinates
                .iter()
                .enumerate()
                .map(|(c, (_, kind, _))| to_user(*kind, r.coordinate_value(i, c)).into()),
        );
        for p in &r.point_positions[i] {
            row.extend([p.x.into(), p.y.into(), p.z.into()]);
        }
        for m in 0..r.muscles.len() {
            row.push(r.muscle_lengths[i][m].into());
            row.push(r.muscle_angles[i][m].to_degrees().into());
        }
        t.push(row);
    }
    t
}
