//! `borelli id --setup` / `borelli id MODEL.osim --coordinates`: the measured-trial mode of
//! `borelli id`, OpenSim 4's InverseDynamicsTool pipeline (FORMATS.md §6): coordinates filtered
//! and splined, residual generalized forces by Newton–Euler at every frame, written as OpenSim's
//! `.sto`.

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use borelli_io::opensim::{
    read_external_loads_file, read_osim_file_parts, read_storage_file, write_storage, IdSetupTrial,
    IdTrial, IdTrialSettings, OsimParts,
};
use serde_json::{json, Map, Value};

use super::id::IdArgs;
use crate::output::{json_num, num, progress_bar, write_atomic, GlobalArgs, Report, Table};

/// Runs the trial the flags describe and prints the summary.
pub fn run(args: &IdArgs, global: &GlobalArgs) -> Result<()> {
    // The whole run, setup read to output written, is timed in process as OpenSim's
    // InverseDynamicsTool is timed from Python (bench/opensim_id.py), without the process start.
    let run_start = Instant::now();
    let (trial, output, source) = match &args.setup {
        Some(setup) => {
            let run = IdSetupTrial::read(setup, args.coordinates.as_deref(), &args.c3d.settings())
                .with_context(|| format!("--setup {}", setup.display()))?;
            let excluded = |keyword: &str| {
                run.setup
                    .forces_to_exclude
                    .iter()
                    .any(|f| f.eq_ignore_ascii_case(keyword))
            };
            let osim = run.trial.osim();
            let has_muscles = !osim.model.muscles().is_empty() || !osim.unread_muscles.is_empty();
            if has_muscles && !["All", "Muscles", "Actuators"].iter().any(|k| excluded(k)) {
                global.note(
                    "the setup keeps the muscles (forces_to_exclude names neither Muscles, Actuators nor All); OpenSim would apply their passive forces, Borelli applies only gravity and the external loads",
                );
            }
            let output = args.output.clone().or(run.output_file);
            (run.trial, output, setup.display().to_string())
        }
        None => {
            let Some(coordinates) = &args.coordinates else {
                bail!("a measured trial needs --setup or --coordinates");
            };
            let model = Path::new(&args.model.model);
            if model.extension().and_then(|e| e.to_str()) != Some("osim") {
                bail!(
                    "--coordinates needs an OpenSim model (.osim) as MODEL, found '{}'",
                    args.model.model
                );
            }
            let osim = read_osim_file_parts(model, OsimParts::SKELETON)?;
            let table = read_storage_file(coordinates)?;
            let loads = args
                .external_loads
                .as_ref()
                .map(|file| {
                    read_external_loads_file(file)?
                        .read_data(&args.c3d.settings())?
                        .with_cubic_splines()
                })
                .transpose()?;
            let settings = IdTrialSettings {
                lowpass_cutoff: args.lowpass,
                time_range: None,
            };
            let origin = coordinates.display().to_string();
            let trial = IdTrial::new(osim, &table, &origin, loads, settings)?;
            (trial, args.output.clone(), origin)
        }
    };
    if !trial.osim().warnings.is_empty() {
        global.note(format!(
            "{} parts of model '{}' are not represented (wrap surfaces, moving path points); inverse dynamics does not use them",
            trial.osim().warnings.len(),
            trial.osim().model.name()
        ));
    }

    if !trial.missing_coordinates().is_empty() {
        global.note(format!(
            "the coordinates file has no column for {}; they stay at their default values, as in OpenSim",
            trial.missing_coordinates().join(", ")
        ));
    }
    let frames = trial.times().len();
    let progress = progress_bar(global, "ID");
    progress.set_length(frames as u64);
    let mut workspace = trial.workspace();
    let mut columns = vec![Vec::with_capacity(frames); trial.labels().len()];
    let start = Instant::now();
    for frame in 0..frames {
        let tau = trial.solve_frame(frame, &mut workspace)?;
        for (column, &value) in columns.iter_mut().zip(tau) {
            column.push(value);
        }
        progress.inc(1);
    }
    let elapsed = start.elapsed().as_secs_f64();
    progress.finish_and_clear();
    let table = trial.table(columns)?;
    if let Some(path) = &output {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        write_atomic(path, write_storage(&table, 8).as_bytes())?;
    }
    let run_elapsed = run_start.elapsed().as_secs_f64();

    let ms_per_frame = 1e3 * elapsed / frames as f64;
    let run_ms_per_frame = 1e3 * run_elapsed / frames as f64;
    let times = table.times();
    let mut header = Table::new(
        format!("inverse dynamics of {source}"),
        &[
            "frames",
            "first s",
            "last s",
            "ms per frame",
            "whole run, ms per frame",
            "written to",
        ],
    );
    let written = output
        .as_ref()
        .map_or_else(|| "-".to_string(), |p| p.display().to_string());
    header.push(vec![
        frames.to_string(),
        num(times[0], 6),
        num(times[frames - 1], 6),
        num(ms_per_frame, 3),
        num(run_ms_per_frame, 3),
        written,
    ]);
    let mut peaks = Table::new(
        "largest |generalized force| per coordinate",
        &["column", "max |τ| (N·m or N)", "at s"],
    );
    let mut peaks_json = Map::new();
    for (label, column) in table.labels().iter().zip(table.columns()) {
        let (row, value) = column
            .iter()
            .enumerate()
            .fold(
                (0, 0.0f64),
                |(r, m), (i, v)| {
                    if v.abs() > m {
                        (i, v.abs())
                    } else {
                        (r, m)
                    }
                },
            );
        peaks.push(vec![label.clone(), num(value, 3), num(times[row], 6)]);
        peaks_json.insert(
            label.clone(),
            json!({"max_abs": json_num(value), "time_s": json_num(times[row])}),
        );
    }
    let json = json!({
        "source": source,
        "frames": frames,
        "first_time_s": json_num(times[0]),
        "last_time_s": json_num(times[frames - 1]),
        "ms_per_frame": json_num(ms_per_frame),
        "run_ms_per_frame": json_num(run_ms_per_frame),
        "output": output.as_ref().map(|p| Value::String(p.display().to_string())),
        "peaks": Value::Object(peaks_json),
    });
    Report {
        json,
        tables: vec![header, peaks],
    }
    .print(global.format)
}
