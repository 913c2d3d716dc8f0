//! `borelli dynamics-check`'s result as tables, JSON and CSV.

use borelli_io::tools::dynamics_check::DynamicsCheck;
use serde::Serialize;

use crate::output::{num, CsvTable, Render, Table};

/// The dynamics of a batch of states.
#[derive(Serialize)]
#[serde(transparent)]
pub struct DynamicsCheckOutput<'a>(pub &'a DynamicsCheck);

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

impl Render for DynamicsCheckOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let r = self.0;
        let mut table = Table::new(
            "dynamics per state",
            &[
                "state",
                "max |tau|",
                "max |ddq|",
                "ABA(RNEA) error",
                "M a + b - tau",
            ],
        );
        for (k, s) in r.states.iter().enumerate() {
            table.push(vec![
                k.to_string(),
                num(max_abs(&s.tau), 4),
                s.ddq.as_deref().map_or("-".into(), |d| num(max_abs(d), 4)),
                format!("{:.2e}", s.checks.aba_of_rnea),
                format!("{:.2e}", s.checks.mass_matrix_residual),
            ]);
        }
        table.notes.push(format!(
            "{} state(s); ABA(RNEA) error in rad/s² or m/s², M a + b - tau in N·m or N (worst {:.2e}, {:.2e})",
            r.states.len(),
            r.checks.aba_of_rnea_max,
            r.checks.mass_matrix_residual_max
        ));
        vec![table]
    }

    /// One row per state: τ by velocity entry (`tau_0` …, N·m or N), q̈ where τ was given
    /// (`ddq_0` …, rad/s² or m/s²), and the two checks.
    fn csv(&self) -> CsvTable {
        let r = self.0;
        let mut headers = vec!["state".to_string()];
        headers.extend((0..r.nv).map(|i| format!("tau_{i}")));
        headers.extend((0..r.nv).map(|i| format!("ddq_{i}")));
        headers.extend([
            "aba_of_rnea".to_string(),
            "mass_matrix_residual".to_string(),
        ]);
        let mut t = CsvTable::new(headers);
        for (k, s) in r.states.iter().enumerate() {
            let mut row = vec![k.into()];
            row.extend(s.tau.iter().map(|&x| x.into()));
            match &s.ddq {
                Some(d) => row.extend(d.iter().map(|&x| x.into())),
                None => row.extend((0..r.nv).map(|_| f64::NAN.into())),
            }
            row.push(s.checks.aba_of_rnea.into());
            row.push(s.checks.mass_matrix_residual.into());
            t.push(row);
        }
        t
    }
}
