/// Why a load cannot be built or used. Each variant names the load or point at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A point the model does not have.
    #[error("the model has no point named '{name}'; it has: {known}")]
    UnknownPoint { name: String, known: String },
    /// A load whose force, couple or point holds NaN or infinity.
    #[error("{label}: force, torque and point must be finite")]
    NotFinite { label: String },
}
