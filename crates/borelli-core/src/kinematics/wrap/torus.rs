//! Wrapping over a torus in the surface frame's XY plane around Z: a tube of radius r
//! (`inner_radius`) about a centre circle of radius R (`outer_radius`), a ring the path threads
//! through (OpenSim's `WrapTorus`, which wraps over a cylinder laid along the centre circle's
//! tangent at the contact).
//!
//! The tube is the union of the balls of radius r centred on its centre circle, and the ball at
//! azimuth ψ touches the torus along the whole cross-section there. The torus holds every such
//! ball, so the shortest path over it is at least as long as the shortest path over any one of
//! them: Borelli wraps the segment over the ball (the great circle of `sphere.rs`) whose
//! path is longest, found by golden-section search on ψ within ±0.5 rad of the segment's nearest
//! approach to the centre circle (60 steps; the best ball found is returned). This is the exact
//! shortest path when p, s and the torus axis lie in one plane (the arc is then in a meridian
//! plane, on the torus); otherwise the tangent points lie on the chosen ball, inside the torus by
//! second order in the path's slant to the meridian plane.
//!
//! A wrap happens when the straight segment threads the ring (its ends on opposite sides of the
//! torus plane, crossing it inside the centre circle) and passes through the tube (comes within r
//! of the centre circle); an end point inside the tube gives no wrap. The quadrant is not used.

use super::{positive, sphere, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;

const SAMPLES: usize = 64;
/// Half-width of the azimuth search about the nearest approach, rad, and its golden-section steps.
const SEARCH: f64 = 0.5;
const STEPS: usize = 60;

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
    // The ball at azimuth ψ on the centre circle, and the path over it (None: it is missed).
    let ball = |psi: f64| -> Option<Wrapping> {
        let centre = Vec3::new(big_r * psi.cos(), big_r * psi.sin(), 0.0);
        // A segment through the ball's centre wraps in the meridian plane, on the torus.
        let meridian_normal = Vec3::new(-psi.sin(), psi.cos(), 0.0);
        let w = sphere::wrap_aligned_in(
            r,
            Quadrant::All,
            &(p - centre),
            &(s - centre),
            Some(&meridian_normal),
        )
        .wrapping()?;
        Some(Wrapping {
            first_tangent: w.first_tangent + centre,
            last_tangent: w.last_tangent + centre,
            arc_length: w.arc_length,
        })
    };
    let psi0 = nearest.y.atan2(nearest.x);
    // p, s and the axis in one meridian plane: the ball there holds the exact path, and its
    // neighbours' (equally long to rounding) would wrap out of the plane.
    if (p.x * s.y - p.y * s.x).abs() <= 1e-12 * p.norm() * s.norm() {
        return ball(psi0).map_or(Outcome::NoWrap, Outcome::Mandatory);
    }
    let length = |psi: f64| ball(psi).map_or((s - p).norm(), |w| w.path_length(p, s));
    // The torus holds every ball, so its shortest path is at least as long as each ball's: take
    // the ball whose path is longest, by golden-section search on ψ about the nearest approach.
    let (mut lo, mut hi) = (psi0 - SEARCH, psi0 + SEARCH);
    for _ in 0..STEPS {
        let (m1, m2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if length(m1) > length(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    match ball(0.5 * (lo + hi)).or_else(|| ball(psi0)) {
        Some(w) => Outcome::Mandatory(w),
        None => Outcome::NoWrap,
    }
}
