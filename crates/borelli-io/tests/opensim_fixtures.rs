//! OpenSim's own data and setup files (the gait2354 and arm26 examples in
//! `shared/fixtures/opensim`) read to the numbers they hold, and written back unchanged.

use std::path::PathBuf;

use approx::assert_relative_eq;
use borelli_core::spatial::Vec3;
use borelli_io::c3d::C3dSettings;
use borelli_io::opensim::{
    read_external_loads_file, read_id_setup_file, read_ik_setup_file, read_storage_file,
    read_storage_str, read_trc_file, read_trc_str, write_storage, write_trc, CoordinateTarget,
    LengthUnit, OpenSimFileError,
};

mod shared;

/// A file of the OpenSim fixtures, or `None` (with a notice) when they are absent.
fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/{relative}"))
}

#[test]
fn walk_trc_has_151_frames_of_41_markers_at_60_hz_in_metres() {
    let Some(path) = fixture("gait2354/subject01_walk1.trc") else {
        return;
    };
    let walk = read_trc_file(&path).unwrap();
    assert_eq!(walk.frame_count(), 151);
    assert_eq!(walk.names().len(), 41);
    assert_eq!(walk.rate(), 60.0);
    assert_eq!(walk.units(), LengthUnit::Millimetres);
    assert_eq!(walk.names()[0], "R.ASIS");
    let asis = walk.marker_index("R.ASIS").unwrap();
    assert_relative_eq!(
        walk.position(0, asis).unwrap(),
        Vec3::new(0.61724762, 1.05527502, 0.17078198),
        epsilon = 1e-12
    );
    // The rounded Time column is kept as written, beside the frame numbers.
    assert_eq!(walk.times()[1], 0.017);
    assert_eq!(walk.frame_numbers()[..3], [1, 2, 3]);
    assert_eq!(walk.times()[150], 2.5);
    // The IK reference's exact 1/60 s multiples find their frame by nearest time.
    assert_eq!(walk.nearest_frame(0.41666667), Some(25));
    assert_eq!(walk.times()[25], 0.417);
    assert!(walk.frame(150).iter().all(Option::is_some));
}

#[test]
fn arm26_trc_with_trailing_tabs_reads_121_frames_at_120_hz() {
    let Some(path) = fixture("arm26/arm26_elbow_flex.trc") else {
        return;
    };
    let arm = read_trc_file(&path).unwrap();
    assert_eq!(arm.frame_count(), 121);
    assert_eq!(arm.rate(), 120.0);
    assert_eq!(
        arm.names(),
        ["r_acromion", "r_humerus_epicondyle", "r_radius_styloid"]
    );
    assert_eq!(arm.times()[120], 1.0);
    assert_relative_eq!(
        arm.position(120, 2).unwrap(),
        Vec3::new(0.2310167559, 0.5005158582, 0.2309769121),
        epsilon = 1e-12
    );
}

#[test]
fn ik_reference_mot_header_labels_and_values() {
    let Some(path) = fixture("gait2354/OutputReference/subject01_walk1_ik.mot") else {
        return;
    };
    let mut ik = read_storage_file(&path).unwrap();
    assert_eq!(ik.name(), "Coordinates");
    assert!(ik.in_degrees());
    assert_eq!(ik.row_count(), 73);
    assert_eq!(ik.labels().len(), 23);
    assert_eq!(ik.labels()[0], "pelvis_tilt");
    assert_eq!(ik.times()[0], 0.4);
    assert_eq!(ik.times()[72], 1.6);
    assert_eq!(ik.column("pelvis_tilt").unwrap()[0], 4.84455933);
    assert_eq!(ik.column("knee_angle_r").unwrap()[0], -54.91982332);
    assert_eq!(ik.column("subtalar_angle_r").unwrap()[0], -0.00000082);
    assert_eq!(ik.column("pelvis_ty").unwrap()[0], 1.04559875);
    assert_eq!(ik.nearest_row(0.417), Some(1));

    // The model decides which columns are rotational: here every one but the pelvis translations.
    ik.to_radians(|label| !label.starts_with("pelvis_t"));
    assert!(!ik.in_degrees());
    assert_relative_eq!(
        ik.column("knee_angle_r").unwrap()[0],
        (-54.91982332f64).to_radians(),
        epsilon = 1e-15
    );
    assert_eq!(ik.column("pelvis_ty").unwrap()[0], 1.04559875);
    ik.to_degrees(|label| !label.starts_with("pelvis_t"));
    assert_relative_eq!(
        ik.column("knee_angle_r").unwrap()[0],
        -54.91982332,
        epsilon = 1e-12
    );
}

#[test]
fn id_reference_sto_is_in_radians_with_shifted_times() {
    let Some(path) =
        fixture("gait2354/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto")
    else {
        return;
    };
    let id = read_storage_file(&path).unwrap();
    assert_eq!(id.name(), "Inverse Dynamics Generalized Forces");
    assert!(!id.in_degrees());
    assert_eq!(id.row_count(), 73);
    assert_eq!(id.labels().len(), 23);
    assert_eq!(id.times()[0], 0.39999976);
    assert_eq!(id.column("pelvis_tilt_moment").unwrap()[0], 12.60993541);
    assert_eq!(id.column("pelvis_ty_force").unwrap()[0], 148.91970354);
}

#[test]
fn grf_mot_columns_and_linear_interpolation_between_rounded_times() {
    let Some(path) = fixture("gait2354/subject01_walk1_grf.mot") else {
        return;
    };
    let grf = read_storage_file(&path).unwrap();
    assert_eq!(grf.name(), "subject01_walk1_grf.mot");
    assert_eq!(grf.row_count(), 1501);
    let labels: Vec<&str> = grf.labels().iter().map(String::as_str).collect();
    let mut expected = Vec::new();
    for prefix in ["", "1_"] {
        for quantity in ["ground_force_v", "ground_force_p"] {
            expected.extend(["x", "y", "z"].map(|a| format!("{prefix}{quantity}{a}")));
        }
    }
    for prefix in ["", "1_"] {
        expected.extend(["x", "y", "z"].map(|a| format!("{prefix}ground_torque_{a}")));
    }
    assert_eq!(labels, expected);
    assert_eq!(grf.times()[1], 0.0017);
    // The right foot is in swing (force exactly 0) in 485 of the 1501 rows.
    let (vx, vy, vz) = (
        grf.column("ground_force_vx").unwrap(),
        grf.column("ground_force_vy").unwrap(),
        grf.column("ground_force_vz").unwrap(),
    );
    let swing = (0..grf.row_count())
        .filter(|&i| vx[i] == 0.0 && vy[i] == 0.0 && vz[i] == 0.0)
        .count();
    assert_eq!(swing, 485);

    let left_vx = grf.column_index("1_ground_force_vx").unwrap();
    // Half way between the rows at 0.4167 s and 0.4183 s.
    assert_relative_eq!(
        grf.value_at(left_vx, 0.4175).unwrap(),
        0.5 * (-10.14474571 + -9.59214193),
        epsilon = 1e-9
    );
    // At a row's own time, that row.
    assert_eq!(grf.value_at(left_vx, 0.4167), Some(-10.14474571));
    // Rounded end times: half a step beyond the ends still reads; further does not.
    assert_eq!(grf.value_at(left_vx, 2.5003), grf.value_at(left_vx, 2.5));
    assert_eq!(grf.value_at(left_vx, 2.51), None);
    assert_eq!(grf.value_at(left_vx, -0.01), None);
}

#[test]
fn grf_external_loads_yield_each_foot_at_the_motion_times() {
    let (Some(path), Some(ik_path)) = (
        fixture("gait2354/subject01_walk1_grf.xml"),
        fixture("gait2354/OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let loads = read_external_loads_file(&path).unwrap();
    assert_eq!(loads.name, "Ex2");
    assert_eq!(loads.forces.len(), 2);
    let right = &loads.forces[0];
    assert_eq!(right.name, "right");
    assert!(right.enabled);
    assert_eq!(right.applied_to_body, "calcn_r");
    assert_eq!(right.force_expressed_in_body, "ground");
    assert_eq!(right.point_expressed_in_body, "ground");
    assert_eq!(right.force_identifier.as_deref(), Some("ground_force_v"));
    assert_eq!(right.point_identifier.as_deref(), Some("ground_force_p"));
    assert_eq!(right.torque_identifier.as_deref(), Some("ground_torque_"));
    assert_eq!(loads.forces[1].applied_to_body, "calcn_l");
    assert_eq!(
        loads.forces[1].force_identifier.as_deref(),
        Some("1_ground_force_v")
    );
    assert_eq!(
        loads.data_file.as_deref(),
        Some(
            path.parent()
                .unwrap()
                .join("subject01_walk1_grf.mot")
                .as_path()
        )
    );
    assert_eq!(loads.model_kinematics_file, None);
    assert_eq!(loads.lowpass_cutoff_frequency_for_load_kinematics, None);

    let data = loads.read_data(&C3dSettings::default()).unwrap();
    let at = data.forces_at(0.4175).unwrap();
    assert_eq!(at.len(), 2);
    assert_eq!((at[0].name, at[0].body), ("right", "calcn_r"));
    assert_eq!(at[0].force, Vec3::zeros());
    assert_eq!(
        (at[1].body, at[1].force_frame, at[1].point_frame),
        ("calcn_l", "ground", "ground")
    );
    assert_relative_eq!(
        at[1].force.x,
        0.5 * (-10.14474571 + -9.59214193),
        epsilon = 1e-9
    );

    // Every time of the 60 Hz motion finds its 600 Hz loads, each column interpolated.
    let grf = data.table();
    let ik = read_storage_file(&ik_path).unwrap();
    for &time in ik.times() {
        let at = data.forces_at(time).unwrap();
        for (force, prefix) in at.iter().zip(["", "1_"]) {
            let value = |label: &str| {
                grf.value_at(grf.column_index(&format!("{prefix}{label}")).unwrap(), time)
                    .unwrap()
            };
            let point = force.point.unwrap();
            assert_eq!(force.force.y, value("ground_force_vy"));
            assert_eq!(point.z, value("ground_force_pz"));
            assert_eq!(force.torque.y, value("ground_torque_y"));
        }
    }
    assert!(matches!(
        data.forces_at(3.0),
        Err(OpenSimFileError::OutsideTimeRange { last, .. }) if last == 2.5
    ));
}

#[test]
fn ik_setup_task_weights_time_range_and_paths() {
    let Some(path) = fixture("gait2354/subject01_Setup_IK.xml") else {
        return;
    };
    let folder = path.parent().unwrap();
    let setup = read_ik_setup_file(&path).unwrap();
    assert_eq!(setup.name, "subject01");
    assert_eq!(
        setup.model_file,
        Some(folder.join("subject01_simbody.osim"))
    );
    assert_eq!(setup.marker_file, Some(folder.join("subject01_walk1.trc")));
    assert!(setup.marker_file.as_ref().unwrap().is_file());
    assert_eq!(setup.coordinate_file, None);
    assert_eq!(setup.time_range, Some((0.4, 1.6)));
    assert_eq!(
        setup.output_motion_file,
        Some(folder.join("subject01_walk1_ik.mot"))
    );
    assert_eq!(setup.accuracy, 1e-5);
    assert_eq!(setup.constraint_weight, 20.0);
    assert_eq!(setup.marker_tasks.len(), 31);
    assert_eq!(setup.coordinate_tasks.len(), 4);
    let weight = |name: &str| {
        setup
            .marker_tasks
            .iter()
            .find(|t| t.name == name)
            .map(|t| t.weight)
    };
    for name in [
        "R.ASIS",
        "L.ASIS",
        "V.Sacral",
        "R.Heel",
        "L.Heel",
        "R.Toe.Tip",
        "L.Toe.Tip",
    ] {
        assert_eq!(weight(name), Some(10.0), "{name}");
    }
    assert_eq!(weight("Sternum"), Some(1.0));
    assert_eq!(weight("R.Acromium"), Some(0.5));
    assert_eq!(weight("Top.Head"), Some(0.1));
    assert!(setup.marker_tasks.iter().all(|t| t.apply));
    let names: Vec<&str> = setup
        .coordinate_tasks
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "subtalar_angle_r",
            "mtp_angle_r",
            "subtalar_angle_l",
            "mtp_angle_l"
        ]
    );
    for task in &setup.coordinate_tasks {
        assert!(task.apply);
        assert_eq!(task.weight, 1000.0);
        assert_eq!(task.target, CoordinateTarget::DefaultValue);
    }
}

#[test]
fn id_setup_cutoff_exclusions_and_output_in_the_results_directory() {
    let Some(path) = fixture("gait2354/subject01_Setup_InverseDynamics.xml") else {
        return;
    };
    let folder = path.parent().unwrap();
    let setup = read_id_setup_file(&path).unwrap();
    assert_eq!(setup.name, "subject01_walk1");
    assert_eq!(setup.lowpass_cutoff_frequency_for_coordinates, Some(6.0));
    assert_eq!(setup.time_range, Some((0.4, 1.6)));
    assert_eq!(setup.forces_to_exclude, ["Muscles"]);
    assert_eq!(
        setup.model_file,
        Some(folder.join("subject01_simbody.osim"))
    );
    assert_eq!(
        setup.coordinates_file,
        Some(folder.join("subject01_walk1_ik.mot"))
    );
    assert_eq!(
        setup.results_directory,
        folder.join("ResultsInverseDynamics")
    );
    assert_eq!(
        setup.output_gen_force_file,
        Some(folder.join("ResultsInverseDynamics/inverse_dynamics.sto"))
    );
    let loads = read_external_loads_file(setup.external_loads_file.unwrap()).unwrap();
    assert_eq!(loads.forces.len(), 2);
}

#[test]
fn fixture_tables_and_markers_write_and_read_back_to_1e_9() {
    let (Some(ik_path), Some(grf_path), Some(trc_path)) = (
        fixture("gait2354/OutputReference/subject01_walk1_ik.mot"),
        fixture("gait2354/subject01_walk1_grf.mot"),
        fixture("gait2354/subject01_walk1.trc"),
    ) else {
        return;
    };
    for path in [ik_path, grf_path] {
        let table = read_storage_file(&path).unwrap();
        let again = read_storage_str(&write_storage(&table, 8), "written.mot").unwrap();
        assert_eq!(
            (again.name(), again.labels(), again.in_degrees()),
            (table.name(), table.labels(), table.in_degrees())
        );
        for (a, b) in again.times().iter().zip(table.times()) {
            assert_relative_eq!(a, b, epsilon = 1e-9);
        }
        for (a, b) in again.columns().iter().zip(table.columns()) {
            for (x, y) in a.iter().zip(b) {
                assert_relative_eq!(x, y, epsilon = 1e-9);
            }
        }
    }
    let walk = read_trc_file(&trc_path).unwrap();
    let again = read_trc_str(&write_trc(&walk, "subject01_walk1.trc"), "written.trc").unwrap();
    assert_eq!(again.names(), walk.names());
    assert_eq!(again.times(), walk.times());
    assert_eq!(again.frame_numbers(), walk.frame_numbers());
    assert_eq!((again.rate(), again.units()), (walk.rate(), walk.units()));
    for frame in 0..walk.frame_count() {
        for (a, b) in again.frame(frame).iter().zip(walk.frame(frame)) {
            assert_relative_eq!(a.unwrap(), b.unwrap(), epsilon = 1e-9);
        }
    }
}
