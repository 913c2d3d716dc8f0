//! `borelli ik`: the flags turned into a pose study or an inverse-kinematics tool, run, written
//! and rendered.

use std::time::Instant;

use anyhow::{bail, Context, Result};
use borelli_io::opensim::{read_marker_file, OsimParts};
use borelli_io::tools::inverse_pose::{solve_pose, PoseMethod, PoseTargets};
use borelli_io::tools::{InverseKinematicsTool, Tool};
use borelli_io::LoadedModel;

use super::args::{IkArgs, Method};
use super::render::{PoseOutput, TrialOutput};
use crate::coordinates::to_model_units;
use crate::output::{note_replaced, notes, print, GlobalArgs, ProgressDisplay};

pub fn run(args: &IkArgs, global: &GlobalArgs) -> Result<()> {
    // The whole run, files read to files written, is timed in process as bench/opensim_ik.py
    // times OpenSim's tool.
    let run_start = Instant::now();
    if let Some(setup) = &args.setup {
        let mut tool = InverseKinematicsTool::from_setup_file(setup, &args.c3d.settings())?;
        if let Some(output) = &args.output {
            tool.set_motion_file(output.clone());
        }
        if tool.outputs().motion_file.is_none() {
            bail!(
                "{} names no output_motion_file; give --output",
                setup.display()
            );
        }
        return run_trial(&tool, run_start, global);
    }
    if let Some(markers_path) = &args.markers {
        let model = args.model.load_parts(OsimParts::SKELETON)?;
        let markers = read_marker_file(markers_path, &args.c3d.settings())?;
        let mut tool = InverseKinematicsTool::new(model, markers);
        tool.set_marker_file(markers_path);
        for (name, weight) in &args.weights {
            tool.set_marker_weight(name, *weight)
                .with_context(|| format!("--weights {name}={weight}"))?;
        }
        tool.set_time_range(args.time_range.as_deref().map(|r| (r[0], r[1])));
        // Required by clap whenever --markers is given.
        let motion_file = args.output.clone().unwrap_or_default();
        if let Some(stem) = motion_file.file_stem() {
            tool.set_name(stem.to_string_lossy());
        }
        tool.set_motion_file(motion_file);
        return run_trial(&tool, run_start, global);
    }
    if args.output.is_some() {
        bail!("--output writes a marker trial's motion; give --setup or --markers");
    }
    let model = args.model.load()?;
    let mut start = model.default_configuration();
    let start_notes = borelli_io::tools::coordinates::set_coordinates(
        &model,
        &mut start,
        &to_model_units(&model, &args.start),
    )
    .context("--start")?;
    notes(global, &start_notes);
    let targets = PoseTargets {
        points: args.targets.clone(),
        orientation: args
            .orientation
            .as_ref()
            .map(|(segment, deg)| (segment.clone(), deg.to_radians())),
    };
    let method = match args.method {
        Method::Auto => PoseMethod::Auto,
        Method::ClosedForm => PoseMethod::ClosedForm,
        Method::Numerical => PoseMethod::Numerical,
    };
    let (pose, pose_notes) = solve_pose(&model, &targets, &start, method)?;
    notes(global, &pose_notes);
    print(&PoseOutput(&pose), global)?;
    if !pose.reached() {
        bail!("no solution reaches the targets (see the result above)");
    }
    Ok(())
}

/// Runs a marker trial, writes its files and prints the summary.
fn run_trial(tool: &InverseKinematicsTool, run_start: Instant, global: &GlobalArgs) -> Result<()> {
    warn_model(tool.model(), global);
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "IK", "frames");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let files = tool.write(&results)?;
    note_replaced(&files, global);
    let run_seconds = run_start.elapsed().as_secs_f64();
    print(&TrialOutput::new(&results, files, run_seconds), global)
}

fn warn_model(model: &LoadedModel, global: &GlobalArgs) {
    if !model.warnings.is_empty() {
        global.note(format!(
            "{} parts of model '{}' are not represented (wrap surfaces, conditional path points, …); \
             inverse kinematics uses only the skeleton and its markers",
            model.warnings.len(),
            model.name()
        ));
    }
}
