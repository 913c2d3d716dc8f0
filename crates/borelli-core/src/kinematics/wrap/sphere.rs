//! Wrapping over a sphere (OpenSim's `WrapSphere`): the shortest path from p to s that does not
//! enter the sphere is the great circle in the plane through p, s and the centre, with straight
//! tangent pieces. In that plane, with p at angle 0 and s at angle φ ∈ (0, π), the tangent points
//! are at α_p = acos(r/|p|) and φ − α_s, and the arc is `r (φ − α_p − α_s)`.
//!
//! A wrap happens when the straight segment passes through the sphere (both of its intersections
//! with the sphere lie strictly between p and s). With a quadrant, when an end point is on the
//! forbidden side, OpenSim's rule picks the side: each end takes, of its two tangent points, the
//! one facing away from the ends (larger dot product with −(p + s)); if together they pull the
//! path toward the forbidden side (`((t₁ − p) + (t₂ − s))·axis` against the allowed sign) both
//! take their other tangent point. The arc is the great-circle arc between them, the long way
//! round when the tangent points lie behind the pull (`(t₁ + t₂)·((t₁ − p) + (t₂ − s)) < 0`,
//! OpenSim's far-side wrap).

use super::{in_plane, on_allowed_side, positive, side, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;
use std::f64::consts::TAU;

pub(super) fn wrap(radius: f64, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Outcome {
    wrap_aligned_in(radius, quadrant, p, s, None)
}

/// [`wrap`], with the normal of the plane to wrap in when p, the centre and s lie in a line
/// (a torus wraps such a segment in the meridian plane of the ball it is over).
pub(super) fn wrap_aligned_in(
    radius: f64,
    quadrant: Quadrant,
    p: &Vec3,
    s: &Vec3,
    aligned_normal: Option<&Vec3>,
) -> Outcome {
    let r = radius;
    if !positive(r) {
        return Outcome::NoWrap;
    }
    let (np, ns) = (p.norm(), s.norm());
    if np < r || ns < r {
        return Outcome::Inside;
    }
    if !segment_passes_through(r, p, s) {
        return Outcome::NoWrap;
    }
    // The wrapping plane: p at angle 0 along e1, s at a positive angle toward e2.
    let e1 = p / np;
    let mut normal = p.cross(s);
    if normal.norm() <= 1e-12 * np * ns {
        // p, the centre and s in a line: every plane through them holds a shortest path; take the
        // one given, or the one that turns toward the quadrant's axis, or else toward the
        // coordinate axis least aligned with p.
        let axis = side(quadrant).map_or(e1.iamin(), |(k, _)| k);
        let mut w = Vec3::zeros();
        w[axis] = 1.0;
        normal = match aligned_normal {
            Some(n) if n.cross(&e1).norm() > 1e-6 * n.norm() => n - n.dot(&e1) * e1,
            _ => e1.cross(&w),
        };
        if normal.norm() <= 1e-12 {
            let mut w = Vec3::zeros();
            w[e1.iamin()] = 1.0;
            normal = e1.cross(&w);
        }
    }
    let normal = normal.normalize();
    let e2 = normal.cross(&e1);
    let phi = s.dot(&e2).atan2(s.dot(&e1)).abs();
    let alpha_p = (r / np).clamp(-1.0, 1.0).acos();
    let alpha_s = (r / ns).clamp(-1.0, 1.0).acos();
    let near = (alpha_p, phi - alpha_s, phi - alpha_p - alpha_s);
    let t1 = in_plane(&e1, &e2, r, near.0);
    let t2 = in_plane(&e1, &e2, r, near.1);
    let mut wrapping = Wrapping {
        first_tangent: t1,
        last_tangent: t2,
        arc_length: r * near.2.max(0.0),
    };
    if let Some((k, sign)) = side(quadrant) {
        if !on_allowed_side(quadrant, p) || !on_allowed_side(quadrant, s) {
            // Each end's tangent point facing away from the ends (OpenSim's choice), both swapped
            // for the others when they would pull the path toward the forbidden side.
            let near_p = [t1, in_plane(&e1, &e2, r, -alpha_p)];
            let near_s = [t2, in_plane(&e1, &e2, r, phi + alpha_s)];
            let away = -(p + s);
            let mut i = usize::from(near_p[1].dot(&away) >= near_p[0].dot(&away));
            let mut j = usize::from(near_s[1].dot(&away) >= near_s[0].dot(&away));
            if sign * ((near_p[i] - p) + (near_s[j] - s))[k] < 0.0 {
                (i, j) = (1 - i, 1 - j);
            }
            let (a, b) = (near_p[i], near_s[j]);
            let between = (a.dot(&b) / (r * r)).clamp(-1.0, 1.0).acos();
            let far_side = (a + b).dot(&((a - p) + (b - s))) < 0.0;
            wrapping = Wrapping {
                first_tangent: a,
                last_tangent: b,
                arc_length: r * if far_side { TAU - between } else { between },
            };
        }
    }
    Outcome::Mandatory(wrapping)
}

/// Whether both intersections of the line through p and s with the sphere lie strictly between
/// p and s: solve |p + t (s − p)|² = r² for t.
fn segment_passes_through(r: f64, p: &Vec3, s: &Vec3) -> bool {
    let d = s - p;
    let a = d.dot(&d);
    let b = 2.0 * p.dot(&d);
    let c = p.dot(p) - r * r;
    let disc = b * b - 4.0 * a * c;
    if a <= 0.0 || disc <= 0.0 {
        return false;
    }
    let root = disc.sqrt();
    let (t1, t2) = ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a));
    0.0 < t1 && t2 < 1.0
}
