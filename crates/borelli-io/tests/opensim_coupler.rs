//! OpenSim's `CoordinateCouplerConstraint` enforced: arm26 with its shoulder elevation coupled
//! to its elbow flexion (a `LinearFunction`, `r_shoulder_elev = 0.3 r_elbow_flex + 0.1`, and a
//! `SimmSpline`) reads without a warning, forward kinematics of the elbow alone places the
//! shoulder, and inverse kinematics of the elbow-flexion trial keeps the relation in every frame
//! and reproduces OpenSim 4.6's IK of the same models.

use std::path::PathBuf;

use borelli_core::kinematics::inverse::IkSettings;
use borelli_core::kinematics::{forward_kinematics, point_position};
use borelli_core::model::Data;
use borelli_io::opensim::{
    marker_tasks_for_all, read_osim_str, read_trc_file, solve_ik_trial, IkTrialTasks,
    OpenSimFileError, OsimModel,
};
use borelli_io::LoadedModel;

mod shared;

fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/{relative}"))
}

const LINEAR: &str =
    "<LinearFunction name=\"f\"><coefficients> 0.3 0.1</coefficients></LinearFunction>";
const SPLINE: &str =
    "<SimmSpline name=\"f\"><x> 0 0.5 1 1.5 2.5</x><y> 0.1 0.2 0.45 0.5 0.6</y></SimmSpline>";

/// arm26's text with a coupler from `independent` to `dependent` through `function` in its
/// empty `<ConstraintSet>`.
fn with_coupler(arm26: &str, dependent: &str, independent: &str, function: &str) -> String {
    let set = arm26
        .find("<ConstraintSet")
        .expect("arm26 has a ConstraintSet");
    let empty = set + arm26[set..].find("<objects />").expect("an empty one");
    format!(
        "{}<objects>\n<CoordinateCouplerConstraint name=\"shoulder_follows_elbow\">\n\
         <isEnforced>true</isEnforced>\n\
         <coupled_coordinates_function>{function}</coupled_coordinates_function>\n\
         <independent_coordinate_names>{independent}</independent_coordinate_names>\n\
         <dependent_coordinate_name>{dependent}</dependent_coordinate_name>\n\
         <scale_factor>1</scale_factor>\n\
         </CoordinateCouplerConstraint>\n</objects>{}",
        &arm26[..empty],
        &arm26[empty + "<objects />".len()..]
    )
}

fn arm26_text() -> Option<String> {
    Some(std::fs::read_to_string(fixture("arm26/arm26.osim")?).unwrap())
}

fn coupled(text: &str, function: &str) -> OsimModel {
    read_osim_str(
        &with_coupler(text, "r_shoulder_elev", "r_elbow_flex", function),
        "arm26_coupled.osim",
    )
    .unwrap()
}

/// `f(elbow)` of the model's coupler, rad.
fn shoulder_of(model: &OsimModel, elbow: f64) -> f64 {
    model.model.couplers()[0]
        .function
        .evaluate(&[elbow], &mut [0.0])
}

#[test]
fn arm26_with_a_coupler_reads_without_a_warning() {
    let Some(text) = arm26_text() else { return };
    for function in [LINEAR, SPLINE] {
        let model = coupled(&text, function);
        assert!(model.warnings.is_empty(), "{:#?}", model.warnings);
        let couplers = model.model.couplers();
        assert_eq!(couplers.len(), 1);
        let m = &model.model;
        assert_eq!(m.coordinate(couplers[0].dependent).name, "r_shoulder_elev");
        assert_eq!(m.coordinate(couplers[0].independent).name, "r_elbow_flex");
    }
    // The linear coupler is the line it says; the spline passes through its knots (OpenSim 4.6
    // assembles r_shoulder_elev = 0.45 at r_elbow_flex = 1).
    let linear = coupled(&text, LINEAR);
    assert!((shoulder_of(&linear, 1.2) - 0.46).abs() < 1e-15);
    let spline = coupled(&text, SPLINE);
    assert!((shoulder_of(&spline, 1.0) - 0.45).abs() < 1e-15);
}

#[test]
fn forward_kinematics_of_the_elbow_alone_places_the_coupled_shoulder() {
    let Some(text) = arm26_text() else { return };
    let free = read_osim_str(&text, "arm26.osim").unwrap();
    for (function, elbow) in [(LINEAR, 1.2), (SPLINE, 0.8)] {
        let model = coupled(&text, function);
        let m = &model.model;
        let (shoulder_q, elbow_q) = (
            m.coordinate(m.coordinate_id("r_shoulder_elev").unwrap())
                .q_index
                .unwrap(),
            m.coordinate(m.coordinate_id("r_elbow_flex").unwrap())
                .q_index
                .unwrap(),
        );
        let mut q = m.default_configuration();
        q[elbow_q] = elbow;
        m.enforce_couplers(&mut q);
        let shoulder = q[shoulder_q];
        assert!((shoulder - shoulder_of(&model, elbow)).abs() < 1e-15);
        assert!(shoulder > 0.1, "the shoulder moved: {shoulder}");
        // The markers sit where the unconstrained arm puts them with both angles set.
        let mut q_free = free.model.default_configuration();
        q_free[shoulder_q] = shoulder;
        q_free[elbow_q] = elbow;
        let (mut data, mut data_free) = (Data::new(m), Data::new(&free.model));
        forward_kinematics(m, &mut data, &q).unwrap();
        forward_kinematics(&free.model, &mut data_free, &q_free).unwrap();
        for p in m.points() {
            let d = point_position(&data, p.body, &p.location)
                - point_position(&data_free, p.body, &p.location);
            assert!(d.norm() < 1e-15, "{}: {d}", p.name);
        }
    }
}

#[test]
fn ik_of_the_elbow_flexion_trial_keeps_the_coupler_in_every_frame() {
    let (Some(text), Some(trc)) = (arm26_text(), fixture("arm26/arm26_elbow_flex.trc")) else {
        return;
    };
    let markers = read_trc_file(&trc).unwrap();
    let free = read_osim_str(&text, "arm26.osim").unwrap();
    let solve = |model: &OsimModel| {
        let model = LoadedModel::from(model.clone());
        let tasks = IkTrialTasks {
            markers: marker_tasks_for_all(&model, &markers),
            ..IkTrialTasks::default()
        };
        solve_ik_trial(&model, &markers, &tasks, &IkSettings::default(), |_, _| {}).unwrap()
    };
    let unconstrained = solve(&free);
    // OpenSim 4.6's InverseKinematicsTool on the same coupled models (the three markers, weight 1,
    // accuracy 1e-5): frame, r_shoulder_elev and r_elbow_flex in degrees.
    let opensim: [[(usize, f64, f64); 4]; 2] = [
        [
            (30, 5.54792849, -0.60549819),
            (60, 11.13076835, 18.00396799),
            (90, 17.01256629, 37.60996113),
            (120, 19.60883481, 46.26418954),
        ],
        [
            (30, 5.28759751, 2.74275573),
            (60, 8.90859375, 23.03864814),
            (90, 15.91302953, 37.0341429),
            (120, 19.00288356, 42.62778061),
        ],
    ];
    for (function, reference) in [LINEAR, SPLINE].into_iter().zip(opensim) {
        let model = coupled(&text, function);
        let trial = solve(&model);
        assert_eq!(trial.frames.len(), markers.frame_count());
        for (k, shoulder, elbow) in reference {
            let q = trial.coordinates(k);
            let (ds, de) = (q[0].to_degrees() - shoulder, q[1].to_degrees() - elbow);
            eprintln!("frame {k}: Borelli − OpenSim: shoulder {ds:.5}°, elbow {de:.5}°");
            assert!(
                ds.abs() < 0.005 && de.abs() < 0.005,
                "frame {k}: {ds}°, {de}°"
            );
        }
        for (k, frame) in trial.frames.iter().enumerate() {
            let q = trial.coordinates(k);
            let (shoulder, elbow) = (q[0], q[1]);
            assert!(
                (shoulder - shoulder_of(&model, elbow)).abs() < 1e-12,
                "t = {}: shoulder {shoulder}, f(elbow) {}",
                frame.time,
                shoulder_of(&model, elbow)
            );
            // One freedom fewer cannot fit the markers better.
            let other = &unconstrained.frames[k];
            assert!(
                frame.total_squared_error >= other.total_squared_error - 1e-12,
                "t = {}: {} < {}",
                frame.time,
                frame.total_squared_error,
                other.total_squared_error
            );
        }
        eprintln!(
            "rms marker error: coupled {:.5} m, unconstrained {:.5} m",
            trial.rms_error(),
            unconstrained.rms_error()
        );
        assert!(trial.rms_error() > unconstrained.rms_error());
    }
}

#[test]
fn a_coupler_naming_an_unknown_coordinate_is_an_error_at_its_line() {
    let Some(text) = arm26_text() else { return };
    let bad = with_coupler(&text, "r_shoulder_elev", "r_wrist_flex", LINEAR);
    let error = read_osim_str(&bad, "arm26_coupled.osim").unwrap_err();
    assert!(matches!(error, OpenSimFileError::Model { .. }), "{error}");
    let line = bad[..bad.find("<CoordinateCouplerConstraint").unwrap()]
        .lines()
        .count()
        + 1;
    let message = error.to_string();
    assert!(
        message.starts_with(&format!("arm26_coupled.osim:{line}:")),
        "{message}"
    );
    assert!(
        message.contains("independent coordinate 'r_wrist_flex' does not exist"),
        "{message}"
    );
}
