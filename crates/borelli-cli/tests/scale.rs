//! `borelli scale --setup`: OpenSim's ScaleTool run from its setup in a copy of the gait2354
//! folder, its files written where the setup says (relative to the setup's folder) or into
//! `--output`, and the scaled model read back.

mod common;

use std::fs;

use borelli_io::opensim::{read_osim_file, read_storage_file};
use common::{borelli_in, json, stderr};

#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

#[test]
fn scale_setup_writes_the_scaled_model_scale_set_pose_and_placed_model() {
    let Some(source) = shared::shared_file("fixtures/opensim/gait2354") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let folder = tmp.path().join("gait2354");
    fs::create_dir(&folder).unwrap();
    for name in [
        "subject01_Setup_Scale.xml",
        "gait2354_simbody.osim",
        "gait2354_Scale_MarkerSet.xml",
        "subject01_static.trc",
    ] {
        fs::copy(source.join(name), folder.join(name)).unwrap();
    }
    // From the temporary directory: the setup's relative paths are its folder's.
    let o = borelli_in(
        tmp.path(),
        &[
            "scale",
            "--setup",
            "gait2354/subject01_Setup_Scale.xml",
            "--format",
            "json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let result = json(&o);
    assert_eq!(result["name"], "subject01");
    let total = result["total_mass_kg"].as_f64().unwrap();
    assert!((total - 72.6).abs() < 1e-9, "{total}");
    let torso = result["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["body"] == "torso")
        .unwrap();
    assert!((torso["factors"][1].as_f64().unwrap() - 1.07972).abs() < 5e-6);
    for name in [
        "subject01_scaledOnly.osim",
        "subject01_scaleSet_applied.xml",
        "subject01_static_output.mot",
        "subject01_simbody.osim",
    ] {
        assert!(folder.join(name).exists(), "{name} not written");
    }
    let placed = read_osim_file(folder.join("subject01_simbody.osim")).unwrap();
    assert_eq!(placed.model.name(), "subject01");
    assert!((placed.model.total_mass() - 72.6).abs() < 1e-9);
    let pose = read_storage_file(folder.join("subject01_static_output.mot")).unwrap();
    assert_eq!(pose.row_count(), 1);

    // --output puts every file into the folder given, relative to the working directory.
    let o = borelli_in(
        tmp.path(),
        &[
            "scale",
            "--setup",
            "gait2354/subject01_Setup_Scale.xml",
            "--output",
            "out",
            "--format",
            "csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tmp.path().join("out/subject01_simbody.osim").exists());
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("body,scale_x"));
}
