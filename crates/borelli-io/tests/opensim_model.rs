//! OpenSim models (`.osim`) read from OpenSim's own arm26 and gait2354 examples in
//! `shared/fixtures/opensim`: their bodies, coordinates, markers and muscles to the numbers the
//! files hold, the gait model's forward kinematics against the walk's measured markers, and
//! randomly mutated files that give errors placed in the text, never a panic.

use std::path::PathBuf;
use std::sync::OnceLock;

use approx::assert_relative_eq;
use borelli_core::kinematics::{forward_kinematics, point_position};
use borelli_core::model::{Data, PathPointKind, PointKind, Quadrant, WrapMethod, WrapShape};
use borelli_core::muscle::{
    ActivationDynamics, CurveSet, MusclePhysiology, MuscleTendonParameters, TendonModel,
    Thelen2003Curves,
};
use borelli_core::spatial::Vec3;
use borelli_io::opensim::{
    read_ik_setup_file, read_osim_file, read_osim_file_parts, read_osim_str, read_osim_str_parts,
    read_storage_file, read_trc_file, MotionType, OpenSimFileError, OsimModel, OsimParts,
};
use proptest::prelude::*;

mod shared;

fn fixture(relative: &str) -> Option<PathBuf> {
    shared::shared_file(&format!("fixtures/opensim/{relative}"))
}

/// The Thelen 2003 curve parameters arm26 and gait2354 give every muscle: `KshapeActive` 0.5,
/// `KshapePassive` 4, `FmaxMuscleStrain` 0.6, `FmaxTendonStrain` 0.033, `Af` 0.3, `Flen` 1.8.
const ARM26_CURVES: Thelen2003Curves = Thelen2003Curves {
    active_shape: 0.5,
    passive_shape: 4.0,
    passive_strain_at_one_norm_force: 0.6,
    tendon_strain_at_one_norm_force: 0.033,
    force_velocity_curvature: 0.3,
    lengthening_plateau: 1.8,
};

/// The physiology of the model's muscle `name`.
fn physiology(model: &borelli_core::model::Model, name: &str) -> MusclePhysiology {
    let muscle = model.muscle(model.muscle_id(name).unwrap());
    muscle
        .physiology
        .unwrap_or_else(|| panic!("{name} has its physiology"))
}

fn arm26() -> Option<OsimModel> {
    fixture("arm26/arm26.osim").map(|p| read_osim_file(p).unwrap())
}

fn gait2354() -> Option<OsimModel> {
    fixture("gait2354/subject01_simbody.osim").map(|p| read_osim_file(p).unwrap())
}

fn count(osim: &OsimModel, component: &str) -> usize {
    osim.warnings
        .iter()
        .filter(|w| w.component.starts_with(component))
        .count()
}

// The file writes the shoulder's range, −π/2 to π, rounded to 8 decimals.
#[allow(clippy::approx_constant)]
#[test]
fn arm26_has_three_bodies_two_coordinates_and_six_thelen_muscles_with_the_files_parameters() {
    let Some(arm) = arm26() else { return };
    let model = &arm.model;
    assert_eq!(model.bodies().len(), 4);
    assert_eq!(model.bodies()[0].name, "ground");
    assert_relative_eq!(model.gravity().y, -9.8066, epsilon = 1e-12);
    let humerus = &model.bodies()[model.body_id("r_humerus").unwrap().0];
    assert_relative_eq!(humerus.mass, 1.864572, epsilon = 1e-12);
    assert_relative_eq!(humerus.centre_of_mass.y, -0.180496, epsilon = 1e-12);
    assert_relative_eq!(humerus.inertia[(1, 1)], 0.004551, epsilon = 1e-12);

    let names: Vec<&str> = model
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["r_shoulder_elev", "r_elbow_flex"]);
    let shoulder = &model.coordinates()[0];
    assert_relative_eq!(shoulder.range[0], -1.57079633, epsilon = 1e-12);
    assert_relative_eq!(shoulder.range[1], 3.14159265, epsilon = 1e-12);
    let elbow = &model.coordinates()[1];
    assert_eq!(elbow.range, [0.0, 2.26892803]);
    assert_eq!((shoulder.default_value, elbow.default_value), (0.0, 0.0));
    assert!(arm
        .coordinates
        .iter()
        .all(|c| c.motion_type == MotionType::Rotational && !c.clamped));

    assert_eq!(model.muscles().len(), 6);
    // TRIlong's <Thelen2003Muscle>: every value as the file writes it.
    let tri = physiology(model, "TRIlong");
    assert_eq!(
        tri,
        MusclePhysiology {
            parameters: MuscleTendonParameters {
                max_isometric_force: 798.52,
                optimal_fibre_length: 0.134,
                tendon_slack_length: 0.143,
                pennation_at_optimum: 0.20943951,
                max_contraction_velocity: 10.0,
            },
            curves: Some(CurveSet::Thelen2003(ARM26_CURVES)),
            tendon: TendonModel::Compliant,
            activation: Some(ActivationDynamics::thelen_2003(0.01, 0.04).unwrap()),
        }
    );
    let bic = physiology(model, "BIClong").parameters;
    assert_eq!(
        (
            bic.max_isometric_force,
            bic.optimal_fibre_length,
            bic.tendon_slack_length
        ),
        (624.3, 0.1157, 0.2723)
    );
    assert_eq!(bic.pennation_at_optimum, 0.0);
    let tri_model = &model.muscles()[model.muscle_id("TRIlong").unwrap().0];
    assert_eq!(tri_model.capacity.max_isometric_force, Some(798.52));
    assert_eq!(model.point(tri_model.path[0].point).name, "TRIlong-P1");
    assert_eq!(
        model.point(tri_model.path[0].point).kind,
        PointKind::MuscleAttachment
    );
}

#[test]
fn arm26_reads_its_four_wrap_surfaces_and_seven_path_wraps() {
    let Some(arm) = arm26() else { return };
    let model = &arm.model;
    let names: Vec<&str> = model
        .wrap_objects()
        .iter()
        .map(|w| w.name.as_str())
        .collect();
    assert_eq!(names, ["TRIlongglen", "TRIlonghh", "BIClonghh", "TRI"]);
    let tri = model.wrap_object(model.wrap_object_id("TRI").unwrap());
    assert_eq!(model.body(tri.body).name, "r_humerus");
    assert_eq!(
        tri.shape,
        WrapShape::Cylinder {
            radius: 0.016,
            length: 0.05
        }
    );
    assert_eq!(tri.quadrant, Quadrant::All);
    assert_eq!(tri.pose.translation, Vec3::new(0.0028, -0.2919, -0.0069));
    // xyz_body_rotation −0.14015 −0.00628319 0.154985: R = Rx Ry Rz, so R[0][2] = sin θy.
    assert_relative_eq!(
        tri.pose.rotation[(0, 2)],
        (-0.00628319f64).sin(),
        epsilon = 1e-15
    );
    let bic = model.wrap_object(model.wrap_object_id("BIClonghh").unwrap());
    assert_eq!(
        bic.shape,
        WrapShape::Ellipsoid {
            semi_axes: Vec3::new(0.025, 0.02, 0.02)
        }
    );
    assert_eq!(bic.quadrant, Quadrant::Negative(1));
    let glen = model.wrap_object(model.wrap_object_id("TRIlongglen").unwrap());
    assert_eq!(
        (model.body(glen.body).name.as_str(), glen.quadrant),
        ("base", Quadrant::Positive(0))
    );

    let wraps = |name: &str| model.muscle(model.muscle_id(name).unwrap()).wraps.clone();
    let total: usize = model.muscles().iter().map(|m| m.wraps.len()).sum();
    assert_eq!(total, 7);
    let over = |name: &str| -> Vec<String> {
        wraps(name)
            .iter()
            .map(|w| model.wrap_object(w.wrap_object).name.clone())
            .collect()
    };
    assert_eq!(over("TRIlong"), ["TRI", "TRIlonghh", "TRIlongglen"]);
    // BIClong's range "2 3" (1-based) is its second and third points.
    assert_eq!(wraps("BIClong")[0].range, Some([1, 2]));
    assert_eq!(wraps("BIClong")[0].method, WrapMethod::Hybrid);
    assert_eq!(wraps("TRIlat")[0].range, None);
    // Everything in arm26 is represented: it loads without a warning.
    assert!(arm.warnings.is_empty(), "{:?}", arm.warnings);
    assert_eq!(count(&arm, "Wrap") + count(&arm, "PathWrap"), 0);
}

#[test]
fn gait2354_has_23_coordinates_54_muscles_39_markers_and_weighs_72_6_kg() {
    let Some(gait) = gait2354() else { return };
    let model = &gait.model;
    assert_eq!(model.coordinates().len(), 23);
    assert_eq!(model.muscles().len(), 54);
    assert!(model.muscles().iter().all(|m| m.physiology.is_some()));
    let markers = model
        .points()
        .iter()
        .filter(|p| p.kind == PointKind::Marker)
        .count();
    assert_eq!(markers, 39);
    assert!(
        (model.total_mass() - 72.6).abs() < 0.1,
        "{}",
        model.total_mass()
    );
    let ty = model.coordinate_id("pelvis_ty").unwrap();
    assert_relative_eq!(model.coordinate(ty).default_value, 1.015, epsilon = 1e-12);
    let motion = |name: &str| {
        gait.coordinates
            .iter()
            .find(|c| c.name == name)
            .unwrap()
            .motion_type
    };
    assert_eq!(motion("knee_angle_r"), MotionType::Rotational);
    assert_eq!(motion("pelvis_tx"), MotionType::Translational);
    // med_gas_r's and soleus_r's <Thelen2003Muscle>, as the file writes them.
    let med_gas = physiology(model, "med_gas_r");
    assert_eq!(
        med_gas.parameters,
        MuscleTendonParameters {
            max_isometric_force: 2500.0,
            optimal_fibre_length: 0.090128703356219,
            tendon_slack_length: 0.360514813424876,
            pennation_at_optimum: 0.29670597,
            max_contraction_velocity: 10.0,
        }
    );
    let soleus = physiology(model, "soleus_r");
    assert_eq!(
        (
            soleus.parameters.max_isometric_force,
            soleus.parameters.optimal_fibre_length,
            soleus.parameters.tendon_slack_length,
            soleus.parameters.pennation_at_optimum,
        ),
        (4000.0, 0.05028880287293, 0.25144401436465, 0.43633231)
    );
    for p in [med_gas, soleus] {
        assert_eq!(p.curves, Some(CurveSet::Thelen2003(ARM26_CURVES)));
        assert_eq!(p.tendon, TendonModel::Compliant);
        let activation = p.activation.unwrap();
        assert_eq!(
            (
                activation.activation_time_constant(),
                activation.deactivation_time_constant()
            ),
            (0.01, 0.04)
        );
    }
    // Origin P1 on the femur, the conditional P2, insertion P3 on the calcaneus.
    assert_eq!(
        model.muscles()[model.muscle_id("med_gas_r").unwrap().0]
            .path
            .len(),
        3
    );
}

/// The skeleton alone, as inverse kinematics and dynamics read it: the same bodies, joints,
/// coordinates and markers, the same poses, and no muscle nor muscle point.
#[test]
fn gait2354_read_without_its_muscles_is_the_same_skeleton() {
    let Some(path) = fixture("gait2354/subject01_simbody.osim") else {
        return;
    };
    let (all, skeleton) = (
        read_osim_file(&path).unwrap(),
        read_osim_file_parts(&path, OsimParts::SKELETON).unwrap(),
    );
    assert!(skeleton.model.muscles().is_empty());
    assert_eq!(skeleton.model.bodies(), all.model.bodies());
    assert_eq!(skeleton.model.coordinates(), all.model.coordinates());
    assert_eq!(skeleton.coordinates, all.coordinates);
    let markers = |osim: &OsimModel| -> Vec<_> {
        osim.model
            .points()
            .iter()
            .filter(|p| p.kind == PointKind::Marker)
            .cloned()
            .collect()
    };
    assert_eq!(markers(&skeleton), markers(&all));
    assert!(skeleton
        .model
        .points()
        .iter()
        .all(|p| p.kind == PointKind::Marker));
    let q: Vec<f64> = all
        .model
        .coordinates()
        .iter()
        .map(|c| c.default_value + 0.1)
        .collect();
    let (mut a, mut b) = (Data::new(&all.model), Data::new(&skeleton.model));
    forward_kinematics(&all.model, &mut a, &q).unwrap();
    forward_kinematics(&skeleton.model, &mut b, &q).unwrap();
    for body in 0..all.model.bodies().len() {
        let id = borelli_core::model::BodyId(body);
        assert_eq!(a.body_pose(id), b.body_pose(id), "body {body}");
    }
}

/// Leaving the muscles out leaves the other forces reported, and the muscles named.
#[test]
fn a_model_read_without_its_muscles_still_reports_its_other_forces() {
    let text = r#"<OpenSimDocument Version="40000"><Model name="m">
  <BodySet><objects><Body name="b"><mass>1</mass></Body></objects></BodySet>
  <JointSet><objects><PinJoint name="j"><socket_parent_frame>ground_offset</socket_parent_frame>
    <socket_child_frame>b_offset</socket_child_frame>
    <coordinates><Coordinate name="q"/></coordinates>
    <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent></PhysicalOffsetFrame>
      <PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent></PhysicalOffsetFrame></frames>
  </PinJoint></objects></JointSet>
  <ForceSet><objects>
    <Thelen2003Muscle name="broken"><max_isometric_force>not a number</max_isometric_force></Thelen2003Muscle>
    <CoordinateLimitForce name="limit"/>
  </objects></ForceSet>
</Model></OpenSimDocument>"#;
    let osim = read_osim_str_parts(text, "m.osim", OsimParts::SKELETON).unwrap();
    assert!(osim.model.muscles().is_empty());
    assert_eq!(osim.unread_muscles, ["broken"]);
    assert_eq!(osim.warnings.len(), 1, "{:?}", osim.warnings);
    assert!(
        osim.warnings[0].component.contains("limit"),
        "{:?}",
        osim.warnings
    );
    // Read whole, the broken muscle is an error.
    assert!(read_osim_str(text, "m.osim").is_err());
}

// The file writes the range −45° to 10° rounded to 6 decimals.
#[allow(clippy::approx_constant)]
#[test]
fn gait2354_reads_its_twelve_conditional_and_four_moving_path_points() {
    let Some(gait) = gait2354() else { return };
    let model = &gait.model;
    let kinds = |conditional: bool| -> Vec<String> {
        model
            .muscles()
            .iter()
            .flat_map(|m| &m.path)
            .filter(|p| match p.kind {
                PathPointKind::Conditional { .. } => conditional,
                PathPointKind::Moving { .. } => !conditional,
                PathPointKind::Fixed => false,
            })
            .map(|p| model.point(p.point).name.clone())
            .collect()
    };
    assert_eq!(kinds(true).len(), 12);
    assert_eq!(kinds(false).len(), 4);
    assert!(kinds(false).contains(&"rect_fem_r-P3".to_string()));
    let med_gas = &model.muscles()[model.muscle_id("med_gas_r").unwrap().0];
    let PathPointKind::Conditional { coordinate, range } = med_gas.path[1].kind else {
        panic!("med_gas_r-P2 is not conditional: {:?}", med_gas.path[1]);
    };
    assert_eq!(model.point(med_gas.path[1].point).name, "med_gas_r-P2");
    assert_eq!(model.coordinate(coordinate).name, "knee_angle_r");
    assert_eq!(range, [-0.785398, 0.174533]);
    // No path point is left out or frozen: gait2354 loads without a warning.
    assert_eq!(count(&gait, "ConditionalPathPoint"), 0);
    assert_eq!(count(&gait, "MovingPathPoint"), 0);
    assert_eq!(count(&gait, "Wrap"), 0);
    assert!(gait.warnings.is_empty(), "{:?}", gait.warnings);
}

/// The knee's translations are splines of its angle (gait2354's `knee_r` spatial transform):
/// the tibia's origin in the femur frame at 0 and at −90°, against the splines' knots scaled by
/// 1.14724.
#[test]
fn gait2354_knee_translation_follows_its_angle_through_the_spline() {
    let Some(gait) = gait2354() else { return };
    let model = &gait.model;
    let knee = model.coordinate_id("knee_angle_r").unwrap();
    let femur = model.body_id("femur_r").unwrap();
    let tibia = model.body_id("tibia_r").unwrap();
    let mut data = Data::new(model);
    let mut tibia_in_femur = |angle: f64| {
        let mut q = model.default_configuration();
        q[model.coordinate(knee).q_index.unwrap()] = angle;
        forward_kinematics(model, &mut data, &q).unwrap();
        let origin = data.body_pose(tibia).translation;
        data.body_pose(femur).inverse_transform_point(&origin)
    };
    let straight = tibia_in_femur(0.0);
    // Between the knots −0.174533 (−0.0031) and 0.197344 (−0.005227) of x, 0.159149 (−0.395264)
    // and −0.174533 (−0.3966) of y.
    assert!(straight.x < -0.0031 * 1.14724 && straight.x > -0.005227 * 1.14724);
    assert!(straight.y < -0.395264 * 1.14724 && straight.y > -0.3966 * 1.14724);
    let bent = tibia_in_femur(-std::f64::consts::FRAC_PI_2);
    // Between the x knots −1.74533 (0.00179) and −1.39626 (0.00411).
    assert!(
        bent.x > 0.00179 * 1.14724 && bent.x < 0.00411 * 1.14724,
        "{bent:?}"
    );
    assert!(bent.y < -0.4082 * 1.14724 && bent.y > -0.4226 * 1.14724);
    assert_relative_eq!(straight.z, 0.0, epsilon = 1e-12);
}

/// The reference IK's first frame (OpenSim's solution for the walk's first marker frame) puts the
/// model's markers on the measured ones: the joints, offsets, Euler angles and splines together.
/// The error is weighed as the IK setup weighs the markers, as OpenSim's IK minimizes it; the
/// unweighted RMS (2.15 cm) is larger through the two acromion markers (6–8 cm, weight 0.5),
/// which OpenSim's own solution leaves that far off.
#[test]
fn gait2354_markers_at_the_reference_ik_first_frame_lie_within_2_cm_weighted_rms_of_the_trc() {
    let (Some(model_path), Some(ik_path), Some(trc_path), Some(setup_path)) = (
        fixture("gait2354/subject01_simbody.osim"),
        fixture("gait2354/OutputReference/subject01_walk1_ik.mot"),
        fixture("gait2354/subject01_walk1.trc"),
        fixture("gait2354/subject01_Setup_IK.xml"),
    ) else {
        return;
    };
    let gait = read_osim_file(model_path).unwrap();
    let model = &gait.model;
    let mut ik = read_storage_file(ik_path).unwrap();
    let rotational: Vec<String> = gait
        .coordinates
        .iter()
        .filter(|c| c.motion_type == MotionType::Rotational)
        .map(|c| c.name.clone())
        .collect();
    ik.to_radians(|label| rotational.iter().any(|r| r == label));
    let time = ik.times()[0];
    let mut q = model.default_configuration();
    for c in model.coordinates() {
        q[c.q_index.unwrap()] = ik.column(&c.name).unwrap()[0];
    }
    let trc = read_trc_file(trc_path).unwrap();
    let setup = read_ik_setup_file(setup_path).unwrap();
    let frame = trc.nearest_frame(time).unwrap();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q).unwrap();
    let (mut weighted, mut weights, mut squares, mut lower_limb_max) = (0.0, 0.0, 0.0, 0.0f64);
    let mut n = 0;
    for point in model
        .points()
        .iter()
        .filter(|p| p.kind == PointKind::Marker)
    {
        let Some(measured) = trc
            .marker_index(&point.name)
            .and_then(|i| trc.position(frame, i))
        else {
            continue;
        };
        let task = setup
            .marker_tasks
            .iter()
            .find(|t| t.name == point.name && t.apply)
            .unwrap();
        let error = (point_position(&data, point.body, &point.location) - measured).norm();
        weighted += task.weight * error * error;
        weights += task.weight;
        squares += error * error;
        n += 1;
        if !["Sternum", "R.Acromium", "L.Acromium", "Top.Head"].contains(&point.name.as_str()) {
            lower_limb_max = lower_limb_max.max(error);
        }
    }
    assert_eq!(n, 31, "markers in the model and the walk");
    let weighted_rms = (weighted / weights).sqrt();
    let rms = (squares / n as f64).sqrt();
    eprintln!("{n} markers: weighted RMS {weighted_rms:.4} m, RMS {rms:.4} m, pelvis and legs max {lower_limb_max:.4} m");
    assert!(weighted_rms < 0.02, "weighted RMS {weighted_rms} m");
    assert!(rms < 0.025, "RMS {rms} m");
    assert!(
        lower_limb_max < 0.03,
        "pelvis and legs max {lower_limb_max} m"
    );
}

#[test]
fn a_socket_that_names_no_frame_is_an_error_at_its_joint() {
    let text = r#"<OpenSimDocument Version="40000"><Model name="m">
<BodySet><objects><Body name="a"><mass>1</mass><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects>
  <PinJoint name="pin">
    <socket_parent_frame>/ground</socket_parent_frame>
    <socket_child_frame>/bodyset/b</socket_child_frame>
    <coordinates><Coordinate name="q"/></coordinates>
  </PinJoint>
</objects></JointSet></Model></OpenSimDocument>"#;
    let error = read_osim_str(text, "m.osim").unwrap_err();
    assert!(
        error
            .to_string()
            .starts_with("m.osim:4:3: expected a frame"),
        "{error}"
    );
}

#[test]
fn pin_slider_and_offset_frames_turn_and_move_as_opensim_says() {
    // A pin about the joint frame's Z, its parent frame turned 90° about X (so Z points along −Y
    // of ground), then a slider along X.
    let text = r#"<OpenSimDocument Version="40000"><Model name="m">
<gravity>0 0 -9.8</gravity>
<BodySet><objects>
  <Body name="a"><mass>1</mass><inertia>1 1 1 0 0 0</inertia></Body>
  <Body name="b"><mass>2</mass><mass_center>0.1 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet><objects>
  <PinJoint name="pin">
    <socket_parent_frame>g</socket_parent_frame>
    <socket_child_frame>/bodyset/a</socket_child_frame>
    <coordinates><Coordinate name="turn"><range>-1 2</range><default_value>0.5</default_value></Coordinate></coordinates>
    <frames><PhysicalOffsetFrame name="g"><socket_parent>/ground</socket_parent>
      <translation>0 1 0</translation><orientation>1.5707963267948966 0 0</orientation></PhysicalOffsetFrame></frames>
  </PinJoint>
  <SliderJoint name="slide">
    <socket_parent_frame>/bodyset/a</socket_parent_frame>
    <socket_child_frame>b_offset</socket_child_frame>
    <coordinates><Coordinate name="shift"><locked>true</locked><clamped>true</clamped></Coordinate></coordinates>
    <frames><PhysicalOffsetFrame name="b_offset"><socket_parent>../../../bodyset/b</socket_parent>
      <translation>0.2 0 0</translation></PhysicalOffsetFrame></frames>
  </SliderJoint>
</objects></JointSet>
<MarkerSet><objects><Marker name="tip"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0.5 0 0</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>"#;
    let osim = read_osim_str(text, "m.osim").unwrap();
    assert!(osim.warnings.is_empty(), "{:?}", osim.warnings);
    let model = &osim.model;
    assert_eq!(model.gravity().z, -9.8);
    assert!(model.coordinates()[1].locked);
    assert_eq!(osim.coordinates[1].motion_type, MotionType::Translational);
    let mut data = Data::new(model);
    let (turn, shift) = (std::f64::consts::FRAC_PI_2, 0.3);
    forward_kinematics(model, &mut data, &[turn, shift]).unwrap();
    let tip = model.point(model.point_id("tip").unwrap());
    let p = point_position(&data, tip.body, &tip.location);
    // In a: the slider frame's origin is 0.3 along X; b's origin sits 0.2 before its joint frame,
    // so the tip is at 0.3 − 0.2 + 0.5 = 0.6 along a's X. a's X is turned 90° about the pin's Z,
    // which is ground's −Y: a's X is ground's Z... (Rx(90°)·Rz(90°) maps X to Z).
    assert_relative_eq!(
        p,
        borelli_core::spatial::Vec3::new(0.0, 1.0, 0.6),
        epsilon = 1e-12
    );
}

fn arm26_text() -> Option<&'static str> {
    static TEXT: OnceLock<Option<String>> = OnceLock::new();
    TEXT.get_or_init(|| fixture("arm26/arm26.osim").map(|p| std::fs::read_to_string(p).unwrap()))
        .as_deref()
}

fn line_of(error: &OpenSimFileError) -> usize {
    error
        .location()
        .line_column
        .unwrap_or_else(|| panic!("no line in {error}"))
        .0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// arm26.osim with a piece cut out or replaced by tokens the reader looks at gives a model or
    /// an error with a line and column, never a panic.
    #[test]
    fn mutated_arm26_never_panics_and_errors_name_a_line(
        at in 0.0f64..1.0,
        cut in 0usize..60,
        insert in proptest::collection::vec(
            prop_oneof![
                Just("<"), Just("/>"), Just("</objects>"), Just("NaN"), Just(" 1e999"), Just("-"),
                Just("<Constant><value>x</value></Constant>"), Just("/bodyset/nowhere"), Just(".."),
                Just("<PathPoint name=\"p\"/>"), Just("0 0"), Just("true"), Just("é"),
                Just("</Thelen2003Muscle>"), Just("<Thelen2003Muscle>"), Just("<!--"), Just("-->"),
                Just("\""), Just("<![CDATA["),
            ],
            0..3,
        ),
    ) {
        let Some(text) = arm26_text() else { return Ok(()) };
        let mut start = ((text.len() as f64) * at) as usize;
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = (start + cut).min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let mutated = format!("{}{}{}", &text[..start], insert.concat(), &text[end..]);
        let whole = read_osim_str(&mutated, "arm26.osim");
        // Read without its muscles, whose content is then passed over unread.
        let skeleton = read_osim_str_parts(&mutated, "arm26.osim", OsimParts::SKELETON);
        if whole.is_ok() {
            prop_assert!(skeleton.is_ok(), "{:?}", skeleton.err());
        }
        for error in [whole.err(), skeleton.err()].into_iter().flatten() {
            // A model error names an element when it names something the file declares.
            if !matches!(error, OpenSimFileError::Model { .. }) {
                prop_assert!(line_of(&error) >= 1, "{}", error);
            }
        }
    }
}
