//! Synthetic marker trials of OpenSim's Hamner full-body model in poses far from its default (arms
//! raised and turned, elbows at 60–120°, forearms pronated, trunk, hip and knee motion), solved by
//! Borelli's IK with the Hamner setup's marker weights at accuracy 1e-7, every clamped coordinate
//! bounded. Prints, per trial, the worst frame's weighted squared marker error above that of the
//! pose its markers were made from (an upper bound of the optimum), the coordinates that frame
//! leaves on a bound, and the time per frame; with an output folder, writes each trial's markers
//! (`<trial>.trc`) and generating motion (`<trial>_generating.mot`) there, for
//! `bench/opensim_ik_bounds.sh` to hand to OpenSim.
//!
//! ```text
//! cargo run --release -p borelli-io --example ik_bounds_trials -- [--out DIR] [--frames 60]
//!     [--random 3] [--noisy] [--only TRIAL] [--hamner HAMNER_FOLDER]
//! ```
//!
//! The trials are three chosen poses, the first `--random` random designs and those that once
//! stopped on bounds, exact or `--noisy`; `--only random_4_noisy` picks one. `HAMNER_FOLDER`
//! defaults to `shared/fixtures/opensim/hamner` beside the checkout.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use borelli_core::model::Data;
use borelli_io::opensim::{
    ik_tool_settings, read_ik_setup_file, read_osim_file_parts, solve_ik_trial, write_storage,
    write_trc, IkMarkerTask, IkTrialTasks, OsimParts,
};
use borelli_io::LoadedModel;

#[path = "../tests/shared/synthetic_ik.rs"]
mod synthetic_ik;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ik_bounds_trials: {e}");
            ExitCode::FAILURE
        }
    }
}

struct Options {
    out: Option<PathBuf>,
    only: Option<String>,
    frames: usize,
    random: usize,
    noisy: bool,
    hamner: Option<PathBuf>,
}

fn options() -> Result<Options, String> {
    let mut options = Options {
        out: None,
        only: None,
        frames: 60,
        random: 3,
        noisy: false,
        hamner: None,
    };
    let mut args = std::env::args_os().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |what: &str| {
            args.next()
                .ok_or_else(|| format!("{what} needs a value"))
                .map(PathBuf::from)
        };
        match arg.to_str() {
            Some("--out") => options.out = Some(value("--out")?),
            Some("--hamner") => options.hamner = Some(value("--hamner")?),
            Some("--frames") => options.frames = count(&value("--frames")?)?,
            Some("--random") => options.random = count(&value("--random")?)?,
            Some("--noisy") => options.noisy = true,
            Some("--only") => options.only = Some(value("--only")?.display().to_string()),
            _ => return Err(format!("unknown argument {arg:?}")),
        }
    }
    Ok(options)
}

fn count(value: &Path) -> Result<usize, String> {
    value
        .to_str()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| format!("{} is not a count", value.display()))
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let options = options()?;
    let folder = match options.hamner {
        Some(folder) => folder,
        None => default_folder()?,
    };
    let model_path = folder.join("outputReference/subject02_registered.osim");
    let model = LoadedModel::from_osim(
        read_osim_file_parts(&model_path, OsimParts::SKELETON)?,
        &model_path.display().to_string(),
    );
    let setup = read_ik_setup_file(folder.join("subject02_Setup_IK_opensim46.xml"))?;
    let settings = ik_tool_settings(1e-7);
    let m = &model.model;
    let mut data = Data::new(m);
    if let Some(out) = &options.out {
        std::fs::create_dir_all(out)?;
    }
    println!(
        "{:<24} {:>6} {:>12} {:>12} {:>6} {:>9}  on a bound at the worst frame",
        "trial", "frames", "excess m²", "total m²", "frame", "ms/frame"
    );
    // The first `random` designs and those that once stopped on bounds.
    let mut random: Vec<usize> = (0..options.random).collect();
    random.extend(
        synthetic_ik::ONCE_STUCK
            .iter()
            .filter(|&&k| k >= options.random),
    );
    let tasks = IkTrialTasks {
        markers: setup.marker_tasks.clone(),
        ..IkTrialTasks::default()
    };
    let mut unit_weights = setup.marker_tasks.clone();
    unit_weights.iter_mut().for_each(|t| t.weight = 1.0);
    let trials = match &options.only {
        Some(name) => vec![synthetic_ik::hamner_trial(&model, name, options.frames)
            .ok_or_else(|| format!("no trial is named {name}"))?],
        None => synthetic_ik::hamner_trials(&model, options.frames, random, options.noisy),
    };
    for trial in trials {
        if let Some(out) = &options.out {
            let trc = format!("{}.trc", trial.name);
            std::fs::write(out.join(&trc), write_trc(&trial.markers, &trc))?;
            std::fs::write(
                out.join(format!("{}_generating.mot", trial.name)),
                write_storage(&trial.motion(&model), 10),
            )?;
        }
        let started = Instant::now();
        let solved = solve_ik_trial(&model, &trial.markers, &tasks, &settings, |_, _| {})?;
        let ms = 1e3 * started.elapsed().as_secs_f64() / solved.frames.len() as f64;
        // (weighted, total unweighted) error above the generating pose's, at the worst frame.
        let (mut worst, mut worst_total, mut worst_frame) = (f64::NEG_INFINITY, 0.0, 0);
        for (f, pose) in trial.poses.iter().enumerate() {
            let q = synthetic_ik::configuration(m, solved.coordinates(f));
            let mut error = |q: &[f64], weights: &[IkMarkerTask]| {
                synthetic_ik::weighted_squared_error(m, &mut data, &trial.markers, weights, f, q)
            };
            let excess = error(&q, &setup.marker_tasks) - error(pose, &setup.marker_tasks);
            if excess > worst {
                // Unit weights give the mean squared error; times the markers, the total.
                let total = (error(&q, &unit_weights) - error(pose, &unit_weights))
                    * solved.frames[f].markers_used as f64;
                (worst, worst_total, worst_frame) = (excess, total, f);
            }
        }
        let q = solved.coordinates(worst_frame);
        let on_bounds: Vec<String> = m
            .coordinates()
            .iter()
            .zip(&model.coordinates)
            .zip(q)
            .filter(|((c, o), &v)| {
                !c.locked && o.clamped && (v <= c.range[0] + 1e-6 || v >= c.range[1] - 1e-6)
            })
            .map(|((c, _), &v)| {
                if model.is_rotational(&c.name) {
                    format!("{} {:.1}°", c.name, v.to_degrees())
                } else {
                    format!("{} {v:.3} m", c.name)
                }
            })
            .collect();
        println!(
            "{:<24} {:>6} {:>12.3e} {:>12.3e} {:>6} {:>9.3}  {}",
            trial.name,
            solved.frames.len(),
            worst,
            worst_total,
            worst_frame,
            ms,
            on_bounds.join(", ")
        );
    }
    Ok(())
}

/// `shared/fixtures/opensim/hamner` beside the checkout (or beside its parent, for a checkout one
/// level deeper).
fn default_folder() -> Result<PathBuf, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let candidates = [
        root.join("../shared/fixtures/opensim/hamner"),
        root.join("../../shared/fixtures/opensim/hamner"),
    ];
    candidates
        .iter()
        .find(|p| p.is_dir())
        .cloned()
        .ok_or_else(|| {
            format!(
                "no hamner folder at {}; give its path with --hamner",
                candidates[0].display()
            )
        })
}
