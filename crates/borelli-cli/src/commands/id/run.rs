//! `borelli id`: the flags turned into inverse dynamics in a state, along a motion or over a
//! measured trial, run, written and rendered.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_io::tools::dynamics::{
    inverse_dynamics_motion, inverse_dynamics_state, DynamicsSetup, MotionDynamics, NamedState,
};
use borelli_io::{write_atomic, WrittenFile};

use super::args::IdArgs;
use super::render::{motion_csv, MotionOutput, StateOutput};
use super::trial;
use crate::commands::shared::{line_plot_svg, reaction_force_series, write_json_result};
use crate::output::{note_replaced, notes, print, GlobalArgs, ProgressDisplay};
use crate::plot::Series;

/// Where a motion's files go without --output.
const DEFAULT_OUTPUT: &str = "borelli-output/id";

pub fn run(args: &IdArgs, global: &GlobalArgs) -> Result<()> {
    if args.setup.is_some() || args.coordinates.is_some() {
        if args.motion.samples.is_some() {
            bail!("--samples applies to a motion (--trajectory) only");
        }
        return trial::run(args, global);
    }
    if args.loads.no_gravity {
        bail!("--no-gravity applies to statics; inverse dynamics always includes the segments' weights (the model's gravity)");
    }
    let model = args.model.load()?;
    let setup = DynamicsSetup {
        loads: args.loads.point_loads(),
        method: args.methods.method(&model, None, None)?,
        contraction: args.methods.contraction.core(),
    };
    let Some(spec) = &args.motion.trajectory else {
        if args.motion.samples.is_some() {
            bail!("--samples applies to a motion (--trajectory) only");
        }
        let state = NamedState {
            values: args.state.state.pose.values(&model),
            speeds: args.state.state.speeds(&model),
            accelerations: args.state.accelerations(&model),
        };
        let result = inverse_dynamics_state(&model, &state, &setup)?;
        notes(global, &result.notes);
        let files = write_json_result(args.output.as_deref(), "id.json", &result, global)?;
        return print(&StateOutput::new(&result, files), global);
    };
    if args.state.is_given() {
        bail!("--set, --speed and --acceleration give one state; along a --trajectory the coordinates it does not drive stay at their defaults, at rest");
    }
    let results = {
        let progress = ProgressDisplay::new(global, "ID", "steps");
        let results = inverse_dynamics_motion(
            &model,
            spec,
            args.motion.samples_or_default(),
            &setup,
            &mut progress.callback(),
        )
        .with_context(|| format!("--trajectory {spec}"))?;
        results
    };
    notes(global, &results.notes);
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_OUTPUT));
    let files = write_motion(&dir, &results)?;
    note_replaced(&files, global);
    print(&MotionOutput::new(&results, &dir, files), global)
}

/// A motion's table (full precision) and plots of torques, tensions and reactions against time.
fn write_motion(dir: &Path, r: &MotionDynamics) -> Result<Vec<WrittenFile>> {
    let s = &r.series;
    let mut files = vec![write_atomic(
        &dir.join("id.csv"),
        &motion_csv(r).to_bytes()?,
        "time, coordinates, speeds, accelerations, joint torques, muscle tensions, joint reactions",
    )?];
    let title = format!("{}, {}", r.model, r.trajectory);
    let over_time = |label: String, values: Vec<f64>| Series {
        label,
        points: s.time.iter().copied().zip(values).collect(),
    };
    let svg = |title: String, y_label: &str, series: Vec<Series>| {
        line_plot_svg(title, "time (s)".into(), y_label, series)
    };
    files.push(write_atomic(
        &dir.join("torques.svg"),
        svg(
            format!("Joint torques — {title}"),
            "torque (N·m or N)",
            r.free
                .iter()
                .map(|&k| {
                    over_time(
                        s.coordinates[k].name.clone(),
                        s.torques.iter().map(|t| t[k]).collect(),
                    )
                })
                .collect(),
        )?
        .as_bytes(),
        "joint torques vs time",
    )?);
    if let Some((names, t)) = &s.tensions {
        files.push(write_atomic(
            &dir.join("tensions.svg"),
            svg(
                format!("Muscle tensions — {title}"),
                "tension (N)",
                names
                    .iter()
                    .enumerate()
                    .map(|(m, name)| over_time(name.clone(), t.iter().map(|r| r[m]).collect()))
                    .collect(),
            )?
            .as_bytes(),
            "muscle tensions vs time",
        )?);
    }
    // Reactions of the joints that move (a locked joint's is the same story told again).
    let reactions = reaction_force_series(
        &s.time,
        &s.reactions,
        r.moving_joints.iter().map(|&j| (j, &s.joints[j])),
        r.planar,
    );
    files.push(write_atomic(
        &dir.join("reactions.svg"),
        svg(
            format!("Joint reaction forces — {title}"),
            "force, ground axes (N)",
            reactions,
        )?
        .as_bytes(),
        "joint reaction forces vs time",
    )?);
    Ok(files)
}
