use crate::muscle::MuscleError;

/// What is wrong with a model being built. Each variant names the item at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// Two items of one kind share a name.
    #[error("{kind} '{name}' is defined twice")]
    DuplicateName { kind: &'static str, name: String },
    /// A reference to a body that does not exist.
    #[error("{item}: body '{body}' does not exist (bodies: {known})")]
    UnknownBody {
        item: String,
        body: String,
        known: String,
    },
    /// A reference to a point that does not exist.
    #[error("{item}: point '{point}' does not exist")]
    UnknownPoint { item: String, point: String },
    /// A body is the child of more than one joint.
    #[error(
        "body '{body}' is the child of two joints, '{first}' and '{second}'; a model is a tree"
    )]
    TwoParents {
        body: String,
        first: String,
        second: String,
    },
    /// A body has no joint connecting it to the tree.
    #[error("body '{body}' has no joint connecting it to 'ground' (missing parent)")]
    MissingParent { body: String },
    /// The joints form a closed loop.
    #[error("joints form a cycle through bodies {bodies}; a model is a tree rooted at 'ground'")]
    Cycle { bodies: String },
    /// A joint makes a body its own parent, or makes ground a child.
    #[error("joint '{joint}': {what}")]
    BadJoint { joint: String, what: String },
    /// A negative or non-finite mass.
    #[error("body '{body}': mass {mass} kg must be finite and non-negative")]
    BadMass { body: String, mass: f64 },
    /// An inertia tensor that is not symmetric positive definite (or not finite).
    #[error("body '{body}': inertia about the centre of mass must be symmetric positive definite, {what}")]
    BadInertia { body: String, what: String },
    /// A non-finite or non-unit vector, or a badly sized list.
    #[error("{item}: {what}")]
    BadValue { item: String, what: String },
    /// A coordinate range with min above max, or a default outside it.
    #[error("coordinate '{coordinate}': {what}")]
    BadRange { coordinate: String, what: String },
    /// A muscle with fewer than two path points that are always active (not conditional).
    #[error(
        "muscle '{muscle}': a path needs an origin and an insertion (found {count} point(s) that \
         are always active)"
    )]
    ShortPath { muscle: String, count: usize },
    /// A muscle whose Hill-type parameters or curve parameters lie outside their ranges.
    #[error("muscle '{muscle}': {reason}")]
    BadPhysiology { muscle: String, reason: MuscleError },
    /// A coordinate coupler naming an unknown or unsuitable coordinate, or a bad function.
    #[error("coordinate coupler '{coupler}': {what}")]
    BadCoupler { coupler: String, what: String },
}
