//! `borelli statics`: the flags turned into a statics study, run, written and rendered.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_core::models::notesbook_arm::NotesbookSubject;
use borelli_io::tools::muscle_method::MuscleMethod;
use borelli_io::tools::statics::{
    statics_in_pose, statics_over_motion, MotionStatics, StaticsSetup, StudyDefaults,
};
use borelli_io::{write_atomic, WrittenFile};

use super::args::StaticsArgs;
use super::render::{motion_csv, MotionOutput, PoseOutput};
use crate::commands::shared::{line_plot_svg, reaction_force_series, write_json_result};
use crate::flags::MethodArg;
use crate::model_arg::Subject;
use crate::output::{note_replaced, notes, print, GlobalArgs, ProgressDisplay};
use crate::plot::Series;

/// Where a motion's files go without --output.
const DEFAULT_OUTPUT: &str = "borelli-output/statics";

pub fn run(args: &StaticsArgs, global: &GlobalArgs) -> Result<()> {
    let study = args.study.map(|s| {
        s.study()
            .defaults(match args.model.subject.unwrap_or(Subject::Male) {
                Subject::Male => NotesbookSubject::AdultMale,
                Subject::Female => NotesbookSubject::AdultFemale,
            })
    });
    let model = match &study {
        Some(s) => {
            let mut study_model = args.model.clone();
            study_model.model = s.model.into();
            study_model.load()?
        }
        None => args.model.load()?,
    };
    let study_method = study.as_ref().map(|s| &s.method);
    let method = args.methods.method(
        &model,
        study_method.map(method_kind),
        study_method.and_then(MuscleMethod::antagonist_tension),
    )?;
    let mut loads = args.loads.point_loads();
    if let Some(s) = &study {
        if args.loads.loads.is_empty() {
            loads.insert(0, s.load.clone());
        }
    }
    let setup = StaticsSetup {
        loads,
        gravity: !args.loads.no_gravity,
        method,
        contraction: args.methods.contraction.core(),
    };
    let spec = args
        .motion
        .trajectory
        .clone()
        .or(study.as_ref().map(|s| s.trajectory.clone()));
    let Some(spec) = spec else {
        if args.motion.samples.is_some() {
            bail!("--samples applies to a motion (--trajectory or --study) only");
        }
        let result = statics_in_pose(&model, &args.pose.values(&model), &setup)?;
        notes(global, result.warnings());
        let files = write_json_result(args.output.as_deref(), "statics.json", &result, global)?;
        return print(&PoseOutput::new(&result, files), global);
    };
    if !args.pose.set.is_empty() {
        bail!("--set fixes one pose; along a --trajectory the coordinates it does not drive stay at their defaults");
    }
    let samples = args.motion.samples_or_default();
    let results = {
        let progress = ProgressDisplay::new(global, "statics", "samples");
        let results = statics_over_motion(
            &model,
            &spec,
            samples,
            &setup,
            study.as_ref().map(|s: &StudyDefaults| s.name),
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

/// The `--method` a library method is.
fn method_kind(method: &MuscleMethod) -> MethodArg {
    match method {
        MuscleMethod::Torques => MethodArg::Torques,
        MuscleMethod::Single { .. } => MethodArg::Single,
        MuscleMethod::Pinv => MethodArg::Pinv,
        MuscleMethod::Nnls => MethodArg::Nnls,
        MuscleMethod::Pretension { .. } => MethodArg::Pretension,
        MuscleMethod::StaticOpt { .. } => MethodArg::StaticOpt,
    }
}

/// A motion's table (full precision) and plots against time and the first moving coordinate.
fn write_motion(dir: &Path, r: &MotionStatics) -> Result<Vec<WrittenFile>> {
    let s = &r.series;
    let mut files = Vec::new();
    let tensions = s.tensions.is_some();
    files.push(write_atomic(
        &dir.join("statics.csv"),
        &motion_csv(r).to_bytes()?,
        if tensions {
            "time, coordinates, muscle tensions, joint reactions, issues"
        } else {
            "time, coordinates, joint torques, joint reactions"
        },
    )?);
    let title = format!("{}, {}", r.header.model, r.header.method.short_label());
    let (kind, noun, y_label) = if tensions {
        ("tensions", "Muscle tensions", "tension (N)")
    } else {
        ("torques", "Joint torques", "torque (N·m or N)")
    };
    let columns: Vec<(String, Vec<f64>)> = match (&s.tensions, &s.torques) {
        (Some((names, t)), _) => names
            .iter()
            .enumerate()
            .map(|(m, n)| (n.clone(), t.iter().map(|row| row[m]).collect()))
            .collect(),
        (None, Some((coords, t))) => coords
            .iter()
            .enumerate()
            .map(|(k, c)| (c.name.clone(), t.iter().map(|row| row[k]).collect()))
            .collect(),
        (None, None) => Vec::new(),
    };
    let angle: Vec<f64> = (0..s.time.len())
        .map(|i| s.value_of(i, &r.moving))
        .collect();
    let against = |x: &[f64]| -> Vec<Series> {
        columns
            .iter()
            .map(|(label, y)| Series {
                label: label.clone(),
                points: x.iter().copied().zip(y.iter().copied()).collect(),
            })
            .collect()
    };
    files.push(write_atomic(
        &dir.join(format!("{kind}.svg")),
        line_plot_svg(
            format!("{noun} — {title}"),
            "time (s)".into(),
            y_label,
            against(&s.time),
        )?
        .as_bytes(),
        format!("{} vs time", noun.to_lowercase()),
    )?);
    files.push(write_atomic(
        &dir.join(format!("{kind}_vs_angle.svg")),
        line_plot_svg(
            format!("{noun} — {title}"),
            format!("{} ({})", r.moving.name, r.moving.unit()),
            y_label,
            against(&angle),
        )?
        .as_bytes(),
        format!("{} vs {}", noun.to_lowercase(), r.moving.name),
    )?);
    let reactions = reaction_force_series(
        &s.time,
        &s.reactions,
        s.joints.iter().enumerate(),
        r.header.planar,
    );
    files.push(write_atomic(
        &dir.join("reactions.svg"),
        line_plot_svg(
            format!("Joint reaction forces — {title}"),
            "time (s)".into(),
            "force, ground axes (N)",
            reactions,
        )?
        .as_bytes(),
        "joint reaction forces vs time (on the child from the parent, ground axes)",
    )?);
    Ok(files)
}
