//! Solvers for the muscle-force redundancy of NotesBook §5.2: more unknown muscle tensions and
//! joint-reaction components than equilibrium equations `A x = b`.
//!
//! - [`nnls`]: Lawson–Hanson non-negative least squares in which only the muscle tensions are
//!   kept non-negative and the reactions are free (the fix for `lsqnonneg`'s positive
//!   reactions), with a reusable allocation-free [`NnlsWorkspace`].
//! - [`static_optimization`]: minimum `Σ (tᵢ / Fmaxᵢ)^p` subject to equilibrium and
//!   `0 ≤ tᵢ ≤ Fmaxᵢ`, by the interior-point conic solver clarabel, reporting the equations no
//!   admissible tensions can meet.
//! - [`minimize_effort`]: minimum `Σ |xᵢ|^p` subject to `A x = b` and each control's own bounds
//!   (muscles, reserves, residuals), by semismooth Newton on the dual, warm-started frame to
//!   frame: the static optimization of a measured motion.

mod effort;
mod error;
mod nnls;
mod static_optimization;

pub use effort::{minimize_effort, EffortError, EffortSolution, EffortWorkspace};
pub use error::{EntryIndex, SolverError, StaticOptimizationError, UnmetEquation};
pub use nnls::{nnls, NnlsSolution, NnlsWorkspace};
pub use static_optimization::{
    static_optimization, StaticOptimizationSettings, StaticOptimizationSolution,
};
