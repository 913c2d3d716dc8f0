//! `borelli muscle analyze --setup` on a copy of the gait2354 folder, as OpenSim's AnalyzeTool
//! resolves paths: the model, the coordinates and `<results_directory>` relative to the setup's
//! folder whatever the working folder, the results directory created when missing, `--output`
//! replacing it; and a setup of an analysis Borelli does not run rejected naming it.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{borelli_in, json, stderr};

#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

/// The MuscleAnalysis setup written beside the copied model and motion, every path relative.
const SETUP: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
    <AnalyzeTool name="subject01_walk1">
        <model_file>subject01_simbody.osim</model_file>
        <results_directory>ResultsMuscleAnalysis</results_directory>
        <initial_time>0.5</initial_time>
        <final_time>0.6</final_time>
        <AnalysisSet name="Analyses">
            <objects>
                <MuscleAnalysis name="MuscleAnalysis">
                    <on>true</on>
                    <muscle_list> rect_fem_r vas_int_r </muscle_list>
                    <moment_arm_coordinate_list> knee_angle_r </moment_arm_coordinate_list>
                    <compute_moments>true</compute_moments>
                </MuscleAnalysis>
            </objects>
        </AnalysisSet>
        <coordinates_file>OutputReference/subject01_walk1_ik.mot</coordinates_file>
        <lowpass_cutoff_frequency_for_coordinates>6</lowpass_cutoff_frequency_for_coordinates>
    </AnalyzeTool>
</OpenSimDocument>
"#;

/// The tables the setup asks for, as OpenSim names them.
const TABLES: [&str; 5] = [
    "subject01_walk1_MuscleAnalysis_Length.sto",
    "subject01_walk1_MuscleAnalysis_FiberLength.sto",
    "subject01_walk1_MuscleAnalysis_TendonLength.sto",
    "subject01_walk1_MuscleAnalysis_MomentArm_knee_angle_r.sto",
    "subject01_walk1_MuscleAnalysis_Moment_knee_angle_r.sto",
];

/// A temporary folder holding `gait2354/` (the model, the reference IK motion and the setup) and
/// an empty `elsewhere/`; `None` when the fixtures are absent.
fn trial_folder() -> Option<(tempfile::TempDir, PathBuf)> {
    let model = shared::shared_file("fixtures/opensim/gait2354/subject01_simbody.osim")?;
    let motion =
        shared::shared_file("fixtures/opensim/gait2354/OutputReference/subject01_walk1_ik.mot")?;
    let root = tempfile::tempdir().unwrap();
    let trial = root.path().join("gait2354");
    fs::create_dir_all(trial.join("OutputReference")).unwrap();
    fs::create_dir_all(root.path().join("elsewhere")).unwrap();
    fs::copy(model, trial.join("subject01_simbody.osim")).unwrap();
    fs::copy(motion, trial.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    fs::write(trial.join("Setup_MuscleAnalysis.xml"), SETUP).unwrap();
    Some((root, trial))
}

/// Runs `muscle analyze --setup SETUP EXTRA… --format json` in `cwd` and returns the files it
/// says it wrote.
fn analyze(cwd: &Path, setup: &Path, extra: &[&str]) -> Vec<PathBuf> {
    let mut args = vec!["muscle", "analyze", "--setup", setup.to_str().unwrap()];
    args.extend_from_slice(extra);
    args.extend(["--format", "json"]);
    let v = json(&borelli_in(cwd, &args));
    v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| PathBuf::from(f["path"].as_str().unwrap()))
        .collect()
}

fn assert_tables_in(dir: &Path) {
    for table in TABLES {
        assert!(
            dir.join(table).is_file(),
            "{} missing",
            dir.join(table).display()
        );
    }
    assert!(dir.join("muscle_analysis.csv").is_file());
    assert!(
        !dir.join("ResultsMuscleAnalysis").exists(),
        "the results directory is applied once"
    );
}

#[test]
fn setup_paths_resolve_against_the_setup_folder_from_inside_it() {
    let Some((_root, trial)) = trial_folder() else {
        return;
    };
    let results = trial.join("ResultsMuscleAnalysis");
    assert!(!results.exists());
    let files = analyze(&trial, Path::new("Setup_MuscleAnalysis.xml"), &[]);
    assert_tables_in(&results);
    // Relative to the working folder, as given.
    assert_eq!(files[0], Path::new("ResultsMuscleAnalysis").join(TABLES[0]));
}

#[test]
fn setup_paths_resolve_against_the_setup_folder_from_elsewhere() {
    let Some((root, trial)) = trial_folder() else {
        return;
    };
    let results = trial.join("ResultsMuscleAnalysis");
    let elsewhere = root.path().join("elsewhere");
    // An absolute setup path.
    analyze(&elsewhere, &trial.join("Setup_MuscleAnalysis.xml"), &[]);
    assert_tables_in(&results);
    fs::remove_dir_all(&results).unwrap();
    // A relative one, from a sibling folder.
    analyze(
        &elsewhere,
        Path::new("../gait2354/Setup_MuscleAnalysis.xml"),
        &[],
    );
    assert_tables_in(&results);
    assert_eq!(
        fs::read_dir(&elsewhere).unwrap().count(),
        0,
        "nothing written in the working folder"
    );
}

#[test]
fn output_replaces_the_results_directory_relative_to_the_working_folder() {
    let Some((root, trial)) = trial_folder() else {
        return;
    };
    let elsewhere = root.path().join("elsewhere");
    analyze(
        &elsewhere,
        Path::new("../gait2354/Setup_MuscleAnalysis.xml"),
        &["--output", "mine/muscles"],
    );
    assert_tables_in(&elsewhere.join("mine/muscles"));
    assert!(!trial.join("ResultsMuscleAnalysis").exists());
}

#[test]
fn a_joint_reaction_setup_is_rejected_naming_the_analysis_found() {
    let dir = tempfile::tempdir().unwrap();
    let setup = dir.path().join("Setup_JointReaction.xml");
    fs::write(
        &setup,
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
    <AnalyzeTool name="walk">
        <model_file>subject01_simbody.osim</model_file>
        <AnalysisSet name="Analyses">
            <objects>
                <JointReaction name="JointReaction">
                    <joint_names>knee_r</joint_names>
                </JointReaction>
            </objects>
        </AnalysisSet>
        <coordinates_file>walk_ik.mot</coordinates_file>
    </AnalyzeTool>
</OpenSimDocument>
"#,
    )
    .unwrap();
    let o = borelli_in(
        dir.path(),
        &["muscle", "analyze", "--setup", "Setup_JointReaction.xml"],
    );
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("<JointReaction>"), "{e}");
    assert!(e.contains("MuscleAnalysis"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    // The fixture's own JointReaction setup is refused the same way.
    if let Some(fixture) =
        shared::shared_file("fixtures/opensim/gait2354/subject01_Setup_JointReaction.xml")
    {
        let o = borelli_in(
            dir.path(),
            &["muscle", "analyze", "--setup", fixture.to_str().unwrap()],
        );
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("<JointReaction>"), "{}", stderr(&o));
    }
}
