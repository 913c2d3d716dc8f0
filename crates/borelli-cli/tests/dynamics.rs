//! `borelli id` and `borelli fd` run as a user runs them: the NotesBook §6.2 biceps-only snapshot,
//! inverse dynamics along a motion, forward simulations and their files, and bad input.

mod common;

use common::{borelli_in, json, stderr};

use std::path::Path;

use approx::assert_abs_diff_eq;
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn fails_with(dir: &Path, args: &[&str], words: &str) {
    let o = borelli_in(dir, args);
    assert!(!o.status.success(), "{args:?} should fail");
    assert!(
        stderr(&o).contains(words),
        "{args:?}: stderr does not say '{words}':\n{}",
        stderr(&o)
    );
}

/// The §6.2 biceps-only snapshot of the elbow at `deg`, 361.5 deg/s, `accel` deg/s².
fn snapshot(deg: &str, accel: &str, subject: &str) -> Value {
    let set = format!("elbow_flexion={deg}");
    let acceleration = format!("elbow_flexion={accel}");
    let tmp = tempfile::tempdir().unwrap();
    json(&borelli_in(
        tmp.path(),
        &[
            "id",
            "notesbook-elbow",
            "--subject",
            subject,
            "--set",
            &set,
            "--speed",
            "elbow_flexion=361.5",
            "--acceleration",
            &acceleration,
            "--load",
            "hand_tip=0,-22.24",
            "--method",
            "single",
            "--muscle",
            "biceps",
            "--format",
            "json",
        ],
    ))
}

/// At the printed state (θ₂ = 31°, ω₂ = 6.31 rad/s, α₂ = 55.71 rad/s²) the library gives
/// t_B = 657.9 N and F_E = (630.2, 109.0) N, 0.1 % under the book's 658.5 N and (630.8, 109.0) N:
/// the book's snapshot is sample 19 of its 60, where θ₂ = 30.97° (printed rounded to 31°).
#[test]
fn biceps_only_snapshot_at_the_printed_state() {
    let v = snapshot("31", "3192", "male");
    assert_abs_diff_eq!(f(&v["tensions_n"]["biceps"]), 657.9, epsilon = 0.1);
    assert_abs_diff_eq!(f(&v["tensions_n"]["triceps"]), 0.0, epsilon = 1e-9);
    let fe = &v["reactions"]["elbow"]["force_n"];
    assert_abs_diff_eq!(f(&fe[0]), 630.2, epsilon = 0.1);
    assert_abs_diff_eq!(f(&fe[1]), 109.0, epsilon = 0.1);
    // The elbow torque an actuator would supply: I_EZ α + r₂₃ₓ W₂₃ + r_Lx W_L.
    assert_abs_diff_eq!(f(&v["torques"]["elbow_flexion"]), 16.77, epsilon = 0.01);
    assert_eq!(v["physical"], Value::Bool(true));
    // Every joint has its reaction; the locked ones carry their coordinates' torques.
    for j in ["shoulder", "elbow", "wrist"] {
        assert!(v["reactions"][j]["moment_nm"].is_array(), "{j}");
        assert!(v["joint_wrenches"][j]["force_n"].is_array(), "{j}");
    }
}

/// NotesBook §6.2 snapshot, male and female, at the book's own sample: θ₂ = 30.97°, α₂ = 3192.3
/// deg/s². The male values to their last printed digit; the female ones 0.02 % off (t_B 429.17 N
/// for 429.1 N, F_Ex 418.64 N for 418.5 N).
#[test]
fn biceps_only_snapshot_reproduces_the_notesbook_at_its_sample() {
    for (subject, tension, fx, fy, tolerance) in [
        ("male", 658.5, 630.8, 109.0, 0.05),
        ("female", 429.1, 418.5, 70.6, 0.15),
    ] {
        let v = snapshot("30.9746", "3192.3", subject);
        assert_abs_diff_eq!(f(&v["tensions_n"]["biceps"]), tension, epsilon = tolerance);
        let fe = &v["reactions"]["elbow"]["force_n"];
        assert_abs_diff_eq!(f(&fe[0]), fx, epsilon = tolerance);
        assert_abs_diff_eq!(f(&fe[1]), fy, epsilon = 0.05);
    }
}

#[test]
fn joint_torques_without_a_method_match_statics_at_rest() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "notesbook-elbow",
        "--set",
        "elbow_flexion=30",
        "--load",
        "hand_tip=0,-22.24",
        "--format",
        "json",
    ];
    let mut id = vec!["id"];
    id.extend_from_slice(&args);
    let mut statics = vec!["statics"];
    statics.extend_from_slice(&args);
    let d = json(&borelli_in(tmp.path(), &id));
    let s = json(&borelli_in(tmp.path(), &statics));
    assert_abs_diff_eq!(
        f(&d["torques"]["elbow_flexion"]),
        f(&s["joints"]["elbow"]["torques"]["elbow_flexion"]),
        epsilon = 1e-9
    );
    assert!(d.get("tensions_n").is_none());
    assert!(d["reactions"]["elbow"]["force_n"].is_array());
}

#[test]
fn inverse_dynamics_along_a_motion_writes_the_table_and_plots() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "id",
            "--trajectory",
            "cycloidal:elbow_flexion=10..145:0.5s",
            "--load",
            "hand_tip=0,-22.24",
            "--method",
            "pretension",
            "--antagonist-tension",
            "80",
            "--samples",
            "61",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    assert_eq!(v["samples"], 61);
    for file in ["id.csv", "torques.svg", "tensions.svg", "reactions.svg"] {
        let path = tmp.path().join("out").join(file);
        assert!(path.exists(), "{file} written");
    }
    let csv = std::fs::read_to_string(tmp.path().join("out/id.csv")).unwrap();
    assert_eq!(csv.lines().count(), 62);
    let header = csv.lines().next().unwrap();
    for column in [
        "elbow_flexion_deg",
        "elbow_flexion_speed_deg_s",
        "elbow_flexion_torque_nm",
        "biceps_tension_n",
        "elbow_reaction_fx_n",
    ] {
        assert!(header.contains(column), "{column} in {header}");
    }
    // Pre-tension keeps both muscles at or above 80 N throughout.
    let tensions = &v["series"]["tensions_n"];
    for m in ["biceps", "triceps"] {
        for t in tensions[m].as_array().unwrap() {
            assert!(f(t) >= 80.0 - 1e-6, "{m}: {t}");
        }
    }
}

#[test]
fn id_rejects_bad_input_with_a_message() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    fails_with(
        dir,
        &["id", "--speed", "elbow=3"],
        "no coordinate named 'elbow'",
    );
    fails_with(dir, &["id", "--method", "single"], "--muscle NAME");
    fails_with(dir, &["id", "--muscle", "biceps"], "--method single only");
    fails_with(
        dir,
        &["id", "--method", "single", "--muscle", "deltoid"],
        "no muscle named 'deltoid'",
    );
    fails_with(dir, &["id", "--load", "hand_tip=1"], "POINT=FX,FY");
    fails_with(dir, &["id", "--load", "nose=0,1"], "nose");
    fails_with(
        dir,
        &[
            "id",
            "--trajectory",
            "cycloidal:elbow_flexion=10..145:0.5s",
            "--set",
            "elbow_flexion=3",
        ],
        "one state",
    );
    fails_with(dir, &["id", "--samples", "10"], "--trajectory");
    fails_with(
        dir,
        &["id", "--acceleration", "elbow_flexion=x"],
        "finite number",
    );
}

#[test]
fn forward_dynamics_of_the_falling_forearm_conserves_energy_and_stops_at_the_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "fd",
            "--duration",
            "1",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    for file in ["fd.csv", "coordinates.svg", "energy.svg", "animation.svg"] {
        assert!(tmp.path().join("out").join(file).exists(), "{file} written");
    }
    let drift = f(&v["energy_drift"]["relative_per_second"]);
    assert!(drift.abs() < 1e-6, "{drift}");
    let elbow = v["series"]["coordinates"]["elbow_flexion_deg"]
        .as_array()
        .unwrap();
    assert_abs_diff_eq!(f(&elbow[0]), 10.0, epsilon = 1e-12);
    let last = f(elbow.last().unwrap());
    assert!(last < 0.0 && last > -0.5, "settles just past 0°: {last}");
    let csv = std::fs::read_to_string(tmp.path().join("out/fd.csv")).unwrap();
    assert_eq!(csv.lines().count(), 102);
    assert!(csv.lines().next().unwrap().contains("total_energy_j"));
}

#[test]
fn forward_dynamics_with_rk4_and_a_tension_prints_the_drift() {
    let tmp = tempfile::tempdir().unwrap();
    let o = borelli_in(
        tmp.path(),
        &[
            "fd",
            "--set",
            "elbow_flexion=60",
            "--tension",
            "biceps=150",
            "--integrator",
            "rk4",
            "--step",
            "0.0005",
            "--duration",
            "0.3",
            "--output",
            "out",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("energy drift"), "{table}");
    assert!(table.contains("rk4, step 0.0005 s"), "{table}");
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "fd",
            "--set",
            "elbow_flexion=60",
            "--tension",
            "biceps=150",
            "--duration",
            "0.3",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    // The biceps does positive work lifting the forearm.
    let work = v["series"]["applied_work_j"].as_array().unwrap();
    assert!(f(work.last().unwrap()) > 0.0);
    let elbow = v["series"]["coordinates"]["elbow_flexion_deg"]
        .as_array()
        .unwrap();
    assert!(f(elbow.last().unwrap()) > 60.0);
}

#[test]
fn fd_rejects_bad_input_with_a_message() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    fails_with(
        dir,
        &["fd", "--tension", "deltoid=10"],
        "no muscle named 'deltoid'",
    );
    fails_with(dir, &["fd", "--tension", "biceps=-10"], "can only pull");
    fails_with(
        dir,
        &["fd", "--torque", "knee=1"],
        "no coordinate named 'knee'",
    );
    fails_with(dir, &["fd", "--duration", "0"], "positive number");
    fails_with(dir, &["fd", "--integrator", "euler"], "euler");
    fails_with(
        dir,
        &["fd", "--duration", "100", "--interval", "0.0001"],
        "samples",
    );
    fails_with(dir, &["fd", "no-such-model"], "unknown model");
}

#[test]
fn fd_reports_peak_point_accelerations_against_the_tolerance_table() {
    let dir = std::env::temp_dir().join(format!("borelli-fd-peaks-{}", std::process::id()));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args([
            "fd",
            "notesbook-elbow",
            "--duration",
            "0.2",
            "--format",
            "json",
            "--output",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let peaks = v["peak_accelerations"]
        .as_array()
        .expect("peak_accelerations");
    let tip = peaks
        .iter()
        .find(|p| p["point"] == "hand_tip")
        .expect("hand_tip peak");
    assert!(tip["peak_g"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Inverse dynamics along a motion writes into borelli-output/id, names the files a rerun
/// replaces, reports the role switch of the pre-tension method as an event, and its `--format
/// csv` is one table at full precision.
#[test]
fn id_along_a_motion_writes_into_its_own_folder_and_reports_events() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "id",
        "--trajectory",
        "cycloidal:elbow_flexion=10..145:0.5s",
        "--samples",
        "21",
        "--load",
        "hand_tip=0,-22.24",
        "--method",
        "pretension",
        "--antagonist-tension",
        "80",
    ];
    let first = borelli_in(tmp.path(), &args);
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(tmp.path().join("borelli-output/id/id.csv").is_file());
    let second = borelli_in(tmp.path(), &args);
    assert!(stderr(&second).contains("replaced"), "{}", stderr(&second));
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let v = json(&borelli_in(tmp.path(), &with_json));
    assert_eq!(v["events"][0]["kind"], "role_switch");
    let mut with_csv = args.to_vec();
    with_csv.extend(["--format", "csv"]);
    let o = borelli_in(tmp.path(), &with_csv);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(text.lines().count(), 22, "a header and one row per sample");
    assert!(!text.contains('#'), "one table, no titles");
}
