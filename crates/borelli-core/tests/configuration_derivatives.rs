//! The configuration-space Jacobians (Pinocchio's `dIntegrate` and `dDifference`) against central
//! finite differences in the tangent space, on random chains mixing every joint kind with spherical
//! and free joints anywhere in the chain; and the chain rule that ties them together.

use borelli_core::model::{
    BodySpec, CoordinateFunction, CoordinateSpec, CustomJoint, JointKind, JointSpec, Model,
    ModelBuilder, TransformAxis,
};
use borelli_core::spatial::{Mat3, Transform, Vec3};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// Step of the central differences, in the tangent space.
const H: f64 = 1e-5;
/// Agreement required, relative to the largest entry (or 1).
const TOLERANCE: f64 = 1e-7;

fn kind(index: usize, axis: Vec3) -> JointKind {
    let axis = axis.normalize();
    match index {
        0 => JointKind::Weld,
        1 => JointKind::Revolute { axis },
        2 => JointKind::Prismatic { axis },
        3 => JointKind::Universal {
            axes: [axis, Vec3::z()],
        },
        4 => JointKind::Gimbal {
            axes: [Vec3::z(), Vec3::x(), Vec3::y()],
        },
        5 => JointKind::Planar,
        6 => JointKind::Custom(Box::new(CustomJoint {
            coordinate_count: 2,
            rotations: [
                TransformAxis::coordinate(axis, 0),
                TransformAxis::coordinate(Vec3::x(), 1),
                TransformAxis::fixed(Vec3::y()),
            ],
            translations: [
                TransformAxis {
                    axis: Vec3::y(),
                    function: CoordinateFunction::Polynomial {
                        coefficients: vec![0.01, 0.02],
                    },
                    coordinates: vec![0],
                },
                TransformAxis::fixed(Vec3::x()),
                TransformAxis::fixed(Vec3::z()),
            ],
        })),
        7 => JointKind::Spherical,
        _ => JointKind::Free,
    }
}

/// A chain of bodies joined by `kinds` (indices into [`kind`]).
fn chain(kinds: &[(usize, Vec3)]) -> Model {
    let mut b = ModelBuilder::new("chain");
    for (i, &(k, axis)) in kinds.iter().enumerate() {
        let name = format!("b{i}");
        let parent = if i == 0 {
            "ground".to_string()
        } else {
            format!("b{}", i - 1)
        };
        b.add_body(BodySpec {
            name: name.clone(),
            mass: 1.0,
            centre_of_mass: Vec3::new(0.0, -0.1, 0.0),
            inertia: Mat3::identity() * 0.01,
        });
        let mut joint = JointSpec::new(format!("j{i}"), kind(k, axis), parent, name)
            .at(Transform::from_translation(Vec3::new(0.0, -0.3, 0.0)));
        if let JointKind::Custom(c) = &joint.kind {
            joint.coordinates = (0..c.coordinate_count)
                .map(|n| CoordinateSpec::unbounded(format!("j{i}_c{n}")))
                .collect();
        }
        b.add_joint(joint);
    }
    b.build().expect("the chain builds")
}

fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.nq()];
    model.integrate(q, v, dt, &mut out);
    out
}

fn difference(model: &Model, q0: &[f64], q1: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; model.nv()];
    model.difference(q0, q1, &mut out);
    out
}

/// `q ⊕ s e_k`: `q` moved by `s` along tangent direction `k`.
fn perturbed(model: &Model, q: &[f64], k: usize, s: f64) -> Vec<f64> {
    let mut e = vec![0.0; model.nv()];
    e[k] = s;
    integrate(model, q, &e, 1.0)
}

/// The central difference of `f` (a tangent vector of the signed step), column by column.
fn central_difference(nv: usize, mut f: impl FnMut(usize, f64) -> Vec<f64>) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(nv, nv);
    for k in 0..nv {
        let (plus, minus) = (f(k, H), f(k, -H));
        for r in 0..nv {
            j[(r, k)] = (plus[r] - minus[r]) / (2.0 * H);
        }
    }
    j
}

fn assert_close(what: &str, analytic: &DMatrix<f64>, numeric: &DMatrix<f64>) {
    let scale = analytic.amax().max(1.0);
    let error = (analytic - numeric).amax();
    assert!(
        error <= TOLERANCE * scale,
        "{what}: error {error:e} (scale {scale})\nanalytic {analytic}\nfinite differences {numeric}"
    );
}

/// A random configuration: the neutral one moved by `dq` (rad, m).
fn configuration(model: &Model, dq: &[f64]) -> Vec<f64> {
    integrate(
        model,
        &model.default_configuration(),
        &dq[..model.nv()],
        1.0,
    )
}

fn joints() -> impl Strategy<Value = Vec<(usize, Vec3)>> {
    let axis = (0.2f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    proptest::collection::vec((0usize..9, axis), 1..6)
}

fn tangent() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-1.0f64..1.0, 30)
}

/// Scales a velocity or a step: small ones reach the Jacobians' small-angle series.
fn scale() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.0), Just(0.05), Just(1e-4), Just(0.0)]
}

/// `∂integrate/∂q` and `∂integrate/∂v` at `(q, v, dt)` against central differences of
/// `difference(integrate(q, v, dt), integrate(q ⊕ δq, v + δv, dt))`.
fn check_integrate_jacobians(model: &Model, q: &[f64], v: &[f64], dt: f64) {
    let nv = model.nv();
    let (mut d_q, mut d_v) = (DMatrix::zeros(nv, nv), DMatrix::zeros(nv, nv));
    model.integrate_jacobians(v, dt, &mut d_q, &mut d_v);
    let reached = integrate(model, q, v, dt);
    let numeric_q = central_difference(nv, |k, s| {
        difference(
            model,
            &reached,
            &integrate(model, &perturbed(model, q, k, s), v, dt),
        )
    });
    assert_close("∂integrate/∂q", &d_q, &numeric_q);
    let numeric_v = central_difference(nv, |k, s| {
        let mut w = v.to_vec();
        w[k] += s;
        difference(model, &reached, &integrate(model, q, &w, dt))
    });
    assert_close("∂integrate/∂v", &d_v, &numeric_v);
}

/// `∂difference/∂q0` and `∂difference/∂q1` at `(q0, q1)` against central differences of
/// `difference(q0 ⊕ δ0, q1)` and `difference(q0, q1 ⊕ δ1)`.
fn check_difference_jacobians(model: &Model, q0: &[f64], q1: &[f64]) {
    let nv = model.nv();
    let (mut d_q0, mut d_q1) = (DMatrix::zeros(nv, nv), DMatrix::zeros(nv, nv));
    model.difference_jacobians(q0, q1, &mut d_q0, &mut d_q1);
    let numeric_q0 = central_difference(nv, |k, s| {
        difference(model, &perturbed(model, q0, k, s), q1)
    });
    assert_close("∂difference/∂q0", &d_q0, &numeric_q0);
    let numeric_q1 = central_difference(nv, |k, s| {
        difference(model, q0, &perturbed(model, q1, k, s))
    });
    assert_close("∂difference/∂q1", &d_q1, &numeric_q1);
}

/// `integrate(q0, difference(q0, q1), 1) = q1` entry by entry, each quaternion up to its sign
/// (`q` and `−q` are one rotation; the logarithm takes the one with `w ≥ 0`).
fn check_integrate_undoes_difference(model: &Model, q0: &[f64], q1: &[f64]) {
    let reached = integrate(model, q0, &difference(model, q0, q1), 1.0);
    for joint in model.joints() {
        let quaternion = match joint.kind {
            JointKind::Spherical => Some(joint.q_start..joint.q_start + 4),
            JointKind::Free => Some(joint.q_start + 3..joint.q_start + 7),
            _ => None,
        };
        let sign = match &quaternion {
            Some(r)
                if reached[r.clone()]
                    .iter()
                    .zip(&q1[r.clone()])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    < 0.0 =>
            {
                -1.0
            }
            _ => 1.0,
        };
        for i in joint.q_range() {
            let s = if quaternion.as_ref().is_some_and(|r| r.contains(&i)) {
                sign
            } else {
                1.0
            };
            assert!(
                (s * reached[i] - q1[i]).abs() < 1e-12,
                "joint {}: entry {i} reached {} instead of {}",
                joint.name,
                reached[i],
                q1[i]
            );
        }
    }
}

/// A chain of every joint kind, one after the other.
fn every_kind() -> Model {
    let axis = Vec3::new(0.6, -0.3, 0.8);
    chain(&(0..9).map(|k| (k, axis)).collect::<Vec<_>>())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn integrate_jacobians_are_its_finite_differences_in_the_tangent_space(
        kinds in joints(), dq in tangent(), v in tangent(), k in scale(), dt in 0.05f64..1.5,
    ) {
        let model = chain(&kinds);
        let q = configuration(&model, &dq);
        let v: Vec<f64> = v[..model.nv()].iter().map(|x| x * k).collect();
        check_integrate_jacobians(&model, &q, &v, dt);
    }

    #[test]
    fn difference_jacobians_are_its_finite_differences_in_the_tangent_space(
        kinds in joints(), dq in tangent(), w in tangent(), k in scale(),
    ) {
        let model = chain(&kinds);
        // q1 within a rotation of √3 rad of q0, inside the logarithm's smooth range (< π).
        let q0 = configuration(&model, &dq);
        let w: Vec<f64> = w[..model.nv()].iter().map(|x| x * k).collect();
        let q1 = integrate(&model, &q0, &w, 1.0);
        check_difference_jacobians(&model, &q0, &q1);
    }

    /// `difference(q, integrate(q, v, dt)) = v dt`, so `∂difference/∂q1 · ∂integrate/∂v = dt I` and
    /// `∂difference/∂q0 + ∂difference/∂q1 · ∂integrate/∂q = 0`.
    #[test]
    fn the_jacobians_obey_the_chain_rule_of_difference_after_integrate(
        kinds in joints(), dq in tangent(), v in tangent(), dt in 0.05f64..1.5,
    ) {
        let model = chain(&kinds);
        let nv = model.nv();
        let (q, v) = (configuration(&model, &dq), &v[..nv]);
        let reached = integrate(&model, &q, v, dt);
        let (mut d_q, mut d_v) = (DMatrix::zeros(nv, nv), DMatrix::zeros(nv, nv));
        model.integrate_jacobians(v, dt, &mut d_q, &mut d_v);
        let (mut d_q0, mut d_q1) = (DMatrix::zeros(nv, nv), DMatrix::zeros(nv, nv));
        model.difference_jacobians(&q, &reached, &mut d_q0, &mut d_q1);
        assert_close("∂q1 · ∂v", &(&d_q1 * &d_v), &(DMatrix::identity(nv, nv) * dt));
        assert_close("∂q0 + ∂q1 · ∂q", &(&d_q0 + &d_q1 * &d_q), &DMatrix::zeros(nv, nv));
    }

    /// Any two configurations (quaternions anywhere on the sphere, rotations up to π apart):
    /// moving from `q0` by their difference arrives at `q1`.
    #[test]
    fn integrate_undoes_difference_between_any_two_configurations(
        kinds in joints(), dq0 in tangent(), dq1 in tangent(), k in 0.0f64..1.8,
    ) {
        let model = chain(&kinds);
        let q0 = configuration(&model, &dq0);
        let dq1: Vec<f64> = dq1.iter().map(|x| x * k).collect();
        let q1 = configuration(&model, &dq1);
        check_integrate_undoes_difference(&model, &q0, &q1);
    }
}

/// Every joint kind in one chain — weld, revolute, prismatic, universal, gimbal, planar, custom,
/// quaternion spherical and free — at a general configuration and velocity, at small ones (the
/// Jacobians' series) and at zero: the four Jacobians are their finite differences, and
/// integrate undoes difference.
#[test]
fn every_joint_kind_has_its_finite_difference_jacobians() {
    let model = every_kind();
    let nv = model.nv();
    let general: Vec<f64> = (0..nv).map(|i| 0.9 * ((i as f64) * 1.7).sin()).collect();
    let other: Vec<f64> = (0..nv)
        .map(|i| 0.8 * ((i as f64) * 0.9 + 0.4).cos())
        .collect();
    for scale in [1.0, 0.03, 1e-6, 0.0] {
        let q0 = configuration(&model, &general);
        let v: Vec<f64> = other.iter().map(|x| x * scale).collect();
        check_integrate_jacobians(&model, &q0, &v, 0.7);
        let q1 = integrate(&model, &q0, &v, 1.0);
        check_difference_jacobians(&model, &q0, &q1);
        check_integrate_undoes_difference(&model, &q0, &q1);
        check_integrate_undoes_difference(&model, &q1, &q0);
    }
}

/// The neutral configuration of each kind: zeros, with identity quaternions `[0, 0, 0, 1]`.
#[test]
fn each_kind_is_neutral_at_zero_with_identity_quaternions() {
    let model = every_kind();
    let mut q = vec![f64::NAN; model.nq()];
    for joint in model.joints() {
        joint.kind.neutral(&mut q[joint.q_range()]);
    }
    let identity_at: Vec<usize> = model
        .joints()
        .iter()
        .filter_map(|j| match j.kind {
            JointKind::Spherical => Some(j.q_start + 3),
            JointKind::Free => Some(j.q_start + 6),
            _ => None,
        })
        .collect();
    assert_eq!(identity_at.len(), 2);
    for (i, x) in q.iter().enumerate() {
        assert_eq!(
            *x,
            if identity_at.contains(&i) { 1.0 } else { 0.0 },
            "entry {i}"
        );
    }
    assert_eq!(q, model.default_configuration());
}

/// A quarter turn of a spherical joint about z: `∂integrate/∂q = exp(φ)ᵀ`, and
/// `∂integrate/∂v = J_r(φ) dt` with `J_r = I − (1 − cos θ)/θ² [φ]ₓ + (θ − sin θ)/θ³ [φ]ₓ²`, which
/// for φ = (0, 0, π/2) is `[[c, c, 0], [−c, c, 0], [0, 0, 1]]` with `c = sin θ/θ = (1 − cos θ)/θ = 2/π`.
#[test]
fn a_quarter_turn_of_a_ball_joint_has_the_right_jacobian_of_the_exponential() {
    use std::f64::consts::FRAC_PI_2;
    let model = chain(&[(7, Vec3::x())]);
    let (dt, v) = (0.5, [0.0, 0.0, FRAC_PI_2 / 0.5]);
    let (mut d_q, mut d_v) = (DMatrix::zeros(3, 3), DMatrix::zeros(3, 3));
    model.integrate_jacobians(&v, dt, &mut d_q, &mut d_v);
    let c = 2.0 / std::f64::consts::PI;
    #[rustfmt::skip]
    let j_r = DMatrix::from_row_slice(3, 3, &[
        c,   c,   0.0,
        -c,  c,   0.0,
        0.0, 0.0, 1.0,
    ]);
    assert!((&d_v - j_r * dt).amax() < 1e-14, "{d_v}");
    #[rustfmt::skip]
    let r_t = DMatrix::from_row_slice(3, 3, &[
        0.0,  1.0, 0.0,
        -1.0, 0.0, 0.0,
        0.0,  0.0, 1.0,
    ]);
    assert!((&d_q - r_t).amax() < 1e-14, "{d_q}");
}
