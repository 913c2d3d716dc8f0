//! `borelli statics` run as a user runs it: the NotesBook §5.2 elbow snapshots and motion, the files
//! written, and the messages for bad input.

mod common;

use common::{borelli, borelli_in, json, stderr};

use approx::assert_abs_diff_eq;
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// The §5.2 snapshot: the elbow at `deg` with 22.24 N at the hand tip, by `method`.
fn elbow(deg: &str, method: &[&str]) -> Value {
    let set = format!("elbow_flexion={deg}");
    let mut args = vec![
        "statics",
        "notesbook-elbow",
        "--set",
        &set,
        "--load",
        "hand_tip=0,-22.24",
        "--format",
        "json",
        "--method",
    ];
    args.extend_from_slice(method);
    json(&borelli(&args))
}

#[test]
fn biceps_only_at_30_degrees_reproduces_the_notesbook_snapshot() {
    let v = elbow("30", &["single", "--muscle", "biceps"]);
    let biceps = &v["muscles"]["biceps"];
    assert_abs_diff_eq!(f(&biceps["tension_n"]), 445.3, epsilon = 0.05);
    assert_abs_diff_eq!(f(&biceps["angle_deg"]), -175.5, epsilon = 0.05);
    assert_eq!(biceps["pushes"], false);
    assert!(f(&biceps["capacity_n"]) > 0.0);
    assert_eq!(v["muscles"]["triceps"]["tension_n"], 0.0);
    let force = &v["reactions"]["elbow"]["force_n"];
    assert_abs_diff_eq!(f(&force[0]), 443.9, epsilon = 0.05);
    assert_abs_diff_eq!(f(&force[1]), 79.6, epsilon = 0.05);
    assert_eq!(v["reactions"]["elbow"]["analysed"], true);
    assert!(v["sign_convention"]
        .as_str()
        .unwrap()
        .contains("on the child segment from the parent"));
    assert!(f(&v["residual"]) < 1e-9);
    assert_eq!(v["issues"].as_array().unwrap().len(), 0);
}

#[test]
fn pinv_at_30_degrees_reproduces_the_notesbook_and_flags_the_pushing_triceps() {
    let v = elbow("30", &["pinv"]);
    assert_abs_diff_eq!(
        f(&v["muscles"]["biceps"]["tension_n"]),
        289.1,
        epsilon = 0.05
    );
    let triceps = &v["muscles"]["triceps"];
    assert_abs_diff_eq!(f(&triceps["tension_n"]), -248.0, epsilon = 0.05);
    assert_eq!(triceps["pushes"], true);
    assert!(triceps["flags"][0]
        .as_str()
        .unwrap()
        .contains("physically impossible"));
    let force = &v["reactions"]["elbow"]["force_n"];
    assert_abs_diff_eq!(f(&force[0]), 40.5, epsilon = 0.05);
    assert_abs_diff_eq!(f(&force[1]), 79.6, epsilon = 0.05);
    assert_eq!(v["physical"], false);
    assert_eq!(v["issues"][0]["kind"], "negative_tension");
}

#[test]
fn triceps_only_at_100_degrees_reproduces_the_notesbook_snapshot() {
    let v = elbow("100", &["single", "--muscle", "triceps"]);
    assert_abs_diff_eq!(
        f(&v["muscles"]["triceps"]["tension_n"]),
        79.6,
        epsilon = 0.05
    );
    let force = &v["reactions"]["elbow"]["force_n"];
    assert_abs_diff_eq!(f(&force[0]), 79.3, epsilon = 0.05);
    assert_abs_diff_eq!(f(&force[1]), 37.7, epsilon = 0.05);
}

#[test]
fn pretension_keeps_the_antagonist_at_its_pretension() {
    let v = elbow("100", &["pretension", "--antagonist-tension", "80"]);
    assert_abs_diff_eq!(
        f(&v["muscles"]["biceps"]["tension_n"]),
        80.0,
        epsilon = 1e-6
    );
    assert_eq!(v["muscles"]["biceps"]["role"], "antagonist");
    assert_eq!(v["muscles"]["triceps"]["role"], "agonist");
    assert!(f(&v["muscles"]["triceps"]["tension_n"]) > 80.0);
    assert_eq!(v["physical"], true);
}

#[test]
fn the_straight_elbow_is_reported_singular_with_the_vanishing_moment_arm() {
    let v = elbow("0", &["single", "--muscle", "biceps"]);
    let issues = v["issues"].as_array().unwrap();
    let singular = issues
        .iter()
        .find(|i| i["kind"] == "singular")
        .expect("a singular issue");
    let text = singular["message"].as_str().unwrap();
    assert!(text.contains("moment arm of biceps vanishes"), "{text}");
    assert!(text.contains("elbow_flexion = 0.0°"), "{text}");
    let unmet = issues
        .iter()
        .find(|i| i["kind"] == "unmet_equation")
        .expect("an unmet equation");
    assert!(unmet["message"].as_str().unwrap().contains("elbow Mz"));
}

#[test]
fn without_a_method_statics_prints_joint_torques_and_their_sign_convention() {
    let o = borelli(&[
        "statics",
        "--set",
        "elbow_flexion=100",
        "--load",
        "hand_tip=0,-22.24",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["method"]["name"], "torques");
    // The forearm-and-hand weight and the load past the vertical pull into flexion: the elbow must extend.
    let tau = f(&v["joints"]["elbow"]["torques"]["elbow_flexion"]);
    assert!(tau < 0.0, "{tau}");
    assert!(v["sign_convention"]["torques"]
        .as_str()
        .unwrap()
        .contains("positive in the coordinate's direction"));
    let table = borelli(&["statics", "--set", "elbow_flexion=100"]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("joint torques") && text.contains("elbow_flexion"));
}

#[test]
fn biceps_only_motion_writes_the_files_and_reports_the_push_past_90_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        dir.path(),
        &[
            "statics",
            "notesbook-elbow",
            "--trajectory",
            "cycloidal:elbow_flexion=10..145:10s",
            "--samples",
            "51",
            "--load",
            "hand_tip=0,-22.24",
            "--method",
            "single",
            "--muscle",
            "biceps",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    let out = dir.path().join("out");
    for file in [
        "statics.csv",
        "tensions.svg",
        "tensions_vs_angle.svg",
        "reactions.svg",
    ] {
        assert!(out.join(file).is_file(), "{file} is missing");
    }
    let csv = std::fs::read_to_string(out.join("statics.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for column in [
        "time_s",
        "elbow_flexion_deg",
        "biceps_tension_n",
        "triceps_tension_n",
        "elbow_reaction_fx_n",
        "elbow_reaction_fy_n",
    ] {
        assert!(
            header.split(',').any(|h| h == column),
            "{column} in {header}"
        );
    }
    assert_eq!(csv.lines().count(), 52);
    assert!(std::fs::read_to_string(out.join("tensions.svg"))
        .unwrap()
        .starts_with("<svg"));
    let events = v["events"].as_array().unwrap();
    let push = events
        .iter()
        .find(|e| e["kind"] == "negative_tension" && e["muscle"] == "biceps")
        .expect("the biceps pushes");
    // NotesBook §5.2: past θ₂ = 90°, at about t = 5.5 s, the biceps would have to push.
    assert_abs_diff_eq!(
        f(&push["start_coordinates"]["elbow_flexion_deg"]),
        90.0,
        epsilon = 0.05
    );
    assert_abs_diff_eq!(f(&push["start_time_s"]), 5.5, epsilon = 0.05);
    assert!(push["end_time_s"].is_null());
    assert_eq!(v["samples"], 51);
    assert_eq!(
        v["series"]["tensions_n"]["biceps"]
            .as_array()
            .unwrap()
            .len(),
        51
    );
    assert_eq!(v["files"].as_array().unwrap().len(), 4);
}

#[test]
fn the_notesbook_elbow_study_switches_roles_once_with_every_tension_at_least_the_pretension() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        dir.path(),
        &["statics", "--study", "notesbook-elbow", "--format", "json"],
    ));
    assert_eq!(v["method"]["name"], "pretension");
    assert_eq!(v["method"]["antagonist_tension_n"], 80.0);
    let switches: Vec<&Value> = v["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "role_switch")
        .collect();
    assert_eq!(switches.len(), 1);
    assert_eq!(switches[0]["agonists_before"][0], "biceps");
    assert_eq!(switches[0]["agonists_after"][0], "triceps");
    for m in ["biceps", "triceps"] {
        assert!(f(&v["peaks"][format!("{m} tension")]["min"]) >= 80.0 - 1e-6);
    }
    assert!(dir
        .path()
        .join("borelli-output/statics/statics.csv")
        .is_file());
}

#[test]
fn bad_input_fails_with_a_message_naming_the_bad_value() {
    let cases: [(&[&str], &str); 5] = [
        (&["--method", "single", "--muscle", "deltoid"], "deltoid"),
        (
            &["--load", "wrist_tip=0,-10", "--method", "pinv"],
            "wrist_tip",
        ),
        (&["--load", "hand_tip=0"], "hand_tip=0"),
        (&["--load", "hand_tip=0,heavy"], "heavy"),
        (&["--method", "single"], "--muscle"),
    ];
    for (args, named) in cases {
        let mut all = vec!["statics"];
        all.extend_from_slice(args);
        let o = borelli(&all);
        assert!(!o.status.success(), "{args:?} succeeded");
        let e = stderr(&o);
        assert!(e.contains(named), "{args:?}: {e}");
    }
    let o = borelli(&["statics", "--method", "single"]);
    assert!(stderr(&o).contains("biceps, triceps"));
    let o = borelli(&[
        "statics",
        "--trajectory",
        "cycloidal:elbow_flex=10..145:10s",
        "--method",
        "pinv",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("elbow_flex"));
}

#[test]
fn nnls_and_static_optimization_keep_tensions_non_negative_on_the_elbow() {
    // At 30° the load needs flexion: both methods leave the triceps slack and the biceps alone holds it.
    for method in [
        &["nnls"][..],
        &["static-opt"][..],
        &["static-opt", "--exponent", "3"][..],
    ] {
        let v = elbow("30", method);
        assert_abs_diff_eq!(
            f(&v["muscles"]["biceps"]["tension_n"]),
            445.3,
            epsilon = 0.05
        );
        assert_abs_diff_eq!(
            f(&v["muscles"]["triceps"]["tension_n"]),
            0.0,
            epsilon = 1e-6
        );
        assert!(f(&v["residual"]) < 1e-6);
    }
}

#[test]
fn static_optimization_beyond_capacity_names_the_unmet_joint_equation() {
    let o = borelli(&[
        "statics",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=30",
        "--load",
        "hand_tip=0,-900",
        "--method",
        "static-opt",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("elbow Mz") && e.contains("cannot be met"), "{e}");
}

#[test]
fn segment_axes_loads_turn_with_the_segment_and_couples_add_to_the_joint_torque() {
    // Forearm vertical (90°): 10 N along the forearm's −Y points anterior (+X) in ground, at the hand
    // tip L₂ + L₃ = 0.392 m above the elbow; a 1.5 N·m couple opposes its moment.
    let v = json(&borelli(&[
        "statics",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=90",
        "--local-load",
        "hand_tip=0,-10",
        "--couple",
        "hand_tip=1.5",
        "--method",
        "torques",
        "--format",
        "json",
    ]));
    let text = v.to_string();
    assert!(text.contains("segment"), "{text}");
    let elbow_torque = v["joints"]["elbow"]["torques"]["elbow_flexion"].as_f64();
    let reaction_x = v["joints"]["elbow"]["reaction"]["force_n"][0].as_f64();
    if let (Some(t), Some(fx)) = (elbow_torque, reaction_x) {
        assert_abs_diff_eq!(t, 10.0 * 0.392 - 1.5, epsilon = 1e-9);
        assert_abs_diff_eq!(fx, -10.0, epsilon = 1e-9);
    } else {
        panic!("torque or reaction missing in {text}");
    }
}

/// A motion's files go to borelli-output/statics, apart from the other commands' files; a rerun
/// says which files it replaced, and the CSV keeps every digit.
#[test]
fn a_motion_writes_into_its_own_folder_and_a_rerun_names_the_files_it_replaces() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "statics",
        "--trajectory",
        "cycloidal:elbow_flexion=10..145:1s",
        "--samples",
        "5",
        "--load",
        "hand_tip=0,-22.24",
        "--method",
        "pinv",
    ];
    let first = borelli_in(dir.path(), &args);
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(!stderr(&first).contains("replaced"), "{}", stderr(&first));
    let csv =
        std::fs::read_to_string(dir.path().join("borelli-output/statics/statics.csv")).unwrap();
    let last = csv.lines().last().unwrap();
    // Full precision: more than the six decimals of a rounded table.
    assert!(
        last.split(',')
            .any(|c| c.split('.').nth(1).is_some_and(|d| d.len() > 6)),
        "{last}"
    );
    let second = borelli_in(dir.path(), &args);
    assert!(
        stderr(&second).contains("replaced 4 earlier files"),
        "{}",
        stderr(&second)
    );
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json", "--quiet"]);
    let v = json(&borelli_in(dir.path(), &with_json));
    assert_eq!(v["files"][0]["replaced"], true);
    assert_eq!(v["series"]["time_s"].as_array().unwrap().len(), 5);
}
