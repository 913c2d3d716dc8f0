//! OpenSim's gait2354 walk through the library alone: inverse kinematics of the marker trial from
//! its IK setup, then inverse dynamics of the motion it found, handed over in memory, under the
//! measured ground reactions; prints the time per frame of each.
//!
//! ```text
//! cargo run --release -p borelli-io --example gait_ik_id [-- GAIT2354_FOLDER]
//! ```
//!
//! `GAIT2354_FOLDER` defaults to `shared/fixtures/opensim/gait2354` beside the checkout.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use borelli_io::c3d::C3dSettings;
use borelli_io::opensim::IdTrialSettings;
use borelli_io::tools::{read_external_loads, InverseDynamicsTool, InverseKinematicsTool, Tool};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gait_ik_id: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let folder = match std::env::args_os().nth(1) {
        Some(folder) => PathBuf::from(folder),
        None => default_folder()?,
    };
    let c3d = C3dSettings::default();

    // IK as the setup says: model, markers, weights, time range.
    let ik = InverseKinematicsTool::from_setup_file(&folder.join("subject01_Setup_IK.xml"), &c3d)?;
    for note in ik.notes() {
        eprintln!("note: {note}");
    }
    let motion = ik.run(&mut |_| {})?;
    let ik_frames = motion.frames.len();
    println!(
        "IK: {ik_frames} frames, RMS marker error {:.2} mm, {:.3} ms per frame",
        1e3 * motion.rms_marker_error_m,
        1e3 * motion.solve_seconds / ik_frames.max(1) as f64
    );

    // ID of that motion on the same model, with the walk's ground reactions and the ID setup's
    // 6 Hz low-pass filter of the coordinates. The marker file's time column is rounded to 1 ms,
    // so, as OpenSim 4.6 does, the filter first resamples the motion at its smallest step: ID
    // has a few more frames than IK.
    let loads = read_external_loads(&folder.join("subject01_walk1_grf.xml"), &c3d)?;
    let settings = IdTrialSettings {
        lowpass_cutoff: Some(6.0),
        time_range: None,
        ..Default::default()
    };
    let id = InverseDynamicsTool::new(
        ik.model().clone(),
        &motion.motion,
        "the IK motion",
        Some(loads),
        settings,
    )?;
    for note in id.notes() {
        eprintln!("note: {note}");
    }
    let forces = id.run(&mut |_| {})?;
    let id_frames = forces.generalized_forces.row_count();
    println!(
        "ID: {id_frames} frames, {:.3} ms per frame",
        1e3 * forces.solve_seconds / id_frames.max(1) as f64
    );
    Ok(())
}

/// `shared/fixtures/opensim/gait2354` beside the checkout (or beside its parent, for a checkout
/// one level deeper).
fn default_folder() -> Result<PathBuf, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let candidates = [
        root.join("../shared/fixtures/opensim/gait2354"),
        root.join("../../shared/fixtures/opensim/gait2354"),
    ];
    candidates
        .iter()
        .find(|p| p.is_dir())
        .cloned()
        .ok_or_else(|| {
            format!(
                "no gait2354 folder at {}; give its path as the first argument",
                candidates[0].display()
            )
        })
}
