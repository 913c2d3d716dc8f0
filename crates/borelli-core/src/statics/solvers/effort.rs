//! Least effort with bounds: the static optimization of a measured motion (Anderson & Pandy 2001,
//! *J Biomech Eng* 123:381; Crowninshield & Brand 1981), every actuator's control `xᵢ` —
//! a muscle's activation, a reserve's or residual's control — with its own bounds:
//!
//! ```text
//! minimize    Σᵢ |xᵢ|^p          (p > 1, `activation_exponent`)
//! subject to  A x = b,           (the generalized forces: Σᵢ xᵢ Fᵢ rᵢ = τ)
//!             lᵢ ≤ xᵢ ≤ uᵢ       (lᵢ = −∞ and uᵢ = +∞ allowed)
//! ```
//!
//! solved through its dual (Rockafellar 1970 §28): for multipliers λ the best controls are
//! separable, `xᵢ(λ) = clamp(ψ(sᵢ), lᵢ, uᵢ)` with `s = Aᵀλ` and `ψ(s) = sign(s) (|s|/p)^{1/(p−1)}`
//! (the inverse of `p |x|^{p−1} sign x`), and the concave dual `g(λ) = λᵀb + Σ (|xᵢ|^p − sᵢ xᵢ)`
//! has gradient `b − A x(λ)`. Newton steps `(A D Aᵀ) Δλ = b − A x(λ)`, `D = diag(ψ'(sᵢ))` over the
//! controls off their bounds (zero on them), with a backtracking line search on `g`, are the
//! semismooth Newton method for the piecewise-smooth dual (Qi & Sun 1993): once the bounds that
//! hold at the optimum are found, p = 2 converges in one step. A warm start from the last frame's
//! λ makes a motion's frames take a step or two each. Nothing allocates once the
//! [`EffortWorkspace`] is sized.

use nalgebra::{DMatrix, DVector};

/// `A x = b` is met when `‖A x − b‖∞ ≤ RELATIVE_TOLERANCE × max(1, ‖b‖∞, ‖A‖ max)`.
const RELATIVE_TOLERANCE: f64 = 1e-10;
/// Newton iterations before giving up.
const MAX_ITERATIONS: usize = 200;
/// Largest `ψ'` used (p > 2 makes it infinite at `s = 0`).
const MAX_CURVATURE: f64 = 1e12;

/// Why a least-effort problem has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EffortError {
    /// Sizes that do not fit together.
    #[error("{what} is {found}, expected {expected}")]
    SizeMismatch {
        /// What has the wrong size.
        what: &'static str,
        /// The size it should have.
        expected: usize,
        /// Its size.
        found: usize,
    },
    /// An exponent that is not a finite number above 1.
    #[error("the exponent {0} must be a finite number above 1")]
    Exponent(f64),
    /// NaN or infinity in `A` or `b`, or bounds that are NaN or cross.
    #[error("{what} {index} is {value}")]
    Invalid {
        /// `A`, `b`, or the bounds.
        what: &'static str,
        /// Entry index (row-major for `A`).
        index: usize,
        /// The value.
        value: f64,
    },
    /// No controls within their bounds meet every equation: the rows left furthest from it.
    #[error("no controls within their bounds meet equation{} {}", if .rows.len() == 1 { "" } else { "s" }, describe(.rows))]
    Infeasible {
        /// Per unmet row: its index and `(A x − b)` when the search stopped.
        rows: Vec<(usize, f64)>,
    },
}

fn describe(rows: &[(usize, f64)]) -> String {
    rows.iter()
        .map(|(row, r)| format!("{row} (left {r:.3e} from it)"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Buffers for [`minimize_effort`], sized for `rows` equations and `n` controls; λ is kept from
/// one solve to the next as its warm start.
#[derive(Debug, Clone)]
pub struct EffortWorkspace {
    lambda: DVector<f64>,
    trial_lambda: DVector<f64>,
    step: DVector<f64>,
    gradient: DVector<f64>,
    trial_gradient: DVector<f64>,
    s: DVector<f64>,
    x: DVector<f64>,
    curvature: DVector<f64>,
    hessian: DMatrix<f64>,
    /// The mean squared column norm of the last `A`, the regularization's floor.
    column_scale: f64,
}

impl EffortWorkspace {
    /// Buffers for `rows` equations and `n` controls, λ = 0.
    pub fn new(rows: usize, n: usize) -> Self {
        EffortWorkspace {
            lambda: DVector::zeros(rows),
            trial_lambda: DVector::zeros(rows),
            step: DVector::zeros(rows),
            gradient: DVector::zeros(rows),
            trial_gradient: DVector::zeros(rows),
            s: DVector::zeros(n),
            x: DVector::zeros(n),
            curvature: DVector::zeros(n),
            hessian: DMatrix::zeros(rows, rows),
            column_scale: 1.0,
        }
    }

    /// The controls of the last solve.
    pub fn controls(&self) -> &[f64] {
        self.x.as_slice()
    }

    /// The multipliers of the last solve: `λ_k` is the marginal effort of row k's right-hand side.
    pub fn multipliers(&self) -> &[f64] {
        self.lambda.as_slice()
    }

    /// Forgets the warm start.
    pub fn reset(&mut self) {
        self.lambda.fill(0.0);
    }
}

/// How a solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffortSolution {
    /// `Σ |xᵢ|^p` at the solution.
    pub objective: f64,
    /// `‖A x − b‖∞`, in the unit of `b`.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Solves the least-effort problem of the module docs: `a` is rows × n, `b` len rows, `lower`
/// and `upper` len n, `exponent` p > 1. The controls are left in
/// [`EffortWorkspace::controls`]. Errors: sizes, non-finite input, crossing bounds, and
/// [`EffortError::Infeasible`] naming the rows no bounded controls meet.
///
/// ```
/// use borelli_core::statics::solvers::{minimize_effort, EffortWorkspace};
/// use nalgebra::{dmatrix, dvector};
/// // Two muscles (strengths 40 and 20 N·m at full activation) share 20 N·m.
/// let a = dmatrix![40.0, 20.0];
/// let mut ws = EffortWorkspace::new(1, 2);
/// minimize_effort(&a, &dvector![20.0], &[0.0, 0.0], &[1.0, 1.0], 2.0, &mut ws).unwrap();
/// // xᵢ = τ kᵢ / Σ kⱼ² = 20·40/2000 and 20·20/2000.
/// assert!((ws.controls()[0] - 0.4).abs() < 1e-12 && (ws.controls()[1] - 0.2).abs() < 1e-12);
/// ```
pub fn minimize_effort(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    exponent: f64,
    ws: &mut EffortWorkspace,
) -> Result<EffortSolution, EffortError> {
    match newton(a, b, lower, upper, exponent, ws) {
        Err(EffortError::Infeasible { .. }) if exponent != 2.0 => {
            // The warm start may sit where ψ is nearly singular: walk from p = 2 to the exponent.
            ws.reset();
            let steps = ((exponent - 2.0).abs() / 0.25).ceil().max(1.0);
            for k in 1..steps as usize {
                let p = 2.0 + (exponent - 2.0) * k as f64 / steps;
                newton(a, b, lower, upper, p, ws)?;
            }
            newton(a, b, lower, upper, exponent, ws)
        }
        other => other,
    }
}

/// The damped semismooth Newton iteration of the module docs.
fn newton(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    exponent: f64,
    ws: &mut EffortWorkspace,
) -> Result<EffortSolution, EffortError> {
    check(a, b, lower, upper, exponent, ws)?;
    if exponent != 2.0 && ws.lambda.iter().all(|&l| l == 0.0) {
        // A cold start for p ≠ 2 starts from the p = 2 answer, where ψ is smooth.
        newton(a, b, lower, upper, 2.0, ws)?;
    }
    let p = exponent;
    let rows = a.nrows();
    ws.column_scale = (a.norm_squared() / a.ncols().max(1) as f64).max(f64::MIN_POSITIVE);
    let tolerance = RELATIVE_TOLERANCE * b.amax().max(a.amax()).max(1.0);
    let mut g = evaluate(a, b, lower, upper, p, false, ws);
    let mut iterations = 0;
    loop {
        // ∇g = b − A x(λ).
        ws.gradient.copy_from(b);
        ws.gradient.gemv(-1.0, a, &ws.x, 1.0);
        let residual = ws.gradient.amax();
        if residual <= tolerance {
            let objective = ws.x.iter().map(|x| x.abs().powf(p)).sum();
            return Ok(EffortSolution {
                objective,
                residual,
                iterations,
            });
        }
        if iterations == MAX_ITERATIONS {
            let mut unmet: Vec<(usize, f64)> = (0..rows)
                .filter(|&k| ws.gradient[k].abs() > tolerance)
                .map(|k| (k, -ws.gradient[k]))
                .collect();
            unmet.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
            return Err(EffortError::Infeasible { rows: unmet });
        }
        iterations += 1;
        // H = A D Aᵀ, regularized where no free control reaches a row.
        ws.hessian.fill(0.0);
        for (j, &d) in ws.curvature.iter().enumerate() {
            if d == 0.0 {
                continue;
            }
            let column = a.column(j);
            for c in 0..rows {
                let ac = d * column[c];
                if ac == 0.0 {
                    continue;
                }
                for r in c..rows {
                    ws.hessian[(r, c)] += ac * column[r];
                }
            }
        }
        let largest = (0..rows)
            .map(|k| ws.hessian[(k, k)])
            .fold(0.0_f64, f64::max);
        // Where no control is free the step still needs a scale: the columns' own.
        let shift = 1e-12 * largest.max(ws.column_scale);
        for k in 0..rows {
            ws.hessian[(k, k)] += shift;
        }
        ws.step.copy_from(&ws.gradient);
        cholesky_solve(&mut ws.hessian, &mut ws.step);
        // Backtracking on the concave dual (Armijo); a step that gains nothing is halved.
        let slope = ws.gradient.dot(&ws.step);
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            ws.trial_lambda.copy_from(&ws.lambda);
            ws.trial_lambda.axpy(t, &ws.step, 1.0);
            let gt = evaluate(a, b, lower, upper, p, true, ws);
            // Near the optimum g stops changing in its last digits: the residual decides.
            let armijo = gt >= g + 1e-4 * t * slope;
            if !armijo {
                ws.trial_gradient.copy_from(b);
                ws.trial_gradient.gemv(-1.0, a, &ws.x, 1.0);
            }
            if armijo || (gt >= g - 1e-15 * g.abs() && ws.trial_gradient.amax() < residual) {
                std::mem::swap(&mut ws.lambda, &mut ws.trial_lambda);
                g = gt;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            g = evaluate(a, b, lower, upper, p, false, ws);
        }
    }
}

/// `x(λ)`, `ψ'` at the free controls (zero at bounds) into `ws`, at the workspace's λ or (with
/// `trial`) its trial λ; returns the dual `g(λ)`.
fn evaluate(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    p: f64,
    trial: bool,
    ws: &mut EffortWorkspace,
) -> f64 {
    let lambda = if trial { &ws.trial_lambda } else { &ws.lambda };
    ws.s.gemv_tr(1.0, a, lambda, 0.0);
    let inv = 1.0 / (p - 1.0);
    let mut g = lambda.dot(b);
    for j in 0..ws.s.len() {
        let s = ws.s[j];
        let magnitude = (s.abs() / p).powf(inv);
        let unconstrained = magnitude.copysign(s);
        // A control exactly on a bound counts as free: the Newton step may move it off.
        let (x, d) = if unconstrained < lower[j] {
            (lower[j], 0.0)
        } else if unconstrained > upper[j] {
            (upper[j], 0.0)
        } else {
            // ψ'(s) = |x| / ((p − 1) |s|), = 1/2 for p = 2.
            let d = if p == 2.0 {
                0.5
            } else if s == 0.0 {
                if p > 2.0 {
                    MAX_CURVATURE
                } else {
                    0.0
                }
            } else {
                (magnitude * inv / s.abs()).min(MAX_CURVATURE)
            };
            (unconstrained, d)
        };
        ws.x[j] = x;
        ws.curvature[j] = d;
        g += x.abs().powf(p) - s * x;
    }
    g
}

/// Solves `H y = r` in place for symmetric positive definite `H` (lower triangle used and
/// overwritten by its Cholesky factor), `r` overwritten by `y`. A pivot that is not positive is
/// replaced by a tiny one, which keeps the step finite.
fn cholesky_solve(h: &mut DMatrix<f64>, r: &mut DVector<f64>) {
    let n = h.nrows();
    for j in 0..n {
        let mut d = h[(j, j)];
        for k in 0..j {
            d -= h[(j, k)] * h[(j, k)];
        }
        let d = if d > 0.0 { d.sqrt() } else { 1e-150_f64.sqrt() };
        h[(j, j)] = d;
        for i in j + 1..n {
            let mut v = h[(i, j)];
            for k in 0..j {
                v -= h[(i, k)] * h[(j, k)];
            }
            h[(i, j)] = v / d;
        }
    }
    for i in 0..n {
        let mut v = r[i];
        for k in 0..i {
            v -= h[(i, k)] * r[k];
        }
        r[i] = v / h[(i, i)];
    }
    for i in (0..n).rev() {
        let mut v = r[i];
        for k in i + 1..n {
            v -= h[(k, i)] * r[k];
        }
        r[i] = v / h[(i, i)];
    }
}

fn check(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    exponent: f64,
    ws: &EffortWorkspace,
) -> Result<(), EffortError> {
    let (rows, n) = a.shape();
    for (what, expected, found) in [
        ("the length of b", rows, b.len()),
        ("the number of lower bounds", n, lower.len()),
        ("the number of upper bounds", n, upper.len()),
        ("the workspace's equations", rows, ws.lambda.len()),
        ("the workspace's controls", n, ws.x.len()),
    ] {
        if expected != found {
            return Err(EffortError::SizeMismatch {
                what,
                expected,
                found,
            });
        }
    }
    if !(exponent.is_finite() && exponent > 1.0) {
        return Err(EffortError::Exponent(exponent));
    }
    // Column-major storage; the index reported is row-major.
    if let Some((k, &value)) = a.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(EffortError::Invalid {
            what: "A",
            index: (k % rows) * n + k / rows,
            value,
        });
    }
    if let Some((index, &value)) = b.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(EffortError::Invalid {
            what: "b",
            index,
            value,
        });
    }
    for (index, (&l, &u)) in lower.iter().zip(upper).enumerate() {
        if l.is_nan() || u.is_nan() || l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
            return Err(EffortError::Invalid {
                what: "the bounds of control",
                index,
                value: if l.is_nan() || l > u { l } else { u },
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    /// The optimality conditions: `A x = b`, bounds, and `∂|xᵢ|^p − (Aᵀλ)ᵢ` zero off the bounds,
    /// ≥ 0 at a lower bound and ≤ 0 at an upper one.
    fn assert_optimal(a: &DMatrix<f64>, b: &DVector<f64>, l: &[f64], u: &[f64], p: f64) {
        let mut ws = EffortWorkspace::new(a.nrows(), a.ncols());
        let solution = minimize_effort(a, b, l, u, p, &mut ws).unwrap();
        assert!(solution.residual < 1e-9, "{solution:?}");
        let x = DVector::from_column_slice(ws.controls());
        let s = a.transpose() * DVector::from_column_slice(ws.multipliers());
        for j in 0..x.len() {
            assert!(x[j] >= l[j] - 1e-15 && x[j] <= u[j] + 1e-15);
            let gradient = p * x[j].abs().powf(p - 1.0) * x[j].signum() - s[j];
            if x[j] > l[j] && x[j] < u[j] {
                assert!(gradient.abs() < 1e-6, "control {j}: {gradient}");
            } else if x[j] == l[j] {
                assert!(
                    gradient > -1e-6,
                    "control {j} at its lower bound: {gradient}"
                );
            } else {
                assert!(
                    gradient < 1e-6,
                    "control {j} at its upper bound: {gradient}"
                );
            }
        }
    }

    #[test]
    fn bounded_controls_meet_the_optimality_conditions() {
        // Three muscles about two joints and a weak reserve on each, the first muscle floored.
        let a = dmatrix![
            30.0, -10.0, 5.0, 1.0, 0.0;
            10.0, 20.0, -15.0, 0.0, 1.0
        ];
        let b = DVector::from_column_slice(&[25.0, 12.0]);
        let l = [0.01, 0.01, 0.01, f64::NEG_INFINITY, f64::NEG_INFINITY];
        let u = [1.0, 1.0, 1.0, f64::INFINITY, f64::INFINITY];
        for p in [1.5, 2.0, 3.0, 4.0] {
            assert_optimal(&a, &b, &l, &u, p);
        }
    }

    #[test]
    fn a_load_beyond_the_muscles_is_infeasible_naming_its_row() {
        let a = dmatrix![10.0, 5.0; 0.0, 1.0];
        let b = DVector::from_column_slice(&[100.0, 0.5]);
        let mut ws = EffortWorkspace::new(2, 2);
        let e = minimize_effort(&a, &b, &[0.0, 0.0], &[1.0, 1.0], 2.0, &mut ws).unwrap_err();
        match e {
            EffortError::Infeasible { rows } => assert_eq!(rows[0].0, 0),
            other => panic!("{other}"),
        }
    }
}
