//! Static optimization on a planar shoulder–elbow arm with six muscles (mono- and biarticular
//! flexors and extensors): the result satisfies equilibrium to 1e-9 and the capacity bounds exactly,
//! and a load beyond the muscles' capacity is reported with the equation that cannot be met.

use borelli_core::kinematics::forward_kinematics;
use borelli_core::loads::ExternalLoad;
use borelli_core::model::{
    BodySpec, CoordinateSpec, Data, JointKind, JointSpec, Model, ModelBuilder, MuscleCapacity,
    MuscleSpec, PointKind, PointSpec,
};
use borelli_core::spatial::{Mat3, Transform, Vec3};
use borelli_core::statics::*;

fn six_muscle_arm() -> Model {
    let mut b = ModelBuilder::new("six-muscle arm");
    for (name, mass, length, parent, at) in [
        ("upper_arm", 2.0, 0.3, "ground", 0.0),
        ("forearm", 1.5, 0.35, "upper_arm", 0.3),
    ] {
        let i = mass * length * length / 12.0;
        b.add_body(BodySpec {
            name: name.into(),
            mass,
            centre_of_mass: Vec3::new(length / 2.0, 0.0, 0.0),
            inertia: Mat3::from_diagonal(&Vec3::new(0.2 * i, i, i)),
        });
        b.add_joint(
            JointSpec::new(
                format!("{name}_joint"),
                JointKind::Revolute { axis: Vec3::z() },
                parent,
                name,
            )
            .at(Transform::from_translation(Vec3::new(at, 0.0, 0.0)))
            .with_coordinates(vec![CoordinateSpec::new(
                format!("{name}_angle"),
                [-3.0, 3.0],
            )]),
        );
    }
    let mut point = |name: &str, body: &str, x: f64, y: f64| {
        b.add_point(PointSpec {
            name: name.into(),
            body: body.into(),
            location: Vec3::new(x, y, 0.0),
            kind: PointKind::MuscleAttachment,
        });
        name.to_string()
    };
    // (name, origin (body, x, y), insertion (body, x, y), F0 N)
    let muscles = [
        (
            "shoulder_flexor",
            ("ground", 0.03, 0.06),
            ("upper_arm", 0.10, 0.02),
            800.0,
        ),
        (
            "shoulder_extensor",
            ("ground", -0.06, 0.04),
            ("upper_arm", 0.08, -0.02),
            900.0,
        ),
        (
            "brachialis",
            ("upper_arm", 0.15, 0.02),
            ("forearm", 0.04, 0.01),
            900.0,
        ),
        (
            "triceps_lateral",
            ("upper_arm", 0.12, -0.02),
            ("forearm", -0.025, 0.0),
            1200.0,
        ),
        (
            "biceps",
            ("ground", 0.02, 0.05),
            ("forearm", 0.05, 0.012),
            700.0,
        ),
        (
            "triceps_long",
            ("ground", -0.04, -0.02),
            ("forearm", -0.025, -0.005),
            800.0,
        ),
    ];
    let mut specs = Vec::new();
    for (name, (ob, ox, oy), (ib, ix, iy), f0) in muscles {
        let o = point(&format!("{name}_origin"), ob, ox, oy);
        let i = point(&format!("{name}_insertion"), ib, ix, iy);
        specs.push(
            MuscleSpec::new(name, vec![o, i]).with_capacity(MuscleCapacity {
                pcsa: None,
                max_isometric_force: Some(f0),
                pennation_angle: 0.0,
            }),
        );
    }
    point("hand", "forearm", 0.35, 0.0);
    for s in specs {
        b.add_muscle(s);
    }
    b.build().unwrap()
}

#[test]
fn static_optimization_on_six_muscles_satisfies_equilibrium_and_bounds() {
    let model = six_muscle_arm();
    let mut data = Data::new(&model);
    for (q, load) in [
        ([-0.3, 0.9], [0.0, -30.0]),
        ([0.4, 1.4], [10.0, -20.0]),
        ([-1.2, 0.5], [-15.0, 5.0]),
    ] {
        forward_kinematics(&model, &mut data, &q).unwrap();
        let loads =
            [ExternalLoad::at_point(&model, "hand", Vec3::new(load[0], load[1], 0.0)).unwrap()];
        let eq = equilibrium(&model, &data, &loads, &EquilibriumOptions::default()).unwrap();
        assert_eq!(eq.a.nrows(), 6);
        for p in [2.0, 3.0] {
            let sol = solve_muscle_forces(
                &model,
                &eq,
                &MuscleForceMethod::StaticOptimization { exponent: p },
                ContractionType::Isometric,
            )
            .unwrap();
            let mut x: Vec<f64> = sol.tensions.clone();
            for aj in &eq.joints {
                let w = sol.reactions[aj.joint.0].reaction.components();
                x.extend(
                    aj.reaction_basis
                        .iter()
                        .map(|e| e.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>()),
                );
            }
            let r = &eq.a * nalgebra::DVector::from_vec(x) - &eq.b;
            assert!(
                r.amax() <= 1e-9 * eq.b.amax().max(1.0),
                "p = {p}: equilibrium residual {}",
                r.amax()
            );
            for (m, t) in sol.tensions.iter().enumerate() {
                let f0 = model.muscles()[m].capacity.max_isometric_force.unwrap();
                assert!(
                    *t >= 0.0 && *t <= f0,
                    "p = {p}: {} = {t} outside [0, {f0}]",
                    model.muscles()[m].name
                );
            }
            assert!(sol.is_physical(), "{:?}", sol.issues);
        }
    }
}

#[test]
fn an_impossible_load_names_the_joint_that_cannot_be_held() {
    let model = six_muscle_arm();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0, 1.0]).unwrap();
    let loads = [ExternalLoad::at_point(&model, "hand", Vec3::new(0.0, -5000.0, 0.0)).unwrap()];
    let eq = equilibrium(&model, &data, &loads, &EquilibriumOptions::default()).unwrap();
    let err = solve_muscle_forces(
        &model,
        &eq,
        &MuscleForceMethod::StaticOptimization { exponent: 2.0 },
        ContractionType::Isometric,
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("Mz") && text.contains("cannot be met"),
        "{text}"
    );
}
