//! The `borelli` binary, run as a user runs it: exit codes, JSON contents, files written, and the
//! messages for bad input.

mod common;

use common::{borelli, borelli_in, json, stderr, stdout};

use std::path::Path;

use approx::assert_abs_diff_eq;

#[test]
fn fk_of_the_notesbook_snapshot_pose_gives_the_books_hand_tip() {
    let o = borelli(&[
        "fk",
        "notesbook-arm",
        "--set",
        "shoulder_flexion=-135",
        "--set",
        "elbow_flexion=90",
        "--set",
        "wrist_flexion=45",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let tip = &v["points"]["hand_tip"]["position_m"];
    assert_abs_diff_eq!(tip[0].as_f64().unwrap(), 0.085, epsilon = 5e-4);
    assert_abs_diff_eq!(tip[1].as_f64().unwrap(), -0.426, epsilon = 5e-4);
    assert_abs_diff_eq!(
        v["coordinates"]["elbow_flexion"]["value_deg"]
            .as_f64()
            .unwrap(),
        90.0
    );
    let biceps = &v["muscles"]["biceps"];
    assert_abs_diff_eq!(biceps["length_m"].as_f64().unwrap(), 0.320, epsilon = 5e-4);
    assert_abs_diff_eq!(biceps["angle_deg"].as_f64().unwrap(), 55.3, epsilon = 0.05);
    assert!(biceps["moment_arms_m"]["elbow_flexion"].as_f64().unwrap() > 0.0);
    assert!(
        v["muscles"]["triceps"]["moment_arms_m"]["elbow_flexion"]
            .as_f64()
            .unwrap()
            < 0.0
    );
    assert_abs_diff_eq!(
        v["bodies"]["hand"]["angle_deg"].as_f64().unwrap(),
        0.0,
        epsilon = 1e-9
    );
    let j = &v["jacobian"];
    assert_eq!(j["point"], "hand_tip");
    assert_eq!(j["rank"], 3);
    assert_eq!(j["singular"], false);
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0);
    assert_eq!(v["planar"], true);
}

#[test]
fn fk_defaults_unspecified_coordinates_and_warns_outside_the_range() {
    let o = borelli(&["fk", "--set", "elbow_flexion=170", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["coordinates"]["shoulder_flexion"]["set"], false);
    assert_eq!(v["coordinates"]["shoulder_flexion"]["value_deg"], 0.0);
    assert_eq!(v["coordinates"]["elbow_flexion"]["within_range"], false);
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].as_str().unwrap().contains("elbow_flexion"));
}

#[test]
fn fk_at_full_extension_of_the_two_link_arm_is_singular() {
    let o = borelli(&["fk", "two-link-arm", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["jacobian"]["point"], "tip");
    assert_eq!(v["jacobian"]["singular"], true);
}

#[test]
fn fk_rejects_an_unknown_coordinate_naming_it_and_the_valid_ones() {
    let o = borelli(&["fk", "notesbook-arm", "--set", "knee_flexion=10"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("knee_flexion"), "{e}");
    assert!(
        e.contains("elbow_flexion") && e.contains("wrist_flexion"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn fk_rejects_a_malformed_set_as_a_usage_error() {
    for bad in ["elbow_flexion", "elbow_flexion=ninety", "=90"] {
        let o = borelli(&["fk", "--set", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(stderr(&o).contains(bad), "{bad}: {}", stderr(&o));
    }
}

#[test]
fn an_unknown_model_is_named_and_the_built_ins_listed() {
    let o = borelli(&["model", "info", "notesbook-leg"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("notesbook-leg"), "{e}");
    for name in ["notesbook-arm", "notesbook-elbow", "two-link-arm"] {
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn model_info_lists_bodies_joints_coordinates_in_degrees() {
    let o = borelli(&["model", "info", "notesbook-arm", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["nq"], 3);
    assert_eq!(v["nv"], 3);
    assert_eq!(v["planar"], true);
    let bodies = v["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), 3);
    assert_abs_diff_eq!(bodies[1]["mass_kg"].as_f64().unwrap(), 1.696);
    assert_eq!(v["joints"][0]["type"], "revolute");
    let shoulder = &v["coordinates"][0];
    assert_eq!(shoulder["name"], "shoulder_flexion");
    assert_abs_diff_eq!(
        shoulder["range_deg"][0].as_f64().unwrap(),
        -140.0,
        epsilon = 1e-9
    );
    assert_eq!(v["muscles"].as_array().unwrap().len(), 2);
}

#[test]
fn model_info_female_arm_has_the_female_lengths() {
    let o = borelli(&[
        "model",
        "info",
        "notesbook-arm",
        "--subject",
        "female",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let tip = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "hand_tip")
        .unwrap();
    assert_abs_diff_eq!(tip["location_m"][0].as_f64().unwrap(), 0.091);
}

#[test]
fn examples_agree_with_the_book_and_exit_zero() {
    let o = borelli(&["examples", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["summary"]["differs"], 0);
    let fpk = v["examples"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "4.2-fpk-snapshot")
        .expect("the FPK snapshot is among the examples");
    let q = &fpk["quantities"][0];
    for key in ["name", "computed", "book", "unit", "status", "book_error"] {
        assert!(q.get(key).is_some(), "quantity lacks {key}: {q}");
    }
    let table = stdout(&borelli(&["examples", "4.2-fpk-snapshot"]));
    assert!(
        table.contains("male x_H") && table.contains("agree"),
        "{table}"
    );
}

#[test]
fn examples_select_by_section_and_reject_an_unknown_id() {
    let o = borelli(&["examples", "4.2", "--format", "csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("example,section,quantity,computed,book,unit,status"));
    let o = borelli(&["examples", "9.9-nothing"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("9.9-nothing") && e.contains("4.2-fpk-snapshot"),
        "{e}"
    );
}

fn assert_svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let start = text.trim_start();
    assert!(
        start.starts_with("<svg") || start.starts_with("<?xml"),
        "{} does not start as SVG",
        path.display()
    );
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{} is cut short",
        path.display()
    );
    text
}

#[test]
fn simulate_with_no_arguments_writes_the_notesbook_fpk_study() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli_in(dir.path(), &["simulate"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("borelli-output");
    for name in [
        "trajectory.csv",
        "coordinates.svg",
        "hand_path.svg",
        "muscle_lengths.svg",
        "muscle_angles.svg",
        "animation.svg",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
        assert!(stdout(&o).contains(name), "{name} not listed");
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "time_s",
        "shoulder_flexion_deg",
        "elbow_flexion_deg",
        "wrist_flexion_deg",
        "hand_tip_x_m",
        "hand_tip_y_m",
        "hand_tip_z_m",
        "biceps_length_m",
        "biceps_angle_deg",
        "triceps_length_m",
        "triceps_angle_deg",
    ] {
        assert!(header.contains(&col), "column {col} missing");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 60);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // §4.2.1: every joint from its minimum to its maximum over an artificial 0–3 s.
    assert_abs_diff_eq!(rows[0][col("shoulder_flexion_deg")], -140.0, epsilon = 1e-6);
    assert_abs_diff_eq!(rows[59][col("shoulder_flexion_deg")], 90.0, epsilon = 1e-6);
    assert_abs_diff_eq!(rows[59][col("elbow_flexion_deg")], 145.0, epsilon = 1e-6);
    assert_abs_diff_eq!(rows[0][col("wrist_flexion_deg")], -70.0, epsilon = 1e-6);
    assert_abs_diff_eq!(rows[59][col("time_s")], 3.0, epsilon = 1e-6);
    for name in ["coordinates.svg", "hand_path.svg", "muscle_lengths.svg"] {
        let svg = assert_svg(&out.join(name));
        assert!(
            svg.contains("time (s)") || svg.contains("x (m)"),
            "{name} has no axis label"
        );
    }
    let animation = assert_svg(&out.join("animation.svg"));
    assert!(animation.contains("<animate"));
    assert!(animation.contains("repeatCount=\"indefinite\""));
    assert!(animation.contains("t = 0.00 s") && animation.contains("t = 3.00 s"));
    // No temporary files are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn simulate_a_cycloidal_elbow_move_into_a_chosen_directory_lists_files_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("elbow");
    let o = borelli(&[
        "simulate",
        "notesbook-arm",
        "--subject",
        "female",
        "--trajectory",
        "cycloidal",
        "--move",
        "elbow_flexion=0..145",
        "--samples",
        "11",
        "--duration",
        "2",
        "--output",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let files = json(&o);
    let files = files.as_array().unwrap();
    assert_eq!(files.len(), 6);
    for f in files {
        assert!(Path::new(f["path"].as_str().unwrap()).is_file());
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12);
    // The shoulder stays at its default when only the elbow moves.
    let second: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(second[1].parse::<f64>().unwrap(), 0.0);
}

#[test]
fn simulate_rejects_an_unknown_coordinate_and_a_malformed_move() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli_in(dir.path(), &["simulate", "--move", "knee=0..90"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("knee"));
    assert!(!dir.path().join("borelli-output").exists());
    let o = borelli_in(dir.path(), &["simulate", "--move", "elbow_flexion=0-90"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("elbow_flexion=0-90"));
}

#[test]
fn every_command_has_help_with_an_example() {
    for args in [
        vec!["examples", "--help"],
        vec!["model", "info", "--help"],
        vec!["fk", "--help"],
        vec!["simulate", "--help"],
    ] {
        let o = borelli(&args);
        assert!(o.status.success());
        let help = stdout(&o);
        assert!(help.contains("borelli "), "{args:?}: no example");
        assert!(
            help.contains("--format") && help.contains("--quiet"),
            "{args:?}"
        );
    }
}

#[test]
fn which_muscles_flex_the_knee_is_one_command() {
    let o = borelli(&[
        "anatomy", "muscles", "--joint", "knee", "--action", "flexion", "--format", "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let ids: Vec<&str> = v[0]["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap())
        .collect();
    assert!(
        ids.contains(&"hamstrings") && ids.contains(&"gastrocnemius"),
        "{ids:?}"
    );
}

#[test]
fn the_normal_elbow_range_is_one_command() {
    let o = borelli(&["anatomy", "range-of-motion", "elbow", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let flexion = v
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["movement"] == "flexion")
        .unwrap();
    assert_eq!(flexion["excursion_deg"], 150.0);
}

#[test]
fn a_forearm_of_a_75_kg_1_78_m_male_is_one_command() {
    let o = borelli(&[
        "anthropometry",
        "--sex",
        "male",
        "--height",
        "1.78",
        "--mass",
        "75",
        "--segment",
        "forearm",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = &json(&o)["segments"][0];
    assert_abs_diff_eq!(s["mass_kg"].as_f64().unwrap(), 1.215, epsilon = 1e-9);
    let com = s["centre_of_mass_from_proximal_m"].as_f64().unwrap();
    assert!(com > 0.1 && com < 0.15, "{com}");
}

#[test]
fn anatomy_rejects_an_unknown_joint_listing_the_joints() {
    let o = borelli(&["anatomy", "joint", "kneee"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("kneee") && e.contains("knee,"), "{e}");
    let o = borelli(&[
        "anthropometry",
        "--sex",
        "male",
        "--height",
        "1.78",
        "--mass",
        "75",
        "--segment",
        "tail",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("tail"));
}

#[test]
fn the_whole_body_model_scales_to_the_subject_and_animates_in_two_views() {
    let o = borelli(&[
        "model",
        "info",
        "whole-body",
        "--sex",
        "female",
        "--height",
        "1.65",
        "--mass",
        "60",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_abs_diff_eq!(v["total_mass_kg"].as_f64().unwrap(), 60.0, epsilon = 1e-9);
    assert_eq!(v["planar"], false);
    let dir = tempfile::tempdir().unwrap();
    let o = borelli(&[
        "simulate",
        "whole-body",
        "--move",
        "knee_angle_r=0..90",
        "--samples",
        "5",
        "--output",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = assert_svg(&dir.path().join("animation.svg"));
    assert!(svg.contains("sagittal") && svg.contains("frontal"));
}

#[test]
fn a_model_file_round_trips_through_export_and_info() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("arm.toml");
    let o = borelli(&[
        "model",
        "export",
        "notesbook-arm",
        "--output",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = borelli(&[
        "fk",
        file.to_str().unwrap(),
        "--set",
        "shoulder_flexion=-135",
        "--set",
        "elbow_flexion=90",
        "--set",
        "wrist_flexion=45",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tip = &json(&o)["points"]["hand_tip"]["position_m"];
    assert_abs_diff_eq!(tip[0].as_f64().unwrap(), 0.085, epsilon = 5e-4);
    let o = borelli(&[
        "model",
        "mobility",
        file.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(json(&o)["mobility"], 3);
}

#[test]
fn ik_of_the_notesbook_pose_gives_both_branches_with_admissibility() {
    let o = borelli(&[
        "ik",
        "notesbook-arm",
        "--target",
        "hand_tip=0.085,-0.426",
        "--orientation",
        "hand=0",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["method"], "closed-form");
    let solutions = v["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 2);
    let down = solutions
        .iter()
        .find(|s| s["branch"] == "elbow down")
        .unwrap();
    assert_eq!(down["admissible"], true);
    assert_abs_diff_eq!(
        down["coordinates"]["shoulder_flexion_deg"]
            .as_f64()
            .unwrap(),
        -135.0,
        epsilon = 0.1
    );
    assert_abs_diff_eq!(
        down["coordinates"]["elbow_flexion_deg"].as_f64().unwrap(),
        90.0,
        epsilon = 0.1
    );
    assert!(down["position_residual_m"].as_f64().unwrap() < 1e-9);
    assert_eq!(down["singular"], false);
    let up = solutions
        .iter()
        .find(|s| s["branch"] == "elbow up")
        .unwrap();
    assert_eq!(up["admissible"], false);
    let violated: Vec<&str> = up["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["coordinate"].as_str().unwrap())
        .collect();
    assert!(violated.contains(&"elbow_flexion"), "{violated:?}");
}

/// An unreachable target exited 0 as if solved; it is reported in full and exits 1.
#[test]
fn ik_out_of_reach_is_reported_in_full_and_exits_1() {
    let o = borelli(&[
        "ik",
        "--target",
        "hand_tip=2,0",
        "--orientation",
        "hand=0",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no solution reaches the targets"));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["reachable"], false);
    assert!(v["unreachable_reason"].as_str().unwrap().contains("reach"));
    assert_eq!(v["solutions"].as_array().unwrap().len(), 0);
    // Numerically, the nearest pose is reported with its errors in metres.
    let o = borelli(&[
        "ik",
        "--target",
        "hand_tip=2,0",
        "--method",
        "numerical",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["solutions"][0];
    assert_ne!(s["status"], "reached");
    assert!(s["rms_error_m"].as_f64().unwrap() > 1.0);
    let o = borelli(&["ik", "--target", "hand_tip=2,0", "--method", "numerical"]);
    assert!(stdout(&o).contains("rms error (m)"), "{}", stdout(&o));
}

#[test]
fn ik_of_a_3d_model_is_numerical() {
    let o = borelli(&[
        "ik",
        "whole-body",
        "--target",
        "hand_tip_r=0.3,1.2,0.25",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["method"], "numerical");
    let s = &v["solutions"][0];
    assert_eq!(s["status"], "reached");
    assert!(s["coordinates"]["elbow_flex_r_deg"].is_number());
}

#[test]
fn ik_rejects_an_unknown_point_and_a_malformed_target() {
    let o = borelli(&["ik", "--target", "finger=0.1,0.2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("finger") && stderr(&o).contains("hand_tip"));
    let o = borelli(&["ik", "--target", "hand_tip=0.1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("hand_tip=0.1"));
}

#[test]
fn simulate_the_notesbook_ipk_trajectory_of_the_female_arm() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli(&[
        "simulate",
        "notesbook-arm",
        "--subject",
        "female",
        "--trajectory",
        "ipk",
        "--output",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    // §4.2.2: 48 steps over 0–2 s, the female elbow nearly straight at the end.
    assert_eq!(rows.len(), 49);
    let header: Vec<&str> = rows[0].split(',').collect();
    let last: Vec<f64> = rows[48].split(',').map(|c| c.parse().unwrap()).collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    assert_abs_diff_eq!(last[col("time_s")], 2.0, epsilon = 1e-9);
    assert_abs_diff_eq!(
        last[col("hand_tip_x_m")],
        0.085 + 47.0 * 0.010,
        epsilon = 1e-6
    );
    let elbow = last[col("elbow_flexion_deg")];
    assert!(elbow > 0.0 && elbow < 10.0, "{elbow}");
}

/// A bad model file's reason used to be printed twice (the message and its chained source).
#[test]
fn a_bad_model_file_is_explained_once() {
    let dir = std::env::temp_dir().join(format!("borelli-bad-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "name = \"x\"\n[[bodies]]\nname = \"a\"\nmass = -1\ninertia = [1, 1, 1]\n[[joints]]\nname = \"j\"\ntype = \"revolute\"\nparent = \"ground\"\nchild = \"a\"\naxis = [0, 0, 1]\n",
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args(["model", "info"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e.matches("mass -1 kg").count(), 1, "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
