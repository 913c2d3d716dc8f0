//! Kinematics of any model: forward pose, velocity and acceleration, point Jacobians, singularity
//! analysis, inverse kinematics, muscle path kinematics and mobility (NotesBook ch. 4).

mod error;
mod forward;
pub mod inverse;
mod jacobian;
mod mobility;
mod muscle;
mod points;
mod singularity;
pub mod wrap;

pub use error::KinematicsError;
pub use forward::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
};
pub use jacobian::{point_jacobian, point_jacobian_full};
pub use mobility::{
    grubler, kutzbach, mobility, planar_mobility, spatial_mobility, Mobility, MobilityFormula,
};
pub use muscle::{
    active_path_points, compute_muscle_path, moment_arm_geometric, moment_arms, muscle_angle,
    muscle_length, muscle_line_of_action, muscle_path, path_point_position, visit_muscle_pulls,
    MusclePath, PathPosition, PathVertexPosition, PathWorkspace, VertexSource,
};
pub use points::{
    body_angular_velocity, centre_of_mass_acceleration, centre_of_mass_position,
    centre_of_mass_velocity, point_acceleration, point_position, point_velocity,
    segment_centre_of_mass,
};
pub use singularity::{analyse_jacobian, JacobianAnalysis};

pub(crate) use error::check_input;
pub(crate) use forward::{carrier_kinematics, CarrierPass};
