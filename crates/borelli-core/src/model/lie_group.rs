//! The Lie groups of the joints' configurations: SO(3) as unit quaternions `[x, y, z, w]` (the
//! spherical joint, the free joint's orientation) and SE(3) as rotation and translation (the free
//! joint). Their exponential and logarithm, and the Jacobians of the exponential that the
//! configuration-space derivatives are made of, with `θ = |φ|` and `[φ]ₓ` the cross-product matrix
//! (Barfoot 2017, *State Estimation for Robotics*, §7.1; Solà, Deray & Atchuthan 2018, *A micro Lie
//! theory for state estimation in robotics*).

use super::joint::quaternion_rotation;
use crate::spatial::{skew, Mat3, Vec3};

/// Quaternion product `a ⊗ b`, both `[x, y, z, w]`.
pub(crate) fn quaternion_multiply(a: &[f64], b: &[f64]) -> [f64; 4] {
    let (ax, ay, az, aw) = (a[0], a[1], a[2], a[3]);
    let (bx, by, bz, bw) = (b[0], b[1], b[2], b[3]);
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// The quaternion `exp(φ/2)` of the rotation vector `φ` (rad), `[x, y, z, w]`.
pub(crate) fn quaternion_exp(phi: &Vec3) -> [f64; 4] {
    let theta = phi.norm();
    let half = 0.5 * theta;
    let k = if theta < 1e-12 {
        0.5 - theta * theta / 48.0
    } else {
        half.sin() / theta
    };
    [phi.x * k, phi.y * k, phi.z * k, half.cos()]
}

/// The rotation vector `φ` with `exp(φ) = q` for a unit quaternion `[x, y, z, w]` (|φ| ≤ π).
pub(crate) fn quaternion_log(q: &[f64]) -> Vec3 {
    let (mut x, mut y, mut z, mut w) = (q[0], q[1], q[2], q[3]);
    if w < 0.0 {
        x = -x;
        y = -y;
        z = -z;
        w = -w;
    }
    let s = (x * x + y * y + z * z).sqrt();
    let theta = 2.0 * s.atan2(w);
    let k = if s < 1e-12 { 2.0 / w } else { theta / s };
    Vec3::new(x * k, y * k, z * k)
}

/// `V(φ)` of the SE(3) exponential: the translation of `exp([ω, v])` is `V(ω) v`
/// (Murray, Li & Sastry 1994, eq. 2.36).
pub(crate) fn se3_left_jacobian(phi: &Vec3) -> Mat3 {
    let theta = phi.norm();
    let k = crate::spatial::skew(phi);
    if theta < 1e-8 {
        return Mat3::identity() + k * 0.5 + k * k / 6.0;
    }
    let t2 = theta * theta;
    Mat3::identity()
        + k * ((1.0 - theta.cos()) / t2)
        + k * k * ((theta - theta.sin()) / (t2 * theta))
}

/// The quaternion divided by its norm.
pub(crate) fn normalized(q: [f64; 4]) -> [f64; 4] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// Rotation vector of `q0⁻¹ ⊗ q1`.
pub(crate) fn relative_rotation(q0: &[f64], q1: &[f64]) -> Vec3 {
    let inv = [-q0[0], -q0[1], -q0[2], q0[3]];
    quaternion_log(&normalized(quaternion_multiply(&inv, q1)))
}

/// The rotation matrix `exp(φ)` of the rotation vector `φ` (rad), through its quaternion.
pub(crate) fn rotation_exp(phi: &Vec3) -> Mat3 {
    quaternion_rotation(&quaternion_exp(phi))
}

/// Below this angle (rad) the Jacobians' coefficients are their Taylor series to θ⁶: the closed
/// forms lose digits to cancellation (`c₃`'s as `ε/θ⁴`) and divide by zero at θ = 0.
const SERIES_BELOW: f64 = 0.1;

/// The coefficients of the SO(3) and SE(3) Jacobians at the angle θ (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coefficients {
    /// `(1 − cos θ)/θ²`.
    a: f64,
    /// `(θ − sin θ)/θ³` (Barfoot's `c₁`).
    b: f64,
    /// `1/θ² − (1 + cos θ)/(2θ sin θ)`, of the logarithm's Jacobian.
    log: f64,
    /// `(θ² + 2 cos θ − 2)/(2θ⁴)`.
    c2: f64,
    /// `(2θ − 3 sin θ + θ cos θ)/(2θ⁵)`.
    c3: f64,
}

impl Coefficients {
    fn at(theta: f64) -> Self {
        if theta < SERIES_BELOW {
            Self::series(theta)
        } else {
            Self::closed_form(theta)
        }
    }

    fn series(theta: f64) -> Self {
        let t2 = theta * theta;
        let (t4, t6) = (t2 * t2, t2 * t2 * t2);
        Coefficients {
            a: 0.5 - t2 / 24.0 + t4 / 720.0 - t6 / 40320.0,
            b: 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0,
            log: 1.0 / 12.0 + t2 / 720.0 + t4 / 30240.0 + t6 / 1209600.0,
            c2: 1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0 - t6 / 3628800.0,
            c3: 1.0 / 120.0 - t2 / 2520.0 + t4 / 120960.0 - t6 / 9979200.0,
        }
    }

    fn closed_form(theta: f64) -> Self {
        let (s, c) = theta.sin_cos();
        let t2 = theta * theta;
        Coefficients {
            a: (1.0 - c) / t2,
            b: (theta - s) / (t2 * theta),
            log: 1.0 / t2 - (1.0 + c) / (2.0 * theta * s),
            c2: (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2),
            c3: (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t2 * t2 * theta),
        }
    }
}

/// The right Jacobian of the SO(3) exponential, `exp(φ + δ) ≈ exp(φ) exp(J_r(φ) δ)`:
/// `J_r(φ) = I − (1 − cos θ)/θ² [φ]ₓ + (θ − sin θ)/θ³ [φ]ₓ²` (Barfoot 2017 §7.1, its left Jacobian at
/// −φ; Pinocchio's `Jexp3`).
pub(crate) fn so3_right_jacobian(phi: &Vec3) -> Mat3 {
    let k = Coefficients::at(phi.norm());
    let p = skew(phi);
    Mat3::identity() - p * k.a + p * p * k.b
}

/// The inverse of [`so3_right_jacobian`], the Jacobian of the logarithm at `exp(φ)`:
/// `J_r⁻¹(φ) = I + ½ [φ]ₓ + (1/θ² − (1 + cos θ)/(2θ sin θ)) [φ]ₓ²` (Pinocchio's `Jlog3`; it grows
/// without bound as θ → 2π, and the logarithm jumps at θ = π).
pub(crate) fn so3_right_jacobian_inverse(phi: &Vec3) -> Mat3 {
    let k = Coefficients::at(phi.norm());
    let p = skew(phi);
    Mat3::identity() + p * 0.5 + p * p * k.log
}

/// Barfoot's `Q(ρ, φ)`, the block that couples rotation into translation in the left Jacobian of
/// the SE(3) exponential of `ξ = (ρ, φ)` (Barfoot 2017 §7.1):
///
/// `Q = ½ [ρ]ₓ + c₁ ([φ]ₓ[ρ]ₓ + [ρ]ₓ[φ]ₓ + [φ]ₓ[ρ]ₓ[φ]ₓ)
///    + c₂ ([φ]ₓ²[ρ]ₓ + [ρ]ₓ[φ]ₓ² − 3 [φ]ₓ[ρ]ₓ[φ]ₓ) + c₃ ([φ]ₓ[ρ]ₓ[φ]ₓ² + [φ]ₓ²[ρ]ₓ[φ]ₓ)`,
///
/// `c₁ = (θ − sin θ)/θ³`, `c₂ = (θ² + 2 cos θ − 2)/(2θ⁴)`, `c₃ = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)`.
/// The right Jacobian's block is `Q(−ρ, −φ)`.
fn se3_coupling(rho: &Vec3, phi: &Vec3) -> Mat3 {
    let k = Coefficients::at(phi.norm());
    let (p, r) = (skew(phi), skew(rho));
    let (pr, rp, prp) = (p * r, r * p, p * r * p);
    r * 0.5
        + (pr + rp + prp) * k.b
        + (p * pr + rp * p - prp * 3.0) * k.c2
        + (prp * p + p * prp) * k.c3
}

/// The right Jacobian of the SE(3) exponential of `ξ = (ρ, φ)` (translation first, as a free
/// joint's velocity), `exp(ξ + δ) ≈ exp(ξ) exp(J_r(ξ) δ)`, as its blocks:
/// `J_r(ξ) = [[J_r(φ), Q(−ρ, −φ)], [0, J_r(φ)]]` (Pinocchio's `Jexp6`). Returns `(J_r(φ), Q(−ρ, −φ))`.
pub(crate) fn se3_right_jacobian(rho: &Vec3, phi: &Vec3) -> (Mat3, Mat3) {
    (so3_right_jacobian(phi), se3_coupling(&-rho, &-phi))
}

/// The inverse of [`se3_right_jacobian`], the Jacobian of the SE(3) logarithm at `exp(ξ)` (Pinocchio's
/// `Jlog6`): `[[J_r⁻¹(φ), −J_r⁻¹(φ) Q(−ρ, −φ) J_r⁻¹(φ)], [0, J_r⁻¹(φ)]]`, as its two blocks.
pub(crate) fn se3_right_jacobian_inverse(rho: &Vec3, phi: &Vec3) -> (Mat3, Mat3) {
    let inv = so3_right_jacobian_inverse(phi);
    (inv, -inv * se3_coupling(&-rho, &-phi) * inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series and the closed forms agree where one takes over from the other and beyond it,
    /// to the closed forms' rounding (relative `10³ ε/θ⁴` at most, for `c₂` and `c₃`) and the
    /// series' truncation (relative `10⁻⁶ θ⁸` at most).
    #[test]
    fn the_small_angle_series_are_the_closed_forms() {
        for theta in [SERIES_BELOW, 0.2, 0.3] {
            let (s, c) = (
                Coefficients::series(theta),
                Coefficients::closed_form(theta),
            );
            let tolerance = 1e3 * f64::EPSILON / theta.powi(4) + 1e-6 * theta.powi(8);
            for (name, x, y) in [
                ("a", s.a, c.a),
                ("b", s.b, c.b),
                ("log", s.log, c.log),
                ("c2", s.c2, c.c2),
                ("c3", s.c3, c.c3),
            ] {
                assert!(
                    (x - y).abs() < tolerance * y.abs(),
                    "{name} at θ = {theta}: series {x}, closed form {y}"
                );
            }
        }
    }

    /// At θ = 0 the coefficients are their limits: ½, 1/6, 1/12, 1/24, 1/120.
    #[test]
    fn at_zero_the_coefficients_are_their_limits() {
        let k = Coefficients::at(0.0);
        assert_eq!(
            [k.a, k.b, k.log, k.c2, k.c3],
            [0.5, 1.0 / 6.0, 1.0 / 12.0, 1.0 / 24.0, 1.0 / 120.0]
        );
    }
}
