//! A per-frame numerical IK solve allocates nothing once its workspace exists (marker IK over
//! thousands of frames reuses one workspace per thread).

mod counting_allocator;
use counting_allocator::allocations;

mod common;

use borelli_core::kinematics::inverse::{inverse_kinematics, IkSettings, IkTarget, IkWorkspace};
use borelli_core::kinematics::{forward_kinematics, point_position};
use borelli_core::model::{BodyId, Data};

#[test]
fn a_solve_on_a_prepared_workspace_allocates_nothing() {
    for seed in [33u64, 44, 50, 14, 2] {
        // Free, spherical, gimbal and custom joints among these seeds' models.
        let model = common::random_model(seed + 500, 2 + (seed as usize % 6), seed % 3 == 0);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let last = BodyId(model.bodies().len() - 1);
        let mut targets: Vec<IkTarget> = model
            .points()
            .iter()
            .map(|p| {
                IkTarget::point(
                    p.body,
                    p.location,
                    point_position(&data, p.body, &p.location),
                )
            })
            .collect();
        targets.push(IkTarget::orientation(last, data.body_pose(last).rotation));
        let start = model.default_configuration();
        let mut ws = IkWorkspace::new(&model, targets.len());
        let settings = IkSettings::default();
        let before = allocations();
        let report = inverse_kinematics(&model, &mut ws, &targets, &start, &settings).unwrap();
        let iterations = report.iterations;
        let after = allocations();
        assert_eq!(after - before, 0, "seed {seed}: {iterations} iterations");
        assert!(iterations > 0);
        // The counter does see this thread's allocations.
        std::hint::black_box(vec![0u8; 16]);
        assert!(allocations() > after);
    }
}

/// A coupled coordinate's elimination (its column carried to its root's, its value set after
/// each step) allocates nothing either.
#[test]
fn a_solve_with_a_coupler_allocates_nothing() {
    use borelli_core::model::{
        BodySpec, CoordinateFunction, CoordinateSpec, CouplerSpec, JointKind, JointSpec,
        ModelBuilder,
    };
    use borelli_core::spatial::{Mat3, Transform, Vec3};
    let mut b = ModelBuilder::new("coupled pair");
    for name in ["upper", "fore"] {
        b.add_body(BodySpec {
            name: name.into(),
            mass: 1.0,
            centre_of_mass: Vec3::zeros(),
            inertia: Mat3::identity() * 0.01,
        });
    }
    b.add_joint(
        JointSpec::new(
            "shoulder",
            JointKind::Revolute { axis: Vec3::z() },
            "ground",
            "upper",
        )
        .with_coordinates(vec![CoordinateSpec::unbounded("shoulder")]),
    );
    b.add_joint(
        JointSpec::new(
            "elbow",
            JointKind::Revolute { axis: Vec3::y() },
            "upper",
            "fore",
        )
        .at(Transform::from_translation(Vec3::new(0.3, 0.0, 0.0)))
        .with_coordinates(vec![CoordinateSpec::unbounded("elbow")]),
    );
    b.add_coupler(CouplerSpec {
        name: "shoulder_follows_elbow".into(),
        dependent: "shoulder".into(),
        independent: "elbow".into(),
        function: CoordinateFunction::SimmSpline {
            x: vec![-1.0, 0.0, 1.0, 2.0],
            y: vec![0.1, 0.0, 0.4, 0.2],
        },
    });
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let mut q = vec![0.0, 0.9];
    model.enforce_couplers(&mut q);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let hand = Vec3::new(0.25, 0.0, 0.05);
    let targets = [IkTarget::point(
        BodyId(2),
        hand,
        point_position(&data, BodyId(2), &hand),
    )];
    let mut ws = IkWorkspace::new(&model, targets.len());
    let start = model.default_configuration();
    let before = allocations();
    let report =
        inverse_kinematics(&model, &mut ws, &targets, &start, &IkSettings::default()).unwrap();
    let (iterations, elbow) = (report.iterations, report.q[1]);
    assert_eq!(allocations() - before, 0, "{iterations} iterations");
    assert!(iterations > 0);
    assert!((elbow - 0.9).abs() < 1e-8, "{elbow}");
}

/// A trial's frames through the tracker allocate nothing once it exists, the restarts of a
/// solution on a range bound (the staged first frame, the free optimum, the middle of the
/// ranges) included.
#[test]
fn tracked_frames_with_restarts_allocate_nothing() {
    use borelli_core::kinematics::inverse::IkTracker;
    use borelli_core::model::{BodySpec, CoordinateSpec, JointKind, JointSpec, ModelBuilder};
    use borelli_core::spatial::{Mat3, Transform, Vec3};
    let mut b = ModelBuilder::new("bounded arm");
    for name in ["upper", "fore"] {
        b.add_body(BodySpec {
            name: name.into(),
            mass: 1.0,
            centre_of_mass: Vec3::zeros(),
            inertia: Mat3::identity() * 0.01,
        });
    }
    b.add_joint(
        JointSpec::new(
            "shoulder",
            JointKind::Revolute { axis: Vec3::z() },
            "ground",
            "upper",
        )
        .with_coordinates(vec![CoordinateSpec::new("shoulder", [-3.0, 3.0])]),
    );
    b.add_joint(
        JointSpec::new(
            "elbow",
            JointKind::Revolute { axis: Vec3::z() },
            "upper",
            "fore",
        )
        .at(Transform::from_translation(Vec3::new(0.3, 0.0, 0.0)))
        .with_coordinates(vec![CoordinateSpec::new("elbow", [0.0, 2.5])]),
    );
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let hand = Vec3::new(0.3, 0.0, 0.0);
    let mut targets = Vec::new();
    for k in 0..20 {
        forward_kinematics(&model, &mut data, &[-1.2 + 0.01 * k as f64, 1.0]).unwrap();
        targets.push(IkTarget::point(
            BodyId(2),
            hand,
            point_position(&data, BodyId(2), &hand),
        ));
    }
    let mut tracker = IkTracker::new(&model, 1);
    let settings = IkSettings::default();
    let before = allocations();
    let (mut restarts, mut iterations) = (0, 0);
    for target in &targets {
        let frame = tracker
            .solve_frame(&model, std::slice::from_ref(target), &settings)
            .unwrap();
        restarts += frame.restarts;
        iterations += frame.iterations;
    }
    assert_eq!(allocations() - before, 0, "{iterations} iterations");
    assert!(restarts > 0);
}
