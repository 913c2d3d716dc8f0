//! Wrapping over a sphere (OpenSim's `WrapSphere`): the shortest path from p to s that does not
//! enter the sphere is the great circle in the plane through p, s and the centre, with straight
//! tangent pieces. In that plane, with p at angle 0 and s at angle φ ∈ (0, π), the tangent points
//! are at α_p = acos(r/|p|) and φ − α_s, and the arc is `r (φ − α_p − α_s)`.
//!
//! A wrap happens when the straight segment passes through the sphere (both of its intersections
//! with the sphere lie strictly between p and s). With a quadrant, when an end point is on the
//! forbidden side and the short arc's tangent points lie, taken together, toward the forbidden side
//! (`((t₁ − p) + (t₂ − s))·axis` against the allowed sign), the path goes the long way round,
//! over the allowed side: arc `r (2π − φ − α_p − α_s)`, OpenSim's far-side wrap.

use super::{in_plane, on_allowed_side, positive, side, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;
use std::f64::consts::TAU;

pub(super) fn wrap(radius: f64, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Outcome {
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
        // one that turns toward the quadrant's axis, or else toward the coordinate axis least
        // aligned with p.
        let axis = side(quadrant).map_or(e1.iamin(), |(k, _)| k);
        let mut w = Vec3::zeros();
        w[axis] = 1.0;
        normal = e1.cross(&w);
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
        let one_forbidden = !on_allowed_side(quadrant, p) || !on_allowed_side(quadrant, s);
        if one_forbidden && sign * ((t1 - p) + (t2 - s))[k] < 0.0 {
            wrapping = Wrapping {
                first_tangent: in_plane(&e1, &e2, r, -alpha_p),
                last_tangent: in_plane(&e1, &e2, r, phi + alpha_s),
                arc_length: r * (TAU - phi - alpha_p - alpha_s),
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
