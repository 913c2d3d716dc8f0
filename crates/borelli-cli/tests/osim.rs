//! `borelli` on OpenSim models (`.osim`) from `shared/fixtures/opensim`, read in place (skipped
//! with a notice when absent; `BORELLI_REQUIRE_FIXTURES=1` makes that a failure).

use std::process::Command;

use serde_json::Value;

#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

#[test]
fn model_info_of_arm26_lists_its_coordinates_and_the_surfaces_its_muscles_wrap_over() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let path = path.display().to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args(["model", "info", &path, "--format", "json"])
        .output()
        .expect("the borelli binary runs");
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = v["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["r_shoulder_elev", "r_elbow_flex"]);
    assert_eq!(v["muscles"].as_array().unwrap().len(), 6);
    let tri_long = &v["muscles"][0];
    assert_eq!(tri_long["name"], "TRIlong");
    assert_eq!(
        tri_long["wraps"],
        serde_json::json!(["TRI", "TRIlonghh", "TRIlongglen"])
    );
    // The wraps are read and only clamped coordinates are bounded: arm26 loads without a warning.
    assert_eq!(stderr.matches("warning: ").count(), 0, "{stderr}");

    let table = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args(["model", "info", &path])
        .output()
        .expect("the borelli binary runs");
    assert!(table.status.success());
    assert!(String::from_utf8(table.stdout)
        .unwrap()
        .contains("r_elbow_flex"));
}

/// Over an elbow flexion of arm26, the elbow flexors shorten and the triceps heads lengthen, and the
/// file's Thelen parameters give every muscle fibre states and forces.
#[test]
fn muscle_analysis_of_arm26_follows_anatomy() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("analysis");
    let o = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args([
            "muscle",
            "analyze",
            &path.display().to_string(),
            "--trajectory",
            "cycloidal:r_elbow_flex=0..130:1",
            "--samples",
            "21",
            "--output",
            &out.display().to_string(),
        ])
        .output()
        .expect("the borelli binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("muscle_analysis.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| -> Vec<f64> {
        let k = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"));
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
            .collect()
    };
    let monotone = |x: &[f64], increasing: bool| {
        x.windows(2).all(|w| {
            if increasing {
                w[1] >= w[0] - 1e-12
            } else {
                w[1] <= w[0] + 1e-12
            }
        })
    };
    for flexor in ["BIClong", "BICshort"] {
        let length = column(&format!("{flexor}_length_m"));
        assert!(monotone(&length, false), "{flexor} shortens: {length:?}");
        assert!(length[0] - length[20] > 0.02, "{flexor}");
    }
    // The brachialis' straight path (arm26 gives it no wrap surface) first lengthens by a fraction
    // of a millimetre near full extension, then shortens: monotone from about 12° of flexion on
    // (sample 5 of the cycloidal motion).
    let brachialis = column("BRA_length_m");
    assert!(monotone(&brachialis[5..], false), "BRA: {brachialis:?}");
    assert!(brachialis[0] - brachialis[20] > 0.02);
    for extensor in ["TRIlong", "TRIlat", "TRImed"] {
        let length = column(&format!("{extensor}_length_m"));
        assert!(monotone(&length, true), "{extensor} lengthens: {length:?}");
    }
    let force = column("TRIlong_thelen2003_tendon_force_N");
    assert!(force.iter().all(|f| f.is_finite() && *f >= 0.0));
}

#[test]
fn ik_setup_of_the_gait2354_walk_writes_every_coordinate_and_the_marker_errors() {
    let Some(setup) = shared::shared_file("fixtures/opensim/gait2354/subject01_Setup_IK.xml")
    else {
        return;
    };
    // The setup, its model and its markers in a folder of their own: the motion goes where the
    // setup says, relative to the setup's folder, whatever the working directory.
    let dir = tempfile::tempdir().unwrap();
    let folder = setup.parent().unwrap();
    for file in [
        "subject01_Setup_IK.xml",
        "subject01_simbody.osim",
        "subject01_walk1.trc",
    ] {
        std::fs::copy(folder.join(file), dir.path().join(file)).unwrap();
    }
    let motion = dir.path().join("subject01_walk1_ik.mot");
    let o = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .current_dir(std::env::temp_dir())
        .arg("ik")
        .arg("--setup")
        .arg(dir.path().join("subject01_Setup_IK.xml"))
        .args(["--format", "json"])
        .output()
        .expect("the borelli binary runs");
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    // Not a terminal: no progress bar on stderr.
    assert!(!stderr.contains("frames,"), "{stderr}");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["frame_count"], 73);
    assert!(v["rms_marker_error_m"].as_f64().unwrap() > 0.0);
    let table = borelli_io::opensim::read_storage_file(&motion).unwrap();
    let model =
        borelli_io::opensim::read_osim_file(setup.parent().unwrap().join("subject01_simbody.osim"))
            .unwrap();
    let names: Vec<&str> = model
        .model
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(table.labels(), names);
    assert_eq!(table.row_count(), 73);
    assert!(table.in_degrees());
    assert!((table.times()[0] - 0.4).abs() < 1e-9 && (table.times()[72] - 1.6).abs() < 1e-9);
    let errors =
        borelli_io::opensim::read_storage_file(dir.path().join("subject01_ik_marker_errors.sto"))
            .unwrap();
    assert_eq!(
        errors.labels(),
        [
            "total_squared_error",
            "marker_error_RMS",
            "marker_error_max"
        ]
    );
    assert_eq!(errors.row_count(), 73);
}

#[test]
fn ik_with_markers_and_weights_solves_the_arm26_trial() {
    let (Some(model), Some(trc)) = (
        shared::shared_file("fixtures/opensim/arm26/arm26.osim"),
        shared::shared_file("fixtures/opensim/arm26/arm26_elbow_flex.trc"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("elbow.mot");
    let run = |weights: &str| {
        Command::new(env!("CARGO_BIN_EXE_borelli"))
            .arg("ik")
            .arg(&model)
            .arg("--markers")
            .arg(&trc)
            .args(["--weights", weights, "--time-range", "0.5", "1.0"])
            .arg("--output")
            .arg(&motion)
            .output()
            .expect("the borelli binary runs")
    };
    let o = run("r_acromion=10,r_radius_styloid=2");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("ms per frame") && stdout.contains("worst frame"),
        "{stdout}"
    );
    let table = borelli_io::opensim::read_storage_file(&motion).unwrap();
    assert_eq!(table.labels(), ["r_shoulder_elev", "r_elbow_flex"]);
    assert_eq!(table.row_count(), 61);
    assert!(dir.path().join("elbow_ik_marker_errors.sto").exists());

    let bad = run("R.ASIS=10");
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("r_acromion"));
}

/// arm26 with `r_shoulder_elev = 0.3 r_elbow_flex + 0.1` (a `CoordinateCouplerConstraint` put
/// into its empty `<ConstraintSet>`): `fk --set` of the elbow moves the shoulder, and setting the
/// shoulder itself is an error naming the coupler; `model info` lists the coupler; a trajectory of
/// the elbow moves the shoulder.
#[test]
fn fk_of_a_coupled_arm26_moves_the_shoulder_with_the_elbow() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let text = std::fs::read_to_string(path).unwrap();
    let coupler = "<objects><CoordinateCouplerConstraint name=\"shoulder_follows_elbow\">\
        <coupled_coordinates_function><LinearFunction><coefficients>0.3 0.1</coefficients>\
        </LinearFunction></coupled_coordinates_function>\
        <independent_coordinate_names>r_elbow_flex</independent_coordinate_names>\
        <dependent_coordinate_name>r_shoulder_elev</dependent_coordinate_name>\
        </CoordinateCouplerConstraint></objects>";
    let set = text.find("<ConstraintSet").unwrap();
    let empty = set + text[set..].find("<objects />").unwrap();
    let coupled = format!(
        "{}{coupler}{}",
        &text[..empty],
        &text[empty + "<objects />".len()..]
    );
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("arm26_coupled.osim");
    std::fs::write(&model, coupled).unwrap();
    let model = model.display().to_string();
    let fk = |set: &str| {
        Command::new(env!("CARGO_BIN_EXE_borelli"))
            .args(["fk", &model, "--set", set, "--format", "json"])
            .output()
            .expect("the borelli binary runs")
    };
    let o = fk("r_elbow_flex=60");
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    assert_eq!(stderr.matches("warning").count(), 0, "{stderr}");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let shoulder = v["coordinates"]["r_shoulder_elev"]["value_deg"]
        .as_f64()
        .unwrap();
    let expected = (0.3 * 60f64.to_radians() + 0.1).to_degrees();
    assert!(
        (shoulder - expected).abs() < 1e-9,
        "{shoulder} vs {expected}"
    );

    let o = fk("r_shoulder_elev=30");
    assert!(!o.status.success());
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(
        stderr.contains(
            "'r_shoulder_elev' follows 'r_elbow_flex' through coupler 'shoulder_follows_elbow'"
        ),
        "{stderr}"
    );

    // `model info` names the coupler.
    let o = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args(["model", "info", &model, "--format", "json"])
        .output()
        .expect("the borelli binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let info: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        info["couplers"],
        serde_json::json!([{
            "name": "shoulder_follows_elbow",
            "dependent": "r_shoulder_elev",
            "independent": "r_elbow_flex",
            "function": "linear",
        }])
    );

    // A trajectory of the elbow moves the shoulder with it, speed and acceleration too.
    let out = dir.path().join("id");
    let o = Command::new(env!("CARGO_BIN_EXE_borelli"))
        .args([
            "id",
            &model,
            "--trajectory",
            "cycloidal:r_elbow_flex=0..90:1s",
        ])
        .args(["--samples", "9", "--output"])
        .arg(&out)
        .output()
        .expect("the borelli binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rows = csv::Reader::from_path(out.join("id.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let mut moving = 0;
    for row in rows.records() {
        let row = row.unwrap();
        let value = |name: &str| row[column(name)].parse::<f64>().unwrap();
        for (shoulder, elbow, offset) in [
            (
                "r_shoulder_elev_deg",
                "r_elbow_flex_deg",
                0.1f64.to_degrees(),
            ),
            (
                "r_shoulder_elev_speed_deg_s",
                "r_elbow_flex_speed_deg_s",
                0.0,
            ),
            (
                "r_shoulder_elev_acceleration_deg_s2",
                "r_elbow_flex_acceleration_deg_s2",
                0.0,
            ),
        ] {
            let expected = 0.3 * value(elbow) + offset;
            assert!(
                (value(shoulder) - expected).abs() < 1e-5,
                "{shoulder}: {} vs {expected}",
                value(shoulder)
            );
        }
        moving += usize::from(value("r_shoulder_elev_speed_deg_s").abs() > 1.0);
    }
    assert!(moving > 3);
}
