//! Numbers written with a fixed count of decimals, as `format!("{x:.d$}")` writes them, for the
//! tables the writers produce (an inverse-dynamics `.sto` is some two thousand of them).
//!
//! `x = m · 2^e` exactly (`m` the 53-bit significand), so `x · 10^d = m · 10^d · 2^e`, an
//! integer product shifted: with `m · 10^d` below 2¹²⁸ the quotient and remainder by `2^−e` are
//! exact, and the rounding to `d` decimals is decided on them, ties to even, as the standard
//! formatting (Steele & White's exact digit generation) rounds. Values whose scaled integer does not
//! fit 64 bits, non-finite values and more than 17 decimals go to the standard formatting.

use std::fmt::Write;

/// `10^d` for `d ≤ 17`.
pub(crate) const POWERS_OF_TEN: [u64; 18] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
    10_000_000_000,
    100_000_000_000,
    1_000_000_000_000,
    10_000_000_000_000,
    100_000_000_000_000,
    1_000_000_000_000_000,
    10_000_000_000_000_000,
    100_000_000_000_000_000,
];

/// Appends `x` with `decimals` digits after the point to `out`: the same text as
/// `write!(out, "{x:.decimals$}")`.
pub(crate) fn push_fixed(out: &mut String, x: f64, decimals: usize) {
    match scaled(x, decimals) {
        Some(scaled) => push_scaled(out, x.is_sign_negative(), scaled, decimals),
        // Writing to a String cannot fail.
        None => {
            let _ = write!(out, "{x:.decimals$}");
        }
    }
}

/// `|x| · 10^decimals` rounded to an integer, ties to even; `None` when it does not fit 64 bits
/// (or `x` is not finite, or `decimals > 17`).
fn scaled(x: f64, decimals: usize) -> Option<u64> {
    let power = *POWERS_OF_TEN.get(decimals)?;
    if !x.is_finite() || x.abs() * power as f64 >= 1.8e19 {
        return None;
    }
    let bits = x.to_bits();
    let (biased, fraction) = ((bits >> 52) & 0x7ff, bits & ((1 << 52) - 1));
    let (significand, exponent) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased as i64 - 1075)
    };
    // Below 2⁵³ · 10¹⁷ < 2¹¹⁰.
    let product = u128::from(significand) * u128::from(power);
    let rounded = if exponent >= 0 {
        product << exponent
    } else if exponent <= -111 {
        // product / 2^s < 2¹¹⁰ / 2¹¹¹ = ½: rounds to zero.
        0
    } else {
        let shift = -exponent as u32;
        let (quotient, remainder) = (product >> shift, product & ((1 << shift) - 1));
        let half = 1u128 << (shift - 1);
        let up = remainder > half || (remainder == half && quotient & 1 == 1);
        quotient + u128::from(up)
    };
    u64::try_from(rounded).ok()
}

/// Writes `scaled / 10^decimals` with its sign and `decimals` digits after the point.
fn push_scaled(out: &mut String, negative: bool, scaled: u64, decimals: usize) {
    let power = POWERS_OF_TEN[decimals];
    let (mut whole, mut fraction) = (scaled / power, scaled % power);
    // 20 digits of the whole part at most, a point and 17 decimals, written from the right.
    let mut text = [0u8; 40];
    let mut at = text.len();
    let mut put = |byte: u8| {
        at -= 1;
        text[at] = byte;
    };
    for _ in 0..decimals {
        put(b'0' + (fraction % 10) as u8);
        fraction /= 10;
    }
    if decimals > 0 {
        put(b'.');
    }
    loop {
        put(b'0' + (whole % 10) as u8);
        whole /= 10;
        if whole == 0 {
            break;
        }
    }
    if negative {
        out.push('-');
    }
    out.push_str(std::str::from_utf8(&text[at..]).expect("ASCII digits and a point"));
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fixed(x: f64, decimals: usize) -> String {
        let mut out = String::new();
        push_fixed(&mut out, x, decimals);
        out
    }

    #[test]
    fn ties_round_to_even_and_the_sign_of_zero_is_kept_as_the_standard_formatting_does() {
        for (x, decimals) in [
            (0.25, 1),
            (0.5, 0),
            (1.5, 0),
            (2.5, 0),
            (0.125, 2),
            (0.375, 2),
            (-0.4, 0),
            (-1e-10, 8),
            (-0.0, 8),
            (0.0, 0),
            (1.599999, 8),
            (181.345_123_456_789, 8),
            (5e-324, 8),
            (1.0e11, 8),
            (1.7e11, 8),
            (1.9e11, 8),
            (f64::MAX, 8),
            (f64::NAN, 8),
            (f64::NEG_INFINITY, 3),
            (0.1, 17),
            (0.1, 18),
            (123.456, 0),
        ] {
            assert_eq!(
                fixed(x, decimals),
                format!("{x:.decimals$}"),
                "{x:e} to {decimals}"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        /// Any finite double, any count of decimals up to 17: the standard formatting's text.
        #[test]
        fn any_double_is_written_as_the_standard_formatting_writes_it(
            bits in any::<u64>(),
            decimals in 0usize..18,
        ) {
            let x = f64::from_bits(bits);
            prop_assert_eq!(fixed(x, decimals), format!("{x:.decimals$}"));
        }

        /// Values of the size measurements have, where the fast path is taken.
        #[test]
        fn measurement_sized_values_are_written_as_the_standard_formatting_writes_them(
            x in -1.0e4f64..1.0e4,
            decimals in 0usize..12,
        ) {
            prop_assert_eq!(fixed(x, decimals), format!("{x:.decimals$}"));
        }

        /// Exact ties: `(2n + 1) / 2^k` has k decimals and lies halfway between two numbers
        /// of k − 1 decimals.
        #[test]
        fn exact_ties_are_written_as_the_standard_formatting_writes_them(
            n in -1_000_000i64..1_000_000,
            k in 1usize..12,
        ) {
            let x = (2 * n + 1) as f64 / (1u64 << k) as f64;
            let decimals = k - 1;
            prop_assert_eq!(fixed(x, decimals), format!("{x:.decimals$}"));
        }
    }
}
