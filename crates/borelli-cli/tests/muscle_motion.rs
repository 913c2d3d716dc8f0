//! `borelli muscle analyze` over a recorded motion: gait2354's muscles along OpenSim's reference
//! IK of the walk, by --motion with flags and by a hand-written AnalyzeTool setup, written as the
//! `.sto` tables OpenSim's MuscleAnalysis names.

mod common;

use std::path::{Path, PathBuf};

use borelli_io::opensim::{read_storage_file, Table};
use common::{borelli, json};

#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/gait2354/{relative}"))
}

/// `muscle analyze MODEL --motion IK --lowpass 6 --time-range 0.5 1.5` into `out`.
fn analyse_motion(model: &Path, motion: &Path, out: &Path) -> serde_json::Value {
    json(&borelli(&[
        "muscle",
        "analyze",
        model.to_str().unwrap(),
        "--motion",
        motion.to_str().unwrap(),
        "--lowpass",
        "6",
        "--time-range",
        "0.5",
        "1.5",
        "--output",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]))
}

fn sto(dir: &Path, name: &str) -> Table {
    read_storage_file(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn muscle_lengths_along_the_gait2354_walk_change_smoothly() {
    let (Some(model), Some(motion)) = (
        fixture("subject01_simbody.osim"),
        fixture("OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let v = analyse_motion(&model, &motion, dir.path());
    // The reference motion's 60 Hz stamps from 0.5 s to 1.5 s.
    assert_eq!(v["samples"], 61);
    let lengths = sto(dir.path(), "subject01_MuscleAnalysis_Length.sto");
    assert_eq!(lengths.labels().len(), 54, "every muscle of gait2354");
    assert!((lengths.times()[0] - 0.5).abs() < 1e-3);
    for (label, column) in lengths.labels().iter().zip(lengths.columns()) {
        let steps: Vec<f64> = column.windows(2).map(|w| w[1] - w[0]).collect();
        let biggest_step = steps.iter().fold(0.0f64, |m, s| m.max(s.abs()));
        let biggest_change = steps
            .windows(2)
            .fold(0.0f64, |m, s| m.max((s[1] - s[0]).abs()));
        // Walking moves a muscle by decimetres per second at most: under 1 cm per 1/60 s step
        // (the rectus femoris in swing: 8 mm), and from one step to the next by a few
        // millimetres at most (a 6 Hz filtered motion; 1.7 mm at worst).
        assert!(biggest_step < 1e-2, "{label}: step {biggest_step} m");
        assert!(
            biggest_change < 3e-3,
            "{label}: change of step {biggest_change} m"
        );
    }
    // Over a stride the knee flexes by about 60°: the rectus femoris and the hamstrings stretch
    // and shorten by centimetres.
    for muscle in ["rect_fem_r", "bifemsh_r", "vas_int_r"] {
        let column = lengths.column(muscle).unwrap();
        let (lo, hi) = column
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        assert!(hi - lo > 0.01, "{muscle}: {lo}..{hi} m");
    }
    let fibres = sto(dir.path(), "subject01_MuscleAnalysis_FiberLength.sto");
    let tendons = sto(dir.path(), "subject01_MuscleAnalysis_TendonLength.sto");
    let (l, f, t) = (
        lengths.column("vas_int_r").unwrap(),
        fibres.column("vas_int_r").unwrap(),
        tendons.column("vas_int_r").unwrap(),
    );
    for i in 0..l.len() {
        // Fibre and tendon lie along the path: l_MT = l_T + l_M cos α, with cos α ≤ 1.
        assert!(t[i] + f[i] >= l[i] - 1e-8 && t[i] < l[i]);
    }
    assert!(dir
        .path()
        .join("subject01_MuscleAnalysis_MomentArm_knee_angle_r.sto")
        .exists());
    assert!(dir
        .path()
        .join("subject01_MuscleAnalysis_Moment_knee_angle_r.sto")
        .exists());
    assert!(dir.path().join("muscle_analysis.csv").exists());
}

/// An AnalyzeTool setup `walk` in `dir`: three muscles about two coordinates, 0.5 s to 1.5 s,
/// coordinates filtered at 6 Hz, results in `dir/results`.
fn write_setup(dir: &Path, model: &Path, motion: &Path, compute_moments: bool) -> PathBuf {
    let setup = dir.join("Setup_Analyze.xml");
    std::fs::write(
        &setup,
        format!(
            r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
    <AnalyzeTool name="walk">
        <model_file>{}</model_file>
        <results_directory>results</results_directory>
        <initial_time>0.5</initial_time>
        <final_time>1.5</final_time>
        <AnalysisSet name="Analyses">
            <objects>
                <MuscleAnalysis name="MuscleAnalysis">
                    <on>true</on>
                    <muscle_list> rect_fem_r vas_int_r bifemlh_r </muscle_list>
                    <moment_arm_coordinate_list> knee_angle_r hip_flexion_r </moment_arm_coordinate_list>
                    <compute_moments>{}</compute_moments>
                </MuscleAnalysis>
            </objects>
        </AnalysisSet>
        <coordinates_file>{}</coordinates_file>
        <lowpass_cutoff_frequency_for_coordinates>6</lowpass_cutoff_frequency_for_coordinates>
    </AnalyzeTool>
</OpenSimDocument>
"#,
            model.display(),
            compute_moments,
            motion.display()
        ),
    )
    .unwrap();
    setup
}

#[test]
fn analyze_setup_writes_opensims_named_tables_with_the_moment_arms_of_motion_flags() {
    let (Some(model), Some(motion)) = (
        fixture("subject01_simbody.osim"),
        fixture("OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let setup = write_setup(dir.path(), &model, &motion, true);
    let v = json(&borelli(&[
        "muscle",
        "analyze",
        "--setup",
        setup.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(v["samples"], 61);
    let results = dir.path().join("results");
    for store in [
        "Length",
        "FiberLength",
        "TendonLength",
        "MomentArm_knee_angle_r",
        "MomentArm_hip_flexion_r",
        "Moment_knee_angle_r",
        "Moment_hip_flexion_r",
    ] {
        let table = sto(&results, &format!("walk_MuscleAnalysis_{store}.sto"));
        assert_eq!(
            table.labels(),
            ["rect_fem_r", "vas_int_r", "bifemlh_r"],
            "{store}"
        );
        assert_eq!(table.name(), store);
    }
    assert!(!results
        .join("walk_MuscleAnalysis_MomentArm_ankle_angle_r.sto")
        .exists());

    let flags = dir.path().join("flags");
    analyse_motion(&model, &motion, &flags);
    for coordinate in ["knee_angle_r", "hip_flexion_r"] {
        let from_setup = sto(
            &results,
            &format!("walk_MuscleAnalysis_MomentArm_{coordinate}.sto"),
        );
        let from_flags = sto(
            &flags,
            &format!("subject01_MuscleAnalysis_MomentArm_{coordinate}.sto"),
        );
        assert_eq!(from_setup.times(), from_flags.times());
        for muscle in from_setup.labels() {
            assert_eq!(
                from_setup.column(muscle),
                from_flags.column(muscle),
                "{muscle} about {coordinate}"
            );
        }
    }
    // The rectus femoris crosses hip and knee; the vastus intermedius only the knee.
    let hip = sto(&results, "walk_MuscleAnalysis_MomentArm_hip_flexion_r.sto");
    assert!(hip.column("vas_int_r").unwrap().iter().all(|r| *r == 0.0));
    assert!(hip
        .column("rect_fem_r")
        .unwrap()
        .iter()
        .all(|r| r.abs() > 0.01));
}

#[test]
fn motion_flags_name_what_is_wrong() {
    let (Some(model), Some(motion)) = (
        fixture("subject01_simbody.osim"),
        fixture("OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let run = |extra: &[&str]| {
        let mut args = vec!["muscle", "analyze", model.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = borelli(&args);
        assert_eq!(o.status.code(), Some(1), "{extra:?}");
        common::stderr(&o)
    };
    let motion = motion.to_str().unwrap();
    let reversed = run(&["--motion", motion, "--time-range", "1.5", "0.5"]);
    assert!(reversed.contains("--time-range 1.5 0.5"), "{reversed}");
    // Any model takes a motion, but only a motion of its own coordinates.
    let other_model = borelli(&["muscle", "analyze", "notesbook-elbow", "--motion", motion]);
    let e = common::stderr(&other_model);
    assert!(
        e.contains("no column names a coordinate of model 'notesbook-elbow"),
        "{e}"
    );
    let missing = run(&["--motion", "no-such-walk.mot"]);
    assert!(missing.contains("no-such-walk.mot"), "{missing}");
}

#[test]
fn analyze_setup_without_compute_moments_writes_no_moment_arms_as_opensim_4() {
    let (Some(model), Some(motion)) = (
        fixture("subject01_simbody.osim"),
        fixture("OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let setup = write_setup(dir.path(), &model, &motion, false);
    json(&borelli(&[
        "muscle",
        "analyze",
        "--setup",
        setup.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let results = dir.path().join("results");
    assert!(results.join("walk_MuscleAnalysis_Length.sto").exists());
    let moment_tables = std::fs::read_dir(&results)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().contains("Moment")
        })
        .count();
    assert_eq!(moment_tables, 0);
}
