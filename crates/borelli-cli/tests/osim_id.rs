//! `borelli id` on a measured trial: OpenSim's gait2354 walking trial from
//! `shared/fixtures/opensim/gait2354`, by its InverseDynamicsTool setup and by flags.

mod common;

use common::borelli;

use std::path::PathBuf;

use borelli_io::opensim::read_storage_file;
use serde_json::Value;

#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

fn gait(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/gait2354/{relative}"))
}

#[test]
fn id_setup_and_id_flags_write_the_same_opensim_sto() {
    let (Some(setup), Some(motion), Some(model), Some(grf)) = (
        gait("subject01_Setup_InverseDynamics.xml"),
        gait("OutputReference/subject01_walk1_ik.mot"),
        gait("subject01_simbody.osim"),
        gait("subject01_walk1_grf.xml"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let by_setup = dir.path().join("setup/id.sto");
    let by_flags = dir.path().join("flags.sto");
    let o = borelli(&[
        "id",
        "--setup",
        setup.to_str().unwrap(),
        "--coordinates",
        motion.to_str().unwrap(),
        "--output",
        by_setup.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["frame_count"], 73);
    assert!(
        v["peaks"]["ankle_angle_r_moment"]["max_abs"]
            .as_f64()
            .unwrap()
            > 100.0
    );

    let o = borelli(&[
        "id",
        model.to_str().unwrap(),
        "--coordinates",
        motion.to_str().unwrap(),
        "--external-loads",
        grf.to_str().unwrap(),
        "--lowpass",
        "6",
        "--output",
        by_flags.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("ms per frame") && stdout.contains("pelvis_ty_force"));

    let (a, b) = (
        read_storage_file(&by_setup).unwrap(),
        read_storage_file(&by_flags).unwrap(),
    );
    assert_eq!(a.labels(), b.labels());
    assert_eq!(a.row_count(), b.row_count());
    for (x, y) in a.columns().iter().zip(b.columns()) {
        for (p, q) in x.iter().zip(y) {
            assert!((p - q).abs() < 1e-6, "{p} vs {q}");
        }
    }
}

#[test]
fn id_trial_refuses_a_motion_of_another_model_and_state_flags() {
    let Some(motion) = gait("OutputReference/subject01_walk1_ik.mot") else {
        return;
    };
    let motion = motion.to_str().unwrap();
    let o = borelli(&["id", "notesbook-elbow", "--coordinates", motion]);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("no column names a coordinate") && stderr.contains("elbow_flexion"),
        "{stderr}"
    );
    let o = borelli(&["id", "--coordinates", motion, "--set", "elbow_flexion=30"]);
    assert_eq!(o.status.code(), Some(2), "clap rejects the combination");
}

/// A setup that keeps the muscles (its `forces_to_exclude` names none of them) gets a note that
/// Borelli applies no muscle force, though the muscles are left unread; the fixture's setup,
/// which excludes them, gets none.
#[test]
fn a_setup_that_keeps_the_muscles_is_told_they_are_not_applied() {
    let (Some(setup), Some(motion)) = (
        gait("subject01_Setup_InverseDynamics.xml"),
        gait("OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let folder = setup.parent().unwrap();
    let text = std::fs::read_to_string(&setup).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let absolute = |name: &str| folder.join(name).display().to_string();
    let kept = text
        .replace(
            "<forces_to_exclude> Muscles </forces_to_exclude>",
            "<forces_to_exclude />",
        )
        .replace(
            " subject01_simbody.osim ",
            &absolute("subject01_simbody.osim"),
        )
        .replace(
            " subject01_walk1_grf.xml ",
            &absolute("subject01_walk1_grf.xml"),
        );
    assert!(kept.contains("<forces_to_exclude />"));
    let kept_setup = dir.path().join("setup.xml");
    std::fs::write(&kept_setup, kept).unwrap();
    let run = |setup: &std::path::Path| {
        let output = dir.path().join("id.sto");
        let o = borelli(&[
            "id",
            "--setup",
            setup.to_str().unwrap(),
            "--coordinates",
            motion.to_str().unwrap(),
            "--output",
            output.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stderr).unwrap()
    };
    let note = "the setup keeps the muscles";
    assert!(run(&kept_setup).contains(note));
    assert!(!run(&setup).contains(note));
}
