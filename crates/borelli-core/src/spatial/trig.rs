//! Sines and cosines of every joint angle in one pass.
//!
//! A kinematics pass needs `sin q` and `cos q` of each revolute coordinate. Taken one at a time
//! through the C library they cost a call and an argument reduction each; here they share one
//! loop with no calls and no branches, which the compiler pipelines across coordinates. The
//! method is the one of FreeBSD's `msun` (and musl's) `sin`/`cos` (Sun Microsystems, 1993):
//!
//! 1. Reduce: `n = round(2x/π)`, `x = n·π/2 + y`, with π/2 split in three parts (Cody & Waite
//!    1980) so that `y = y₀ + y₁` keeps about 118 bits for `|x| < 2²⁰·π/2`.
//! 2. Evaluate on `|y| ≤ π/4` the minimax polynomials of the `__kernel_sin` / `__kernel_cos`
//!    routines (error below 1 ulp), carrying the tail `y₁`.
//! 3. Pick by quadrant `n mod 4`: `(sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s)`.
//!
//! Arguments outside the reduction's range (|x| ≥ 2²⁰·π/2, NaN, ±∞) go to `libm::sincos`.

// The constants are written with msun's digits, so that they can be checked against it.
#![allow(clippy::excessive_precision)]

/// Below this |x| the three-part reduction keeps `y` to about 118 bits.
const REDUCTION_LIMIT: f64 = 1.647_099_3e6;
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 / ε: adding and subtracting it rounds to the nearest integer.
const TO_INT: f64 = 6_755_399_441_055_744.0;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_2: f64 = 6.077_100_506_303_965_976_6e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `sin[k] = sin x[k]`, `cos[k] = cos x[k]` for every k (x in rad; all three slices of one length).
pub(crate) fn sin_cos_all(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    debug_assert!(sin.len() == x.len() && cos.len() == x.len());
    if !x.iter().all(|v| v.abs() < REDUCTION_LIMIT) {
        for ((&v, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            (*s, *c) = libm::sincos(v);
        }
        return;
    }
    for ((&v, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        (*s, *c) = reduced_sin_cos(v);
    }
}

/// sin and cos of x for |x| < [`REDUCTION_LIMIT`].
#[inline(always)]
fn reduced_sin_cos(x: f64) -> (f64, f64) {
    let n = (x * INV_PIO2 + TO_INT) - TO_INT;
    // x − n·π/2 in two steps of the three-part π/2 (msun's `__ieee754_rem_pio2`, second iteration).
    let r = x - n * PIO2_1;
    let w = n * PIO2_2;
    let t = r - w;
    let w = n * PIO2_2T - ((r - t) - w);
    let y0 = t - w;
    let y1 = (t - y0) - w;
    let z = y0 * y0;
    // __kernel_sin(y0, y1, 1)
    let zz = z * z;
    let p = S2 + z * (S3 + z * S4) + z * zz * (S5 + z * S6);
    let v = z * y0;
    let s = y0 - ((z * (0.5 * y1 - v * p) - y1) - v * S1);
    // __kernel_cos(y0, y1)
    let q = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus + (((1.0 - one_minus) - hz) + (z * q - y0 * y1));
    let quadrant = (n as i64) & 3;
    let (s, c) = if quadrant & 1 == 1 { (c, s) } else { (s, c) };
    let sin = if quadrant & 2 == 2 { -s } else { s };
    let cos = if (quadrant + 1) & 2 == 2 { -c } else { c };
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn agrees_with_the_c_library_to_within_one_ulp_over_many_turns() {
        let x: Vec<f64> = (-200_000..=200_000)
            .map(|k| k as f64 * 1.000_37e-3)
            .chain((0..2000).map(|k| 1.0e6 * (k as f64 / 2000.0) - 0.5e6))
            .chain([
                0.0,
                -0.0,
                1e-300,
                std::f64::consts::FRAC_PI_4,
                1e6 * std::f64::consts::PI,
            ])
            .collect();
        let (mut s, mut c) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        sin_cos_all(&x, &mut s, &mut c);
        for (k, &v) in x.iter().enumerate() {
            // Compare in absolute terms near zeros of the function, in ulps elsewhere.
            for (got, want) in [(s[k], v.sin()), (c[k], v.cos())] {
                assert!(
                    (got - want).abs() <= 2.3e-16 || ulps(got, want) <= 1.0,
                    "x = {v:e}: {got:e} against {want:e}"
                );
            }
        }
    }

    #[test]
    fn signed_zero_huge_and_non_finite_arguments() {
        let x = [-0.0, 1e22, f64::NAN, f64::INFINITY, 3.0];
        let (mut s, mut c) = ([0.0; 5], [0.0; 5]);
        sin_cos_all(&x, &mut s, &mut c);
        assert!(s[0] == 0.0 && s[0].is_sign_negative() && c[0] == 1.0);
        assert_eq!((s[1], c[1]), libm::sincos(1e22));
        assert!(s[2].is_nan() && c[2].is_nan() && s[3].is_nan() && c[3].is_nan());
        assert!((s[4] - 3f64.sin()).abs() < 1e-16 && (c[4] - 3f64.cos()).abs() < 1e-16);
    }
}
