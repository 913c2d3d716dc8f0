//! OpenSim's inverse kinematics reproduced: the gait2354 walk solved from its IK setup against
//! OpenSim's reference motion, and the arm26 elbow-flexion trial solved from its markers alone.

use std::path::PathBuf;

use borelli_core::kinematics::inverse::IkSettings;
use borelli_io::c3d::C3dSettings;
use borelli_io::opensim::{
    marker_tasks_for_all, read_osim_file, read_storage_file, read_trc_file, solve_ik_trial,
    write_storage, IkMarkerTask, IkTrialTasks, MarkerTable, MotionType,
};
use borelli_io::tools::{InverseKinematicsTool, Tool};
use borelli_io::LoadedModel;

mod shared;

fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/{relative}"))
}

#[test]
fn gait2354_walk_ik_reproduces_opensims_reference_motion() {
    let (Some(setup_path), Some(reference_path)) = (
        fixture("gait2354/subject01_Setup_IK.xml"),
        fixture("gait2354/OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let tool =
        InverseKinematicsTool::from_setup_file(&setup_path, &C3dSettings::default()).unwrap();
    let run = tool.run(&mut |_| {}).unwrap();
    let reference = read_storage_file(&reference_path).unwrap();
    let motion = run.motion.clone();
    assert_eq!(motion.row_count(), reference.row_count());
    assert_eq!(motion.labels(), reference.labels());
    // Written and read back, the motion is the same table.
    let again =
        borelli_io::opensim::read_storage_str(&write_storage(&motion, 8), "walk.mot").unwrap();
    assert_eq!(again.labels(), motion.labels());
    assert!(again.in_degrees());

    let mut failures = Vec::new();
    for (k, coordinate) in tool.model().coordinates.iter().enumerate() {
        let ours = &motion.columns()[k];
        let theirs = reference.column(&coordinate.name).unwrap();
        let mut squared = 0.0;
        let mut max: f64 = 0.0;
        for (row, &time) in motion.times().iter().enumerate() {
            let other = reference.nearest_row(time).unwrap();
            assert!((reference.times()[other] - time).abs() < 1e-3);
            let d = ours[row] - theirs[other];
            squared += d * d;
            max = max.max(d.abs());
        }
        let rms = (squared / ours.len() as f64).sqrt();
        let (rms_limit, max_limit, unit) = match coordinate.motion_type {
            MotionType::Rotational => (0.25, 0.5, "deg"),
            _ => (0.002, 0.002, "m"),
        };
        eprintln!("{:<20} rms {rms:.4} max {max:.4} {unit}", coordinate.name);
        if rms > rms_limit || max > max_limit {
            failures.push(format!("{} rms {rms} max {max} {unit}", coordinate.name));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    // The marker errors table holds each frame's own errors.
    let errors = &run.marker_errors;
    for (row, frame) in run.frames.iter().enumerate() {
        let n = frame.markers_used as f64;
        assert_eq!(frame.markers_used, run.markers.len());
        assert!((errors.columns()[0][row] - n * frame.rms_error.powi(2)).abs() < 1e-12);
        assert!(frame.rms_error <= frame.max_error);
    }
    let worst = run.worst_frame().unwrap();
    eprintln!(
        "markers {}: rms {:.4} m, worst {:.4} m at {} s",
        run.markers.len(),
        run.rms_marker_error_m,
        worst.max_error,
        worst.time
    );
    // The unscaled gait2354 model leaves errors of centimetres; this bound catches a broken fit.
    assert!(run.rms_marker_error_m < 0.03);
}

#[test]
fn arm26_elbow_flexion_trial_follows_the_elbow() {
    let (Some(model_path), Some(trc_path)) = (
        fixture("arm26/arm26.osim"),
        fixture("arm26/arm26_elbow_flex.trc"),
    ) else {
        return;
    };
    let model = LoadedModel::from(read_osim_file(&model_path).unwrap());
    let markers = read_trc_file(&trc_path).unwrap();
    let tasks = IkTrialTasks {
        markers: marker_tasks_for_all(&model, &markers),
        ..IkTrialTasks::default()
    };
    assert_eq!(
        tasks.markers.len(),
        3,
        "arm26 has 3 markers, all in the trial"
    );
    let mut calls = 0;
    let trial = solve_ik_trial(
        &model,
        &markers,
        &tasks,
        &IkSettings::default(),
        |done, total| {
            calls += 1;
            assert_eq!((done, total), (calls, markers.frame_count()));
        },
    )
    .unwrap();
    assert_eq!(trial.frames.len(), markers.frame_count());
    let motion = trial.motion(&model).unwrap();
    let elbow = motion.column("r_elbow_flex").unwrap();
    // The trial flexes the elbow from near straight by well over 90°, and the markers are met.
    let (first, largest) = (elbow[0], elbow.iter().copied().fold(f64::MIN, f64::max));
    assert!(first.abs() < 10.0, "starts at {first}°");
    assert!(largest - first > 90.0, "flexes to {largest}°");
    assert!(
        trial.rms_error() < 0.01,
        "rms marker error {} m",
        trial.rms_error()
    );
    // The elbow angle follows the angle the three markers make at the epicondyle.
    for (frame, &angle) in trial.frames.iter().zip(elbow) {
        let f = markers.nearest_frame(frame.time).unwrap();
        let [a, e, s] = [0, 1, 2].map(|i| markers.position(f, i).unwrap());
        let included = (a - e).angle(&(s - e)).to_degrees();
        assert!(
            ((180.0 - included) - angle).abs() < 15.0,
            "t = {}: markers {}°, elbow {angle}°",
            frame.time,
            180.0 - included
        );
    }
}

#[test]
fn markers_without_an_applied_task_do_not_take_part() {
    let (Some(model_path), Some(trc_path)) = (
        fixture("arm26/arm26.osim"),
        fixture("arm26/arm26_elbow_flex.trc"),
    ) else {
        return;
    };
    let model = LoadedModel::from(read_osim_file(&model_path).unwrap());
    let markers = read_trc_file(&trc_path).unwrap();
    let mut all = marker_tasks_for_all(&model, &markers);
    all[0].apply = false;
    all.push(IkMarkerTask {
        name: "not_in_the_model".into(),
        apply: true,
        weight: 1.0,
    });
    let tasks = IkTrialTasks {
        markers: all,
        time_range: Some((0.1, 0.2)),
        ..IkTrialTasks::default()
    };
    let trial =
        solve_ik_trial(&model, &markers, &tasks, &IkSettings::default(), |_, _| {}).unwrap();
    assert_eq!(trial.markers, ["r_humerus_epicondyle", "r_radius_styloid"]);
    // 0.1 s to 0.2 s inclusive at 120 Hz.
    assert_eq!(trial.frames.len(), 13);
    assert!(trial.frames.iter().all(|f| f.markers_used == 2));
}

#[test]
fn a_marker_missing_from_a_frame_is_left_out_of_that_frame_only() {
    let (Some(model_path), Some(trc_path)) = (
        fixture("arm26/arm26.osim"),
        fixture("arm26/arm26_elbow_flex.trc"),
    ) else {
        return;
    };
    let model = LoadedModel::from(read_osim_file(&model_path).unwrap());
    let full = read_trc_file(&trc_path).unwrap();
    // The wrist marker lost in frame 5.
    let mut positions: Vec<_> = (0..full.frame_count())
        .flat_map(|f| full.frame(f).to_vec())
        .collect();
    positions[5 * full.names().len() + 2] = None;
    let gappy = MarkerTable::new(
        full.rate(),
        full.units(),
        full.names().to_vec(),
        full.frame_numbers().to_vec(),
        full.times().to_vec(),
        positions,
    )
    .unwrap();
    let tasks = IkTrialTasks {
        markers: marker_tasks_for_all(&model, &full),
        time_range: Some((0.0, 0.1)),
        ..IkTrialTasks::default()
    };
    let settings = IkSettings::default();
    let with = solve_ik_trial(&model, &full, &tasks, &settings, |_, _| {}).unwrap();
    let without = solve_ik_trial(&model, &gappy, &tasks, &settings, |_, _| {}).unwrap();
    let used: Vec<usize> = without.frames.iter().map(|f| f.markers_used).collect();
    assert_eq!(used[5], 2);
    assert!(used.iter().enumerate().all(|(i, &n)| i == 5 || n == 3));
    // The two remaining markers still fix the arm: the frame barely moves.
    let (a, b) = (with.coordinates(5), without.coordinates(5));
    assert!((a[1] - b[1]).abs() < 0.05, "elbow {} vs {} rad", a[1], b[1]);
}
