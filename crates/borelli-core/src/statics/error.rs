use crate::kinematics::KinematicsError;
use crate::loads::LoadError;

/// Why a statics computation could not run. Numerical trouble that still has an answer (a singular
/// pose, a negative tension, an unmet joint torque) is reported in the solution, not here.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StaticsError {
    /// A name the model does not have.
    #[error("the model has no {kind} named '{name}'; it has: {known}")]
    UnknownName {
        kind: &'static str,
        name: String,
        known: String,
    },
    /// An input that is not finite or not allowed.
    #[error("{what}")]
    BadInput { what: String },
    /// No muscle tensions within the bounds hold the pose: which equations cannot be met, and by how much.
    #[error("infeasible: {0}")]
    Infeasible(String),
    /// The method cannot be applied to this problem.
    #[error("{0}")]
    Unsupported(String),
    /// A load that cannot be used (an unknown point, a non-finite force).
    #[error(transparent)]
    Load(#[from] LoadError),
    /// Kinematics failed (wrong sizes, non-finite coordinates).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}
