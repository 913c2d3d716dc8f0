//! `borelli id --setup` / `borelli id MODEL --coordinates`: the measured-trial mode of
//! `borelli id`, OpenSim 4's InverseDynamicsTool (FORMATS.md §6) as the library runs it:
//! coordinates filtered and splined, residual generalized forces by Newton–Euler at every frame,
//! written as OpenSim's `.sto`.

use std::time::Instant;

use anyhow::{bail, Context, Result};
use borelli_io::opensim::{read_storage_file, OsimParts};
use borelli_io::tools::{IdResults, InverseDynamicsTool, Tool};
use borelli_io::WrittenFile;
use serde::Serialize;

use super::IdArgs;
use crate::output::{
    files_table, note_replaced, notes, num, print, Cell, CsvTable, GlobalArgs, ProgressDisplay,
    Render, Table,
};

/// Runs the trial the flags describe and prints the summary.
pub fn run(args: &IdArgs, global: &GlobalArgs) -> Result<()> {
    // The whole run, setup read to output written, is timed in process as OpenSim's
    // InverseDynamicsTool is timed from Python (bench/opensim_id.py), without the process start.
    let run_start = Instant::now();
    let mut tool = match &args.setup {
        Some(setup) => {
            let mut tool = InverseDynamicsTool::from_setup_file(
                setup,
                args.coordinates.as_deref(),
                &args.c3d.settings(),
            )
            .with_context(|| format!("--setup {}", setup.display()))?;
            if let Some(output) = &args.output {
                tool.set_output_file(Some(output.clone()));
            }
            tool
        }
        None => {
            let Some(coordinates) = &args.coordinates else {
                bail!("a measured trial needs --setup or --coordinates");
            };
            let model = args.model.load_parts(OsimParts::SKELETON)?;
            let table = read_storage_file(coordinates)?;
            let loads = args
                .external_loads
                .as_ref()
                .map(|file| borelli_io::tools::read_external_loads(file, &args.c3d.settings()))
                .transpose()?;
            let settings = borelli_io::opensim::IdTrialSettings {
                lowpass_cutoff: args.lowpass,
                time_range: None,
                ..Default::default()
            };
            let origin = coordinates.display().to_string();
            InverseDynamicsTool::new(model, &table, &origin, loads, settings)?
        }
    };
    if args.setup.is_none() {
        tool.set_output_file(args.output.clone());
    }
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "ID", "frames");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let files = tool.write(&results)?;
    note_replaced(&files, global);
    let run_seconds = run_start.elapsed().as_secs_f64();
    print(&TrialOutput::new(&results, files, run_seconds), global)
}

/// The largest |value| of a column and when.
#[derive(Serialize)]
struct Peak {
    max_abs: f64,
    time_s: f64,
}

/// A solved trial, the files it wrote and how long it took.
#[derive(Serialize)]
struct TrialOutput<'a> {
    #[serde(flatten)]
    results: &'a IdResults,
    frame_count: usize,
    first_time_s: f64,
    last_time_s: f64,
    ms_per_frame: f64,
    run_ms_per_frame: f64,
    /// Per column: the largest |τ| and its time.
    peaks: serde_json::Map<String, serde_json::Value>,
    files: Vec<WrittenFile>,
    #[serde(skip)]
    peak_rows: Vec<(String, Peak)>,
}

impl<'a> TrialOutput<'a> {
    fn new(results: &'a IdResults, files: Vec<WrittenFile>, run_seconds: f64) -> Self {
        let table = &results.generalized_forces;
        let times = table.times();
        let frames = times.len();
        let peak_rows: Vec<(String, Peak)> = table
            .labels()
            .iter()
            .zip(table.columns())
            .map(|(label, column)| {
                let (row, value) = column
                    .iter()
                    .enumerate()
                    .fold(
                        (0, 0.0f64),
                        |(r, m), (i, v)| if v.abs() > m { (i, v.abs()) } else { (r, m) },
                    );
                (
                    label.clone(),
                    Peak {
                        max_abs: value,
                        time_s: times.get(row).copied().unwrap_or(f64::NAN),
                    },
                )
            })
            .collect();
        TrialOutput {
            results,
            frame_count: frames,
            first_time_s: times.first().copied().unwrap_or(f64::NAN),
            last_time_s: times.last().copied().unwrap_or(f64::NAN),
            ms_per_frame: 1e3 * results.solve_seconds / frames.max(1) as f64,
            run_ms_per_frame: 1e3 * run_seconds / frames.max(1) as f64,
            peaks: peak_rows
                .iter()
                .map(|(label, p)| {
                    (
                        label.clone(),
                        serde_json::json!({"max_abs": p.max_abs, "time_s": p.time_s}),
                    )
                })
                .collect(),
            files,
            peak_rows,
        }
    }
}

impl Render for TrialOutput<'_> {
    fn tables(&self) -> Vec<Table> {
        let mut header = Table::new(
            format!("inverse dynamics of {}", self.results.source),
            &[
                "frames",
                "first s",
                "last s",
                "ms per frame",
                "whole run, ms per frame",
                "written to",
            ],
        );
        let written = self.files.first().map_or_else(
            || "-".to_string(),
            |f| {
                let replaced = if f.replaced { " (replaced)" } else { "" };
                format!("{}{replaced}", f.path.display())
            },
        );
        header.push(vec![
            self.frame_count.to_string(),
            num(self.first_time_s, 6),
            num(self.last_time_s, 6),
            num(self.ms_per_frame, 3),
            num(self.run_ms_per_frame, 3),
            written,
        ]);
        let mut peaks = Table::new(
            "largest |generalized force| per coordinate",
            &["column", "max |τ| (N·m or N)", "at s"],
        );
        for (label, p) in &self.peak_rows {
            peaks.push(vec![label.clone(), num(p.max_abs, 3), num(p.time_s, 6)]);
        }
        let mut tables = vec![header, peaks];
        if self.files.len() > 1 {
            tables.push(files_table("files written", &self.files));
        }
        tables
    }

    fn csv(&self) -> CsvTable {
        let table = &self.results.generalized_forces;
        let mut headers = vec!["time_s".to_string()];
        headers.extend(table.labels().iter().cloned());
        let mut t = CsvTable::new(headers);
        for (row, time) in table.times().iter().enumerate() {
            let mut cells: Vec<Cell> = vec![(*time).into()];
            cells.extend(table.columns().iter().map(|c| Cell::Number(c[row])));
            t.push(cells);
        }
        t
    }
}
