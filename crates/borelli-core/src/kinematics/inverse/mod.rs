//! Inverse pose kinematics: the configuration that puts points and bodies where they should be
//! (NotesBook §4.2.2; Craig 2005 ch. 4).
//!
//! - [`planar`]: the closed form of planar 2R and 3R chains of any planar model, every branch with
//!   its admissibility, residual and singularity (the NotesBook's elbow-down and elbow-up arms).
//! - [`path`]: a point led along a Cartesian path by the closed form of its planar chain, step by
//!   step on the branch nearest the last (the NotesBook's IPK trajectory).
//! - [`numerical`]: Levenberg–Marquardt damped least squares for any model and many weighted targets
//!   at once, with coordinate ranges, on a reusable allocation-free workspace (marker IK).
//! - [`tracking`]: a sequence of frames (a marker trial), each from the last, restarted from other
//!   starts when a solution rests on a range bound.

pub mod numerical;
pub mod path;
pub mod planar;
pub mod tracking;

pub use numerical::{
    inverse_kinematics, IkJacobian, IkReport, IkSettings, IkStatus, IkTarget, IkWorkspace,
};
pub use path::{follow_planar_path, PathStop, PlanarPathFollowing};
pub use planar::{
    planar_ik, ElbowBranch, PlanarBranch, PlanarChain, PlanarIkResult, PlanarLink, PlanarTarget,
    Reachability,
};
pub use tracking::{IkTracker, TrackedFrame, MAX_RESTART_INTERVAL};
