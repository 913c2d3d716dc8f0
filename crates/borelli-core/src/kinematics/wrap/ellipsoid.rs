//! Wrapping over an ellipsoid with semi-axes a along the surface frame's axes (OpenSim's
//! `WrapEllipsoid`, method `hybrid`; the SIMM algorithm of Peter Loan and Frans van der Helm).
//!
//! OpenSim does not seek the geodesic: the path runs in a *wrapping plane* through p, s and a
//! point c₁ of the surface, and over the surface along the plane's section of the ellipsoid (an
//! ellipse). Borelli takes the same plane and then solves the planar problem exactly:
//!
//! 1. Wrap only when the straight segment passes through the ellipsoid (both intersections
//!    r₁, r₂ of its line strictly between p and s), no end point is inside
//!    (`Σ (x_i/a_i)² − 1 < −10⁻⁴`) and p, s are not in one direction from the centre.
//! 2. c₁, `hybrid`: with μ the largest |component| of the segment's unit direction (axis k), the
//!    "Frans" point is the surface point nearest to where the chord r₁r₂ crosses the plane
//!    x_k = 0, within that plane; the "fan" point is the surface point nearest to the chord's
//!    middle moved (by the ellipsoid's mean semi-axis) along the mean of the unit vectors from 298
//!    evenly spaced chord points to their nearest surface points. μ ≥ 0.9 takes Frans, μ ≤ 0.7073
//!    the fan, and between the two blend linearly (then projected to the surface); Frans fades out
//!    when the crossing is within 30 % of the chord's ends. With a quadrant, a c₁ on the forbidden
//!    side is mirrored and pulled toward the plane x_axis = 0 by the fan's weight.
//! 3. The tangent points are where the lines from p and from s touch the section ellipse, of the
//!    two the one nearer c₁ (exact: the polar line of the point meets the conic; OpenSim finds the
//!    same points by Levenberg–Marquardt iteration). An end point on the surface is its own
//!    tangent point.
//! 4. The arc runs the way that, seen from where the coordinate axis most normal to the plane
//!    pierces it, turns less than half a turn; with a quadrant, if the arc then leaves a tangent
//!    point heading back toward its end point, the other way. Its length is the exact length of the
//!    ellipse arc (Gauss–Legendre quadrature); OpenSim sums a polyline of about 1 mm chords, which
//!    is shorter by about `Σ κ² h³ / 24` (a few µm on arm26).
//!
//! OpenSim's `midpoint` (c₁ nearest the chord's middle) and `axial` (always Frans) methods differ
//! only in step 2; Borelli offers `hybrid`, the one OpenSim models use. Nearest points on the
//! ellipsoid are the root of `Σ (a_i u_i / (t + a_i²))² = 1` above −min a_i² (Eberly), found by
//! bracketed Newton steps, at most 100; for a point deep inside on a symmetry plane, whose two
//! nearest points mirror each other across it, the one on the + side.

use super::{on_allowed_side, positive, side, Outcome, Wrapping};
use crate::model::Quadrant;
use crate::spatial::Vec3;

const MU_BLEND_MIN: f64 = 0.7073;
const MU_BLEND_MAX: f64 = 0.9;
const FAN_SAMPLES: usize = 300;
const SV_BOUNDARY_BLEND: f64 = 0.3;
const ON_SURFACE: f64 = 1e-4;

pub(super) fn wrap(a: &Vec3, quadrant: Quadrant, p: &Vec3, s: &Vec3) -> Outcome {
    if !positive(a.min()) {
        return Outcome::NoWrap;
    }
    let level = |x: &Vec3| x.component_div(a).norm_squared() - 1.0;
    let (pe, se) = (level(p), level(s));
    if pe < -ON_SURFACE || se < -ON_SURFACE {
        return Outcome::Inside;
    }
    if (p.normalize().dot(&s.normalize()) - 1.0).abs() < 1e-4 {
        return Outcome::NoWrap;
    }
    // The line x = s + l (p − s) meets the ellipsoid at l₂ < l₁, both within (0, 1).
    let d = p - s;
    let (f1, f2) = (d.component_div(a), s.component_div(a));
    let (qa, qb, qc) = (f1.dot(&f1), 2.0 * f1.dot(&f2), f2.dot(&f2) - 1.0);
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return Outcome::NoWrap;
    }
    let (l1, l2) = (
        (-qb + disc.sqrt()) / (2.0 * qa),
        (-qb - disc.sqrt()) / (2.0 * qa),
    );
    if !(0.0 < l1 && l1 < 1.0 && 0.0 < l2 && l2 < 1.0) {
        return Outcome::NoWrap;
    }
    let (r1, r2) = (s + l1 * d, s + l2 * d);
    let chord = r2 - r1;

    let (c1, mu, fan_weight) = hybrid_point(a, &d, &r1, &chord);
    let mut c1 = c1;
    if let Some((k, _)) = side(quadrant) {
        if !on_allowed_side(quadrant, &c1) {
            c1[k] = -c1[k];
            let weight = fan_weight
                .unwrap_or(1.0 - (mu - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN))
                .min(1.0);
            if weight > 0.0 {
                c1[k] *= 1.0 - weight;
                c1 = nearest_point(a, &c1);
            }
        }
    }

    let normal = d.cross(&(p - c1));
    if normal.norm() <= 1e-12 * d.norm() * (p - c1).norm() {
        return Outcome::NoWrap;
    }
    let Some(section) = Section::new(a, &normal.normalize(), &c1) else {
        return Outcome::NoWrap;
    };
    let phi1 = if pe.abs() < ON_SURFACE {
        section.angle_of(p)
    } else {
        section.tangent_from(p, &c1)
    };
    let phi2 = if se.abs() < ON_SURFACE {
        section.angle_of(s)
    } else {
        section.tangent_from(s, &c1)
    };
    let (x1, x2) = (section.point(phi1), section.point(phi2));

    // The way round: less than half a turn seen from the plane's pierce point of the coordinate
    // axis most normal to it (the section's centre if that point is outside the section).
    let pierce = section.pierce_point();
    let centre = if section.contains(&pierce) {
        pierce
    } else {
        section.centre3()
    };
    let (v1, v2) = (x1 - centre, x2 - centre);
    let n = v1.cross(&v2);
    let ccw_turn = (phi2 - phi1).rem_euclid(std::f64::consts::TAU);
    let ccw_middle = section.point(phi1 + 0.5 * ccw_turn) - centre;
    let in_cone = if n.norm() <= 1e-12 * v1.norm() * v2.norm() {
        // Tangent points in one direction from there (coincident): the shorter way.
        ccw_turn <= std::f64::consts::PI
    } else {
        v1.cross(&ccw_middle).dot(&n) >= 0.0 && ccw_middle.cross(&v2).dot(&n) >= 0.0
    };
    let mut sense = if in_cone { 1.0 } else { -1.0 };
    if side(quadrant).is_some() {
        let leaves_back = (p - x1).dot(&(sense * section.derivative(phi1))) > 0.0
            || (s - x2).dot(&(-sense * section.derivative(phi2))) > 0.0;
        if leaves_back {
            sense = -sense;
        }
    }
    let turn = if sense > 0.0 {
        ccw_turn
    } else {
        (phi1 - phi2).rem_euclid(std::f64::consts::TAU)
    };
    Outcome::Mandatory(Wrapping {
        first_tangent: x1,
        last_tangent: x2,
        arc_length: section.arc_length(phi1, sense * turn),
    })
}

/// OpenSim's `hybrid` surface point c₁ (step 2 of the module doc), the blend's μ after fading, and
/// the fan's weight (None when Frans alone was used).
fn hybrid_point(a: &Vec3, d: &Vec3, r1: &Vec3, chord: &Vec3) -> (Vec3, f64, Option<f64>) {
    let direction = d.normalize().abs();
    let k = direction.imax();
    let mut mu = direction[k];
    let t = -r1[k] / chord[k];
    let crossing = r1 + t * chord;
    let frans = nearest_in_plane(a, &crossing, k);
    if mu > MU_BLEND_MIN {
        let fade = if !(0.0..=1.0).contains(&t) {
            0.0
        } else if t < SV_BOUNDARY_BLEND {
            t / SV_BOUNDARY_BLEND
        } else if t > 1.0 - SV_BOUNDARY_BLEND {
            (1.0 - t) / SV_BOUNDARY_BLEND
        } else {
            1.0
        };
        if fade < 1.0 {
            mu = MU_BLEND_MIN + fade * (mu - MU_BLEND_MIN);
        }
    }
    if mu >= MU_BLEND_MAX {
        return (frans, mu, None);
    }
    let mut blades = Vec3::zeros();
    let mut guess = None;
    for i in 1..FAN_SAMPLES - 1 {
        let x = r1 + (i as f64 / FAN_SAMPLES as f64) * chord;
        // Neighbouring samples have neighbouring roots: start from the last one.
        let (y, t) = nearest::<3>([a.x, a.y, a.z], [x.x, x.y, x.z], guess);
        guess = Some(t);
        let blade = Vec3::new(y[0], y[1], y[2]) - x;
        let norm = blade.norm();
        if norm > 0.0 {
            blades += blade / norm;
        }
    }
    let middle = r1 + 0.5 * chord;
    let mean_semi_axis = (a.x + a.y + a.z) / 3.0;
    let reach = if blades.norm() > 0.0 {
        blades.normalize() * mean_semi_axis
    } else {
        blades
    };
    let fan = nearest_point(a, &(middle + reach));
    if mu <= MU_BLEND_MIN {
        return (fan, mu, Some(1.0));
    }
    let w = (mu - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
    (
        nearest_point(a, &(w * frans + (1.0 - w) * fan)),
        mu,
        Some(1.0 - w),
    )
}

/// The point of the ellipsoid nearest to `u`.
pub(super) fn nearest_point(a: &Vec3, u: &Vec3) -> Vec3 {
    let (x, _) = nearest::<3>([a.x, a.y, a.z], [u.x, u.y, u.z], None);
    Vec3::new(x[0], x[1], x[2])
}

/// The point of the section of the ellipsoid by the plane `x_k = u_k` nearest to `u` (`u_k` is 0
/// where it is used, so the section is the ellipse of the other two semi-axes).
fn nearest_in_plane(a: &Vec3, u: &Vec3, k: usize) -> Vec3 {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let (x, _) = nearest::<2>([a[i], a[j]], [u[i], u[j]], None);
    let mut out = *u;
    out[i] = x[0];
    out[j] = x[1];
    out
}

/// Nearest point of the ellipse or ellipsoid `Σ (x_i/a_i)² = 1` to `u`: `x_i = a_i² u_i/(t + a_i²)`
/// with t the largest root of `F(t) = Σ (a_i u_i/(t + a_i²))² − 1` (Eberly, *Distance from a point
/// to an ellipse, an ellipsoid, or a hyperellipsoid*, 2013), F decreasing and convex above
/// −min a_i²: bracketed Newton from `guess` (when it lies in the bracket), at most 100 steps.
/// Returns the point and t.
fn nearest<const N: usize>(a: [f64; N], u: [f64; N], guess: Option<f64>) -> ([f64; N], f64) {
    let f = |t: f64| -> (f64, f64) {
        let (mut value, mut slope) = (-1.0, 0.0);
        for i in 0..N {
            let q = a[i] * u[i] / (t + a[i] * a[i]);
            value += q * q;
            slope -= 2.0 * q * q / (t + a[i] * a[i]);
        }
        (value, slope)
    };
    let (m, a_min) = (0..N).fold((0, f64::INFINITY), |(m, v), i| {
        if a[i] < v {
            (i, a[i])
        } else {
            (m, v)
        }
    });
    let a_max = a.iter().cloned().fold(0.0, f64::max);
    let norm_u = u.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut lo = -a_min * a_min;
    let mut hi = a_max * norm_u;
    let tiny = 1e-14 * (a_max * a_max).max(f64::MIN_POSITIVE);
    // A point of the plane x_m = 0 deep inside: F stays below 0 up to the pole, and the nearest
    // points leave that plane (two mirror solutions; take x_m > 0).
    if f(lo + tiny).0 < 0.0 {
        let mut x = [0.0; N];
        let mut rest = 1.0;
        for i in 0..N {
            let gap = a[i] * a[i] - a_min * a_min;
            if i != m && gap > 0.0 {
                x[i] = a[i] * a[i] * u[i] / gap;
                rest -= (x[i] / a[i]) * (x[i] / a[i]);
            }
        }
        x[m] = a_min * rest.max(0.0).sqrt();
        return (x, lo);
    }
    let mut t = match guess {
        Some(t) if t > lo && t < hi => t,
        _ if f(0.0).0 > 0.0 => 0.5 * hi,
        _ => 0.5 * lo,
    };
    for _ in 0..100 {
        let (value, slope) = f(t);
        if value > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        if value.abs() < 1e-15 || hi - lo <= 1e-15 * hi.abs().max(lo.abs()).max(tiny) {
            break;
        }
        let newton = t - value / slope;
        t = if slope < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    let mut x = [0.0; N];
    for i in 0..N {
        x[i] = a[i] * a[i] * u[i] / (t + a[i] * a[i]);
    }
    (x, t)
}

/// The section of the ellipsoid by a plane, an ellipse `x(φ) = o + α cos φ w₁ + β sin φ w₂`.
struct Section {
    origin: Vec3,
    w1: Vec3,
    w2: Vec3,
    alpha: f64,
    beta: f64,
    normal: Vec3,
    offset: f64,
}

impl Section {
    /// The section by the plane through `on` with unit `normal`; None when the plane misses.
    fn new(a: &Vec3, normal: &Vec3, on: &Vec3) -> Option<Self> {
        let offset = normal.dot(on);
        let foot = offset * normal;
        // Any orthonormal u, v in the plane; the quadratic form of the ellipsoid in (ξ, η).
        let seed = if normal.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let u = normal.cross(&seed).normalize();
        let v = normal.cross(&u);
        let dq = |x: &Vec3, y: &Vec3| x.component_div(a).dot(&y.component_div(a));
        let (qa, qb, qc) = (dq(&u, &u), dq(&u, &v), dq(&v, &v));
        let (qe, qf, qg) = (dq(&u, &foot), dq(&v, &foot), dq(&foot, &foot) - 1.0);
        // Centre: [A B; B C] (ξ, η) = −(E, F).
        let det = qa * qc - qb * qb;
        if !positive(det) {
            return None;
        }
        let xi = (-qe * qc + qf * qb) / det;
        let eta = (-qf * qa + qe * qb) / det;
        let k = -(qg + qe * xi + qf * eta);
        if !positive(k) {
            return None;
        }
        // Principal axes of the 2×2 form.
        let half_trace = 0.5 * (qa + qc);
        let spread = (0.25 * (qa - qc) * (qa - qc) + qb * qb).sqrt();
        let (l1, l2) = (half_trace - spread, half_trace + spread);
        let angle = 0.5 * (2.0 * qb).atan2(qa - qc);
        // (cos, sin)(angle) is the direction of the larger eigenvalue; w₁ along the other, the
        // major axis.
        let major = -angle.sin() * u + angle.cos() * v;
        Some(Self {
            origin: foot + xi * u + eta * v,
            w1: major,
            w2: normal.cross(&major),
            alpha: (k / l1).sqrt(),
            beta: (k / l2).sqrt(),
            normal: *normal,
            offset,
        })
    }

    fn point(&self, phi: f64) -> Vec3 {
        self.origin + self.alpha * phi.cos() * self.w1 + self.beta * phi.sin() * self.w2
    }

    fn derivative(&self, phi: f64) -> Vec3 {
        -self.alpha * phi.sin() * self.w1 + self.beta * phi.cos() * self.w2
    }

    fn angle_of(&self, x: &Vec3) -> f64 {
        let r = x - self.origin;
        (r.dot(&self.w2) / self.beta).atan2(r.dot(&self.w1) / self.alpha)
    }

    fn centre3(&self) -> Vec3 {
        self.origin
    }

    fn contains(&self, x: &Vec3) -> bool {
        let r = x - self.origin;
        let (c, s) = (r.dot(&self.w1) / self.alpha, r.dot(&self.w2) / self.beta);
        c * c + s * s < 1.0
    }

    /// Where the coordinate axis most normal to the plane pierces it.
    fn pierce_point(&self) -> Vec3 {
        let k = self.normal.abs().imax();
        let mut x = Vec3::zeros();
        x[k] = self.offset / self.normal[k];
        x
    }

    /// The tangent point from `x` (in the plane, outside the ellipse) nearer to `near`: in the
    /// ellipse's own coordinates (c, s) = ((r·w₁)/α, (r·w₂)/β) the ellipse is the unit circle, and
    /// the tangent points from (X, Y) are at angles `atan2(Y, X) ± acos(1/√(X² + Y²))`.
    fn tangent_from(&self, x: &Vec3, near: &Vec3) -> f64 {
        let r = x - self.origin;
        let (cx, sy) = (r.dot(&self.w1) / self.alpha, r.dot(&self.w2) / self.beta);
        let rho = cx.hypot(sy);
        if !positive(rho - 1.0) {
            return self.angle_of(x);
        }
        let base = sy.atan2(cx);
        let spread = (1.0 / rho).acos();
        let (ta, tb) = (base + spread, base - spread);
        let da = (self.point(ta) - near).norm_squared();
        let db = (self.point(tb) - near).norm_squared();
        if da <= db {
            ta
        } else {
            tb
        }
    }

    /// Length of the ellipse arc from φ₀ through the signed turn Δφ: `∫ |x'(φ)| dφ`, composite
    /// 5-point Gauss–Legendre on panels of at most π/16.
    fn arc_length(&self, phi0: f64, turn: f64) -> f64 {
        const NODES: [f64; 5] = [
            0.0,
            -0.538_469_310_105_683_1,
            0.538_469_310_105_683_1,
            -0.906_179_845_938_664,
            0.906_179_845_938_664,
        ];
        const WEIGHTS: [f64; 5] = [
            0.568_888_888_888_888_9,
            0.478_628_670_499_366_5,
            0.478_628_670_499_366_5,
            0.236_926_885_056_189_1,
            0.236_926_885_056_189_1,
        ];
        let panels = ((turn.abs() / (std::f64::consts::PI / 16.0)).ceil() as usize).max(1);
        let h = turn / panels as f64;
        let mut sum = 0.0;
        for i in 0..panels {
            let mid = phi0 + (i as f64 + 0.5) * h;
            for (x, w) in NODES.iter().zip(WEIGHTS) {
                let phi = mid + 0.5 * h * x;
                sum += w * (self.alpha * phi.sin()).hypot(self.beta * phi.cos());
            }
        }
        sum * 0.5 * h.abs()
    }
}
