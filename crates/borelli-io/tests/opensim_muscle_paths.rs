//! gait2354's muscle paths, whose conditional and moving points make them change with the pose:
//! lengths and moment arms against OpenSim 4.6's (`tests/data/gait2354_path_reference.json`,
//! written by `bench/opensim_muscle_paths.py`; OpenSim gait2354, Delp et al. 1990; CC BY 3.0),
//! moment arms against finite differences of length, a conditional point switching at its range
//! edges, the knee extensors lengthening with knee flexion; and arm26's wrapped paths
//! shortening (flexors) and lengthening (triceps) with elbow flexion.

use borelli_core::kinematics::{
    active_path_points, forward_kinematics, moment_arms, muscle_length,
};
use borelli_core::model::{Data, Model, MuscleId, PathPointKind, CONDITIONAL_RANGE_TOLERANCE};
use borelli_io::model_file::{read_model_str, write_model};
use borelli_io::opensim::read_osim_file;
use serde_json::Value;

mod shared;

fn gait2354() -> Option<Model> {
    shared::shared_file("fixtures/opensim/gait2354/subject01_simbody.osim")
        .map(|p| read_osim_file(p).unwrap().model)
}

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/gait2354_path_reference.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The default configuration with the pose's coordinates (rad) set.
fn configuration(model: &Model, pose: &Value) -> Vec<f64> {
    let mut q = model.default_configuration();
    for (name, value) in pose.as_object().unwrap() {
        let c = model.coordinate(model.coordinate_id(name).unwrap());
        q[c.q_index.unwrap()] = value.as_f64().unwrap();
    }
    q
}

fn muscle(model: &Model, name: &str) -> MuscleId {
    model
        .muscle_id(name)
        .unwrap_or_else(|| panic!("no muscle {name}"))
}

fn length_at(model: &Model, data: &mut Data, m: MuscleId, q: &[f64]) -> f64 {
    forward_kinematics(model, data, q).unwrap();
    muscle_length(model, data, m)
}

#[test]
fn gait2354_path_lengths_and_moment_arms_match_opensim_4_6_within_1e_9_m() {
    let Some(model) = gait2354() else { return };
    let reference = reference();
    let coordinates: Vec<&str> = reference["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let poses = reference["poses"].as_array().unwrap();
    let muscles = reference["muscles"].as_object().unwrap();
    assert_eq!((poses.len(), muscles.len()), (10, 12));
    let mut data = Data::new(&model);
    let mut arms = vec![0.0; model.nv()];
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for (k, pose) in poses.iter().enumerate() {
        forward_kinematics(&model, &mut data, &configuration(&model, pose)).unwrap();
        for (name, entry) in muscles {
            let m = muscle(&model, name);
            let length = entry["length"][k].as_f64().unwrap();
            let ours = muscle_length(&model, &mut data, m);
            assert!(
                (ours - length).abs() < 1e-9,
                "{name}, pose {k}: length {ours} m, OpenSim {length} m"
            );
            moment_arms(&model, &mut data, m, &mut arms).unwrap();
            for c in &coordinates {
                let v = model.coordinate(model.coordinate_id(c).unwrap()).v_index;
                // The table leaves out the coordinates a muscle does not cross (arms all 0).
                let theirs = entry["moment_arms"][c]
                    .get(k)
                    .map_or(0.0, |x| x.as_f64().unwrap());
                assert!(
                    (arms[v] - theirs).abs() < 1e-9,
                    "{name} about {c}, pose {k}: {} m, OpenSim {theirs} m",
                    arms[v]
                );
                worst = worst.max((arms[v] - theirs).abs());
                checked += 1;
            }
            worst = worst.max((ours - length).abs());
        }
    }
    assert_eq!(checked, 10 * 12 * 10);
    eprintln!("largest difference from OpenSim 4.6: {worst:.3e} m");
}

/// −∂L/∂q by central differences (h = 1e-6 rad) for every muscle about every hip, knee and ankle
/// coordinate, at the reference poses (each at least 0.05 rad from a conditional switch).
#[test]
fn gait2354_moment_arms_are_central_differences_of_length_for_every_muscle() {
    let Some(model) = gait2354() else { return };
    let reference = reference();
    let mut data = Data::new(&model);
    let mut arms = vec![0.0; model.nv()];
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for pose in reference["poses"].as_array().unwrap() {
        let q = configuration(&model, pose);
        for m in (0..model.muscles().len()).map(MuscleId) {
            forward_kinematics(&model, &mut data, &q).unwrap();
            moment_arms(&model, &mut data, m, &mut arms).unwrap();
            for c in pose.as_object().unwrap().keys() {
                let coordinate = model.coordinate(model.coordinate_id(c).unwrap());
                let i = coordinate.q_index.unwrap();
                let (mut plus, mut minus) = (q.clone(), q.clone());
                plus[i] += h;
                minus[i] -= h;
                let fd = -(length_at(&model, &mut data, m, &plus)
                    - length_at(&model, &mut data, m, &minus))
                    / (2.0 * h);
                let r = arms[coordinate.v_index];
                assert!(
                    (r - fd).abs() < 1e-8,
                    "{} about {c}: {r} m, finite differences {fd} m",
                    model.muscle(m).name
                );
                worst = worst.max((r - fd).abs());
            }
        }
    }
    eprintln!("largest difference from finite differences: {worst:.3e} m");
}

/// med_gas_r-P2 takes part while knee_angle_r ∈ [−0.785398, 0.174533] (OpenSim's 1e-5 tolerance
/// included): three points inside, two outside, and the length jumps by the detour through it.
#[test]
fn gait2354_med_gas_conditional_point_switches_at_its_knee_range_edges() {
    let Some(model) = gait2354() else { return };
    let m = muscle(&model, "med_gas_r");
    let knee = model.coordinate(model.coordinate_id("knee_angle_r").unwrap());
    let i = knee.q_index.unwrap();
    let mut data = Data::new(&model);
    let tol = CONDITIONAL_RANGE_TOLERANCE;
    let PathPointKind::Conditional { range, .. } = model.muscle(m).path[1].kind else {
        panic!("med_gas_r-P2 is not conditional");
    };
    assert_eq!(range.map(|x| (x * 1e6).round()), [-785398.0, 174533.0]);
    for (edge, outward) in [(range[0], -1.0), (range[1], 1.0)] {
        let mut q = model.default_configuration();
        let mut at = |knee: f64| {
            q[i] = knee;
            forward_kinematics(&model, &mut data, &q).unwrap();
            let points: Vec<_> = active_path_points(&model, &data, m)
                .map(|p| p.position)
                .collect();
            (points, muscle_length(&model, &mut data, m))
        };
        let (inside, _) = at(edge + outward * 0.5 * tol);
        let (outside, _) = at(edge + outward * 2.0 * tol);
        assert_eq!((inside.len(), outside.len()), (3, 2), "edge {edge}");
        let (through, l_in) = at(edge);
        let (_, l_out) = at(edge + outward * 1.0001 * tol);
        let detour = (through[1] - through[0]).norm() + (through[2] - through[1]).norm()
            - (through[2] - through[0]).norm();
        assert!(detour > 1e-4, "edge {edge}: detour {detour} m");
        // Across the switch the pose barely moves: the jump is the detour.
        assert!(
            ((l_in - l_out) - detour).abs() < 1e-6,
            "edge {edge}: jump {} m, detour {detour} m",
            l_in - l_out
        );
    }
}

/// rect_fem and vas_int run over the front of the knee (moving insertions on the tibia, via
/// points that switch on in deep flexion): both lengthen at every step of knee flexion from 0 to
/// 120° (knee_angle_r from 0 to −2.0944 rad).
#[test]
fn gait2354_rect_fem_and_vas_int_lengthen_with_knee_flexion() {
    let Some(model) = gait2354() else { return };
    let knee = model.coordinate(model.coordinate_id("knee_angle_r").unwrap());
    let i = knee.q_index.unwrap();
    let mut data = Data::new(&model);
    for name in ["rect_fem_r", "vas_int_r"] {
        let m = muscle(&model, name);
        let mut q = model.default_configuration();
        let lengths: Vec<f64> = (0..=120)
            .map(|k| {
                q[i] = -2.0944 * f64::from(k) / 120.0;
                length_at(&model, &mut data, m, &q)
            })
            .collect();
        for (k, w) in lengths.windows(2).enumerate() {
            assert!(w[1] > w[0], "{name} shortens at knee step {k}: {w:?}");
        }
        assert!(
            lengths[120] - lengths[0] > 0.05,
            "{name}: {} m over 120°",
            lengths[120] - lengths[0]
        );
    }
}

/// arm26's paths wrap over its humerus cylinder and ellipsoids: over elbow flexion from 0 to 130°
/// (1° steps, shoulder at 0) the flexors' lengths fall and the triceps' rise at every step.
#[test]
fn arm26_flexors_shorten_and_triceps_lengthen_with_elbow_flexion() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let model = read_osim_file(path).unwrap().model;
    let elbow = model.coordinate(model.coordinate_id("r_elbow_flex").unwrap());
    let i = elbow.q_index.unwrap();
    let mut data = Data::new(&model);
    for (name, flexor) in [
        ("BIClong", true),
        ("BICshort", true),
        ("BRA", true),
        ("TRIlong", false),
        ("TRIlat", false),
        ("TRImed", false),
    ] {
        let m = muscle(&model, name);
        let mut q = model.default_configuration();
        let lengths: Vec<f64> = (0..=130)
            .map(|deg| {
                q[i] = f64::from(deg).to_radians();
                length_at(&model, &mut data, m, &q)
            })
            .collect();
        for (deg, w) in lengths.windows(2).enumerate() {
            let change = w[1] - w[0];
            assert!(
                if flexor { change < 0.0 } else { change > 0.0 },
                "{name} from {deg}° to {}°: {} m to {} m",
                deg + 1,
                w[0],
                w[1]
            );
        }
    }
}

/// gait2354 and arm26 written as Borelli model files and read back keep their conditional and
/// moving points and their wraps: every muscle's length and moment arms at the reference poses
/// (gait2354) and over elbow flexion (arm26) are those of the `.osim` model.
#[test]
fn conditional_moving_and_wrapped_paths_survive_a_model_file() {
    let reference = reference();
    let gait_poses: Vec<Value> = reference["poses"].as_array().unwrap().clone();
    let elbow: Vec<Value> = (0..=26)
        .map(|k| serde_json::json!({ "r_elbow_flex": (5.0 * f64::from(k)).to_radians() }))
        .collect();
    for (file, poses) in [
        ("gait2354/subject01_simbody.osim", gait_poses),
        ("arm26/arm26.osim", elbow),
    ] {
        let Some(path) = shared::shared_file(&format!("fixtures/opensim/{file}")) else {
            return;
        };
        let model = read_osim_file(path).unwrap().model;
        let text = write_model(&model);
        let again = read_model_str(&text, "written.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again.wrap_objects().len(), model.wrap_objects().len());
        let (mut data, mut data_again) = (Data::new(&model), Data::new(&again));
        let (mut arms, mut arms_again) = (vec![0.0; model.nv()], vec![0.0; again.nv()]);
        for pose in &poses {
            let q = configuration(&model, pose);
            forward_kinematics(&model, &mut data, &q).unwrap();
            forward_kinematics(&again, &mut data_again, &configuration(&again, pose)).unwrap();
            for (m, muscle) in model.muscles().iter().enumerate() {
                let m2 = self::muscle(&again, &muscle.name);
                let (l, l2) = (
                    muscle_length(&model, &mut data, MuscleId(m)),
                    muscle_length(&again, &mut data_again, m2),
                );
                assert!(
                    (l - l2).abs() < 1e-12,
                    "{file} {}: {l} vs {l2}",
                    muscle.name
                );
                moment_arms(&model, &mut data, MuscleId(m), &mut arms).unwrap();
                moment_arms(&again, &mut data_again, m2, &mut arms_again).unwrap();
                for c in model.coordinates() {
                    let c2 = again.coordinate(again.coordinate_id(&c.name).unwrap());
                    let (r, r2) = (arms[c.v_index], arms_again[c2.v_index]);
                    assert!(
                        (r - r2).abs() < 1e-10,
                        "{file} {} about {}",
                        muscle.name,
                        c.name
                    );
                }
            }
        }
    }
}
