//! Spatial algebra: rigid transforms and spatial motion vectors over nalgebra 3-vectors.
//!
//! Conventions follow Featherstone (2008, *Rigid Body Dynamics Algorithms*, ch. 2) and Pinocchio:
//! a [`Transform`] `a_T_b` gives the pose of frame *b* in frame *a* (`p_a = R p_b + t`), and a
//! [`Motion`] is a twist (angular, linear) expressed in some frame, with its linear part taken at
//! that frame's origin.

mod force;
mod inertia;
mod motion;
mod transform;
mod trig;

pub use force::Force;
pub use inertia::SpatialInertia;
pub use motion::Motion;
pub use transform::Transform;

pub(crate) use trig::sin_cos_all;

/// A 3-vector of `f64` (m, m/s, rad/s, ... as the context says).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 matrix of `f64` (rotations, inertia tensors).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Rotation matrix for a right-handed rotation of `angle` rad about the unit vector `axis`
/// (Rodrigues' formula, Craig 2005 eq. 2.80).
pub fn rotation_about(axis: &Vec3, angle: f64) -> Mat3 {
    // R = c I + s [k×] + (1 − c) k kᵀ, written out entry by entry.
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Mat3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// The rotation `R_a(θ)` about coordinate axis `a` (0 = x, 1 = y, 2 = z) from θ's sine and cosine.
#[inline]
pub fn coordinate_axis_rotation(axis: usize, sin: f64, cos: f64) -> Mat3 {
    let (s, c) = (sin, cos);
    match axis {
        0 => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// `r · R_a(θ)` for a rotation of θ (given as its sine and cosine) about coordinate axis `a`:
/// column a is kept and the other two mix, `r_b' = c r_b + s r_d`, `r_d' = −s r_b + c r_d` with
/// (a, b, d) cyclic — 12 products instead of a full 27.
#[inline]
pub fn rotate_about_coordinate_axis(r: &Mat3, axis: usize, sin: f64, cos: f64) -> Mat3 {
    let (b, d) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let mut out = *r;
    for row in 0..3 {
        let (rb, rd) = (r[(row, b)], r[(row, d)]);
        out[(row, b)] = cos * rb + sin * rd;
        out[(row, d)] = cos * rd - sin * rb;
    }
    out
}

/// `R S Rᵀ` for a symmetric `S`: only the six distinct entries are formed (45 products, not 54).
#[inline]
pub fn rotate_symmetric(r: &Mat3, s: &Mat3) -> Mat3 {
    let rs = r * s;
    let row = |i: usize| Vec3::new(rs[(i, 0)], rs[(i, 1)], rs[(i, 2)]);
    let col = |j: usize| Vec3::new(r[(j, 0)], r[(j, 1)], r[(j, 2)]);
    let (a0, a1, a2) = (row(0), row(1), row(2));
    let (r0, r1, r2) = (col(0), col(1), col(2));
    let (xy, xz, yz) = (a0.dot(&r1), a0.dot(&r2), a1.dot(&r2));
    Mat3::new(
        a0.dot(&r0),
        xy,
        xz,
        xy,
        a1.dot(&r1),
        yz,
        xz,
        yz,
        a2.dot(&r2),
    )
}

/// The skew-symmetric matrix `[a×]` with `[a×] b = a × b`.
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rotation_about_a_coordinate_axis_is_rodrigues() {
        let r = rotation_about(&Vec3::new(0.3, -0.5, 0.8).normalize(), 1.1);
        for axis in 0..3 {
            let mut e = Vec3::zeros();
            e[axis] = 1.0;
            let (s, c) = 0.7f64.sin_cos();
            let expected = r * rotation_about(&e, 0.7);
            let got = rotate_about_coordinate_axis(&r, axis, s, c);
            assert!((got - expected).abs().max() < 1e-15, "axis {axis}");
            let alone = coordinate_axis_rotation(axis, s, c) - rotation_about(&e, 0.7);
            assert!(alone.abs().max() < 1e-15, "axis {axis}");
        }
    }

    #[test]
    fn rotation_about_z_by_quarter_turn_maps_x_to_y() {
        let r = rotation_about(&Vec3::z(), std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(r * Vec3::x(), Vec3::y(), epsilon = 1e-15);
    }
}
