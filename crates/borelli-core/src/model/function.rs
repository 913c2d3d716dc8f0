//! Functions that map coordinates to the value of one axis of a custom joint
//! (OpenSim's `TransformAxis` functions: Seth et al. 2011, OpenSim API `Function`).

use serde::{Deserialize, Serialize};

/// A scalar function of one or more joint coordinates, with its gradient.
///
/// Single-variable functions read the first coordinate they are given; [`CoordinateFunction::LinearCombination`]
/// reads as many as it has coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CoordinateFunction {
    /// `f = value`, independent of the coordinates.
    Constant { value: f64 },
    /// `f = slope·q + intercept`.
    Linear { slope: f64, intercept: f64 },
    /// `f = Σ cᵢ qⁱ`, coefficients from the constant term up.
    Polynomial { coefficients: Vec<f64> },
    /// `f = Σ cᵢ qᵢ + intercept` over several coordinates.
    LinearCombination {
        coefficients: Vec<f64>,
        intercept: f64,
    },
    /// Natural cubic spline through `(x, y)` knots (zero second derivative at both ends), extrapolated
    /// linearly outside the knots.
    NaturalCubicSpline { x: Vec<f64>, y: Vec<f64> },
    /// OpenSim's `SimmSpline`: the cubic spline of Forsythe, Malcolm & Moler (1977, *Computer
    /// Methods for Mathematical Computations*, §4.4, `spline`/`seval`) through `(x, y)` knots. With
    /// four knots or more, the third derivative at each end equals that of the cubic through the
    /// four end knots (not a natural spline); with three, the end intervals are parabolic; with two,
    /// a line. Extrapolated linearly with the end slopes outside the knots.
    SimmSpline { x: Vec<f64>, y: Vec<f64> },
    /// `f = scale · g(q)`.
    Multiplier {
        scale: f64,
        function: Box<CoordinateFunction>,
    },
}

impl CoordinateFunction {
    /// The identity of one coordinate, `f = q`.
    pub fn identity() -> Self {
        CoordinateFunction::Linear {
            slope: 1.0,
            intercept: 0.0,
        }
    }

    /// Number of coordinates the function reads.
    pub fn arity(&self) -> usize {
        match self {
            CoordinateFunction::Constant { .. } => 0,
            CoordinateFunction::LinearCombination { coefficients, .. } => coefficients.len(),
            CoordinateFunction::Multiplier { function, .. } => function.arity(),
            _ => 1,
        }
    }

    /// Checks the parameters; returns what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            CoordinateFunction::Constant { value } if !value.is_finite() => {
                Err("constant is not finite".into())
            }
            CoordinateFunction::Linear { slope, intercept }
                if !(slope.is_finite() && intercept.is_finite()) =>
            {
                Err("linear function has a non-finite slope or intercept".into())
            }
            CoordinateFunction::Polynomial { coefficients }
                if coefficients.iter().any(|c| !c.is_finite()) =>
            {
                Err("polynomial has a non-finite coefficient".into())
            }
            CoordinateFunction::NaturalCubicSpline { x, y }
            | CoordinateFunction::SimmSpline { x, y } => {
                if x.len() != y.len() || x.len() < 2 {
                    return Err(format!(
                        "spline needs at least 2 knots with as many x as y (x: {}, y: {})",
                        x.len(),
                        y.len()
                    ));
                }
                if x.windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    return Err("spline knots x must be strictly increasing".into());
                }
                if y.iter().any(|v| !v.is_finite()) {
                    return Err("spline has a non-finite value".into());
                }
                Ok(())
            }
            CoordinateFunction::Multiplier { scale, function } => {
                if !scale.is_finite() {
                    return Err("multiplier scale is not finite".into());
                }
                function.validate()
            }
            _ => Ok(()),
        }
    }

    /// Value `f(q)` and the partial derivatives `∂f/∂qᵢ` written into `gradient` (len [`Self::arity`]).
    /// A spline is solved at each call, without allocating up to 64 knots; a model's joints and
    /// couplers keep theirs solved from when the model is built.
    pub fn evaluate(&self, q: &[f64], gradient: &mut [f64]) -> f64 {
        match self {
            CoordinateFunction::Constant { value } => *value,
            CoordinateFunction::Linear { slope, intercept } => {
                gradient[0] = *slope;
                slope * q[0] + intercept
            }
            CoordinateFunction::Polynomial { coefficients } => {
                // Horner's rule for the value and its derivative together.
                let (mut f, mut df) = (0.0, 0.0);
                for c in coefficients.iter().rev() {
                    df = df * q[0] + f;
                    f = f * q[0] + c;
                }
                gradient[0] = df;
                f
            }
            CoordinateFunction::LinearCombination {
                coefficients,
                intercept,
            } => {
                let mut f = *intercept;
                for (i, c) in coefficients.iter().enumerate() {
                    gradient[i] = *c;
                    f += c * q[i];
                }
                f
            }
            CoordinateFunction::NaturalCubicSpline { x, y } => {
                let (f, df) = with_scratch(3 * x.len(), |buf| {
                    natural_second_derivatives(x, y, buf);
                    let m = &buf[..x.len()];
                    evaluate_cubic(x, y, natural_end_slopes(x, y, m), q[0], |i| {
                        natural_interval(x, y, m, i)
                    })
                });
                gradient[0] = df;
                f
            }
            CoordinateFunction::SimmSpline { x, y } => {
                let (f, df) = with_scratch(4 * x.len(), |buf| {
                    let solved = SimmSigma::solve(x, y, buf);
                    evaluate_cubic(x, y, solved.end_slopes(), q[0], |i| solved.interval(i))
                });
                gradient[0] = df;
                f
            }
            CoordinateFunction::Multiplier { scale, function } => {
                let f = function.evaluate(q, gradient);
                scale_gradient(*scale, gradient, function.arity());
                scale * f
            }
        }
    }
}

/// A function of coordinates as a model evaluates it: a spline's coefficients are solved once,
/// when the model is built, so that evaluating it is a search for the interval and a Horner step
/// (the same arithmetic as [`CoordinateFunction::evaluate`], which solves them at every call).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum PreparedFunction {
    /// A function without a spline, evaluated as given.
    Direct(CoordinateFunction),
    /// A natural cubic spline or a `SimmSpline`, solved.
    Spline(PiecewiseCubic),
    /// `f = scale · g(q)` of a prepared `g`.
    Multiplier {
        scale: f64,
        function: Box<PreparedFunction>,
    },
}

impl PreparedFunction {
    /// The prepared form of a function that [`CoordinateFunction::validate`] accepts.
    pub(crate) fn new(function: &CoordinateFunction) -> Self {
        match function {
            CoordinateFunction::NaturalCubicSpline { x, y } => {
                PreparedFunction::Spline(PiecewiseCubic::natural(x, y))
            }
            CoordinateFunction::SimmSpline { x, y } => {
                PreparedFunction::Spline(PiecewiseCubic::simm(x, y))
            }
            CoordinateFunction::Multiplier { scale, function } => PreparedFunction::Multiplier {
                scale: *scale,
                function: Box::new(PreparedFunction::new(function)),
            },
            other => PreparedFunction::Direct(other.clone()),
        }
    }

    /// Number of coordinates the function reads.
    fn arity(&self) -> usize {
        match self {
            PreparedFunction::Direct(f) => f.arity(),
            PreparedFunction::Spline(_) => 1,
            PreparedFunction::Multiplier { function, .. } => function.arity(),
        }
    }

    /// Value `f(q)` and the partial derivatives `∂f/∂qᵢ` written into `gradient` (len of the
    /// coordinates read), as [`CoordinateFunction::evaluate`]. Allocates nothing.
    pub(crate) fn evaluate(&self, q: &[f64], gradient: &mut [f64]) -> f64 {
        match self {
            PreparedFunction::Direct(f) => f.evaluate(q, gradient),
            PreparedFunction::Spline(s) => {
                let (f, df) = s.evaluate(q[0]);
                gradient[0] = df;
                f
            }
            PreparedFunction::Multiplier { scale, function } => {
                let f = function.evaluate(q, gradient);
                scale_gradient(*scale, gradient, function.arity());
                scale * f
            }
        }
    }
}

impl PreparedFunction {
    /// `q̇ᵀ (∂²f/∂q²) q̇` at `q` for the velocities `v` of the coordinates read: `f''(q) v²` for a
    /// function of one coordinate (exactly, from the spline's cubic or the polynomial), zero for
    /// the linear ones. Allocates nothing for a prepared function.
    pub(crate) fn second_directional_derivative(&self, q: &[f64], v: &[f64]) -> f64 {
        match self {
            PreparedFunction::Direct(function) => match function {
                CoordinateFunction::Constant { .. }
                | CoordinateFunction::Linear { .. }
                | CoordinateFunction::LinearCombination { .. } => 0.0,
                CoordinateFunction::Polynomial { coefficients } => {
                    // Horner's rule for the value and both derivatives together.
                    let (mut f, mut df, mut ddf) = (0.0, 0.0, 0.0);
                    for c in coefficients.iter().rev() {
                        ddf = ddf * q[0] + 2.0 * df;
                        df = df * q[0] + f;
                        f = f * q[0] + c;
                    }
                    ddf * v[0] * v[0]
                }
                // Never made by `new`, which prepares these.
                CoordinateFunction::NaturalCubicSpline { .. }
                | CoordinateFunction::SimmSpline { .. }
                | CoordinateFunction::Multiplier { .. } => {
                    PreparedFunction::new(function).second_directional_derivative(q, v)
                }
            },
            PreparedFunction::Spline(s) => s.second_derivative(q[0]) * v[0] * v[0],
            PreparedFunction::Multiplier { scale, function } => {
                scale * function.second_directional_derivative(q, v)
            }
        }
    }
}

/// Scales the first `arity` partial derivatives, those a multiplier's function wrote.
fn scale_gradient(scale: f64, gradient: &mut [f64], arity: usize) {
    for g in gradient.iter_mut().take(arity) {
        *g *= scale;
    }
}

/// A cubic spline solved: on `[x_i, x_{i+1}]` the cubic `y_i + b_i u + c_i u² + d_i u³`,
/// `u = t − x_i`, and outside the knots the lines with the end slopes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PiecewiseCubic {
    x: Vec<f64>,
    y: Vec<f64>,
    /// `[b_i, c_i, d_i]` per interval.
    coefficients: Vec<[f64; 3]>,
    /// The slopes at the first and the last knot.
    end_slopes: [f64; 2],
}

impl PiecewiseCubic {
    /// The natural cubic spline through the knots (at least 2, `x` strictly increasing).
    fn natural(x: &[f64], y: &[f64]) -> Self {
        let mut m = vec![0.0; 3 * x.len()];
        natural_second_derivatives(x, y, &mut m);
        let m = &m[..x.len()];
        Self::from_intervals(x, y, natural_end_slopes(x, y, m), |i| {
            natural_interval(x, y, m, i)
        })
    }

    /// OpenSim's `SimmSpline` through the knots (at least 2, `x` strictly increasing).
    fn simm(x: &[f64], y: &[f64]) -> Self {
        let mut scratch = vec![0.0; 4 * x.len()];
        let solved = SimmSigma::solve(x, y, &mut scratch);
        Self::from_intervals(x, y, solved.end_slopes(), |i| solved.interval(i))
    }

    fn from_intervals(
        x: &[f64],
        y: &[f64],
        end_slopes: [f64; 2],
        interval: impl Fn(usize) -> [f64; 3],
    ) -> Self {
        PiecewiseCubic {
            x: x.to_vec(),
            y: y.to_vec(),
            coefficients: (0..x.len() - 1).map(interval).collect(),
            end_slopes,
        }
    }

    /// Second derivative at `t`: `2 c_i + 6 d_i u` on interval `i`, zero on the lines outside
    /// the knots and for a two-knot spline.
    fn second_derivative(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t <= self.x[0] || t >= self.x[n - 1] {
            return 0.0;
        }
        let i = self.x.partition_point(|&v| v <= t).clamp(1, n - 1) - 1;
        let [_, c, d] = self.coefficients[i];
        2.0 * c + 6.0 * d * (t - self.x[i])
    }

    /// Value and slope at `t`.
    fn evaluate(&self, t: f64) -> (f64, f64) {
        evaluate_cubic(&self.x, &self.y, self.end_slopes, t, |i| {
            self.coefficients[i]
        })
    }
}

/// Value and slope at `t` of the spline whose interval `i` has the coefficients `interval(i)`
/// (see [`PiecewiseCubic`]). A two-knot spline is one line from its first knot on both sides.
fn evaluate_cubic(
    x: &[f64],
    y: &[f64],
    [start_slope, end_slope]: [f64; 2],
    t: f64,
    interval: impl Fn(usize) -> [f64; 3],
) -> (f64, f64) {
    let n = x.len();
    if t <= x[0] {
        return (y[0] + start_slope * (t - x[0]), start_slope);
    }
    if n > 2 && t >= x[n - 1] {
        return (y[n - 1] + end_slope * (t - x[n - 1]), end_slope);
    }
    let i = x.partition_point(|&v| v <= t).clamp(1, n - 1) - 1;
    let [b, c, d] = interval(i);
    let u = t - x[i];
    (
        y[i] + u * (b + u * (c + u * d)),
        b + u * (2.0 * c + 3.0 * u * d),
    )
}

/// Runs `f` on a zeroed scratch buffer of `len` values: on the stack up to 256 (a `SimmSpline`
/// of 64 knots), on the heap beyond.
fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut stack = [0.0; 4 * 64];
    match stack.get_mut(..len) {
        Some(buf) => f(buf),
        None => f(&mut vec![0.0; len]),
    }
}

/// Second derivatives `m` of the natural cubic spline through the knots (`m_0 = m_{n−1} = 0`),
/// into `buf[..n]`, `buf` of len `3n` (Burden & Faires, *Numerical Analysis*, alg. 3.4:
/// `h_{i−1} m_{i−1} + 2 (h_{i−1} + h_i) m_i + h_i m_{i+1} = 6 (Δ_i − Δ_{i−1})`, Δ the slopes of
/// the chords, solved by the tridiagonal (Thomas) algorithm).
fn natural_second_derivatives(x: &[f64], y: &[f64], buf: &mut [f64]) {
    let n = x.len();
    let (m, rest) = buf.split_at_mut(n);
    let (cp, dp) = rest.split_at_mut(n);
    for i in 1..n - 1 {
        let h0 = x[i] - x[i - 1];
        let h1 = x[i + 1] - x[i];
        let a = h0;
        let b = 2.0 * (h0 + h1);
        let c = h1;
        let d = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        let denom = b - a * cp[i - 1];
        cp[i] = c / denom;
        dp[i] = (d - a * dp[i - 1]) / denom;
    }
    m[n - 1] = 0.0;
    for i in (1..n - 1).rev() {
        m[i] = dp[i] - cp[i] * m[i + 1];
    }
    m[0] = 0.0;
}

/// `[b_i, c_i, d_i]` of the natural spline on interval `i` from the second derivatives `m`:
/// `b = Δ_i − h_i (2 m_i + m_{i+1}) / 6`, `c = m_i / 2`, `d = (m_{i+1} − m_i) / (6 h_i)`.
fn natural_interval(x: &[f64], y: &[f64], m: &[f64], i: usize) -> [f64; 3] {
    let h = x[i + 1] - x[i];
    [
        (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0,
        0.5 * m[i],
        (m[i + 1] - m[i]) / (6.0 * h),
    ]
}

/// The natural spline's slopes at its first and last knot.
fn natural_end_slopes(x: &[f64], y: &[f64], m: &[f64]) -> [f64; 2] {
    let n = x.len();
    let h = x[n - 1] - x[n - 2];
    [
        natural_interval(x, y, m, 0)[0],
        (y[n - 1] - y[n - 2]) / h + h * (m[n - 2] + 2.0 * m[n - 1]) / 6.0,
    ]
}

/// The Forsythe–Malcolm–Moler spline's σ (see [`CoordinateFunction::SimmSpline`]) with the
/// interval lengths and chord slopes they were solved from. The spline on `[x_i, x_{i+1}]` is
/// `y_i + b_i u + 3σ_i u² + (σ_{i+1} − σ_i)/h_i u³` with `u = t − x_i`, `h_i = x_{i+1} − x_i`; the σ
/// (a sixth of the second derivatives) solve the tridiagonal system
/// `h_{i−1} σ_{i−1} + 2 (h_{i−1} + h_i) σ_i + h_i σ_{i+1} = Δ_i − Δ_{i−1}` (Δ the slopes of the chords)
/// with end rows `−h_0 σ_0 + h_0 σ_1 = h_0² Δ³[x_0..x_3]` and
/// `h_{n−2} σ_{n−2} − h_{n−2} σ_{n−1} = −h_{n−2}² Δ³[x_{n−4}..x_{n−1}]` (Δ³ third divided differences;
/// zero right-hand sides with three knots), eliminated without pivoting as the book does. With
/// two knots, σ = 0: the chord.
struct SimmSigma<'a> {
    h: &'a [f64],
    slope: &'a [f64],
    sigma: &'a [f64],
}

impl<'a> SimmSigma<'a> {
    /// Solves for the knots (at least 2) in `buf` (len `4n`).
    fn solve(x: &[f64], y: &[f64], buf: &'a mut [f64]) -> Self {
        let n = x.len();
        let (h, rest) = buf.split_at_mut(n);
        let (diag, rest) = rest.split_at_mut(n);
        let (sigma, slope) = rest.split_at_mut(n);
        for i in 0..n - 1 {
            h[i] = x[i + 1] - x[i];
            slope[i] = (y[i + 1] - y[i]) / h[i];
        }
        if n > 2 {
            // Right-hand sides (in `sigma`, solved in place) and the diagonal.
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                sigma[i] = slope[i] - slope[i - 1];
            }
            diag[0] = -h[0];
            diag[n - 1] = -h[n - 2];
            sigma[0] = 0.0;
            sigma[n - 1] = 0.0;
            if n > 3 {
                let second = |i: usize, span: f64| (slope[i] - slope[i - 1]) / span;
                let third_first = (second(2, x[3] - x[1]) - second(1, x[2] - x[0])) / (x[3] - x[0]);
                let third_last = (second(n - 2, x[n - 1] - x[n - 3])
                    - second(n - 3, x[n - 2] - x[n - 4]))
                    / (x[n - 1] - x[n - 4]);
                sigma[0] = third_first * h[0] * h[0];
                sigma[n - 1] = -third_last * h[n - 2] * h[n - 2];
            }
            for i in 1..n {
                let ratio = h[i - 1] / diag[i - 1];
                diag[i] -= ratio * h[i - 1];
                sigma[i] -= ratio * sigma[i - 1];
            }
            sigma[n - 1] /= diag[n - 1];
            for i in (0..n - 1).rev() {
                sigma[i] = (sigma[i] - h[i] * sigma[i + 1]) / diag[i];
            }
        }
        SimmSigma { h, slope, sigma }
    }

    /// `[b_i, c_i, d_i]` on interval `i`: `b_i = Δ_i − h_i (σ_{i+1} + 2σ_i)`, `c_i = 3σ_i`,
    /// `d_i = (σ_{i+1} − σ_i) / h_i`.
    fn interval(&self, i: usize) -> [f64; 3] {
        let (h, sigma) = (self.h, self.sigma);
        [
            self.slope[i] - h[i] * (sigma[i + 1] + 2.0 * sigma[i]),
            3.0 * sigma[i],
            (sigma[i + 1] - sigma[i]) / h[i],
        ]
    }

    /// The slopes at the first and the last knot.
    fn end_slopes(&self) -> [f64; 2] {
        let n = self.sigma.len();
        [
            self.interval(0)[0],
            self.slope[n - 2] + self.h[n - 2] * (self.sigma[n - 2] + 2.0 * self.sigma[n - 1]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn numeric_slope(f: &CoordinateFunction, q: f64) -> f64 {
        let h = 1e-6;
        let mut g = [0.0];
        (f.evaluate(&[q + h], &mut g) - f.evaluate(&[q - h], &mut g)) / (2.0 * h)
    }

    #[test]
    fn every_single_variable_function_has_the_slope_of_its_finite_difference() {
        let functions = [
            CoordinateFunction::Linear {
                slope: 2.0,
                intercept: 0.3,
            },
            CoordinateFunction::Polynomial {
                coefficients: vec![0.1, -0.5, 0.25, 0.125],
            },
            CoordinateFunction::NaturalCubicSpline {
                x: vec![-2.0, -1.0, 0.0, 0.5, 2.0],
                y: vec![0.0, 0.3, 0.1, -0.2, 0.4],
            },
            CoordinateFunction::SimmSpline {
                x: vec![-2.0, -1.0, 0.0, 0.5, 2.0],
                y: vec![0.0, 0.3, 0.1, -0.2, 0.4],
            },
            CoordinateFunction::SimmSpline {
                x: vec![0.0, 1.0, 3.0],
                y: vec![1.0, -1.0, 0.5],
            },
            CoordinateFunction::Multiplier {
                scale: 0.5,
                function: Box::new(CoordinateFunction::NaturalCubicSpline {
                    x: vec![0.0, 1.0, 2.0],
                    y: vec![1.0, 0.0, 1.0],
                }),
            },
        ];
        for f in &functions {
            for q in [-2.5, -1.3, 0.2, 0.7, 1.9, 2.4] {
                let mut g = [0.0];
                f.evaluate(&[q], &mut g);
                assert_relative_eq!(g[0], numeric_slope(f, q), epsilon = 1e-6);
            }
        }
        // The second derivative (times v²) is the central difference of the slope, inside the
        // knots and on the lines outside them; the linear combination's is zero.
        for f in &functions {
            let prepared = PreparedFunction::new(f);
            for q in [-2.5, -1.3, 0.2, 0.7, 1.9, 2.4] {
                let (h, v) = (1e-6, 1.5);
                let slope = |q: f64| {
                    let mut g = [0.0];
                    prepared.evaluate(&[q], &mut g);
                    g[0]
                };
                let numeric = (slope(q + h) - slope(q - h)) / (2.0 * h) * v * v;
                let exact = prepared.second_directional_derivative(&[q], &[v]);
                assert_relative_eq!(exact, numeric, epsilon = 1e-6, max_relative = 1e-6);
            }
        }
        let combination = PreparedFunction::new(&CoordinateFunction::LinearCombination {
            coefficients: vec![1.0, -2.0],
            intercept: 0.5,
        });
        assert_eq!(
            combination.second_directional_derivative(&[0.3, 0.4], &[1.0, 2.0]),
            0.0
        );
    }

    /// With four knots or more the end conditions match the third derivative of the cubic through
    /// the end knots, so the spline reproduces any cubic exactly (a natural spline would not).
    #[test]
    fn simm_spline_reproduces_a_cubic_and_extends_it_with_the_end_slopes() {
        let cubic = |t: f64| 0.2 - 0.5 * t + 0.3 * t * t + 0.1 * t * t * t;
        let slope = |t: f64| -0.5 + 0.6 * t + 0.3 * t * t;
        let x = vec![-2.0, -1.2, 0.0, 0.4, 1.5, 2.0];
        let y: Vec<f64> = x.iter().map(|&t| cubic(t)).collect();
        let f = CoordinateFunction::SimmSpline { x, y };
        for t in [-1.9, -0.7, 0.1, 0.9, 1.99] {
            let mut g = [0.0];
            assert_relative_eq!(f.evaluate(&[t], &mut g), cubic(t), epsilon = 1e-12);
            assert_relative_eq!(g[0], slope(t), epsilon = 1e-10);
        }
        let mut g = [0.0];
        assert_relative_eq!(
            f.evaluate(&[3.0], &mut g),
            cubic(2.0) + slope(2.0),
            epsilon = 1e-10
        );
        assert_relative_eq!(g[0], slope(2.0), epsilon = 1e-10);
    }

    /// The natural spline through (0, 0), (1, 1), (2, 0): `m_1 = −3`, so `f = 1.5 t − 0.5 t³` on
    /// [0, 1], mirrored on [1, 2], and lines of slope ±1.5 outside.
    #[test]
    fn natural_spline_matches_its_closed_form() {
        let f = CoordinateFunction::NaturalCubicSpline {
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 1.0, 0.0],
        };
        let prepared = PreparedFunction::new(&f);
        for (t, value, slope) in [
            (0.5, 0.6875, 1.125),
            (1.5, 0.6875, -1.125),
            (1.0, 1.0, 0.0),
            (-1.0, -1.5, 1.5),
            (3.0, -1.5, -1.5),
        ] {
            for g in [&prepared, &PreparedFunction::Direct(f.clone())] {
                let mut d = [0.0];
                assert_relative_eq!(g.evaluate(&[t], &mut d), value, epsilon = 1e-15);
                assert_relative_eq!(d[0], slope, epsilon = 1e-15);
            }
        }
    }

    /// The coefficients solved once give, to the bit, what solving them at every call gives: few
    /// knots (solved on the stack), many (on the heap), three, two, and under a multiplier.
    #[test]
    fn prepared_splines_evaluate_as_the_splines_solved_at_each_call() {
        let many: Vec<f64> = (0..90)
            .map(|i| 0.05 * i as f64 + 0.01 * (i % 3) as f64)
            .collect();
        let wavy: Vec<f64> = many.iter().map(|t| (3.0 * t).sin()).collect();
        let few = vec![-2.0, -1.0, 0.0, 0.5, 2.0];
        let bumps = vec![0.0, 0.3, 0.1, -0.2, 0.4];
        let mut functions = vec![];
        for (x, y) in [
            (few.clone(), bumps.clone()),
            (many.clone(), wavy.clone()),
            (vec![0.0, 1.0, 3.0], vec![1.0, -1.0, 0.5]),
            (vec![-1.0, 2.0], vec![0.3, -0.4]),
        ] {
            functions.push(CoordinateFunction::SimmSpline {
                x: x.clone(),
                y: y.clone(),
            });
            functions.push(CoordinateFunction::NaturalCubicSpline { x, y });
        }
        functions.push(CoordinateFunction::Multiplier {
            scale: -0.7,
            function: Box::new(CoordinateFunction::SimmSpline { x: few, y: bumps }),
        });
        for f in &functions {
            let prepared = PreparedFunction::new(f);
            for k in 0..=200 {
                let t = -2.5 + 7.5 * k as f64 / 200.0;
                let (mut g, mut gp) = ([0.0], [0.0]);
                let value = f.evaluate(&[t], &mut g);
                assert_eq!(prepared.evaluate(&[t], &mut gp).to_bits(), value.to_bits());
                assert_eq!(gp[0].to_bits(), g[0].to_bits());
            }
        }
    }

    /// A two-knot spline is the line through its knots from the first knot on both sides.
    #[test]
    fn two_knot_spline_is_the_line_from_its_first_knot() {
        let (x, y) = (vec![0.1, 0.4], vec![0.2, 0.9]);
        let s = (y[1] - y[0]) / (x[1] - x[0]);
        let f = PreparedFunction::new(&CoordinateFunction::SimmSpline {
            x: x.clone(),
            y: y.clone(),
        });
        for t in [-1.0, 0.1, 0.25, 0.4, 2.0] {
            let mut g = [0.0];
            assert_eq!(f.evaluate(&[t], &mut g), y[0] + s * (t - x[0]));
            assert_eq!(g[0], s);
        }
    }

    #[test]
    fn spline_passes_through_its_knots() {
        let x = vec![0.0, 1.0, 2.5, 3.0];
        let y = vec![1.0, -1.0, 2.0, 0.5];
        let f = CoordinateFunction::NaturalCubicSpline {
            x: x.clone(),
            y: y.clone(),
        };
        for (xi, yi) in x.iter().zip(&y) {
            assert_relative_eq!(f.evaluate(&[*xi], &mut [0.0]), *yi, epsilon = 1e-12);
        }
    }
}
