//! The flags of `borelli dynamics-check`.

use std::path::PathBuf;

use clap::Args;

use crate::model_arg::ModelArgs;

/// Inverse dynamics τ = RNEA(q, q̇, q̈), the mass matrix M(q) = CRBA(q) and forward dynamics
/// q̈ = ABA(q, q̇, τ) on every state of a JSON file, under the model's gravity and no other load.
///
/// The states file is `{"states": [STATE, ...]}` (or a bare array of states); each STATE has `q`
/// (required), and `v`, `a`, `tau` (optional; `v` and `a` default to zero, forward dynamics runs only
/// when `tau` is given). Each is either an array in the model's order (len nq for `q`, nv for the
/// others) or an object from joint name to that joint's entries (an array, or a number for a 1-dof
/// joint); joints left out keep their default configuration or zero. Values are SI: rad, m, rad/s,
/// m/s, rad/s², m/s², N·m, N. A free joint's `q` is `[x y z qx qy qz qw]` and its `v` is the linear
/// then the angular velocity of the child frame in its own axes (Pinocchio's free-flyer).
///
/// Every state also gets two checks that need no reference: ABA undoes RNEA
/// (`max |ABA(q, q̇, RNEA(q, q̇, q̈)) − q̈|`) and `max |M q̈ + RNEA(q, q̇, 0) − RNEA(q, q̇, q̈)|`.
/// Without --states, the model's default pose at rest is used (τ are then the gravity torques).
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli dynamics-check whole-body
  borelli dynamics-check humanoid.urdf --freeflyer --states states.json --format json
  cat states.json | borelli dynamics-check arm7.urdf --states -")]
pub struct DynamicsCheckArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// JSON file of states (`-` for stdin) [default: the default pose at rest].
    #[arg(long, value_name = "FILE")]
    pub states: Option<PathBuf>,
    /// Leave the mass matrices out of the JSON output (they are still computed and checked).
    #[arg(long)]
    pub no_mass_matrix: bool,
}
