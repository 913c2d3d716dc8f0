use borelli_io::tools::{JointReactionResults, StaticOptimizationResults};
use borelli_io::WrittenFile;
use serde::Serialize;

use crate::output::{files_table, num, Cell, CsvTable, Render, Table};

/// What one analysis did.
#[derive(Debug, Serialize)]
pub struct AnalysisRun {
    /// `StaticOptimization`, `JointReaction` or `MuscleAnalysis`.
    pub analysis: &'static str,
    /// The method, for a static optimization.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    pub frame_count: usize,
    /// Time the frames took, s (the tables' writing left out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solve_time_s: Option<f64>,
    /// For a static optimization: the largest |A x − τ| over the frames (N·m or N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub largest_residual: Option<f64>,
    pub files: Vec<WrittenFile>,
}

impl AnalysisRun {
    pub fn static_optimization(r: &StaticOptimizationResults, files: Vec<WrittenFile>) -> Self {
        AnalysisRun {
            analysis: "StaticOptimization",
            method: Some(r.method.name()),
            frame_count: r.activations.row_count(),
            solve_time_s: Some(r.solve_seconds),
            largest_residual: Some(r.residuals.iter().fold(0.0, |m, v| m.max(*v))),
            files,
        }
    }

    pub fn joint_reaction(r: &JointReactionResults, files: Vec<WrittenFile>) -> Self {
        AnalysisRun {
            analysis: "JointReaction",
            method: None,
            frame_count: r.reaction_loads.row_count(),
            solve_time_s: Some(r.solve_seconds),
            largest_residual: None,
            files,
        }
    }

    pub fn muscle_analysis(frames: usize, files: Vec<WrittenFile>) -> Self {
        AnalysisRun {
            analysis: "MuscleAnalysis",
            method: None,
            frame_count: frames,
            solve_time_s: None,
            largest_residual: None,
            files,
        }
    }
}

/// Every analysis of the setup.
#[derive(Debug, Serialize)]
pub struct AnalyzeOutput {
    pub setup: String,
    pub analyses: Vec<AnalysisRun>,
}

impl Render for AnalyzeOutput {
    fn tables(&self) -> Vec<Table> {
        let mut summary = Table::new(
            format!("analyses of {}", self.setup),
            &[
                "analysis",
                "method",
                "frames",
                "ms per frame",
                "largest residual (N·m or N)",
            ],
        );
        for a in &self.analyses {
            summary.push(vec![
                a.analysis.to_string(),
                a.method.clone().unwrap_or_else(|| "-".into()),
                a.frame_count.to_string(),
                a.solve_time_s.map_or_else(
                    || "-".into(),
                    |s| num(1e3 * s / a.frame_count.max(1) as f64, 3),
                ),
                a.largest_residual
                    .map_or_else(|| "-".into(), |r| format!("{r:.2e}")),
            ]);
        }
        let files: Vec<WrittenFile> = self.analyses.iter().flat_map(|a| a.files.clone()).collect();
        vec![summary, files_table("files written", &files)]
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(["analysis", "frames", "solve_time_s", "file"]);
        for a in &self.analyses {
            for f in &a.files {
                t.push(vec![
                    Cell::Text(a.analysis.to_string()),
                    Cell::Number(a.frame_count as f64),
                    Cell::Number(a.solve_time_s.unwrap_or(f64::NAN)),
                    Cell::Text(f.path.display().to_string()),
                ]);
            }
        }
        t
    }
}
