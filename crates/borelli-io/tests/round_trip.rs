//! A model written with `write_model` reads back as the same model, for every joint kind.

use approx::assert_relative_eq;
use borelli_core::model::{
    BodySpec, CoordinateFunction, CoordinateSpec, CouplerSpec, CustomJoint, JointKind, JointSpec,
    Model, ModelBuilder, MuscleCapacity, MuscleSpec, PointKind, PointSpec, TransformAxis,
};
use borelli_core::spatial::{rotation_about, Mat3, Transform, Vec3};
use borelli_io::model_file::{read_model_str, write_model};

fn body(name: &str, mass: f64) -> BodySpec {
    BodySpec {
        name: name.into(),
        mass,
        centre_of_mass: Vec3::new(0.01, -0.2, 0.003),
        inertia: Mat3::new(
            0.1, 0.002, -0.001, 0.002, 0.05, 0.0005, -0.001, 0.0005, 0.09,
        ),
    }
}

fn placed(x: f64, angles: [f64; 3]) -> Transform {
    Transform {
        rotation: rotation_about(&Vec3::x(), angles[0])
            * rotation_about(&Vec3::y(), angles[1])
            * rotation_about(&Vec3::z(), angles[2]),
        translation: Vec3::new(x, -0.4, 0.05),
    }
}

/// A chain through every joint kind, with offsets, ranges, locks, a coordinate coupler, points
/// and a muscle.
fn every_joint_kind() -> Model {
    let mut b = ModelBuilder::new("every \"joint\" kind");
    b.set_gravity(Vec3::new(0.0, -9.80665, 0.1));
    let names = [
        "pelvis",
        "thigh",
        "shank",
        "foot",
        "toes",
        "arm",
        "hand",
        "head",
        "block",
        "knee_body",
    ];
    for (i, n) in names.iter().enumerate() {
        b.add_body(body(n, 1.0 + i as f64));
    }
    b.add_body(BodySpec {
        name: "frame".into(),
        mass: 0.0,
        centre_of_mass: Vec3::zeros(),
        inertia: Mat3::zeros(),
    });
    let deg = f64::to_radians;
    let joints = [
        JointSpec::new("root", JointKind::Free, "ground", "pelvis"),
        JointSpec::new(
            "hip",
            JointKind::Gimbal {
                axes: [Vec3::z(), Vec3::x(), Vec3::y()],
            },
            "pelvis",
            "thigh",
        )
        .at(placed(-0.07, [0.1, -0.2, 0.3]))
        .with_coordinates(vec![
            CoordinateSpec::new("hip_flexion", [deg(-30.0), deg(120.0)]),
            CoordinateSpec::new("hip_adduction", [deg(-50.0), deg(30.0)]).with_default(deg(5.0)),
            CoordinateSpec::new("hip_rotation", [deg(-40.0), deg(45.0)]).locked(),
        ]),
        JointSpec::new(
            "knee",
            JointKind::Revolute {
                axis: Vec3::new(0.0, 0.0, -1.0),
            },
            "thigh",
            "shank",
        )
        .at(placed(0.0, [0.0, 0.0, 0.0]))
        .with_coordinates(vec![CoordinateSpec::new("knee_flexion", [0.0, deg(140.0)])]),
        JointSpec::new(
            "ankle",
            JointKind::Universal {
                axes: [Vec3::z(), Vec3::x()],
            },
            "shank",
            "foot",
        ),
        JointSpec::new("mtp", JointKind::Weld, "foot", "toes").at(placed(0.18, [0.0, 0.0, 0.2])),
        JointSpec::new("shoulder", JointKind::Spherical, "pelvis", "arm")
            .at(placed(0.0, [0.0, std::f64::consts::FRAC_PI_2, 0.4])),
        JointSpec::new("wrist", JointKind::Planar, "arm", "hand").with_coordinates(vec![
            CoordinateSpec::new("wrist_rz", [deg(-70.0), deg(80.0)]),
            CoordinateSpec::new("wrist_tx", [-0.01, 0.01]).with_default(0.002),
            CoordinateSpec::unbounded("wrist_ty"),
        ]),
        JointSpec::new(
            "neck",
            JointKind::Prismatic {
                axis: Vec3::new(0.0, 2.0, 0.0),
            },
            "pelvis",
            "head",
        ),
        JointSpec::new("bench", JointKind::Weld, "ground", "block"),
        JointSpec::new(
            "tibiofemoral",
            JointKind::Custom(Box::new(CustomJoint {
                coordinate_count: 2,
                rotations: [
                    TransformAxis::coordinate(Vec3::z(), 0),
                    TransformAxis {
                        axis: Vec3::x(),
                        function: CoordinateFunction::LinearCombination {
                            coefficients: vec![0.1, -0.2],
                            intercept: 0.01,
                        },
                        coordinates: vec![0, 1],
                    },
                    TransformAxis::fixed(Vec3::y()),
                ],
                translations: [
                    TransformAxis {
                        axis: Vec3::x(),
                        function: CoordinateFunction::NaturalCubicSpline {
                            x: vec![-2.094, -1.0, 0.0],
                            y: vec![-0.0032, 0.00179, -0.0052],
                        },
                        coordinates: vec![0],
                    },
                    TransformAxis {
                        axis: Vec3::y(),
                        function: CoordinateFunction::Multiplier {
                            scale: 1.2,
                            function: Box::new(CoordinateFunction::Polynomial {
                                coefficients: vec![-0.4, 0.01, 0.002],
                            }),
                        },
                        coordinates: vec![0],
                    },
                    TransformAxis {
                        axis: Vec3::z(),
                        function: CoordinateFunction::Constant { value: 0.003 },
                        coordinates: vec![],
                    },
                ],
            })),
            "block",
            "knee_body",
        )
        .with_coordinates(vec![
            CoordinateSpec::new("knee_angle", [deg(-120.0), deg(10.0)]),
            CoordinateSpec::new("knee_adduction", [deg(-5.0), deg(5.0)]),
        ]),
        JointSpec::new("marker_frame", JointKind::Weld, "knee_body", "frame"),
    ];
    for j in joints {
        b.add_joint(j);
    }
    b.add_point(PointSpec {
        name: "toe tip".into(),
        body: "toes".into(),
        location: Vec3::new(0.05, -0.01, 0.0),
        kind: PointKind::Landmark,
    });
    b.add_point(PointSpec {
        name: "RASI".into(),
        body: "pelvis".into(),
        location: Vec3::new(0.02, 0.0, 0.13),
        kind: PointKind::Marker,
    });
    b.add_point(PointSpec {
        name: "rf_origin".into(),
        body: "pelvis".into(),
        location: Vec3::new(0.03, -0.03, 0.1),
        kind: PointKind::MuscleAttachment,
    });
    b.add_point(PointSpec {
        name: "rf_insertion".into(),
        body: "shank".into(),
        location: Vec3::new(0.05, -0.02, 0.0),
        kind: PointKind::MuscleAttachment,
    });
    b.add_coupler(CouplerSpec {
        name: "adduction_follows_flexion".into(),
        dependent: "knee_adduction".into(),
        independent: "knee_angle".into(),
        function: CoordinateFunction::SimmSpline {
            x: vec![deg(-120.0), deg(-60.0), 0.0, deg(10.0)],
            y: vec![deg(3.0), deg(1.5), 0.0, deg(-0.5)],
        },
    });
    b.add_muscle(
        MuscleSpec::new(
            "rectus_femoris",
            vec!["rf_origin".into(), "rf_insertion".into()],
        )
        .with_capacity(MuscleCapacity {
            pcsa: Some(13.5e-4),
            max_isometric_force: None,
            pennation_angle: 5f64.to_radians(),
        }),
    );
    b.build().expect("the test model is valid")
}

fn assert_transform_eq(a: &Transform, b: &Transform) {
    assert_relative_eq!(a.rotation, b.rotation, epsilon = 1e-12);
    assert_relative_eq!(a.translation, b.translation, epsilon = 1e-15);
}

#[test]
fn written_model_reads_back_with_the_same_bodies_joints_coordinates_couplers_points_and_muscles() {
    let model = every_joint_kind();
    let text = write_model(&model);
    let again = read_model_str(&text, "written.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));

    assert_eq!(again.name(), model.name());
    assert_eq!(again.gravity(), model.gravity());
    assert_eq!((again.nq(), again.nv()), (model.nq(), model.nv()));
    assert_eq!(again.bodies(), model.bodies());

    assert_eq!(again.joints().len(), model.joints().len());
    for (a, b) in again.joints().iter().zip(model.joints()) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.kind, b.kind, "joint '{}'", b.name);
        assert_eq!((a.parent, a.child), (b.parent, b.child));
        assert_eq!((a.q_start, a.v_start), (b.q_start, b.v_start));
        assert_transform_eq(&a.parent_offset, &b.parent_offset);
        assert_transform_eq(&a.child_offset, &b.child_offset);
    }

    assert_eq!(again.coordinates().len(), model.coordinates().len());
    for (a, b) in again.coordinates().iter().zip(model.coordinates()) {
        assert_eq!(a.name, b.name);
        assert_eq!(
            (a.joint, a.kind, a.locked),
            (b.joint, b.kind, b.locked),
            "{}",
            b.name
        );
        assert_eq!((a.v_index, a.q_index), (b.v_index, b.q_index));
        assert_relative_eq!(a.range[0], b.range[0], max_relative = 1e-12);
        assert_relative_eq!(a.range[1], b.range[1], max_relative = 1e-12);
        assert_relative_eq!(a.default_value, b.default_value, max_relative = 1e-12);
    }

    assert_eq!(again.couplers(), model.couplers());
    assert_eq!(again.points(), model.points());
    assert_eq!(again.muscles(), model.muscles());
}

#[test]
fn writing_a_model_read_back_gives_the_same_text() {
    let text = write_model(&every_joint_kind());
    let again = write_model(&read_model_str(&text, "written.toml").unwrap());
    assert_eq!(again, text);
}

#[test]
fn rotational_ranges_are_written_in_degrees_as_typed() {
    let text = write_model(&every_joint_kind());
    assert!(text.contains("range_deg = [-30.0, 120.0]"), "{text}");
    assert!(text.contains("range = [-0.01, 0.01]"), "{text}");
}
