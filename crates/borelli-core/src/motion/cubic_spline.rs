//! The natural interpolating cubic spline (de Boor 2001, ch. IV): C² through every knot, zero
//! second derivative at both ends. OpenSim evaluates measured loads between their samples with
//! an interpolating cubic spline; in the interior the end conditions matter little.
//!
//! With `h_i = x_{i+1} − x_i` and knot second derivatives `m_i`,
//! `h_{i−1} m_{i−1} + 2 (h_{i−1} + h_i) m_i + h_i m_{i+1} = 6 (δ_i − δ_{i−1})`, `δ_i = (y_{i+1} − y_i) / h_i`,
//! `m_0 = m_{n−1} = 0`, solved by the Thomas algorithm (the matrix is diagonally dominant).

use std::sync::Arc;

use super::error::{finite, spline_knots, MotionError};

/// A natural cubic spline through knots `(x_i, y_i)`.
///
/// ```
/// use borelli_core::motion::CubicSpline;
/// let s = CubicSpline::interpolate(&[0.0, 1.0, 2.0], &[0.0, 2.0, 4.0]).unwrap();
/// assert!((s.evaluate(0.25) - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    /// The knots, shared by every spline fitted by one [`CubicKnots`].
    x: Arc<[f64]>,
    y: Vec<f64>,
    curvature: Vec<f64>,
}

/// The natural cubic spline's tridiagonal system for one set of knots, eliminated once (the
/// Thomas algorithm's forward sweep of the matrix): every column of a table sampled at the same
/// times is then fitted by a sweep of its right-hand side and a back substitution
/// ([`CubicKnots::interpolate`]), as [`super::QuinticKnots`] does for the quintic spline.
///
/// ```
/// use borelli_core::motion::CubicKnots;
/// let knots = CubicKnots::new(&[0.0, 1.0, 2.0]).unwrap();
/// let s = knots.interpolate(&[0.0, 2.0, 4.0]).unwrap();
/// assert!((s.evaluate(0.25) - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CubicKnots {
    x: Arc<[f64]>,
    /// Per interior unknown `k` (knot `k + 1`): the eliminated row's pivot and its upper entry
    /// divided by the pivot.
    pivot: Vec<f64>,
    upper: Vec<f64>,
}

impl CubicKnots {
    /// The system for knots `x`: finite, strictly increasing, at least 2.
    pub fn new(x: &[f64]) -> Result<CubicKnots, MotionError> {
        spline_knots("a cubic spline", x, 2)?;
        let n = x.len();
        // Interior unknowns m_1 … m_{n−2}.
        let m = n.saturating_sub(2);
        let h = |i: usize| x[i + 1] - x[i];
        let (mut pivot, mut upper) = (Vec::with_capacity(m), Vec::with_capacity(m));
        for k in 0..m {
            let i = k + 1;
            let (lower, diagonal) = (h(i - 1), 2.0 * (h(i - 1) + h(i)));
            let prev_upper = if k == 0 { 0.0 } else { upper[k - 1] };
            let p = diagonal - lower * prev_upper;
            pivot.push(p);
            upper.push(h(i) / p);
        }
        Ok(CubicKnots {
            x: x.into(),
            pivot,
            upper,
        })
    }

    /// The natural cubic spline through `(x[i], y[i])` for these knots `x`; `y` finite, one
    /// value per knot.
    pub fn interpolate(&self, y: &[f64]) -> Result<CubicSpline, MotionError> {
        let mut splines = self.interpolate_columns(&[y]).map_err(|(_, error)| error)?;
        Ok(splines.remove(0))
    }

    /// The natural cubic spline of each column for these knots, as [`CubicKnots::interpolate`]
    /// fits it, to the bit; a column that cannot be fitted is named by its index. The columns
    /// are swept together, knot by knot: each column's sweep is a chain of divisions that waits
    /// on the one before, and the columns' chains overlap.
    pub fn interpolate_columns(
        &self,
        columns: &[&[f64]],
    ) -> Result<Vec<CubicSpline>, (usize, MotionError)> {
        let (x, n) = (&self.x, self.x.len());
        for (j, y) in columns.iter().enumerate() {
            if y.len() != n {
                return Err((
                    j,
                    MotionError::WrongLength {
                        what: "spline ordinates",
                        expected: n,
                        found: y.len(),
                    },
                ));
            }
            for &yi in y.iter() {
                finite("spline ordinate", yi).map_err(|e| (j, e))?;
            }
        }
        // The sweep leaves each right-hand side in `curvature[k + 1]`; the back substitution
        // turns them into the knots' second derivatives, m_0 = m_{n−1} = 0 staying.
        let mut curvatures: Vec<Vec<f64>> = columns.iter().map(|_| vec![0.0; n]).collect();
        let m = self.pivot.len();
        if m > 0 {
            // Knot i = k + 1 with its intervals i − 1 and i; each slope is carried to the next knot.
            let mut h_before = x[1] - x[0];
            let mut slope_before: Vec<f64> =
                columns.iter().map(|y| (y[1] - y[0]) / h_before).collect();
            let mut rhs_before = vec![0.0; columns.len()];
            for k in 0..m {
                let h = x[k + 2] - x[k + 1];
                for (j, (y, curvature)) in columns.iter().zip(&mut curvatures).enumerate() {
                    let slope = (y[k + 2] - y[k + 1]) / h;
                    let r = 6.0 * (slope - slope_before[j]);
                    let rhs = (r - h_before * rhs_before[j]) / self.pivot[k];
                    curvature[k + 1] = rhs;
                    (rhs_before[j], slope_before[j]) = (rhs, slope);
                }
                h_before = h;
            }
            for k in (0..m).rev() {
                for curvature in &mut curvatures {
                    let next = curvature[k + 2];
                    curvature[k + 1] -= self.upper[k] * next;
                }
            }
        }
        Ok(columns
            .iter()
            .zip(curvatures)
            .map(|(y, curvature)| CubicSpline {
                x: Arc::clone(x),
                y: y.to_vec(),
                curvature,
            })
            .collect())
    }
}

impl CubicSpline {
    /// The natural cubic spline through `(x[i], y[i])`; `x` strictly increasing, both finite and of
    /// the same length, at least 2 knots (two give the straight line). Columns sharing their
    /// knots are fitted faster by one [`CubicKnots`].
    pub fn interpolate(x: &[f64], y: &[f64]) -> Result<CubicSpline, MotionError> {
        if y.len() != x.len() {
            return Err(MotionError::WrongLength {
                what: "spline ordinates",
                expected: x.len(),
                found: y.len(),
            });
        }
        CubicKnots::new(x)?.interpolate(y)
    }

    /// The value at `t`; outside the knots, the end interval's cubic continued.
    pub fn evaluate(&self, t: f64) -> f64 {
        let n = self.x.len();
        let i = self.x.partition_point(|&xi| xi <= t).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - t) / h, (t - self.x[i]) / h);
        let (m0, m1) = (self.curvature[i], self.curvature[i + 1]);
        a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_knots_and_reproduces_lines() {
        let x: Vec<f64> = (0..30)
            .map(|i| 0.1 * i as f64 + 0.01 * (i % 3) as f64)
            .collect();
        let y: Vec<f64> = x.iter().map(|t| (4.0 * t).sin()).collect();
        let s = CubicSpline::interpolate(&x, &y).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.evaluate(*xi) - yi).abs() < 1e-12);
        }
        let line: Vec<f64> = x.iter().map(|t| 3.0 - 2.0 * t).collect();
        let s = CubicSpline::interpolate(&x, &line).unwrap();
        for k in 0..100 {
            let t = 2.9 * k as f64 / 99.0;
            assert!((s.evaluate(t) - (3.0 - 2.0 * t)).abs() < 1e-12);
        }
    }

    #[test]
    fn matches_a_smooth_function_between_knots_and_is_natural_at_the_ends() {
        let x: Vec<f64> = (0..101).map(|i| 0.01 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|t| t.exp()).collect();
        let s = CubicSpline::interpolate(&x, &y).unwrap();
        assert!((s.evaluate(0.505) - 0.505f64.exp()).abs() < 1e-9);
        assert_eq!((s.curvature[0], s.curvature[100]), (0.0, 0.0));
    }

    #[test]
    fn shared_knots_fit_each_column_as_its_own_spline_would() {
        let x: Vec<f64> = (0..40)
            .map(|i| 0.0017 * i as f64 + 1e-4 * (i % 2) as f64)
            .collect();
        let knots = CubicKnots::new(&x).unwrap();
        for phase in [0.0, 0.7, 2.1] {
            let y: Vec<f64> = x.iter().map(|t| (30.0 * t + phase).sin()).collect();
            let (alone, shared) = (
                CubicSpline::interpolate(&x, &y).unwrap(),
                knots.interpolate(&y).unwrap(),
            );
            let m = reference_curvature(&x, &y);
            for (a, b) in shared.curvature.iter().zip(&m) {
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
            }
            assert_eq!(alone, shared);
        }
        assert!(knots.interpolate(&[1.0; 39]).is_err());
        assert!(knots.interpolate(&[f64::NAN; 40]).is_err());
    }

    #[test]
    fn columns_fitted_together_are_each_fitted_as_alone() {
        let x: Vec<f64> = (0..25)
            .map(|i| 0.01 * i as f64 + 1e-3 * (i % 3) as f64)
            .collect();
        let knots = CubicKnots::new(&x).unwrap();
        let columns: Vec<Vec<f64>> = (0..5)
            .map(|j| {
                x.iter()
                    .map(|t| (9.0 * t + j as f64).sin() * (1.0 + j as f64))
                    .collect()
            })
            .collect();
        let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        let together = knots.interpolate_columns(&slices).unwrap();
        for (spline, y) in together.iter().zip(&columns) {
            assert_eq!(spline, &knots.interpolate(y).unwrap());
        }
        let mut bad = columns.clone();
        bad[3][7] = f64::INFINITY;
        let slices: Vec<&[f64]> = bad.iter().map(Vec::as_slice).collect();
        assert!(matches!(
            knots.interpolate_columns(&slices),
            Err((3, MotionError::NotFinite { .. }))
        ));
        assert!(knots.interpolate_columns(&[]).unwrap().is_empty());
    }

    /// The natural spline's second derivatives by dense Gaussian elimination of the full
    /// system, as a reference for the banded sweep.
    fn reference_curvature(x: &[f64], y: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mut a = vec![vec![0.0; n + 1]; n];
        a[0][0] = 1.0;
        a[n - 1][n - 1] = 1.0;
        for i in 1..n - 1 {
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            a[i][i - 1] = h0;
            a[i][i] = 2.0 * (h0 + h1);
            a[i][i + 1] = h1;
            a[i][n] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        }
        for col in 0..n {
            let (above, below) = a.split_at_mut(col + 1);
            let pivot_row = &above[col];
            for row in below {
                let f = row[col] / pivot_row[col];
                for (v, p) in row.iter_mut().zip(pivot_row).skip(col) {
                    *v -= f * p;
                }
            }
        }
        let mut m = vec![0.0; n];
        for row in (0..n).rev() {
            let tail: f64 = (row + 1..n).map(|k| a[row][k] * m[k]).sum();
            m[row] = (a[row][n] - tail) / a[row][row];
        }
        m
    }

    #[test]
    fn bad_knots_are_errors() {
        assert!(CubicSpline::interpolate(&[0.0], &[0.0]).is_err());
        assert!(CubicSpline::interpolate(&[0.0, 0.0], &[0.0, 1.0]).is_err());
    }
}
