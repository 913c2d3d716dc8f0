//! C3D files read into Borelli's marker and ground-reaction tables: the gait2354 walk written as a
//! C3D (Z-up lab, a type 2 and a type 3 force platform) reads back as its `.trc` and `_grf.mot`;
//! malformed files are errors that name the file.

use std::path::{Path, PathBuf};

use borelli_core::spatial::Vec3;
use borelli_io::c3d::{read_c3d_bytes, read_c3d_file, C3dSettings, LabAxes};
use borelli_io::opensim::{
    read_external_loads_file, read_marker_file, read_storage_file, read_trc_file,
};

#[path = "shared/gait_c3d.rs"]
mod gait_c3d;

use gait_c3d::Storage;
mod shared;

fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/gait2354/{relative}"))
}

fn z_up() -> C3dSettings {
    C3dSettings {
        axes: "x:-90".parse().unwrap(),
        ..C3dSettings::default()
    }
}

/// The walk as a C3D in `dir`, with marker 3 lost in frames 10 and 11.
fn walk_c3d(dir: &Path, storage: Storage) -> Option<(PathBuf, PathBuf, PathBuf)> {
    let (Some(trc), Some(grf)) = (
        fixture("subject01_walk1.trc"),
        fixture("subject01_walk1_grf.mot"),
    ) else {
        return None;
    };
    let c3d = dir.join("walk.c3d");
    gait_c3d::write_gait_c3d(&trc, &grf, &c3d, &[(10, 3), (11, 3)], storage);
    Some((c3d, trc, grf))
}

#[test]
fn c3d_markers_of_the_gait_walk_equal_its_trc_to_single_precision() {
    // f32 millimetres near 1 m carry 6e-5 mm.
    markers_equal_the_trc(Storage::Float, 1e-7);
}

#[test]
fn c3d_markers_of_the_gait_walk_in_integers_equal_its_trc_to_half_a_count() {
    // Counts of 0.1 mm: each coordinate within 0.05 mm, the position within √3 × 0.05 mm.
    markers_equal_the_trc(Storage::Integer, 8.67e-5);
}

fn markers_equal_the_trc(storage: Storage, tolerance: f64) {
    let dir = tempfile::tempdir().unwrap();
    let Some((c3d, trc, _)) = walk_c3d(dir.path(), storage) else {
        return;
    };
    let from_trc = read_trc_file(&trc).unwrap();
    let from_c3d = read_marker_file(&c3d, &z_up()).unwrap();
    assert_eq!(from_c3d.names(), from_trc.names());
    assert_eq!(from_c3d.frame_count(), 151);
    assert_eq!(from_c3d.rate(), 60.0);
    assert_eq!(from_c3d.frame_numbers(), from_trc.frame_numbers());
    let mut worst: f64 = 0.0;
    for frame in 0..from_trc.frame_count() {
        // The .trc rounds its times to 3 decimals; the C3D's are (frame − 1) / rate.
        assert!((from_c3d.times()[frame] - frame as f64 / 60.0).abs() < 1e-12);
        assert!((from_c3d.times()[frame] - from_trc.times()[frame]).abs() < 5e-4);
        for marker in 0..from_trc.names().len() {
            let c3d_position = from_c3d.position(frame, marker);
            if marker == 3 && (frame == 10 || frame == 11) {
                assert_eq!(
                    c3d_position, None,
                    "a negative residual is a missing marker"
                );
                continue;
            }
            let error = (c3d_position.unwrap() - from_trc.position(frame, marker).unwrap()).norm();
            worst = worst.max(error);
        }
    }
    assert!(worst < tolerance, "worst marker difference {worst} m");
    assert!(worst > 0.0, "the storage cannot hold every .trc digit");

    // As recorded, the lab's +Z (up) stays +Z.
    let as_recorded = read_c3d_file(&c3d, &C3dSettings::default())
        .unwrap()
        .markers;
    let p = from_trc.position(0, 0).unwrap();
    let q = as_recorded.position(0, 0).unwrap();
    assert!((q - gait_c3d::to_lab(p)).norm() < tolerance);
}

#[test]
fn c3d_force_platforms_of_the_gait_walk_give_back_its_grf_mot() {
    grf_equals_the_mot(Storage::Float, [2e-4, 1e-6, 1e-4, 1e-3]);
}

#[test]
fn c3d_force_platforms_of_the_gait_walk_in_integers_give_back_its_grf_mot() {
    // Half a count is 0.025 N per force channel (four add up in the type 3 plate's Fz) and
    // 0.005 N·m per moment channel; a force error of 0.1 N a metre from ground's origin moves the
    // moment about it by 0.1 N·m.
    grf_equals_the_mot(Storage::Integer, [0.125, 5e-4, 0.05, 0.15]);
}

/// The GRF read back against the .mot: largest errors of force (N), centre of pressure (m), free
/// torque (N·m) and moment about ground's origin (N·m) within `tolerances`.
fn grf_equals_the_mot(storage: Storage, tolerances: [f64; 4]) {
    let dir = tempfile::tempdir().unwrap();
    let Some((c3d, _, grf)) = walk_c3d(dir.path(), storage) else {
        return;
    };
    let mot = read_storage_file(&grf).unwrap();
    let table = read_c3d_file(&c3d, &z_up()).unwrap().ground_reactions;
    let mut labels = table.labels().to_vec();
    let mut expected = mot.labels().to_vec();
    labels.sort();
    expected.sort();
    assert_eq!(labels, expected, "OpenSim's GRF column names");
    // 151 frames of 10 analog samples at 600 Hz.
    assert_eq!(table.row_count(), 1510);
    assert!((table.times()[600] - 1.0).abs() < 1e-12);
    let vector = |t: &borelli_io::opensim::Table, prefix: &str, row: usize| {
        let c = |axis: &str| t.column(&format!("{prefix}{axis}")).unwrap()[row];
        Vec3::new(c("x"), c("y"), c("z"))
    };
    let (mut force_error, mut point_error, mut torque_error, mut moment_error) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut loaded, mut vertical) = ([0, 0], [0, 0]);
    for row in 0..mot.row_count() {
        for (plate, prefix) in ["", "1_"].iter().enumerate() {
            let v = |t, what: &str| vector(t, &format!("{prefix}{what}"), row);
            let (force, point, torque) = (
                v(&table, "ground_force_v"),
                v(&table, "ground_force_p"),
                v(&table, "ground_torque_"),
            );
            let (mot_force, mot_point, mot_torque) = (
                v(&mot, "ground_force_v"),
                v(&mot, "ground_force_p"),
                v(&mot, "ground_torque_"),
            );
            force_error = force_error.max((force - mot_force).norm());
            if mot_force.y.abs() < 20.0 {
                if mot_force.y == 0.0 {
                    assert_eq!((point, torque), (Vec3::zeros(), Vec3::zeros()));
                }
                continue;
            }
            loaded[plate] += 1;
            // The same wrench about ground's origin whatever the plate's type.
            let moment = point.cross(&force) + torque;
            let mot_moment = mot_point.cross(&mot_force) + mot_torque;
            moment_error = moment_error.max((moment - mot_moment).norm());
            // A plate's free torque is about its normal (ground's y) at a point on its surface.
            assert!(torque.x.abs() < 1e-12 && torque.z.abs() < 1e-12);
            assert!((point.y + 0.0075).abs() < 1e-6);
            // Where the .mot's torque is vertical too, the two give the same point and torque.
            if mot_torque.x == 0.0 && mot_torque.z == 0.0 {
                vertical[plate] += 1;
                point_error = point_error.max((point - mot_point).norm());
                torque_error = torque_error.max((torque - mot_torque).norm());
            }
        }
    }
    assert!(
        vertical[0] > 500,
        "{vertical:?} rows with a vertical torque"
    );
    assert!(loaded[0] > 500 && loaded[1] > 500, "{loaded:?} loaded rows");
    let [force, point, torque, moment] = tolerances;
    assert!(force_error < force, "force {force_error} N");
    assert!(point_error < point, "centre of pressure {point_error} m");
    assert!(torque_error < torque, "free torque {torque_error} N·m");
    assert!(
        moment_error < moment,
        "moment about the origin {moment_error} N·m"
    );
}

#[test]
fn external_loads_read_a_c3d_datafile_as_its_grf_mot() {
    let dir = tempfile::tempdir().unwrap();
    let Some((_, _, grf)) = walk_c3d(dir.path(), Storage::Float) else {
        return;
    };
    let Some(xml) = fixture("subject01_walk1_grf.xml") else {
        return;
    };
    let text = std::fs::read_to_string(&xml)
        .unwrap()
        .replace("subject01_walk1_grf.mot", "walk.c3d");
    let with_c3d = dir.path().join("walk_grf.xml");
    std::fs::write(&with_c3d, text).unwrap();
    let data = read_external_loads_file(&with_c3d)
        .unwrap()
        .read_data(&z_up())
        .unwrap();
    let mot = read_external_loads_file(&xml)
        .unwrap()
        .read_data(&C3dSettings::default())
        .unwrap();
    assert_eq!(
        mot.table().row_count(),
        read_storage_file(&grf).unwrap().row_count()
    );
    for time in [0.5, 1.0, 1.2] {
        let (a, b) = (data.forces_at(time).unwrap(), mot.forces_at(time).unwrap());
        for (a, b) in a.iter().zip(&b) {
            assert_eq!(a.body, b.body);
            // The .mot's times are rounded to 4 decimals; the C3D's are exact.
            assert!((a.force - b.force).norm() < 1.0, "{} at {time} s", a.name);
        }
    }
}

#[test]
fn lab_axes_parse_rotations_and_reject_what_is_not_one() {
    let z_up: LabAxes = "x:-90".parse().unwrap();
    let r = z_up.rotation();
    assert!((r * Vec3::new(1.0, 2.0, 3.0) - Vec3::new(1.0, 3.0, -2.0)).norm() < 1e-12);
    let two: LabAxes = "x:-90, y:90".parse().unwrap();
    // +Z up, then a quarter turn about the new vertical: lab +X ends along −Z.
    assert!((two.rotation() * Vec3::x() - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    assert_eq!(
        LabAxes::default().rotation(),
        &borelli_core::spatial::Mat3::identity()
    );
    for bad in ["", "x", "w:90", "x:ninety", "x:inf"] {
        let error = bad.parse::<LabAxes>().unwrap_err();
        assert!(!error.is_empty(), "'{bad}'");
    }
}

#[test]
fn malformed_c3d_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let Some((c3d, _, _)) = walk_c3d(dir.path(), Storage::Float) else {
        return;
    };
    let good = std::fs::read(&c3d).unwrap();
    let mut bad_key = good.clone();
    bad_key[1] = 0x20;
    let mut bad_parameter_block = good.clone();
    bad_parameter_block[0] = 0;
    let mut far_parameter_block = good.clone();
    far_parameter_block[0] = 200;
    let cases: [(&str, Vec<u8>); 7] = [
        ("empty", Vec::new()),
        ("text", b"time\tx\n0\t1\n".repeat(100)),
        ("header only", good[..512].to_vec()),
        ("truncated parameters", good[..1000].to_vec()),
        ("bad key", bad_key),
        ("parameters in block 0", bad_parameter_block),
        ("parameters past the end", far_parameter_block),
    ];
    for (what, bytes) in cases {
        let path = dir.path().join(format!("{}.c3d", what.replace(' ', "_")));
        std::fs::write(&path, &bytes).unwrap();
        let error = read_c3d_file(&path, &C3dSettings::default()).unwrap_err();
        let message = error.to_string();
        assert!(
            message.starts_with(&path.display().to_string()),
            "{what}: {message}"
        );
    }
    // Cut anywhere, a file reads or is refused; it never brings the reader down.
    for end in (0..good.len()).step_by(997) {
        let _ = read_c3d_bytes(&good[..end], "cut.c3d", &C3dSettings::default());
    }
}

#[test]
fn converting_the_walk_writes_its_trc_and_grf_mot_and_says_what_it_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let Some((c3d, trc, _)) = walk_c3d(dir.path(), Storage::Float) else {
        return;
    };
    let out = dir.path().join("converted");
    let (first, notes) =
        borelli_io::tools::c3d_conversion::convert_c3d(&c3d, Some(&out), &z_up()).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(first.force_platforms, 2);
    // Marker 3 is lost in two frames.
    assert_eq!(first.missing_marker_positions, 2);
    assert_eq!(first.marker_file, out.join("walk.trc"));
    assert_eq!(first.ground_reactions_file, Some(out.join("walk_grf.mot")));
    let written = read_trc_file(&first.marker_file).unwrap();
    let original = read_trc_file(&trc).unwrap();
    assert_eq!(written.frame_count(), original.frame_count());
    assert_eq!(first.frames, original.frame_count());
    assert!(first.files.iter().all(|f| !f.replaced));
    let (again, _) =
        borelli_io::tools::c3d_conversion::convert_c3d(&c3d, Some(&out), &z_up()).unwrap();
    assert!(again.files.iter().all(|f| f.replaced));
}
