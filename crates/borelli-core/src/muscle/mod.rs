//! Muscle physiology (NotesBook chapter 3): Hill-type muscle–tendon units (Zajac 1989, *Crit Rev
//! Biomed Eng* 17:359) — Hill's force–velocity equation and muscle power, published normalized curve
//! sets, the five muscle–tendon parameters, pennation with constant fibre thickness, muscle–tendon
//! equilibrium with a rigid or a compliant tendon, muscle moments about a joint, the physiology a
//! model's muscle carries (parameters, curves, tendon, activation) — and activation:
//! excitation-to-activation dynamics with an electromechanical delay, the motor-unit twitch and its
//! summation into tetanus, and motor-unit recruitment by the size principle.
//!
//! Units are SI (N, m, m/s, rad, s, Hz); normalized quantities say so in their names
//! (`normalized_fibre_length` = `l_M/l_M0`); excitation and activation are dimensionless in [0, 1].
//! Fibre and muscle–tendon velocities are positive when lengthening, except in Hill's equation
//! (`hill.rs`), which keeps the book's shortening-positive `v`.

mod activation;
mod curves;
mod equilibrium;
mod error;
mod hill;
mod moment;
mod parameters;
pub mod pennation;
mod physiology;
mod recruitment;
mod twitch;

pub use activation::{
    linear_step_response, simulate_activation, ActivationDynamics, ActivationError, ActivationLaw,
    ActivationSample, ActivationSettings, Excitation, DE_GROOTE_2016_ACTIVATION_TIME_CONSTANT,
    DE_GROOTE_2016_DEACTIVATION_TIME_CONSTANT, DE_GROOTE_2016_TANH_STEEPNESS, MAX_COUNT,
    THELEN_2003_ACTIVATION_TIME_CONSTANT, THELEN_2003_DEACTIVATION_TIME_CONSTANT,
};
pub use curves::{CurveSet, DeGroote2016Curves, Thelen2003Curves, MIN_NORMALIZED_FIBRE_LENGTH};
pub use equilibrium::{
    compliant_fibre_velocity, compliant_tendon_equilibrium, rigid_tendon_equilibrium, FibreState,
    HillTypeMuscle, MuscleTendonEquilibrium, TendonModel,
};
pub use error::MuscleError;
pub use hill::{
    hill_normalized_force, ForcePowerSample, HillMuscle, MaximumPower, DEFAULT_LENGTHENING_PLATEAU,
};
pub use moment::{joint_moment, sample_muscle_moment, MomentSample};
pub use parameters::{fibre_force_from_pcsa, MuscleTendonParameters};
pub use physiology::MusclePhysiology;
pub use recruitment::{MotorUnit, MotorUnitPool, MotorUnitPoolSettings};
pub use twitch::{
    summation_gain, ForceSample, SteadyState, StimulusTrain, Twitch, FAST_TWITCH_CONTRACTION_TIME,
    FUSION_RIPPLE, LINEAR_SUMMATION_LIMIT, SLOW_TWITCH_CONTRACTION_TIME,
};
