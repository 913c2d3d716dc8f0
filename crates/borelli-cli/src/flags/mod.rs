//! Flag groups that several commands share, each defined once so that a flag has one name, one
//! unit and one help text everywhere. A command flattens the groups it needs
//! (`#[command(flatten)]`) and turns them into the library's SI inputs with their methods.
//!
//! - [`coordinates`]: `--set` ([`PoseArgs`]), with `--speed` ([`coordinates::StateArgs`]), with
//!   `--acceleration` ([`DynamicStateArgs`]).
//! - [`loads`]: `--load`, `--local-load`, `--couple`, `--no-gravity` ([`LoadArgs`]).
//! - [`muscle_method`]: `--method`, `--muscle`, `--antagonist-tension`, `--exponent`,
//!   `--contraction` ([`MuscleMethodArgs`], [`muscle_method::ContractionArg`]).
//! - [`muscle_model`]: `--curves`, `--tendon`, `--activation`: the Hill-type model a muscle's
//!   force is computed with.
//! - [`trajectory`]: `--trajectory`, `--samples` ([`TrajectoryArgs`]).

pub mod coordinates;
pub mod loads;
pub mod muscle_method;
pub mod muscle_model;
pub mod trajectory;

pub use coordinates::{DynamicStateArgs, PoseArgs};
pub use loads::LoadArgs;
pub use muscle_method::{MethodArg, MuscleMethodArgs};
pub use trajectory::TrajectoryArgs;
