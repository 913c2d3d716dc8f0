//! Identities between the dynamics algorithms on random chains and trees with every joint kind:
//! ABA undoes RNEA, RNEA(q, 0, q̈) − RNEA(q, 0, 0) = M(q) q̈, M is symmetric positive definite,
//! ½ vᵀ M v is the kinetic energy, and the static part of RNEA is the statics' joint torques.

mod common;

use borelli_core::dynamics::{aba, crba, joint_wrench, kinetic_energy, rnea};
use borelli_core::kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
};
use borelli_core::loads::{inertial_loads, ExternalLoad, LoadFrame};
use borelli_core::model::{Data, JointId};
use borelli_core::spatial::Vec3;
use borelli_core::statics::joint_loads;
use nalgebra::{DMatrix, DVector};

const SEEDS: u64 = 40;

#[test]
fn aba_undoes_rnea() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 700, 2 + (seed as usize % 7), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, v, a) = common::random_state(&model, seed);
        let last = model.points().last().unwrap();
        let loads = [ExternalLoad {
            label: "push".into(),
            body: last.body,
            point: last.location,
            force: Vec3::new(2.0, -3.0, 1.0),
            torque: Vec3::new(0.1, 0.0, -0.2),
            frame: LoadFrame::World,
        }];
        let tau = rnea(&model, &mut data, &q, &v, &a, &loads)
            .unwrap()
            .to_vec();
        let qdd = aba(&model, &mut data, &q, &v, &tau, &loads).unwrap();
        for (x, y) in qdd.iter().zip(&a) {
            assert!(
                (x - y).abs() < 1e-8 * (1.0 + y.abs()),
                "seed {seed}: {x} vs {y}"
            );
        }
    }
}

/// A load at a point given in ground is the same load at that point of the body.
#[test]
fn a_load_at_a_ground_point_is_the_load_at_that_point_of_the_body() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 2300, 2 + (seed as usize % 7), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, v, a) = common::random_state(&model, seed);
        let last = model.points().last().unwrap();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let at_ground = data.body_pose(last.body).transform_point(&last.location);
        let load = |point, frame| {
            [ExternalLoad {
                label: "plate".into(),
                body: last.body,
                point,
                force: Vec3::new(20.0, 700.0, -15.0),
                torque: Vec3::new(0.0, 1.5, 0.0),
                frame,
            }]
        };
        let on_body = rnea(
            &model,
            &mut data,
            &q,
            &v,
            &a,
            &load(last.location, LoadFrame::World),
        )
        .unwrap()
        .to_vec();
        let in_ground = rnea(
            &model,
            &mut data,
            &q,
            &v,
            &a,
            &load(at_ground, LoadFrame::GroundPoint),
        )
        .unwrap()
        .to_vec();
        for (x, y) in in_ground.iter().zip(&on_body) {
            assert!(
                (x - y).abs() < 1e-9 * (1.0 + y.abs()),
                "seed {seed}: {x} vs {y}"
            );
        }
        let qdd = aba(
            &model,
            &mut data,
            &q,
            &v,
            &in_ground,
            &load(at_ground, LoadFrame::GroundPoint),
        )
        .unwrap();
        for (x, y) in qdd.iter().zip(&a) {
            assert!(
                (x - y).abs() < 1e-8 * (1.0 + y.abs()),
                "seed {seed}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn rnea_differences_are_the_mass_matrix_times_acceleration() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 800, 2 + (seed as usize % 7), seed % 3 == 0);
        let mut data = Data::new(&model);
        let (q, _, a) = common::random_state(&model, seed);
        let zero = vec![0.0; model.nv()];
        let with = rnea(&model, &mut data, &q, &zero, &a, &[])
            .unwrap()
            .to_vec();
        let bias = rnea(&model, &mut data, &q, &zero, &zero, &[])
            .unwrap()
            .to_vec();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let ma = &m * DVector::from_column_slice(&a);
        for k in 0..model.nv() {
            assert!(
                (with[k] - bias[k] - ma[k]).abs() < 1e-9 * (1.0 + ma[k].abs()),
                "seed {seed} dof {k}"
            );
        }
        assert!(
            (&m - m.transpose()).amax() < 1e-12 * (1.0 + m.amax()),
            "seed {seed}: M not symmetric"
        );
        assert!(
            m.clone().cholesky().is_some(),
            "seed {seed}: M not positive definite"
        );
    }
}

#[test]
fn half_v_m_v_is_the_kinetic_energy() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 900, 2 + (seed as usize % 6), seed % 2 == 1);
        let mut data = Data::new(&model);
        let (q, v, _) = common::random_state(&model, seed);
        let m: DMatrix<f64> = crba(&model, &mut data, &q).unwrap().clone();
        let vv = DVector::from_column_slice(&v);
        let t = 0.5 * vv.dot(&(&m * &vv));
        forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
        let e = kinetic_energy(&model, &data);
        assert!((t - e).abs() < 1e-10 * (1.0 + e), "seed {seed}: {t} vs {e}");
    }
}

#[test]
fn the_static_part_of_rnea_is_the_statics_joint_torques_and_wrenches() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 1000, 2 + (seed as usize % 6), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        let zero = vec![0.0; model.nv()];
        let tau = rnea(&model, &mut data, &q, &zero, &zero, &[])
            .unwrap()
            .to_vec();
        let wrenches: Vec<_> = (0..model.joints().len())
            .map(|j| joint_wrench(&model, &data, JointId(j)))
            .collect();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let statics = joint_loads(&model, &data, &[], true).unwrap();
        for (j, jl) in statics.iter().enumerate() {
            for &(c, t) in &jl.torques {
                assert!(
                    (t - tau[c.0]).abs() < 1e-9 * (1.0 + t.abs()),
                    "seed {seed} coordinate {}",
                    c.0
                );
            }
            assert!(
                (jl.wrench.force - wrenches[j].force).norm()
                    < 1e-9 * (1.0 + jl.wrench.force.norm()),
                "seed {seed} joint {j}"
            );
            assert!(
                (jl.wrench.moment - wrenches[j].moment).norm()
                    < 1e-9 * (1.0 + jl.wrench.moment.norm()),
                "seed {seed} joint {j}"
            );
        }
    }
}

/// Every joint's wrench from RNEA in motion under loads (welded bodies lumped into their carriers)
/// equals the static equilibrium wrench with the d'Alembert inertial loads added.
#[test]
fn rnea_joint_wrenches_in_motion_are_the_statics_wrenches_with_inertial_loads() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 1500, 2 + (seed as usize % 7), seed % 2 == 1);
        let mut data = Data::new(&model);
        let (q, v, a) = common::random_state(&model, seed);
        let loads: Vec<ExternalLoad> = (1..model.bodies().len())
            .map(|b| ExternalLoad {
                label: format!("load {b}"),
                body: borelli_core::model::BodyId(b),
                point: Vec3::new(0.1 * b as f64, -0.05, 0.02),
                force: Vec3::new(1.0, -2.0 + b as f64, 0.5),
                torque: Vec3::new(0.0, 0.3, -0.1 * b as f64),
                frame: match b % 3 {
                    0 => LoadFrame::World,
                    1 => LoadFrame::Body,
                    _ => LoadFrame::GroundPoint,
                },
            })
            .collect();
        rnea(&model, &mut data, &q, &v, &a, &loads).unwrap();
        let wrenches: Vec<_> = (0..model.joints().len())
            .map(|j| joint_wrench(&model, &data, JointId(j)))
            .collect();
        forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
        let mut all = loads.clone();
        all.extend(inertial_loads(&model, &data));
        let statics = joint_loads(&model, &data, &all, true).unwrap();
        for (j, jl) in statics.iter().enumerate() {
            let (f, m) = (&wrenches[j].force, &wrenches[j].moment);
            assert!(
                (jl.wrench.force - f).norm() < 1e-9 * (1.0 + f.norm()),
                "seed {seed} joint {j}: {} vs {f}",
                jl.wrench.force
            );
            assert!(
                (jl.wrench.moment - m).norm() < 1e-9 * (1.0 + m.norm()),
                "seed {seed} joint {j}: {} vs {m}",
                jl.wrench.moment
            );
        }
    }
}
