//! Identities between the kinematics algorithms on random chains and trees with every joint kind:
//! the Jacobian is the derivative of forward kinematics, velocities are J·v and the derivative of
//! positions along a motion, accelerations the derivative of velocities, and muscle moment arms
//! −∂L/∂q agree with the geometric r × u form.

mod common;

use borelli_core::kinematics::*;
use borelli_core::model::{BodyId, Data, JointKind, Model, MuscleId};
use borelli_core::spatial::Vec3;
use nalgebra::DMatrix;

const SEEDS: u64 = 40;

fn points(model: &Model) -> Vec<(BodyId, Vec3)> {
    model
        .points()
        .iter()
        .map(|p| (p.body, p.location))
        .collect()
}

fn positions_at(model: &Model, data: &mut Data, q: &[f64]) -> Vec<Vec3> {
    forward_kinematics(model, data, q).unwrap();
    points(model)
        .iter()
        .map(|(b, l)| point_position(data, *b, l))
        .collect()
}

fn moved(model: &Model, q: &[f64], dv: &[f64], t: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.nq()];
    model.integrate(q, dv, t, &mut out);
    out
}

#[test]
fn jacobian_columns_are_finite_differences_of_point_positions() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed, 2 + (seed as usize % 6), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let mut j = DMatrix::zeros(3, model.nv());
        let h = 1e-6;
        for (b, l) in points(&model) {
            forward_kinematics(&model, &mut data, &q).unwrap();
            point_jacobian(&model, &data, b, &l, &mut j).unwrap();
            for k in 0..model.nv() {
                let mut e = vec![0.0; model.nv()];
                e[k] = 1.0;
                forward_kinematics(&model, &mut data, &moved(&model, &q, &e, h)).unwrap();
                let plus = point_position(&data, b, &l);
                forward_kinematics(&model, &mut data, &moved(&model, &q, &e, -h)).unwrap();
                let minus = point_position(&data, b, &l);
                let fd = (plus - minus) / (2.0 * h);
                for r in 0..3 {
                    assert!(
                        (fd[r] - j[(r, k)]).abs() < 1e-6,
                        "seed {seed} dof {k}: fd {} vs J {}",
                        fd[r],
                        j[(r, k)]
                    );
                }
            }
        }
    }
}

#[test]
fn point_velocities_are_jacobian_times_v_and_derivatives_of_positions() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 100, 2 + (seed as usize % 6), seed % 3 == 0);
        let mut data = Data::new(&model);
        let (q, v, _) = common::random_state(&model, seed);
        let h = 1e-6;
        let plus = positions_at(&model, &mut data, &moved(&model, &q, &v, h));
        let minus = positions_at(&model, &mut data, &moved(&model, &q, &v, -h));
        forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
        let mut j = DMatrix::zeros(3, model.nv());
        let vv = nalgebra::DVector::from_column_slice(&v);
        for (i, (b, l)) in points(&model).into_iter().enumerate() {
            let vel = point_velocity(&data, b, &l);
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (vel - fd).norm() < 1e-6,
                "seed {seed}: velocity {vel:?} vs fd {fd:?}"
            );
            point_jacobian(&model, &data, b, &l, &mut j).unwrap();
            assert!((vel - Vec3::from_iterator((&j * &vv).iter().copied())).norm() < 1e-12);
        }
    }
}

#[test]
fn point_accelerations_are_derivatives_of_velocities_along_the_motion() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 200, 2 + (seed as usize % 6), seed % 2 == 1);
        let mut data = Data::new(&model);
        let (q, v, a) = common::random_state(&model, seed);
        let h = 1e-5;
        let vel_at = |data: &mut Data, t: f64| -> Vec<Vec3> {
            // q(t) = q ⊕ (v t + a t²/2), v(t) = v + a t: second-order accurate on the joints' groups.
            let dq: Vec<f64> = v
                .iter()
                .zip(&a)
                .map(|(v, a)| v * t + 0.5 * a * t * t)
                .collect();
            let qt = moved(&model, &q, &dq, 1.0);
            let vt: Vec<f64> = v.iter().zip(&a).map(|(v, a)| v + a * t).collect();
            forward_kinematics_velocity(&model, data, &qt, &vt).unwrap();
            points(&model)
                .iter()
                .map(|(b, l)| point_velocity(data, *b, l))
                .collect()
        };
        let plus = vel_at(&mut data, h);
        let minus = vel_at(&mut data, -h);
        forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
        for (i, (b, l)) in points(&model).into_iter().enumerate() {
            let acc = point_acceleration(&data, b, &l);
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (acc - fd).norm() < 1e-5 * (1.0 + acc.norm()),
                "seed {seed}: acceleration {acc:?} vs fd {fd:?}"
            );
        }
    }
}

#[test]
fn moment_arms_are_minus_length_derivatives_and_match_r_cross_u() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 300, 3 + (seed as usize % 5), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        let m = MuscleId(0);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let mut arms = vec![0.0; model.nv()];
        moment_arms(&model, &mut data, m, &mut arms).unwrap();
        let h = 1e-6;
        for k in 0..model.nv() {
            let mut e = vec![0.0; model.nv()];
            e[k] = 1.0;
            forward_kinematics(&model, &mut data, &moved(&model, &q, &e, h)).unwrap();
            let lp = muscle_length(&model, &mut data, m);
            forward_kinematics(&model, &mut data, &moved(&model, &q, &e, -h)).unwrap();
            let lm = muscle_length(&model, &mut data, m);
            assert!(
                (arms[k] + (lp - lm) / (2.0 * h)).abs() < 1e-6,
                "seed {seed} dof {k}"
            );
        }
        forward_kinematics(&model, &mut data, &q).unwrap();
        for (k, c) in model.coordinates().iter().enumerate() {
            let kind = &model.joints()[c.joint.0].kind;
            if matches!(
                kind,
                JointKind::Revolute { .. } | JointKind::Prismatic { .. }
            ) {
                let g = moment_arm_geometric(
                    &model,
                    &mut data,
                    m,
                    borelli_core::model::CoordinateId(k),
                )
                .unwrap();
                assert!(
                    (g - arms[k]).abs() < 1e-10,
                    "seed {seed} coordinate {k}: r×u {g} vs −∂L/∂q {}",
                    arms[k]
                );
            }
        }
    }
}

#[test]
fn integrate_and_difference_are_inverse() {
    for seed in 0..SEEDS {
        let model = common::random_model(seed + 400, 4, true);
        let (q, v, _) = common::random_state(&model, seed);
        let q1 = moved(&model, &q, &v, 0.3);
        let mut d = vec![0.0; model.nv()];
        model.difference(&q, &q1, &mut d);
        for (di, vi) in d.iter().zip(&v) {
            assert!((di - 0.3 * vi).abs() < 1e-9, "seed {seed}");
        }
    }
}

#[test]
fn wrong_sizes_and_non_finite_inputs_are_errors_not_panics() {
    let model = common::random_model(7, 3, false);
    let mut data = Data::new(&model);
    let err = forward_kinematics(&model, &mut data, &[0.0]).unwrap_err();
    assert!(err.to_string().contains("q has 1 entries"), "{err}");
    let mut q = model.default_configuration();
    q[0] = f64::NAN;
    let err = forward_kinematics(&model, &mut data, &q).unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
}
