use std::path::Path;

use anyhow::{Context, Result};
use borelli_io::opensim::{read_analyze_setup_file, Analysis};
use borelli_io::tools::static_optimization::TrialMethod;
use borelli_io::tools::{JointReactionTool, MuscleAnalysisTool, StaticOptimizationTool, Tool};

use super::args::{AnalyzeArgs, Method};
use super::render::{AnalysisRun, AnalyzeOutput};
use crate::output::{note_replaced, notes, print, GlobalArgs, ProgressDisplay};

/// Runs every analysis of the setup in order, writing each one's tables before the next starts
/// (a JointReaction may read the forces a StaticOptimization just wrote).
pub fn run(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<()> {
    let setup_path = &args.setup;
    let context = || format!("--setup {}", setup_path.display());
    let setup = read_analyze_setup_file(setup_path).with_context(context)?;
    if !setup.other_analyses.is_empty() {
        global.note(format!(
            "{}: Borelli does not run {}",
            setup_path.display(),
            setup
                .other_analyses
                .iter()
                .map(|t| format!("<{t}>"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut runs = Vec::new();
    for analysis in &setup.analyses {
        let run = match analysis {
            Analysis::StaticOptimization(_) => static_optimization(args, global)?,
            Analysis::JointReaction(_) => joint_reaction(args, global)?,
            Analysis::Muscle(_) => muscle_analysis(args, global)?,
        };
        note_replaced(&run.files, global);
        runs.push(run);
    }
    print(
        &AnalyzeOutput {
            setup: setup_path.display().to_string(),
            analyses: runs,
        },
        global,
    )
}

fn static_optimization(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<AnalysisRun> {
    let mut tool = StaticOptimizationTool::from_setup_file(&args.setup, &args.c3d.settings())
        .with_context(|| format!("--setup {}", args.setup.display()))?;
    let method = match args.method {
        Method::LeastEffort => TrialMethod::LeastEffort {
            exponent: args.exponent.unwrap_or(match tool.settings().method {
                TrialMethod::LeastEffort { exponent } => exponent,
                _ => 2.0,
            }),
        },
        Method::Pseudoinverse => TrialMethod::Pseudoinverse,
        Method::Nnls => TrialMethod::NonNegativeLeastSquares,
    };
    tool.set_method(method)?;
    redirect(args, |dir| {
        tool.set_results_directory(Some(dir.to_path_buf()))
    });
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "static optimization", "frames");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let files = tool.write(&results)?;
    Ok(AnalysisRun::static_optimization(&results, files))
}

fn joint_reaction(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<AnalysisRun> {
    let mut tool = JointReactionTool::from_setup_file(
        &args.setup,
        args.forces.as_deref(),
        &args.c3d.settings(),
    )
    .with_context(|| format!("--setup {}", args.setup.display()))?;
    redirect(args, |dir| {
        tool.set_results_directory(Some(dir.to_path_buf()))
    });
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "joint reaction", "frames");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let files = tool.write(&results)?;
    Ok(AnalysisRun::joint_reaction(&results, files))
}

fn muscle_analysis(args: &AnalyzeArgs, global: &GlobalArgs) -> Result<AnalysisRun> {
    let mut tool = MuscleAnalysisTool::from_setup_file(&args.setup)
        .with_context(|| format!("--setup {}", args.setup.display()))?;
    redirect(args, |dir| {
        tool.set_results_directory(Some(dir.to_path_buf()))
    });
    notes(global, tool.notes());
    let results = {
        let progress = ProgressDisplay::new(global, "muscle analysis", "frames");
        let results = tool.run(&mut progress.callback())?;
        results
    };
    let files = tool.write(&results)?;
    Ok(AnalysisRun::muscle_analysis(
        tool.motion().times.len(),
        files,
    ))
}

/// Sends the tables to `--output` when given.
fn redirect(args: &AnalyzeArgs, set: impl FnOnce(&Path)) {
    if let Some(dir) = &args.output {
        set(dir);
    }
}
