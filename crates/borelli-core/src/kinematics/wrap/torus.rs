//! Wrapping over a torus in the surface frame's XY plane around Z: a tube of radius r
//! (`inner_radius`) about a centre circle of radius R (`outer_radius`), a ring the path threads
//! through (OpenSim's `WrapTorus`, which wraps over a cylinder laid along the centre circle's
//! tangent at the contact).
//!
//! The tube is the union of the balls of radius r centred on its centre circle, and the ball at the
//! contact touches the torus along the whole cross-section there. Borelli wraps the segment over
//! that ball ([`sphere`](super::sphere)'s great circle) and moves the ball along the centre circle
//! until it sits under the arc's middle (fixed-point iteration on the contact's azimuth, at most
//! 32 steps, ending when the contact moves less than 10⁻¹² m; when it does not converge, the last
//! path is returned). The result is the exact shortest path when p, s and the torus axis lie in
//! one plane (the arc is then in a meridian plane, on the torus); otherwise the tangent points lie
//! on the contact ball, off the torus by second order in the path's slant to the meridian.
//!
//! A wrap happens when the straight segment threads the ring (its ends on opposite sides of the
//! torus plane, crossing it inside the centre circle) and passes through the tube (comes within r
//! of the centre circle); an end point inside the tube gives no wrap. The quadrant is not used.

use super::{positive, sphere, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;

const MAX_STEPS: usize = 32;
const SAMPLES: usize = 64;

pub(super) fn wrap(
    tube: f64,
    centre_radius: f64,
    _quadrant: Quadrant,
    p: &Vec3,
    s: &Vec3,
) -> Outcome {
    let (r, big_r) = (tube, centre_radius);
    if !positive(r) || !positive(big_r) {
        return Outcome::NoWrap;
    }
    let distance = |x: &Vec3| (x.xy().norm() - big_r).hypot(x.z);
    if distance(p) < r || distance(s) < r {
        return Outcome::Inside;
    }
    if p.z * s.z >= 0.0 {
        return Outcome::NoWrap;
    }
    let crossing = p + (p.z / (p.z - s.z)) * (s - p);
    if crossing.xy().norm() >= big_r {
        return Outcome::NoWrap;
    }
    // Nearest approach of the segment to the centre circle: the best of evenly spaced samples,
    // refined by golden-section search on its neighbourhood.
    let at = |t: f64| p + t * (s - p);
    let h = 1.0 / SAMPLES as f64;
    let start = (0..=SAMPLES)
        .map(|i| i as f64 * h)
        .min_by(|a, b| distance(&at(*a)).total_cmp(&distance(&at(*b))))
        .unwrap_or(0.0);
    let (mut lo, mut hi) = ((start - h).max(0.0), (start + h).min(1.0));
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (m1, m2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if distance(&at(m1)) < distance(&at(m2)) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let nearest = at(0.5 * (lo + hi));
    if distance(&nearest) >= r {
        return Outcome::NoWrap;
    }
    let centre_at = |x: &Vec3| {
        let xy = x.xy();
        let n = xy.norm();
        if n > 0.0 {
            Vec3::new(big_r * xy.x / n, big_r * xy.y / n, 0.0)
        } else {
            Vec3::new(big_r, 0.0, 0.0)
        }
    };
    let mut centre = centre_at(&nearest);
    let mut best: Option<Wrapping> = None;
    for _ in 0..MAX_STEPS {
        let Some(w) = sphere::wrap(r, Quadrant::All, &(p - centre), &(s - centre)).wrapping()
        else {
            break;
        };
        let placed = Wrapping {
            first_tangent: w.first_tangent + centre,
            last_tangent: w.last_tangent + centre,
            arc_length: w.arc_length,
        };
        best = Some(placed);
        let middle = arc_middle(&placed, &centre, r);
        let next = centre_at(&middle);
        let moved = (next - centre).norm();
        centre = next;
        if moved < 1e-12 {
            break;
        }
    }
    match best {
        Some(w) => Outcome::Mandatory(w),
        None => Outcome::NoWrap,
    }
}

/// The middle of a great-circle arc of radius r about `centre` between the wrapping's tangent
/// points (the arc is shorter than a half turn here: the ball is wrapped the short way).
fn arc_middle(w: &Wrapping, centre: &Vec3, r: f64) -> Vec3 {
    let sum = (w.first_tangent - centre) + (w.last_tangent - centre);
    let n = sum.norm();
    if n > 0.0 {
        centre + r * sum / n
    } else {
        w.first_tangent
    }
}
