//! The natural interpolating quintic spline: what Woltring's GCVSPL (Woltring 1986, Adv. Eng.
//! Software 8:104–113) returns for half-order m = 3 when the error variance is zero, and so what
//! OpenSim's `GCVSpline` of degree 5 fits to coordinates before inverse dynamics.
//!
//! On each interval `[x_i, x_{i+1}]` the spline is the quintic with the knot values `y`, slopes
//! `d` and second derivatives `c` at both ends (quintic Hermite form); `d` and `c` are chosen so
//! that the third and fourth derivatives are continuous at every interior knot and vanish at both
//! ends (the natural conditions `s⁽ᵐ⁾ = … = s⁽²ᵐ⁻²⁾ = 0` of a smoothing spline of order 2m). The
//! spline is C⁴ and reproduces polynomials of degree ≤ 2 exactly; outside the knots it continues
//! as the quadratic its end conditions make it.

use std::sync::Arc;

use super::error::{finite, spline_knots, MotionError};

/// A natural quintic spline through knots `(x_i, y_i)`, with value, first and second derivative
/// in closed form.
///
/// ```
/// use borelli_core::motion::QuinticSpline;
/// let s = QuinticSpline::interpolate(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 4.0, 9.0]).unwrap();
/// let (y, dy, ddy) = s.evaluate(1.5);
/// assert!((y - 2.25).abs() < 1e-12 && (dy - 3.0).abs() < 1e-12 && (ddy - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticSpline {
    /// The knots, shared by every spline fitted by one [`QuinticKnots`].
    x: Arc<[f64]>,
    y: Vec<f64>,
    /// Slope and second derivative at each knot, `[d_0, c_0, d_1, c_1, …]`.
    derivatives: Vec<f64>,
}

/// Where a time lies among a spline's knots ([`QuinticSpline::position`]): its interval, or
/// `None` outside the knots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnotPosition {
    t: f64,
    interval: Option<usize>,
    /// The address of the knots it was found among.
    knots: usize,
}

/// Third and fourth derivatives at the start and at the end of an interval of length `h` whose
/// Hermite data are `[y0, d0, c0, y1, d1, c1]`: `[s'''(0), s''''(0), s'''(h), s''''(h)]`.
fn end_derivatives(h: f64, data: [f64; 6]) -> [f64; 4] {
    let [a3, a4, a5] = upper_coefficients(h, data);
    [
        6.0 * a3,
        24.0 * a4,
        6.0 * a3 + h * (24.0 * a4 + 60.0 * a5 * h),
        24.0 * a4 + 120.0 * a5 * h,
    ]
}

/// The coefficients of t³, t⁴, t⁵ of the Hermite quintic on `[0, h]`.
fn upper_coefficients(h: f64, [y0, d0, c0, y1, d1, c1]: [f64; 6]) -> [f64; 3] {
    let r0 = y1 - y0 - h * (d0 + 0.5 * c0 * h);
    let r1 = (d1 - d0 - c0 * h) * h;
    let r2 = (c1 - c0) * h * h;
    let (h3, h4, h5) = (h * h * h, h * h * h * h, h * h * h * h * h);
    [
        (10.0 * r0 - 4.0 * r1 + 0.5 * r2) / h3,
        (-15.0 * r0 + 7.0 * r1 - r2) / h4,
        (6.0 * r0 - 3.0 * r1 + 0.5 * r2) / h5,
    ]
}

/// Sub-diagonals of the natural quintic spline's band matrix; as many super-diagonals.
const BAND: usize = 3;
/// Entries of a row of U after elimination with partial pivoting: the diagonal and `2 · BAND`
/// super-diagonals.
const U_WIDTH: usize = 2 * BAND + 1;

/// The natural quintic spline's equations for one set of knots, factored once: every column of
/// a table sampled at the same times is then fitted by a forward and a back substitution
/// ([`QuinticKnots::interpolate`]), as OpenSim fits one `GCVSpline` per coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticKnots {
    x: Arc<[f64]>,
    /// Per knot `i`, the right-hand sides of its two rows as weights of
    /// `(y_{i−1}, y_i, y_i, y_{i+1})`: the end of interval `i − 1`, then the start of interval `i`
    /// (zero where the interval does not exist).
    rhs: Vec<[[f64; 4]; 2]>,
    /// Per elimination step `k`: the row it swapped in and its multipliers of rows `k + 1 ..= k + 3`
    /// (zero beyond the last row).
    steps: Vec<(usize, [f64; BAND])>,
    /// Per row `k`, U from its diagonal on (zero beyond the last column).
    upper: Vec<[f64; U_WIDTH]>,
}

impl QuinticKnots {
    /// The equations for knots `x` (strictly increasing, finite, at least 3).
    pub fn new(x: &[f64]) -> Result<QuinticKnots, MotionError> {
        spline_knots("a quintic spline", x, 3)?;
        let n = x.len();
        // Unknowns (d_i, c_i) at index 2i, 2i + 1. Row pair 2i, 2i + 1 states the third and
        // fourth derivative conditions at knot i, scaled by h³ and h⁴ of a neighbouring interval
        // so that every row is of the order of the data.
        let size = 2 * n;
        let mut band = Banded::new(size, BAND, BAND);
        let mut rhs = vec![[[0.0; 4]; 2]; n];
        // The linear map from an interval's Hermite data to its end derivatives, column by column.
        let columns = |h: f64| -> [[f64; 4]; 6] {
            std::array::from_fn(|k| {
                let mut unit = [0.0; 6];
                unit[k] = 1.0;
                end_derivatives(h, unit)
            })
        };
        for i in 0..n {
            // Contributions: +(end of interval i − 1) − (start of interval i), interior knots;
            // start of interval 0 at the first knot; end of the last interval at the last.
            let mut add = |interval: usize, which: usize, sign: f64, scale: [f64; 2]| {
                let h = x[interval + 1] - x[interval];
                let map = columns(h);
                let knots = [interval, interval + 1];
                let first_weight = if interval == i { 2 } else { 0 };
                for (row_offset, &s) in scale.iter().enumerate() {
                    let row = 2 * i + row_offset;
                    for (k, col) in map.iter().enumerate() {
                        let coefficient = sign * s * col[which + row_offset];
                        let knot = knots[k / 3];
                        match k % 3 {
                            0 => rhs[i][row_offset][first_weight + k / 3] = -coefficient,
                            slot => band.add(row, 2 * knot + slot - 1, coefficient),
                        }
                    }
                }
            };
            let h = if i + 1 < n {
                x[i + 1] - x[i]
            } else {
                x[i] - x[i - 1]
            };
            let scale = [h.powi(3), h.powi(4)];
            if i > 0 {
                add(i - 1, 2, 1.0, scale);
            }
            if i + 1 < n {
                add(i, 0, -1.0, scale);
            }
        }
        let pivots = band.factor().ok_or(MotionError::Unreachable(
            "the quintic spline's equations are singular".to_string(),
        ))?;
        let steps = pivots
            .iter()
            .enumerate()
            .map(|(k, &pivot)| {
                let multipliers = std::array::from_fn(|j| {
                    let row = k + 1 + j;
                    if row < size {
                        band.rows[band.slot(row, k)]
                    } else {
                        0.0
                    }
                });
                (pivot, multipliers)
            })
            .collect();
        let upper = (0..size)
            .map(|k| {
                std::array::from_fn(|j| {
                    if k + j < size {
                        band.get(k, k + j)
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        Ok(QuinticKnots {
            x: x.into(),
            rhs,
            steps,
            upper,
        })
    }

    /// The natural quintic spline through `(x[i], y[i])` for these knots `x`; `y` finite, one
    /// value per knot. Allocates only the spline's values and derivatives.
    pub fn interpolate(&self, y: &[f64]) -> Result<QuinticSpline, MotionError> {
        self.check(y)?;
        let size = 2 * y.len();
        let mut b = vec![0.0; size + 2 * BAND];
        self.right_hand_side(y, |row, value| b[row] = value);
        self.substitute(&mut b, 1);
        b.truncate(size);
        Ok(QuinticSpline {
            x: Arc::clone(&self.x),
            y: y.to_vec(),
            derivatives: b,
        })
    }

    /// The natural quintic spline of each column for these knots, as
    /// [`QuinticKnots::interpolate`] fits it, to the bit; a column that cannot be fitted is
    /// named by its index. The columns are substituted together, row by row: each column's back
    /// substitution is a chain of sums and divisions that waits on the rows below, and the
    /// columns' chains overlap.
    pub fn interpolate_columns(
        &self,
        columns: &[&[f64]],
    ) -> Result<Vec<QuinticSpline>, (usize, MotionError)> {
        for (j, y) in columns.iter().enumerate() {
            self.check(y).map_err(|e| (j, e))?;
        }
        // The unknowns of every column, row-major (`b[row · width + column]`).
        let (size, width) = (2 * self.x.len(), columns.len());
        let mut b = vec![0.0; (size + 2 * BAND) * width];
        for (j, y) in columns.iter().enumerate() {
            self.right_hand_side(y, |row, value| b[row * width + j] = value);
        }
        self.substitute(&mut b, width);
        Ok(columns
            .iter()
            .enumerate()
            .map(|(j, y)| QuinticSpline {
                x: Arc::clone(&self.x),
                y: y.to_vec(),
                derivatives: (0..size).map(|row| b[row * width + j]).collect(),
            })
            .collect())
    }

    /// Checks that `y` has one finite value per knot.
    fn check(&self, y: &[f64]) -> Result<(), MotionError> {
        if y.len() != self.x.len() {
            return Err(MotionError::WrongLength {
                what: "spline ordinates",
                expected: self.x.len(),
                found: y.len(),
            });
        }
        for &yi in y {
            finite("spline ordinate", yi)?;
        }
        Ok(())
    }

    /// The right-hand side of the equations (`2n` rows) from the ordinates `y`, row pair by row
    /// pair, each row given to `set`.
    fn right_hand_side(&self, y: &[f64], mut set: impl FnMut(usize, f64)) {
        let n = y.len();
        let mut pair = |knot: usize, [before, at, after]: [f64; 3]| {
            for (row, w) in self.rhs[knot].iter().enumerate() {
                set(
                    2 * knot + row,
                    w[0] * before + w[1] * at + w[2] * at + w[3] * after,
                );
            }
        };
        // The end knots have one interval each: their missing neighbour has weight zero.
        pair(0, [y[0], y[0], y[1]]);
        for (i, window) in y.windows(3).enumerate() {
            pair(i + 1, [window[0], window[1], window[2]]);
        }
        pair(n - 1, [y[n - 2], y[n - 1], y[n - 1]]);
    }

    /// Solves `A x = b` in place for `width` right-hand sides at once (`b` row-major, padded
    /// with zero rows that the zero multipliers and entries of U beyond the last row and column
    /// leave as they are, so that every step reads and writes a full band): the row swaps and
    /// multipliers of the elimination, then the back substitution through U, each row's sum
    /// taken in the same order for every column.
    fn substitute(&self, b: &mut [f64], width: usize) {
        for (k, (pivot, multipliers)) in self.steps.iter().enumerate() {
            if *pivot != k {
                for j in 0..width {
                    b.swap(k * width + j, pivot * width + j);
                }
            }
            let (head, below) = b.split_at_mut((k + 1) * width);
            let bk = &head[k * width..];
            for (row, m) in below.chunks_exact_mut(width).zip(multipliers) {
                for (r, bk) in row.iter_mut().zip(bk) {
                    *r -= m * bk;
                }
            }
        }
        // Eight columns at a time, their sums on the stack.
        for block in (0..width).step_by(8) {
            let columns = block..(block + 8).min(width);
            for (k, u) in self.upper.iter().enumerate().rev() {
                let mut sums = [-0.0; 8];
                for (j, &u) in u[1..].iter().enumerate() {
                    let row = &b[(k + 1 + j) * width..][columns.clone()];
                    for (sum, x) in sums.iter_mut().zip(row) {
                        *sum += u * x;
                    }
                }
                for (x, sum) in b[k * width..][columns.clone()].iter_mut().zip(&sums) {
                    *x = (*x - sum) / u[0];
                }
            }
        }
    }
}

impl QuinticSpline {
    /// The natural quintic spline through `(x[i], y[i])`; `x` strictly increasing, both finite and
    /// of the same length, at least 3 knots. Columns sharing their knots are fitted faster by one
    /// [`QuinticKnots`].
    pub fn interpolate(x: &[f64], y: &[f64]) -> Result<QuinticSpline, MotionError> {
        if y.len() != x.len() {
            return Err(MotionError::WrongLength {
                what: "spline ordinates",
                expected: x.len(),
                found: y.len(),
            });
        }
        QuinticKnots::new(x)?.interpolate(y)
    }

    /// The knots' abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// Value, first and second derivative at `t` (units of y, per unit of x, per unit of x²).
    /// Outside the knots, the quadratic continuation of the end interval.
    pub fn evaluate(&self, t: f64) -> (f64, f64, f64) {
        self.evaluate_at(self.position(t))
    }

    /// Where `t` lies among the knots: found once, it serves every spline fitted to the same
    /// knots (by one [`QuinticKnots`]), which [`QuinticSpline::evaluate_at`] then evaluates
    /// without a search of its own.
    pub fn position(&self, t: f64) -> KnotPosition {
        let n = self.x.len();
        let interval = if t < self.x[0] || t > self.x[n - 1] {
            None
        } else {
            Some(self.x.partition_point(|&xi| xi <= t).clamp(1, n - 1) - 1)
        };
        KnotPosition {
            t,
            interval,
            knots: Arc::as_ptr(&self.x).cast::<f64>() as usize,
        }
    }

    /// [`QuinticSpline::evaluate`] at a position found by [`QuinticSpline::position`] of a
    /// spline with the same knots; a position among other knots is found again.
    pub fn evaluate_at(&self, at: KnotPosition) -> (f64, f64, f64) {
        if at.knots != Arc::as_ptr(&self.x).cast::<f64>() as usize {
            return self.evaluate_at(self.position(at.t));
        }
        let t = at.t;
        let Some(i) = at.interval else {
            let i = if t < self.x[0] { 0 } else { self.x.len() - 1 };
            let u = t - self.x[i];
            let (y, [d, c]) = (self.y[i], self.derivatives_at(i));
            return (y + u * (d + 0.5 * c * u), d + c * u, c);
        };
        let h = self.x[i + 1] - self.x[i];
        let (y0, [d0, c0]) = (self.y[i], self.derivatives_at(i));
        let [d1, c1] = self.derivatives_at(i + 1);
        let [a3, a4, a5] = upper_coefficients(h, [y0, d0, c0, self.y[i + 1], d1, c1]);
        let u = t - self.x[i];
        let value = y0 + u * (d0 + u * (0.5 * c0 + u * (a3 + u * (a4 + u * a5))));
        let first = d0 + u * (c0 + u * (3.0 * a3 + u * (4.0 * a4 + u * 5.0 * a5)));
        let second = c0 + u * (6.0 * a3 + u * (12.0 * a4 + u * 20.0 * a5));
        (value, first, second)
    }

    /// Slope and second derivative at knot `i`.
    fn derivatives_at(&self, i: usize) -> [f64; 2] {
        [self.derivatives[2 * i], self.derivatives[2 * i + 1]]
    }
}

/// A square band matrix (`lower` sub-, `upper` super-diagonals), factored by Gaussian elimination
/// with partial pivoting; pivoting widens the upper band to `lower + upper`.
#[derive(Debug, Clone, PartialEq)]
struct Banded {
    n: usize,
    lower: usize,
    width: usize,
    /// Row-major, each row holding columns `row − lower ..= row − lower + width − 1`.
    rows: Vec<f64>,
}

impl Banded {
    fn new(n: usize, lower: usize, upper: usize) -> Self {
        let width = 2 * lower + upper + 1;
        Banded {
            n,
            lower,
            width,
            rows: vec![0.0; n * width],
        }
    }

    fn slot(&self, row: usize, col: usize) -> usize {
        row * self.width + (col + self.lower - row)
    }

    fn add(&mut self, row: usize, col: usize, value: f64) {
        let s = self.slot(row, col);
        self.rows[s] += value;
    }

    fn get(&self, row: usize, col: usize) -> f64 {
        if col + self.lower < row || col + self.lower >= row + self.width {
            0.0
        } else {
            self.rows[self.slot(row, col)]
        }
    }

    /// LU factorization with partial pivoting in place (LAPACK's `gbtrf` layout: U on and above
    /// the diagonal, the multipliers of each step below it); returns the pivot rows, `None` when
    /// the matrix is singular.
    fn factor(&mut self) -> Option<Vec<usize>> {
        let n = self.n;
        let mut pivots = Vec::with_capacity(n);
        for k in 0..n {
            let last_row = (k + self.lower).min(n - 1);
            let pivot = (k..=last_row)
                .max_by(|&i, &j| self.get(i, k).abs().total_cmp(&self.get(j, k).abs()))?;
            if self.get(pivot, k) == 0.0 {
                return None;
            }
            let last_col = (k + self.width - self.lower - 1).min(n - 1);
            if pivot != k {
                for col in k..=last_col {
                    let (a, c) = (self.get(k, col), self.get(pivot, col));
                    let (sa, sc) = (self.slot(k, col), self.slot(pivot, col));
                    self.rows[sa] = c;
                    self.rows[sc] = a;
                }
            }
            pivots.push(pivot);
            let diagonal = self.get(k, k);
            for row in k + 1..=last_row {
                let factor = self.get(row, k) / diagonal;
                if factor == 0.0 {
                    continue;
                }
                for col in k + 1..=last_col {
                    let v = self.get(k, col);
                    self.add(row, col, -factor * v);
                }
                let s = self.slot(row, k);
                self.rows[s] = factor;
            }
        }
        Some(pivots)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uneven_knots(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| 0.1 * i as f64 + 0.013 * ((i * 7) % 5) as f64)
            .collect()
    }

    #[test]
    fn one_factorization_fits_every_column_of_the_knots() {
        let x = uneven_knots(30);
        let knots = QuinticKnots::new(&x).unwrap();
        for k in 1..4 {
            let y: Vec<f64> = x.iter().map(|t| (k as f64 * t).cos() * t).collect();
            let shared = knots.interpolate(&y).unwrap();
            assert_eq!(shared, QuinticSpline::interpolate(&x, &y).unwrap());
            for (xi, yi) in x.iter().zip(&y) {
                assert!((shared.evaluate(*xi).0 - yi).abs() < 1e-12);
            }
        }
        assert!(matches!(
            knots.interpolate(&[1.0; 29]),
            Err(MotionError::WrongLength { found: 29, .. })
        ));
        let mut bad = vec![0.0; 30];
        bad[4] = f64::NAN;
        assert!(knots.interpolate(&bad).is_err());
        assert!(QuinticKnots::new(&[0.0, 1.0]).is_err());
        assert!(QuinticKnots::new(&[0.0, 1.0, 1.0]).is_err());
    }

    /// Eleven columns: a block of eight and a block of three in the back substitution.
    #[test]
    fn columns_fitted_together_are_each_fitted_as_alone() {
        let x = uneven_knots(33);
        let knots = QuinticKnots::new(&x).unwrap();
        let columns: Vec<Vec<f64>> = (0..11)
            .map(|j| {
                x.iter()
                    .map(|t| (j as f64 * t + 0.3).sin() * (1.0 + j as f64))
                    .collect()
            })
            .collect();
        let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        let together = knots.interpolate_columns(&slices).unwrap();
        assert_eq!(together.len(), 11);
        for (spline, y) in together.iter().zip(&columns) {
            assert_eq!(spline, &knots.interpolate(y).unwrap());
        }
        let mut bad = columns.clone();
        bad[9].pop();
        let slices: Vec<&[f64]> = bad.iter().map(Vec::as_slice).collect();
        assert!(matches!(
            knots.interpolate_columns(&slices),
            Err((9, MotionError::WrongLength { found: 32, .. }))
        ));
    }

    /// A position found on one spline serves every spline of the same knots, inside and outside
    /// them; one found among other knots is found again.
    #[test]
    fn a_position_serves_every_spline_of_the_same_knots() {
        let x = uneven_knots(20);
        let knots = QuinticKnots::new(&x).unwrap();
        let (a, b) = (
            knots
                .interpolate(&x.iter().map(|t| t.sin()).collect::<Vec<_>>())
                .unwrap(),
            knots
                .interpolate(&x.iter().map(|t| t * t * t).collect::<Vec<_>>())
                .unwrap(),
        );
        let other = QuinticSpline::interpolate(&[0.0, 0.5, 3.0], &[1.0, 2.0, 0.0]).unwrap();
        for t in [x[0] - 0.1, x[0], 0.37, x[7], x[19], x[19] + 0.2] {
            let position = a.position(t);
            assert_eq!(b.evaluate_at(position), b.evaluate(t), "t = {t}");
            assert_eq!(other.evaluate_at(position), other.evaluate(t), "t = {t}");
        }
    }

    #[test]
    fn interpolates_every_knot() {
        let x = uneven_knots(40);
        let y: Vec<f64> = x.iter().map(|t| (3.0 * t).sin() + t * t).collect();
        let s = QuinticSpline::interpolate(&x, &y).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.evaluate(*xi).0 - yi).abs() < 1e-12);
        }
    }

    #[test]
    fn reproduces_quadratics_with_their_derivatives() {
        let x = uneven_knots(25);
        let p = |t: f64| (1.5 - 0.7 * t + 2.5 * t * t, -0.7 + 5.0 * t, 5.0);
        let y: Vec<f64> = x.iter().map(|&t| p(t).0).collect();
        let s = QuinticSpline::interpolate(&x, &y).unwrap();
        for k in 0..200 {
            let t = -0.2 + 2.9 * k as f64 / 199.0;
            let (v, d, c) = s.evaluate(t);
            let (pv, pd, pc) = p(t);
            assert!((v - pv).abs() < 1e-10 && (d - pd).abs() < 1e-9 && (c - pc).abs() < 1e-8);
        }
    }

    #[test]
    fn third_and_fourth_derivatives_are_continuous_and_vanish_at_the_ends() {
        let x = uneven_knots(12);
        let y: Vec<f64> = x.iter().map(|t| (5.0 * t).cos()).collect();
        let s = QuinticSpline::interpolate(&x, &y).unwrap();
        let data = |i: usize| {
            let ([d0, c0], [d1, c1]) = (s.derivatives_at(i), s.derivatives_at(i + 1));
            [s.y[i], d0, c0, s.y[i + 1], d1, c1]
        };
        let ends: Vec<[f64; 4]> = (0..11)
            .map(|i| end_derivatives(x[i + 1] - x[i], data(i)))
            .collect();
        assert!(ends[0][0].abs() < 1e-8 && ends[0][1].abs() < 1e-7);
        assert!(ends[10][2].abs() < 1e-8 && ends[10][3].abs() < 1e-7);
        for i in 1..11 {
            assert!((ends[i - 1][2] - ends[i][0]).abs() < 1e-8);
            assert!((ends[i - 1][3] - ends[i][1]).abs() < 1e-6);
        }
    }

    #[test]
    fn derivatives_of_a_smooth_signal_converge_away_from_the_ends() {
        let x: Vec<f64> = (0..201).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = x.iter().map(|t| (2.0 * t).sin()).collect();
        let s = QuinticSpline::interpolate(&x, &y).unwrap();
        let (_, d, c) = s.evaluate(1.005);
        assert!((d - 2.0 * (2.0 * 1.005f64).cos()).abs() < 1e-9);
        assert!((c + 4.0 * (2.0 * 1.005f64).sin()).abs() < 1e-7);
    }

    #[test]
    fn bad_knots_are_errors() {
        assert!(QuinticSpline::interpolate(&[0.0, 1.0], &[0.0, 1.0]).is_err());
        assert!(QuinticSpline::interpolate(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]).is_err());
        assert!(QuinticSpline::interpolate(&[0.0, 1.0, 2.0], &[0.0, 1.0]).is_err());
    }
}
