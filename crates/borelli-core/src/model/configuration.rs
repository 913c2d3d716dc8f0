//! A joint's configuration space, as Pinocchio's joint models own it (Carpentier et al. 2019): its
//! neutral configuration, `integrate` (`q ⊕ v dt`), `difference` (`q₁ ⊖ q₀`) and their Jacobians.
//!
//! Revolute, prismatic, universal, gimbal, planar and custom joints move in a vector space
//! (`q ⊕ v dt = q + v dt`). A spherical joint moves on SO(3), its unit quaternion turned by
//! `R exp(ω dt)` with ω in the child frame. A free joint moves on SE(3), `M exp(ξ dt)` with the
//! twist `ξ = (v, ω)` in the child frame, translation first ([`super::lie_group`]).
//!
//! The Jacobians are those of Pinocchio's `dIntegrate` and `dDifference`, in the tangent space: a
//! configuration is perturbed on the right, `q ⊕ δ` (`R exp(δ)`, `M exp(δ)`, δ in the child frame),
//! and each Jacobian maps the perturbation of an argument to that of the result,
//!
//! `integrate(q ⊕ δq, v + δv, dt) ≈ integrate(q, v, dt) ⊕ (J_q δq + J_v δv)`,
//! `difference(q₀ ⊕ δ₀, q₁ ⊕ δ₁) ≈ difference(q₀, q₁) + J₀ δ₀ + J₁ δ₁`.
//!
//! With `φ = ω dt`, `ξ dt = (ρ, φ)`, `J_r` the right Jacobian of the exponential and `Ad` the adjoint:
//!
//! | joint | `J_q` | `J_v` | `J₀` | `J₁` |
//! |---|---|---|---|---|
//! | vector space | `I` | `I dt` | `−I` | `I` |
//! | spherical, `d = log(R₀ᵀR₁)` | `exp(φ)ᵀ` | `J_r(φ) dt` | `−J_r⁻¹(d) exp(d)ᵀ` | `J_r⁻¹(d)` |
//! | free, `d = log(M₀⁻¹M₁)` | `Ad(exp(ξ dt)⁻¹)` | `J_r(ξ dt) dt` | `−J_r⁻¹(d) Ad(exp(d)⁻¹)` | `J_r⁻¹(d)` |
//!
//! with `Ad(M⁻¹) = [[Rᵀ, −Rᵀ[t]ₓ], [0, Rᵀ]]` for `M = (R, t)`. None depends on `q` in `integrate`:
//! the groups act on themselves from the right.

use nalgebra::DMatrixViewMut;

use super::joint::{quaternion_rotation, JointKind};
use super::lie_group::{
    normalized, quaternion_exp, quaternion_multiply, relative_rotation, rotation_exp,
    se3_left_jacobian, se3_right_jacobian, se3_right_jacobian_inverse, so3_right_jacobian,
    so3_right_jacobian_inverse,
};
use crate::spatial::{skew, Mat3, Vec3};

impl JointKind {
    /// Writes the joint's neutral configuration into `q` (its nq entries): zeros, and the identity
    /// quaternion `[0, 0, 0, 1]` for a spherical joint and a free joint's orientation. The model
    /// then sets its coordinates' defaults ([`super::Model::default_configuration`]).
    pub fn neutral(&self, q: &mut [f64]) {
        q.fill(0.0);
        match self {
            JointKind::Spherical => q[3] = 1.0,
            JointKind::Free => q[6] = 1.0,
            _ => {}
        }
    }

    /// The configuration reached from `q` by moving with velocity `v` for `dt` seconds, into `out`:
    /// exact on the joint's group (see the module doc). `q`, `out`: the joint's nq entries (rad, m,
    /// quaternion); `v`: its nv entries (rad/s, m/s, child frame for spherical and free joints).
    pub fn integrate(&self, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) {
        match self {
            JointKind::Spherical => {
                let phi = Vec3::new(v[0], v[1], v[2]) * dt;
                let r = normalized(quaternion_multiply(&q[0..4], &quaternion_exp(&phi)));
                out[0..4].copy_from_slice(&r);
            }
            JointKind::Free => {
                let lin = Vec3::new(v[0], v[1], v[2]) * dt;
                let phi = Vec3::new(v[3], v[4], v[5]) * dt;
                let rot = quaternion_rotation(&q[3..7]);
                let dp = rot * (se3_left_jacobian(&phi) * lin);
                for i in 0..3 {
                    out[i] = q[i] + dp[i];
                }
                let r = normalized(quaternion_multiply(&q[3..7], &quaternion_exp(&phi)));
                out[3..7].copy_from_slice(&r);
            }
            _ => {
                for ((o, q), v) in out.iter_mut().zip(q).zip(v) {
                    *o = q + v * dt;
                }
            }
        }
    }

    /// The velocity that carries `q0` to `q1` in unit time, into `out`: the inverse of
    /// [`JointKind::integrate`] (for rotations of less than π). `q0`, `q1`: the joint's nq entries;
    /// `out`: its nv entries.
    pub fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        match self {
            JointKind::Spherical => {
                let phi = relative_rotation(&q0[0..4], &q1[0..4]);
                out[0..3].copy_from_slice(phi.as_slice());
            }
            JointKind::Free => {
                let phi = relative_rotation(&q0[3..7], &q1[3..7]);
                let r0 = quaternion_rotation(&q0[3..7]);
                let dp = Vec3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
                let lin = se3_left_jacobian(&phi)
                    .try_inverse()
                    .map(|m| m * (r0.transpose() * dp))
                    .unwrap_or_else(|| r0.transpose() * dp);
                out[0..3].copy_from_slice(lin.as_slice());
                out[3..6].copy_from_slice(phi.as_slice());
            }
            _ => {
                for ((o, a), b) in out.iter_mut().zip(q0).zip(q1) {
                    *o = b - a;
                }
            }
        }
    }

    /// The Jacobians of [`JointKind::integrate`] in the tangent space, Pinocchio's `dIntegrate`
    /// (the module doc gives them): `d_q = ∂integrate/∂q` and `d_v = ∂integrate/∂v`, each nv × nv.
    /// They do not depend on `q`. `v`: the joint's nv entries; `dt`: s.
    pub fn integrate_jacobians(
        &self,
        v: &[f64],
        dt: f64,
        mut d_q: DMatrixViewMut<'_, f64>,
        mut d_v: DMatrixViewMut<'_, f64>,
    ) {
        match self {
            JointKind::Spherical => {
                let phi = Vec3::new(v[0], v[1], v[2]) * dt;
                d_q.copy_from(&rotation_exp(&phi).transpose());
                d_v.copy_from(&(so3_right_jacobian(&phi) * dt));
            }
            JointKind::Free => {
                let rho = Vec3::new(v[0], v[1], v[2]) * dt;
                let phi = Vec3::new(v[3], v[4], v[5]) * dt;
                let rt = rotation_exp(&phi).transpose();
                let t = se3_left_jacobian(&phi) * rho;
                write_blocks(&mut d_q, &rt, &(-rt * skew(&t)), &rt);
                let (j, q) = se3_right_jacobian(&rho, &phi);
                write_blocks(&mut d_v, &(j * dt), &(q * dt), &(j * dt));
            }
            _ => {
                d_q.fill_with_identity();
                d_v.fill(0.0);
                d_v.fill_diagonal(dt);
            }
        }
    }

    /// The Jacobians of [`JointKind::difference`] in the tangent space, Pinocchio's `dDifference`
    /// (the module doc gives them): `d_q0 = ∂difference/∂q0` and `d_q1 = ∂difference/∂q1`, each
    /// nv × nv. `q0`, `q1`: the joint's nq entries, a rotation of less than π apart.
    pub fn difference_jacobians(
        &self,
        q0: &[f64],
        q1: &[f64],
        mut d_q0: DMatrixViewMut<'_, f64>,
        mut d_q1: DMatrixViewMut<'_, f64>,
    ) {
        match self {
            JointKind::Spherical => {
                let d = relative_rotation(&q0[0..4], &q1[0..4]);
                let log = so3_right_jacobian_inverse(&d);
                d_q1.copy_from(&log);
                d_q0.copy_from(&(-log * rotation_exp(&d).transpose()));
            }
            JointKind::Free => {
                let mut d = [0.0; 6];
                self.difference(q0, q1, &mut d);
                let (rho, phi) = (Vec3::new(d[0], d[1], d[2]), Vec3::new(d[3], d[4], d[5]));
                let (log, coupling) = se3_right_jacobian_inverse(&rho, &phi);
                write_blocks(&mut d_q1, &log, &coupling, &log);
                // M = M₀⁻¹M₁ = (R₀ᵀR₁, R₀ᵀ(p₁ − p₀)); −Ad(M⁻¹) = [[−Rᵀ, Rᵀ[t]ₓ], [0, −Rᵀ]].
                let r0 = quaternion_rotation(&q0[3..7]);
                let rt = (r0.transpose() * quaternion_rotation(&q1[3..7])).transpose();
                let t = r0.transpose() * Vec3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
                let rt_t = rt * skew(&t);
                write_blocks(
                    &mut d_q0,
                    &(-log * rt),
                    &(log * rt_t - coupling * rt),
                    &(-log * rt),
                );
            }
            _ => {
                d_q0.fill_with_identity();
                d_q0.neg_mut();
                d_q1.fill_with_identity();
            }
        }
    }
}

/// Writes the 6 × 6 block upper-triangular matrix `[[a, b], [0, c]]` into `m`.
fn write_blocks(m: &mut DMatrixViewMut<'_, f64>, a: &Mat3, b: &Mat3, c: &Mat3) {
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).fill(0.0);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(c);
}
