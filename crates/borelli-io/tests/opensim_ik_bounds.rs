//! Full-body IK with OpenSim's bounds (every clamped coordinate kept in its range) fits no worse
//! than it should: synthetic trials of the Hamner model far from its default pose (arms raised
//! and turned, elbows at 60–120°, forearms pronated, trunk, hip and knee motion) fit every frame
//! at least as well as the pose its markers were made from, exact or noisy; and the Hamner
//! running trial fits every frame at least as well as OpenSim 4.6 run to convergence.

use borelli_core::model::Data;
use borelli_io::opensim::{
    ik_tool_settings, read_ik_setup_file, read_osim_file_parts, read_storage_file, read_trc_file,
    solve_ik_trial, IkMarkerTask, IkTrialTasks, OsimParts,
};
use borelli_io::LoadedModel;

mod shared;
// The example that writes the trials for the OpenSim bench uses the parts these tests do not.
#[allow(dead_code)]
#[path = "shared/synthetic_ik.rs"]
mod synthetic_ik;

/// Weighted squared marker error `Σ wᵢ|eᵢ|² / Σ wᵢ` a frame may exceed its bound by, m²: the
/// solver stops at a step of 1e-7 × |q|, which leaves ~1e-15 above the optimum.
const TOLERANCE_M2: f64 = 1e-12;

/// The registered Hamner model and the marker weights of its IK setup.
fn hamner() -> Option<(LoadedModel, Vec<IkMarkerTask>)> {
    let model_path =
        shared::shared_file("fixtures/opensim/hamner/outputReference/subject02_registered.osim")?;
    let setup_path =
        shared::shared_file("fixtures/opensim/hamner/subject02_Setup_IK_opensim46.xml")?;
    let model = LoadedModel::from_osim(
        read_osim_file_parts(&model_path, OsimParts::SKELETON).unwrap(),
        &model_path.display().to_string(),
    );
    Some((model, read_ik_setup_file(&setup_path).unwrap().marker_tasks))
}

/// Solves every trial at accuracy 1e-7 and checks each frame's weighted marker error against the
/// pose its markers were made from; returns the worst excess, m².
fn fit_no_worse_than_the_generating_poses(noisy: bool) -> Option<f64> {
    let (model, weights) = hamner()?;
    let m = &model.model;
    let mut data = Data::new(m);
    let tasks = IkTrialTasks {
        markers: weights.clone(),
        ..IkTrialTasks::default()
    };
    let mut worst = f64::NEG_INFINITY;
    let mut failures = Vec::new();
    for trial in synthetic_ik::hamner_trials(&model, 30, synthetic_ik::ONCE_STUCK, noisy) {
        let solved = solve_ik_trial(
            &model,
            &trial.markers,
            &tasks,
            &ik_tool_settings(1e-7),
            |_, _| {},
        )
        .unwrap();
        assert_eq!(solved.frames.len(), trial.poses.len());
        for (f, pose) in trial.poses.iter().enumerate() {
            let q = synthetic_ik::configuration(m, solved.coordinates(f));
            let ours =
                synthetic_ik::weighted_squared_error(m, &mut data, &trial.markers, &weights, f, &q);
            let made = synthetic_ik::weighted_squared_error(
                m,
                &mut data,
                &trial.markers,
                &weights,
                f,
                pose,
            );
            // Every clamped coordinate in its range.
            for (c, o) in m.coordinates().iter().zip(&model.coordinates) {
                let value = q[c.q_index.unwrap()];
                assert!(
                    !o.clamped || (value >= c.range[0] && value <= c.range[1]),
                    "{} frame {f}: {} = {value} outside {:?}",
                    trial.name,
                    c.name,
                    c.range
                );
            }
            worst = worst.max(ours - made);
            if ours > made + TOLERANCE_M2 {
                failures.push(format!(
                    "{} frame {f}: {ours:.3e} m² against {made:.3e}",
                    trial.name
                ));
            }
        }
    }
    eprintln!("worst frame: {worst:.3e} m² above the generating pose");
    assert!(failures.is_empty(), "{failures:#?}");
    Some(worst)
}

/// The bug: the first frame's path from the default pose ran into range bounds (shoulder rotation
/// at −90°, elbow at 0°, forearm rotation at a bound) and stopped there, every frame after it
/// following, up to 0.015 m² of weighted squared marker error above the generating pose.
#[test]
fn hamner_trials_far_from_the_default_pose_fit_as_well_as_the_poses_they_were_made_from() {
    if let Some(worst) = fit_no_worse_than_the_generating_poses(false) {
        // Exact markers: the optimum is the generating pose itself.
        assert!(worst > -TOLERANCE_M2);
    }
}

#[test]
fn noisy_hamner_trials_far_from_the_default_pose_fit_no_worse_than_their_generating_poses() {
    if let Some(worst) = fit_no_worse_than_the_generating_poses(true) {
        // 3 mm of noise per axis: the optimum fits the noise a little, below the generating
        // pose's ~3 × (3 mm)².
        assert!(worst < 0.0, "{worst}");
    }
}

/// OpenSim 4.6's IK at accuracy 1e-7 on synthetic Hamner trials, 60 frames each
/// (`tests/data/hamner_ik_bounds_opensim.json`, written by `bench/opensim_ik_bounds.py
/// --write-reference`): its weighted marker error per frame and the generating pose's, both by
/// OpenSim's kinematics. Borelli's is no larger on any frame. The noisy trials hold the arm
/// abducted 90°, in gimbal lock, where a warm-started frame used to stop on the shoulder flexion
/// bound while OpenSim slid along the flexion–rotation valley to a fit up to 3.4e-6 m² better;
/// on `random_30` OpenSim stops on the bounds itself, 2.2e-3 m² above the generating pose.
#[test]
fn synthetic_hamner_trials_fit_no_worse_than_opensim_run_to_convergence() {
    let Some((model, weights)) = hamner() else {
        return;
    };
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("data/hamner_ik_bounds_opensim.json")).unwrap();
    let frames = reference["frames"].as_u64().unwrap() as usize;
    let trials = reference["trials"].as_object().unwrap();
    assert!(trials.len() >= 4);
    let m = &model.model;
    let mut data = Data::new(m);
    let tasks = IkTrialTasks {
        markers: weights.clone(),
        ..IkTrialTasks::default()
    };
    let numbers = |value: &serde_json::Value| -> Vec<f64> {
        value
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let (mut worst, mut failures) = (f64::NEG_INFINITY, Vec::new());
    for (name, values) in trials {
        let trial = synthetic_ik::hamner_trial(&model, name, frames).unwrap();
        let (theirs, made) = (numbers(&values["opensim"]), numbers(&values["generating"]));
        assert_eq!(theirs.len(), frames);
        let solved = solve_ik_trial(
            &model,
            &trial.markers,
            &tasks,
            &ik_tool_settings(1e-7),
            |_, _| {},
        )
        .unwrap();
        for f in 0..frames {
            let q = synthetic_ik::configuration(m, solved.coordinates(f));
            let ours =
                synthetic_ik::weighted_squared_error(m, &mut data, &trial.markers, &weights, f, &q);
            // The same trial, and the two engines' kinematics agree.
            let generating = synthetic_ik::weighted_squared_error(
                m,
                &mut data,
                &trial.markers,
                &weights,
                f,
                &trial.poses[f],
            );
            assert!(
                (generating - made[f]).abs() < 1e-12,
                "{name} frame {f}: {generating} against {}",
                made[f]
            );
            worst = worst.max(ours - theirs[f]);
            if ours > theirs[f] + 1e-9 {
                failures.push(format!(
                    "{name} frame {f}: {ours:.4e} m² against OpenSim's {:.4e}",
                    theirs[f]
                ));
            }
        }
    }
    eprintln!("worst frame: {worst:.3e} m² above OpenSim's");
    assert!(failures.is_empty(), "{failures:#?}");
}

/// OpenSim 4.6 at accuracy 1e-7 (its solution converged) against Borelli at the same accuracy on
/// the Hamner running trial's first 2 s: no frame's weighted marker error is higher than
/// OpenSim's, and every coordinate is within 0.02° (0.02 mm) of OpenSim's: OpenSim stops its
/// forearm rotations ~0.01° inside the 0° bound that Borelli's fit rests on.
#[test]
fn hamner_running_ik_fits_no_worse_than_opensim_run_to_convergence() {
    let (Some(setup_path), Some(reference), Some((model, _))) = (
        shared::shared_file("fixtures/opensim/hamner/subject02_Setup_IK_accuracy1e-7.xml"),
        shared::shared_file(
            "fixtures/opensim/hamner/outputReference/opensim46/ResultsIK_accuracy1e-7/subject02_running_ik.mot",
        ),
        hamner(),
    ) else {
        return;
    };
    let setup = read_ik_setup_file(&setup_path).unwrap();
    let markers = read_trc_file(setup.marker_file.as_ref().unwrap()).unwrap();
    let tasks = IkTrialTasks {
        markers: setup.marker_tasks.clone(),
        coordinates: setup.coordinate_tasks.clone(),
        time_range: Some((0.0, 2.0)),
        ..IkTrialTasks::default()
    };
    let trial = solve_ik_trial(
        &model,
        &markers,
        &tasks,
        &ik_tool_settings(setup.accuracy),
        |_, _| {},
    )
    .unwrap();
    let mut theirs = read_storage_file(&reference).unwrap();
    theirs.to_radians(|label| model.is_rotational(label));
    let m = &model.model;
    let mut data = Data::new(m);
    let (mut worst_gap, mut worst_angle, mut worst_length) = (f64::NEG_INFINITY, 0.0f64, 0.0f64);
    let mut q_theirs = m.default_configuration();
    for (f, frame) in trial.frames.iter().enumerate() {
        let row = theirs.nearest_row(frame.time).unwrap();
        assert!((theirs.times()[row] - frame.time).abs() < 1e-6);
        let ours = trial.coordinates(f);
        for (k, c) in m.coordinates().iter().enumerate() {
            let value = theirs.column(&c.name).unwrap()[row];
            q_theirs[c.q_index.unwrap()] = value;
            let d = (ours[k] - value).abs();
            if model.is_rotational(&c.name) {
                worst_angle = worst_angle.max(d);
            } else {
                worst_length = worst_length.max(d);
            }
        }
        let marker_frame = markers.nearest_frame(frame.time).unwrap();
        let weights = &setup.marker_tasks;
        let q_ours = synthetic_ik::configuration(m, ours);
        let e_ours = synthetic_ik::weighted_squared_error(
            m,
            &mut data,
            &markers,
            weights,
            marker_frame,
            &q_ours,
        );
        let e_theirs = synthetic_ik::weighted_squared_error(
            m,
            &mut data,
            &markers,
            weights,
            marker_frame,
            &q_theirs,
        );
        worst_gap = worst_gap.max(e_ours - e_theirs);
    }
    eprintln!(
        "{} frames: weighted error at most {worst_gap:.3e} m² above OpenSim's; coordinates within \
         {:.4}° and {:.6} m",
        trial.frames.len(),
        worst_angle.to_degrees(),
        worst_length
    );
    assert_eq!(trial.frames.len(), 121);
    assert!(worst_gap <= 1e-9, "{worst_gap}");
    assert!(
        worst_angle.to_degrees() < 0.02,
        "{}°",
        worst_angle.to_degrees()
    );
    assert!(worst_length < 2e-5, "{worst_length} m");
}
