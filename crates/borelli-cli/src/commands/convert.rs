//! `borelli convert`: a C3D file as the text files OpenSim's tools read, the markers as a `.trc`
//! and the force platforms' ground reactions as a GRF `.mot` (FORMATS.md §1, §2).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use borelli_io::c3d::read_c3d_file;
use borelli_io::opensim::{write_storage, write_trc};
use clap::Args;
use serde_json::json;

use crate::c3d_arg::C3dArgs;
use crate::output::{num, write_atomic, GlobalArgs, Report, Table};

/// Convert a C3D file into OpenSim's text files: its markers as FILE.trc (in POINT:UNITS) and,
/// when it has force platforms, their ground reactions on the subject as FILE_grf.mot (force,
/// centre of pressure and free torque per plate, at the analog rate, columns named as OpenSim's
/// GRF files: ground_force_vx…, 1_ground_force_vx… for the second plate).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli convert walk.c3d
  borelli convert walk.c3d --c3d-axes x:-90 --c3d-threshold 20 --output converted")]
pub struct ConvertArgs {
    /// The C3D file.
    #[arg(value_name = "FILE.c3d")]
    pub input: PathBuf,
    /// Directory the files are written into (created if missing) [default: the input's folder].
    #[arg(long, short, value_name = "DIR")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub c3d: C3dArgs,
}

pub fn run(args: &ConvertArgs, global: &GlobalArgs) -> Result<()> {
    let trial = read_c3d_file(&args.input, &args.c3d.settings())?;
    let dir = match &args.output {
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            dir.clone()
        }
        None => args
            .input
            .parent()
            .map_or_else(PathBuf::new, Path::to_path_buf),
    };
    let stem = args
        .input
        .file_stem()
        .map_or_else(|| "markers".into(), |s| s.to_string_lossy().into_owned());
    let trc_name = format!("{stem}.trc");
    let trc = dir.join(&trc_name);
    write_atomic(&trc, write_trc(&trial.markers, &trc_name).as_bytes())?;
    let plates = trial.ground_reactions.labels().len() / 9;
    let grf = (plates > 0)
        .then(|| -> Result<PathBuf> {
            let path = dir.join(format!("{stem}_grf.mot"));
            write_atomic(&path, write_storage(&trial.ground_reactions, 8).as_bytes())?;
            Ok(path)
        })
        .transpose()?;
    let markers = &trial.markers;
    let missing = (0..markers.frame_count())
        .flat_map(|f| markers.frame(f).iter())
        .filter(|p| p.is_none())
        .count();
    let mut summary = Table::new(
        format!("{} converted", args.input.display()),
        &["quantity", "value"],
    );
    summary.push(vec!["markers".into(), markers.names().len().to_string()]);
    summary.push(vec!["frames".into(), markers.frame_count().to_string()]);
    summary.push(vec!["frame rate (Hz)".into(), num(markers.rate(), 2)]);
    summary.push(vec!["missing marker positions".into(), missing.to_string()]);
    summary.push(vec!["force platforms".into(), plates.to_string()]);
    summary.push(vec!["marker file".into(), trc.display().to_string()]);
    if let Some(grf) = &grf {
        summary.push(vec![
            "analog samples".into(),
            trial.ground_reactions.row_count().to_string(),
        ]);
        summary.push(vec!["ground reactions".into(), grf.display().to_string()]);
    }
    if plates == 0 {
        global.note(format!(
            "{} has no force platform; only the markers were written",
            args.input.display()
        ));
    }
    Report {
        json: json!({
            "input": args.input.display().to_string(),
            "markers": markers.names(),
            "frames": markers.frame_count(),
            "rate_hz": markers.rate(),
            "missing_marker_positions": missing,
            "force_platforms": plates,
            "analog_samples": trial.ground_reactions.row_count(),
            "marker_file": trc.display().to_string(),
            "ground_reactions_file": grf.map(|p| p.display().to_string()),
        }),
        tables: vec![summary],
    }
    .print(global.format)
}
