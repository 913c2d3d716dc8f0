//! `borelli muscle analyze`: the flags turned into a muscle-analysis tool (a setup or a recorded
//! motion) or the library's study of a synthetic trajectory, run, written and rendered.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use borelli_core::motion::MeasuredMotionSettings;
use borelli_io::opensim::{read_storage_file, OsimParts};
use borelli_io::tools::muscle_analysis::{
    analyse_motion, full_range_sweep, AnalysedMotion, MuscleModelSettings,
};
use borelli_io::tools::{MuscleAnalysisResults, MuscleAnalysisTool, Tool};
use borelli_io::{write_atomic, WrittenFile};

use super::args::AnalyzeArgs;
use super::render::{plots, AnalyzeOutput};
use crate::output::{note_replaced, notes, print, Format, GlobalArgs, ProgressDisplay, Render};
use crate::plot::render_svg;

/// Where the files go without --output (and without a setup's results directory).
const DEFAULT_OUTPUT: &str = "borelli-output/muscle-analyze";

pub fn run(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<()> {
    let settings = MuscleModelSettings {
        curve_sets: args.muscle_model.curve_sets(),
        tendon: args.muscle_model.tendon_model(),
        activation: args.activation.activation,
    };
    if let Some(setup) = &args.setup {
        let mut tool = MuscleAnalysisTool::from_setup_file(setup)
            .with_context(|| format!("--setup {}", setup.display()))?;
        if let Some(output) = &args.output {
            tool.set_results_directory(Some(output.clone()));
        }
        tool.set_muscle_model(settings);
        return run_tool(&tool, global);
    }
    if let Some(file) = &args.motion {
        let time_range = args.time_range.as_deref().map(|r| (r[0], r[1]));
        if let Some((a, b)) = time_range {
            if !(a.is_finite() && b.is_finite() && a <= b) {
                bail!("--time-range {a} {b}: the first time must be finite and not after the last");
            }
        }
        let model = args.model.load_parts(OsimParts::ALL)?;
        let table = read_storage_file(file)?;
        let measured = MeasuredMotionSettings {
            lowpass_cutoff: args.lowpass,
            time_range,
            accelerations: borelli_core::motion::Accelerations::OfSplinedSpeeds,
        };
        let mut tool =
            MuscleAnalysisTool::new(model, &table, &file.display().to_string(), &measured)?;
        tool.set_results_directory(Some(output_dir(args)));
        tool.set_muscle_model(settings);
        return run_tool(&tool, global);
    }
    let model = args.model.load()?;
    let spec = match &args.trajectory.trajectory {
        Some(spec) => spec.clone(),
        None => full_range_sweep(&model)?,
    };
    let (trajectory, moving, trajectory_notes) =
        borelli_io::tools::coordinates::resolve_trajectory(&model, &spec)
            .with_context(|| format!("--trajectory {spec}"))?;
    crate::output::notes(global, &trajectory_notes);
    let samples = trajectory.sample(args.trajectory.samples_or_default())?;
    let motion = AnalysedMotion::from_samples(samples, moving, spec.to_string());
    let results = {
        let progress = ProgressDisplay::new(global, "muscles", "samples");
        let results = analyse_motion(&model, &motion, &settings, &mut progress.callback())?;
        results
    };
    finish(&results, Vec::new(), &output_dir(args), global)
}

fn output_dir(args: &AnalyzeArgs) -> PathBuf {
    args.output
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_OUTPUT))
}

/// Runs a tool, writes OpenSim's tables into its results directory and the rest beside them.
fn run_tool(tool: &MuscleAnalysisTool, global: &GlobalArgs) -> Result<()> {
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "muscles", "samples");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let tables = tool.write(&results)?;
    let dir = tool
        .results_directory()
        .map_or_else(|| PathBuf::from(DEFAULT_OUTPUT), Path::to_path_buf);
    finish(&results, tables, &dir, global)
}

/// Writes the CSV and the plots into `dir` after the files already written, and prints.
fn finish(
    results: &MuscleAnalysisResults,
    mut files: Vec<WrittenFile>,
    dir: &Path,
    global: &GlobalArgs,
) -> Result<()> {
    let csv = AnalyzeOutput::new(results, Vec::new(), dir).csv();
    files.push(write_atomic(
        &dir.join("muscle_analysis.csv"),
        &csv.to_bytes()?,
        "per sample: coordinates; per muscle: length, velocity, moment arms; fibre length, \
         pennation, tendon and passive force where Hill-type parameters exist",
    )?);
    for (name, plot, content) in plots(results) {
        files.push(write_atomic(
            &dir.join(name),
            render_svg(&plot)?.as_bytes(),
            content,
        )?);
    }
    note_replaced(&files, global);
    let output = AnalyzeOutput::new(results, files, dir);
    if global.format != Format::Table {
        // The table shows its notes; other formats carry the facts in their fields.
        notes(global, output.summary_notes());
    }
    print(&output, global)
}
