//! Forward kinematics, Jacobians, moment arms (conditional, moving and wrapped paths too), RNEA,
//! CRBA and ABA allocate nothing per call once `Data` exists, nor do `integrate`, `difference` and
//! their Jacobians into the caller's buffers; a quintic spline fitted to shared knots allocates
//! only itself.

mod common;
mod counting_allocator;
use counting_allocator::allocations;

use borelli_core::dynamics::{aba, crba, rnea};
use borelli_core::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, moment_arms, muscle_length,
    muscle_line_of_action, muscle_path, point_jacobian_full,
};
use borelli_core::model::{
    BodySpec, CoordinateFunction, CoordinateSpec, CustomJoint, Data, JointKind, JointSpec,
    LocationFunction, ModelBuilder, MovingLocation, MuscleId, MuscleSpec, PathPointKind,
    PathPointSpec, PathWrapSpec, PointKind, PointSpec, Quadrant, TransformAxis, WrapMethod,
    WrapObjectSpec, WrapShape,
};
use borelli_core::motion::QuinticKnots;
use borelli_core::spatial::{Mat3, Transform, Vec3};
use nalgebra::DMatrix;

#[test]
fn the_hot_paths_allocate_nothing_per_call() {
    for seed in [3u64, 8, 21] {
        let model = common::random_model(seed + 1100, 6, true);
        let mut data = Data::new(&model);
        let (q, v, a) = common::random_state(&model, seed);
        let mut j = DMatrix::zeros(6, model.nv());
        let mut arms = vec![0.0; model.nv()];
        let tau = vec![0.5; model.nv()];
        let p = model.points()[0].clone();
        // Warm up once (nothing is lazily allocated, but keep the measurement to steady state).
        rnea(&model, &mut data, &q, &v, &a, &[]).unwrap();
        let before = allocations();
        forward_kinematics(&model, &mut data, &q).unwrap();
        forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
        point_jacobian_full(&model, &data, p.body, &p.location, &mut j).unwrap();
        moment_arms(&model, &mut data, MuscleId(0), &mut arms).unwrap();
        rnea(&model, &mut data, &q, &v, &a, &[]).unwrap();
        crba(&model, &mut data, &q).unwrap();
        aba(&model, &mut data, &q, &v, &tau, &[]).unwrap();
        assert_eq!(allocations() - before, 0, "seed {seed}");
    }
}

#[test]
fn integrate_difference_and_their_jacobians_allocate_nothing_per_call() {
    for seed in [4u64, 9, 30] {
        let model = common::random_model(seed + 1200, 6, true);
        let (q, v, _) = common::random_state(&model, seed);
        let (nq, nv) = (model.nq(), model.nv());
        let (mut q1, mut dq) = (vec![0.0; nq], vec![0.0; nv]);
        let (mut j0, mut j1) = (DMatrix::zeros(nv, nv), DMatrix::zeros(nv, nv));
        let before = allocations();
        model.integrate(&q, &v, 0.1, &mut q1);
        model.difference(&q, &q1, &mut dq);
        model.integrate_jacobians(&v, 0.1, &mut j0, &mut j1);
        model.difference_jacobians(&q, &q1, &mut j0, &mut j1);
        assert_eq!(allocations() - before, 0, "seed {seed}");
        assert!(dq.iter().zip(&v).all(|(d, v)| (d - 0.1 * v).abs() < 1e-12));
    }
}

/// A path with a conditional point, a moving insertion and a cylinder it wraps over: its length,
/// line of action and moment arms allocate nothing per call, wrapped or not.
#[test]
fn conditional_moving_and_wrapped_paths_allocate_nothing_per_call() {
    let mut b = ModelBuilder::new("knee");
    b.add_body(BodySpec {
        name: "shank".into(),
        mass: 1.0,
        centre_of_mass: Vec3::zeros(),
        inertia: Mat3::identity() * 0.01,
    });
    b.add_joint(
        JointSpec::new(
            "knee",
            JointKind::Revolute { axis: Vec3::z() },
            "ground",
            "shank",
        )
        .with_coordinates(vec![CoordinateSpec::new("knee", [-3.0, 3.0])]),
    );
    for (name, body, x, y) in [
        ("O", "ground", -2.0, 0.0),
        ("V", "ground", -1.0, -0.6),
        ("I", "shank", 2.0, 0.0),
    ] {
        b.add_point(PointSpec {
            name: name.into(),
            body: body.into(),
            location: Vec3::new(x, y, 0.0),
            kind: PointKind::MuscleAttachment,
        });
    }
    b.add_wrap_object(WrapObjectSpec {
        name: "condyle".into(),
        body: "ground".into(),
        pose: Transform::identity(),
        shape: WrapShape::Cylinder {
            radius: 0.5,
            length: 1.0,
        },
        quadrant: Quadrant::Negative(1),
    });
    let constant = |value| LocationFunction {
        coordinate: None,
        function: CoordinateFunction::Constant { value },
    };
    b.add_muscle(
        MuscleSpec::through(
            "m",
            vec![
                PathPointSpec::fixed("O"),
                PathPointSpec {
                    point: "V".into(),
                    kind: PathPointKind::Conditional {
                        coordinate: "knee".into(),
                        range: [-1.0, 0.15],
                    },
                },
                PathPointSpec {
                    point: "I".into(),
                    kind: PathPointKind::Moving(Box::new(MovingLocation {
                        frame: Transform::identity(),
                        location: [
                            LocationFunction {
                                coordinate: Some("knee".into()),
                                function: CoordinateFunction::Linear {
                                    slope: 0.1,
                                    intercept: 2.0,
                                },
                            },
                            constant(0.0),
                            constant(0.0),
                        ],
                    })),
                },
            ],
        )
        .with_wraps(vec![PathWrapSpec {
            wrap_object: "condyle".into(),
            range: None,
            method: WrapMethod::Hybrid,
        }]),
    );
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let mut arms = vec![0.0; model.nv()];
    let mut total = 0.0;
    let mut wrapped = 0;
    forward_kinematics(&model, &mut data, &[0.0]).unwrap();
    muscle_length(&model, &mut data, MuscleId(0));
    let before = allocations();
    for k in 0..40 {
        let theta = -0.6 + 0.03 * f64::from(k);
        forward_kinematics(&model, &mut data, &[theta]).unwrap();
        total += muscle_length(&model, &mut data, MuscleId(0));
        moment_arms(&model, &mut data, MuscleId(0), &mut arms).unwrap();
        total +=
            arms[0] + muscle_line_of_action(&model, &mut data, MuscleId(0)).map_or(0.0, |u| u.x);
        let path = muscle_path(&model, &mut data, MuscleId(0));
        wrapped += usize::from((0..path.vertices().len() - 1).any(|i| path.is_arc(i)));
    }
    assert_eq!(allocations() - before, 0);
    assert!(total.is_finite() && wrapped > 0);
}

/// A custom joint driven by a `SimmSpline` of 100 knots (more than a per-call solve keeps on the
/// stack) and a scaled one: kinematics and RNEA allocate nothing, the splines being solved when
/// the model is built.
#[test]
fn a_custom_joint_of_long_splines_allocates_nothing_per_call() {
    let x: Vec<f64> = (0..100).map(|i| -2.0 + 0.04 * f64::from(i)).collect();
    let y: Vec<f64> = x.iter().map(|t| 0.3 * t.sin()).collect();
    let spline = CoordinateFunction::SimmSpline { x, y };
    let mut b = ModelBuilder::new("knee");
    b.add_body(BodySpec {
        name: "shank".into(),
        mass: 1.0,
        centre_of_mass: Vec3::new(0.0, -0.2, 0.0),
        inertia: Mat3::identity() * 0.01,
    });
    b.add_joint(
        JointSpec::new(
            "knee",
            JointKind::Custom(Box::new(CustomJoint {
                coordinate_count: 1,
                rotations: [
                    TransformAxis::coordinate(Vec3::z(), 0),
                    TransformAxis::fixed(Vec3::x()),
                    TransformAxis::fixed(Vec3::y()),
                ],
                translations: [
                    TransformAxis {
                        axis: Vec3::x(),
                        function: spline.clone(),
                        coordinates: vec![0],
                    },
                    TransformAxis {
                        axis: Vec3::y(),
                        function: CoordinateFunction::Multiplier {
                            scale: 0.5,
                            function: Box::new(spline),
                        },
                        coordinates: vec![0],
                    },
                    TransformAxis::fixed(Vec3::z()),
                ],
            })),
            "ground",
            "shank",
        )
        .with_coordinates(vec![CoordinateSpec::new("knee", [-2.0, 2.0])]),
    );
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    rnea(&model, &mut data, &[0.1], &[0.5], &[0.2], &[]).unwrap();
    let before = allocations();
    let mut total = 0.0;
    for k in 0..40 {
        let theta = -1.9 + 0.1 * f64::from(k);
        forward_kinematics_acceleration(&model, &mut data, &[theta], &[0.5], &[0.2]).unwrap();
        total += rnea(&model, &mut data, &[theta], &[0.5], &[0.2], &[]).unwrap()[0];
    }
    assert_eq!(allocations() - before, 0);
    assert!(total.is_finite() && total != 0.0);
}

/// Fitting a column to knots factored once allocates the spline's ordinates and derivatives and
/// nothing else.
#[test]
fn a_quintic_fit_to_shared_knots_allocates_only_the_spline() {
    let x: Vec<f64> = (0..145).map(|i| 0.01 * f64::from(i)).collect();
    let knots = QuinticKnots::new(&x).unwrap();
    let y: Vec<f64> = x.iter().map(|t| (4.0 * t).cos()).collect();
    let before = allocations();
    let spline = knots.interpolate(&y).unwrap();
    assert_eq!(allocations() - before, 2);
    assert!((spline.evaluate(0.505).0 - (4.0 * 0.505f64).cos()).abs() < 1e-8);
}
