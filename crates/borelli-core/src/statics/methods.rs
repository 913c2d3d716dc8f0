//! Muscle-force redundancy (NotesBook §5.2): the equilibrium equations `A x = b` solved for muscle
//! tensions and joint reactions by a chosen method.
//!
//! - `Single`: one named muscle carries the load, the others are slack (the book's biceps-only and
//!   triceps-only solutions); a negative tension is physically impossible and reported.
//! - `Pseudoinverse`: the minimum-norm solution of all unknowns, `x = A⁺ b` (the book's `pinv`); it
//!   lets muscles push, which is reported.
//! - `Nnls`: least squares with the muscle tensions kept non-negative and the reactions free (the
//!   book's `lsqnonneg`, without its positive reactions).
//! - `StaticOptimization`: minimum `Σ (tᵢ/Fmaxᵢ)^p` within `0 ≤ tᵢ ≤ Fmaxᵢ` (Crowninshield & Brand 1981),
//!   Fmax the muscle's capacity for the contraction type.
//! - `Pretension`: the book's acceptable method — the antagonists held at a chosen tension while the
//!   agonists carry the rest, the roles chosen so that every tension is at least the pre-tension.

use nalgebra::{DMatrix, DVector};

use super::capacity::{muscle_capacity, ContractionType};
use super::solvers::{
    nnls, static_optimization, NnlsWorkspace, StaticOptimizationError, StaticOptimizationSettings,
};
use super::{Equilibrium, StaticsError};
use crate::loads::Wrench;
use crate::model::{JointId, Model, MuscleId};
use crate::spatial::Vec3;

/// How to share the load among the muscles.
#[derive(Debug, Clone, PartialEq)]
pub enum MuscleForceMethod {
    /// Only this muscle pulls.
    Single { muscle: MuscleId },
    /// Minimum norm over tensions and reactions (Moore–Penrose pseudoinverse).
    Pseudoinverse,
    /// Antagonists held at `antagonist_tension` (N), agonists solved, roles switched as needed.
    Pretension { antagonist_tension: f64 },
    /// Non-negative least squares on the tensions, reactions free.
    Nnls,
    /// Static optimization with exponent `exponent` (p ≥ 1; 2 is the usual choice).
    StaticOptimization { exponent: f64 },
}

impl MuscleForceMethod {
    /// Short name (`single`, `pinv`, `pretension`).
    pub fn name(&self) -> &'static str {
        match self {
            MuscleForceMethod::Single { .. } => "single",
            MuscleForceMethod::Pseudoinverse => "pinv",
            MuscleForceMethod::Pretension { .. } => "pretension",
            MuscleForceMethod::Nnls => "nnls",
            MuscleForceMethod::StaticOptimization { .. } => "static-opt",
        }
    }
}

/// The reaction a joint's structure carries, on the child from the parent.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReaction {
    /// The joint.
    pub joint: JointId,
    /// Joint centre in ground, m.
    pub centre: Vec3,
    /// Force and moment about the centre, ground axes (the book's `F_E` is `force`).
    pub reaction: Wrench,
    /// The wrench components the joint's structure cannot carry and the muscles did not balance
    /// (`[Fx, Fy, Mz]` or all six; ≈ 0, and then empty, when the muscles balance the joint).
    pub unbalanced: Vec<f64>,
}

/// Something about a solution a user must know.
#[derive(Debug, Clone, PartialEq)]
pub enum StaticsIssue {
    /// A muscle would have to push: physically impossible.
    NegativeTension { muscle: MuscleId, tension: f64 },
    /// A tension above the muscle's capacity for the contraction type.
    AboveCapacity {
        muscle: MuscleId,
        tension: f64,
        capacity: f64,
    },
    /// The equations used are rank deficient: a muscle's moment arm vanishes (the book's θ₂ = 0).
    Singular { smallest_singular_value: f64 },
    /// An equation the method cannot satisfy: the joint torque the chosen muscles cannot supply.
    Unmet { equation: String, residual: f64 },
    /// No role assignment keeps every tension at or above the pre-tension.
    NoRoleAssignment,
}

/// Muscle tensions and joint reactions that hold the pose.
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleForceSolution {
    /// The method used.
    pub method: MuscleForceMethod,
    /// Tension of every muscle of the model, N (0 for a slack muscle).
    pub tensions: Vec<f64>,
    /// For the pre-tension method: which muscles were the agonists.
    pub agonists: Vec<MuscleId>,
    /// Reactions at every joint of the model, in model order.
    pub reactions: Vec<JointReaction>,
    /// `‖A x − b‖`, N and N·m together.
    pub residual: f64,
    /// What the user must know about this solution.
    pub issues: Vec<StaticsIssue>,
}

impl MuscleForceSolution {
    /// Whether the solution is physically possible: no pushing muscle, no unmet equation, not singular.
    pub fn is_physical(&self) -> bool {
        !self
            .issues
            .iter()
            .any(|i| !matches!(i, StaticsIssue::AboveCapacity { .. }))
    }
}

/// Relative size below which a singular value counts as zero.
const RANK_TOLERANCE: f64 = 1e-9;

/// Solves the equilibrium `eq` (from [`super::equilibrium`]) for muscle tensions and joint reactions.
/// `contraction` sets the capacity used for the above-capacity check.
pub fn solve_muscle_forces(
    model: &Model,
    eq: &Equilibrium,
    method: &MuscleForceMethod,
    contraction: ContractionType,
) -> Result<MuscleForceSolution, StaticsError> {
    let nm = eq.n_muscles;
    let nr = eq.a.ncols() - nm;
    let reaction_cols: Vec<usize> = (nm..nm + nr).collect();
    let mut issues = Vec::new();
    let mut agonists = Vec::new();
    let x = match method {
        MuscleForceMethod::Single { muscle } => {
            if muscle.0 >= nm {
                return Err(StaticsError::BadInput {
                    what: format!("muscle #{} is not in the model", muscle.0),
                });
            }
            let cols: Vec<usize> = std::iter::once(muscle.0)
                .chain(reaction_cols.iter().copied())
                .collect();
            least_squares(eq, &cols, &DVector::zeros(nm + nr), &mut issues)
        }
        MuscleForceMethod::Pseudoinverse => {
            let all: Vec<usize> = (0..nm + nr).collect();
            least_squares(eq, &all, &DVector::zeros(nm + nr), &mut issues)
        }
        MuscleForceMethod::Pretension { antagonist_tension } => {
            let p = *antagonist_tension;
            if !(p.is_finite() && p >= 0.0) {
                return Err(StaticsError::BadInput {
                    what: format!("antagonist tension {p} N must be finite and non-negative"),
                });
            }
            let (x, chosen) = pretension(eq, p, &mut issues)?;
            agonists = chosen.into_iter().map(MuscleId).collect();
            x
        }
        MuscleForceMethod::Nnls => {
            let mut ws = NnlsWorkspace::new(eq.a.nrows(), eq.a.ncols());
            let sol = nnls(&eq.a, &eq.b, nm, &mut ws).map_err(|e| StaticsError::BadInput {
                what: e.to_string(),
            })?;
            DVector::from_column_slice(sol.x)
        }
        MuscleForceMethod::StaticOptimization { exponent } => {
            let mut missing = Vec::new();
            let fmax: Vec<f64> = (0..nm)
                .map(|m| {
                    let muscle = model.muscle(MuscleId(m));
                    muscle_capacity(muscle, contraction)
                        .map(|[lo, _]| lo)
                        .unwrap_or_else(|| {
                            missing.push(muscle.name.clone());
                            f64::NAN
                        })
                })
                .collect();
            if !missing.is_empty() {
                return Err(StaticsError::Unsupported(format!(
                    "static optimization needs every muscle's capacity (a PCSA or a maximum isometric force); missing for: {}",
                    missing.join(", ")
                )));
            }
            let settings = StaticOptimizationSettings {
                exponent: *exponent,
                ..Default::default()
            };
            let sol = static_optimization(&eq.a, &eq.b, &fmax, &eq.row_labels, &settings).map_err(
                |e| match e {
                    StaticOptimizationError::Infeasible { .. } => {
                        StaticsError::Infeasible(format!("{e}"))
                    }
                    other => StaticsError::BadInput {
                        what: other.to_string(),
                    },
                },
            )?;
            let mut x = DVector::zeros(nm + nr);
            x.rows_mut(0, nm).copy_from(&sol.tensions);
            x.rows_mut(nm, nr).copy_from(&sol.reactions);
            x
        }
    };
    let tensions: Vec<f64> = x.rows(0, nm).iter().copied().collect();
    for (m, &t) in tensions.iter().enumerate() {
        if t < -1e-9 {
            issues.push(StaticsIssue::NegativeTension {
                muscle: MuscleId(m),
                tension: t,
            });
        }
        if let Some([_, hi]) = muscle_capacity(model.muscle(MuscleId(m)), contraction) {
            if t > hi {
                issues.push(StaticsIssue::AboveCapacity {
                    muscle: MuscleId(m),
                    tension: t,
                    capacity: hi,
                });
            }
        }
    }
    let r = &eq.a * &x - &eq.b;
    let scale = 1.0 + eq.b.amax();
    for (i, v) in r.iter().enumerate() {
        if v.abs() > 1e-8 * scale {
            issues.push(StaticsIssue::Unmet {
                equation: eq.row_labels[i].clone(),
                residual: *v,
            });
        }
    }
    let reactions = reactions(model, eq, &tensions);
    Ok(MuscleForceSolution {
        method: method.clone(),
        tensions,
        agonists,
        reactions,
        residual: r.norm(),
        issues,
    })
}

/// Least squares over the columns `cols` of `A` with the other unknowns fixed at `fixed`, minimum
/// norm when underdetermined (SVD pseudoinverse). Reports rank deficiency.
fn least_squares(
    eq: &Equilibrium,
    cols: &[usize],
    fixed: &DVector<f64>,
    issues: &mut Vec<StaticsIssue>,
) -> DVector<f64> {
    let n = eq.a.ncols();
    let mut rhs = eq.b.clone();
    for j in (0..n).filter(|j| !cols.contains(j)) {
        if fixed[j] != 0.0 {
            rhs -= eq.a.column(j) * fixed[j];
        }
    }
    let sub = DMatrix::from_fn(eq.a.nrows(), cols.len(), |r, c| eq.a[(r, cols[c])]);
    let svd = sub.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let dim = sub.nrows().min(sub.ncols());
    let smallest = if dim == 0 {
        0.0
    } else {
        svd.singular_values
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    };
    if dim > 0 && smallest <= RANK_TOLERANCE * largest.max(1e-300) {
        issues.push(StaticsIssue::Singular {
            smallest_singular_value: smallest,
        });
    }
    let sol = svd
        .solve(&rhs, RANK_TOLERANCE * largest.max(1e-300))
        .unwrap_or_else(|_| DVector::zeros(cols.len()));
    let mut x = fixed.clone();
    for (c, &j) in cols.iter().enumerate() {
        x[j] = sol[c];
    }
    x
}

/// The pre-tension method: as many agonists as the equations have muscle-borne rows (rows minus
/// reaction unknowns), every other muscle at `p`; among the role assignments whose agonists all
/// pull at least `p`, the one with the least total agonist tension.
fn pretension(
    eq: &Equilibrium,
    p: f64,
    issues: &mut Vec<StaticsIssue>,
) -> Result<(DVector<f64>, Vec<usize>), StaticsError> {
    let nm = eq.n_muscles;
    let nr = eq.a.ncols() - nm;
    let k = eq.a.nrows().saturating_sub(nr);
    if k == 0 || k > nm {
        return Err(StaticsError::Unsupported(format!(
            "the pre-tension method needs at least as many muscles ({nm}) as joint-torque equations ({k})"
        )));
    }
    if nm > 16 {
        return Err(StaticsError::Unsupported(format!(
            "the pre-tension method tries every role assignment; {nm} muscles are too many"
        )));
    }
    // (total agonist tension, unknowns, agonists, issues) of the best assignment so far.
    type Candidate = (f64, DVector<f64>, Vec<usize>, Vec<StaticsIssue>);
    let mut best: Option<Candidate> = None;
    let mut fixed = DVector::zeros(nm + nr);
    for m in 0..nm {
        fixed[m] = p;
    }
    for set in combinations(nm, k) {
        let cols: Vec<usize> = set.iter().copied().chain(nm..nm + nr).collect();
        let mut local = Vec::new();
        let x = least_squares(eq, &cols, &fixed, &mut local);
        let residual = (&eq.a * &x - &eq.b).norm();
        let ok = set.iter().all(|&m| x[m] >= p - 1e-9 * (1.0 + p))
            && residual <= 1e-8 * (1.0 + eq.b.amax())
            && local.is_empty();
        if ok {
            let total: f64 = set.iter().map(|&m| x[m]).sum();
            if best.as_ref().is_none_or(|(b, ..)| total < *b) {
                best = Some((total, x, set, local));
            }
        }
    }
    match best {
        Some((_, x, set, local)) => {
            issues.extend(local);
            Ok((x, set))
        }
        None => {
            issues.push(StaticsIssue::NoRoleAssignment);
            let all: Vec<usize> = (0..nm + nr).collect();
            Ok((least_squares(eq, &all, &fixed, issues), vec![]))
        }
    }
}

/// All `k`-element subsets of `0..n`, in lexicographic order.
fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..k).collect();
    if k > n {
        return out;
    }
    loop {
        out.push(idx.clone());
        let Some(i) = (0..k).rev().find(|&i| idx[i] < n - k + i) else {
            break;
        };
        idx[i] += 1;
        for j in i + 1..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
    out
}

/// Every joint's wrench for the tensions, split into what its unlocked coordinates still need and
/// what its structure carries.
fn reactions(model: &Model, eq: &Equilibrium, tensions: &[f64]) -> Vec<JointReaction> {
    (0..model.joints().len())
        .map(|j| {
            let id = JointId(j);
            let w = eq.joint_wrench(id, tensions);
            let (reaction, unbalanced) = match eq.joints.iter().find(|a| a.joint == id) {
                Some(a) => {
                    // The structure carries the projection on the reaction basis; the rest is unbalanced.
                    let wc = w.components();
                    let mut r = [0.0; 6];
                    for e in &a.reaction_basis {
                        let d: f64 = e.iter().zip(&wc).map(|(x, y)| x * y).sum();
                        r.iter_mut().zip(e).for_each(|(x, y)| *x += d * y);
                    }
                    let leftover: Vec<f64> = wc.iter().zip(&r).map(|(a, b)| a - b).collect();
                    let rows: Vec<f64> = if eq.planar {
                        vec![leftover[0], leftover[1], leftover[5]]
                    } else {
                        leftover
                    };
                    let unbalanced = rows.into_iter().filter(|v| v.abs() > 1e-9).collect();
                    (Wrench::from_components(&r), unbalanced)
                }
                None => (w, vec![]),
            };
            JointReaction {
                joint: id,
                centre: eq.centre(id),
                reaction,
                unbalanced,
            }
        })
        .collect()
}
