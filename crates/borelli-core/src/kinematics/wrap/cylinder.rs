//! Wrapping over a cylinder along the surface frame's Z axis, centred on the origin (OpenSim's
//! `WrapCylinder`). The shortest path from p to s over the cylinder is a helix between the tangent
//! points: the tangent planes through p and s are developable with the cylinder, so on the
//! unrolled surface the whole path is a straight line. Seen along the axis, the path is the
//! shortest path around the circle of radius r: from p (at distance ρ_p from the axis, angle θ_p)
//! the tangent point is at `θ_p ± acos(r/ρ_p)`, the straight piece `ℓ_p = √(ρ_p² − r²)` long; the
//! arc turns through Δθ. Unrolled, the horizontal run is `D = ℓ_p + r Δθ + ℓ_s` and the rise
//! `z_s − z_p` is shared in proportion, so the tangent points sit at
//! `z₁ = z_p + (z_s − z_p) ℓ_p / D`, `z₂ = z_s − (z_s − z_p) ℓ_s / D`, and the helix is
//! `√((r Δθ)² + (z₂ − z₁)²)` long.
//!
//! A wrap happens when the straight segment passes within r of the axis (seen along the axis, the
//! segment crosses the circle), going round the side the segment passes; and only when both
//! tangent points lie on the cylinder's finite length (|z| ≤ length/2). With a quadrant on X or Y
//! (OpenSim's convention): when an end point is on the allowed side, a segment crossing the circle
//! must wrap; a segment that misses the circle but runs from one side to the other, passing the
//! circle on the forbidden side, wraps too (a non-mandatory wrap); both end points on the forbidden
//! side always wrap. The path then goes round the allowed side: of the two ways round, those whose
//! arc's middle is on the allowed side, the shorter. A quadrant on Z does not restrict a cylinder.

use super::{positive, side, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;
use std::f64::consts::TAU;

/// One way round the circle: the tangent angles and the turn, rad.
#[derive(Debug, Clone, Copy)]
struct Way {
    first: f64,
    last: f64,
    turn: f64,
    /// +1 counter-clockwise seen from +Z, −1 clockwise.
    sense: f64,
}

impl Way {
    fn middle(&self) -> f64 {
        self.first + self.sense * 0.5 * self.turn
    }
}

pub(super) fn wrap(radius: f64, length: f64, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Outcome {
    let r = radius;
    if !positive(r) || !(positive(length) || length == 0.0) {
        return Outcome::NoWrap;
    }
    let (rho_p, rho_s) = (p.xy().norm(), s.xy().norm());
    if rho_p < r || rho_s < r {
        return Outcome::Inside;
    }
    // Seen along the axis: where the segment comes closest to the axis.
    let d = s.xy() - p.xy();
    let dd = d.dot(&d);
    let t = if dd > 0.0 { -p.xy().dot(&d) / dd } else { 0.0 };
    let closest = p.xy() + t.clamp(0.0, 1.0) * d;
    let crosses = dd > 0.0 && 0.0 < t && t < 1.0 && closest.norm_squared() < r * r;

    let (theta_p, theta_s) = (p.y.atan2(p.x), s.y.atan2(s.x));
    let (beta_p, beta_s) = ((r / rho_p).acos(), (r / rho_s).acos());
    let ccw = Way {
        first: theta_p + beta_p,
        last: theta_s - beta_s,
        turn: (theta_s - beta_s - theta_p - beta_p).rem_euclid(TAU),
        sense: 1.0,
    };
    let cw = Way {
        first: theta_p - beta_p,
        last: theta_s + beta_s,
        turn: (theta_p - beta_p - theta_s - beta_s).rem_euclid(TAU),
        sense: -1.0,
    };
    let shorter = |a: Way, b: Way| if a.turn <= b.turn { a } else { b };

    let (way, mandatory) = match side(quadrant).filter(|(k, _)| *k < 2) {
        None => {
            if !crosses {
                return Outcome::NoWrap;
            }
            (shorter(ccw, cw), true)
        }
        Some((k, sign)) => {
            let allowed = |x: f64| if sign > 0.0 { x >= 0.0 } else { x < 0.0 };
            let (ap, as_) = (allowed(p[k]), allowed(s[k]));
            let mandatory = if ap || as_ {
                if crosses {
                    true
                } else if ap != as_ && !allowed(closest[k]) {
                    false
                } else {
                    return Outcome::NoWrap;
                }
            } else {
                false
            };
            let over_allowed = |w: &Way| {
                let m = w.middle();
                allowed(if k == 0 { m.cos() } else { m.sin() })
            };
            let way = match (over_allowed(&ccw), over_allowed(&cw)) {
                (true, true) => shorter(ccw, cw),
                (true, false) => ccw,
                (false, true) => cw,
                (false, false) => return Outcome::NoWrap,
            };
            (way, mandatory)
        }
    };

    let (l_p, l_s) = (
        (rho_p * rho_p - r * r).sqrt(),
        (rho_s * rho_s - r * r).sqrt(),
    );
    let arc = r * way.turn;
    let run = l_p + arc + l_s;
    let rise = s.z - p.z;
    let (z1, z2) = if run > 0.0 {
        (p.z + rise * l_p / run, s.z - rise * l_s / run)
    } else {
        (p.z, s.z)
    };
    let half = 0.5 * length;
    if z1.abs() > half || z2.abs() > half {
        return Outcome::NoWrap;
    }
    let wrapping = Wrapping {
        first_tangent: Vec3::new(r * way.first.cos(), r * way.first.sin(), z1),
        last_tangent: Vec3::new(r * way.last.cos(), r * way.last.sin(), z2),
        arc_length: arc.hypot(z2 - z1),
    };
    if mandatory {
        Outcome::Mandatory(wrapping)
    } else {
        Outcome::Wrapped(wrapping)
    }
}
