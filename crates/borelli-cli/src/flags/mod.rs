//! Flag groups that several commands share, each defined once so that a flag has one name, one
//! unit and one help text everywhere. A command flattens the groups it needs
//! (`#[command(flatten)]`) and turns them into the library's SI inputs with their methods.
//!
//! - [`coordinates`]: `--set` ([`PoseArgs`]), with `--speed` ([`StateArgs`]), with
//!   `--acceleration` ([`DynamicStateArgs`]).
//! - [`loads`]: `--load`, `--local-load`, `--couple`, `--no-gravity` ([`LoadArgs`]).
//! - [`muscle_method`]: `--method`, `--muscle`, `--antagonist-tension`, `--exponent`,
//!   `--contraction` ([`MuscleMethodArgs`]).
//! - [`trajectory`]: `--trajectory`, `--samples` ([`TrajectoryArgs`]).

pub mod coordinates;
pub mod loads;
pub mod muscle_method;
pub mod trajectory;

pub use coordinates::{DynamicStateArgs, PoseArgs, StateArgs};
pub use loads::LoadArgs;
pub use muscle_method::{ContractionArg, MethodArg, MuscleMethodArgs};
pub use trajectory::TrajectoryArgs;
