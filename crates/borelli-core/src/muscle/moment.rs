//! Muscle moments about a joint (NotesBook §3.2, "Maximum Muscle Moment"): the moment of the muscles
//! crossing a coordinate is `M = Σᵢ rᵢ Fᵢ`, with `rᵢ = −∂Lᵢ/∂q` the moment arms of
//! [`crate::kinematics::moment_arms`] and `Fᵢ` the tendon forces. Because the moment arm and the
//! force–length–velocity capacity change with the joint angle in different ways, the greatest
//! moment occurs at neither the greatest force nor the greatest moment arm;
//! [`sample_muscle_moment`] shows it over a coordinate's range.

use super::equilibrium::HillTypeMuscle;
use super::error::MuscleError;
use crate::kinematics::{forward_kinematics, moment_arms, muscle_length, KinematicsError};
use crate::model::{CoordinateId, Data, Model, MuscleId};

/// The moment about `coordinate` (N·m, or N for a translational coordinate) of every muscle's
/// tendon force, `Σᵢ rᵢ Fᵢ`, in the pose of the last forward-kinematics call on `data`.
/// `tendon_forces`: N, len `model.muscles().len()`; `moment_arm_buffer`: scratch, len `model.nv()`.
/// A muscle that does not cross the coordinate has a zero moment arm and adds nothing.
pub fn joint_moment(
    model: &Model,
    data: &mut Data,
    coordinate: CoordinateId,
    tendon_forces: &[f64],
    moment_arm_buffer: &mut [f64],
) -> Result<f64, MuscleError> {
    let n = model.muscles().len();
    if tendon_forces.len() != n {
        return Err(MuscleError::WrongLength {
            what: "tendon_forces",
            expected: n,
            found: tendon_forces.len(),
        });
    }
    let k = model.coordinate(coordinate).v_index;
    let mut moment = 0.0;
    for (i, &force) in tendon_forces.iter().enumerate() {
        moment_arms(model, data, MuscleId(i), moment_arm_buffer)?;
        moment += moment_arm_buffer[k] * force;
    }
    Ok(moment)
}

/// One pose of [`sample_muscle_moment`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentSample {
    /// Coordinate value, rad or m.
    pub coordinate_value: f64,
    /// Muscle–tendon length, m.
    pub muscle_tendon_length: f64,
    /// Moment arm `−∂L/∂q`, m.
    pub moment_arm: f64,
    /// Tendon force in isometric equilibrium, N.
    pub tendon_force: f64,
    /// `r F`, N·m.
    pub moment: f64,
}

/// One muscle's isometric (`v_MT = 0`) moment–angle curve: `samples` (≥ 2) evenly spaced values of
/// `coordinate` over its range, every other coordinate at its default value; at each, the path
/// length and moment arm from the model and the tendon force of `unit`'s muscle–tendon equilibrium
/// at `activation` (in `[0, 1]`).
pub fn sample_muscle_moment(
    model: &Model,
    muscle: MuscleId,
    coordinate: CoordinateId,
    unit: &HillTypeMuscle,
    activation: f64,
    samples: usize,
) -> Result<Vec<MomentSample>, MuscleError> {
    if samples < 2 {
        return Err(MuscleError::OutOfRange {
            name: "samples",
            value: samples as f64,
            expected: "at least 2",
        });
    }
    let c = model.coordinate(coordinate);
    let q_index = c.q_index.ok_or_else(|| {
        KinematicsError::Unsupported(format!(
            "coordinate '{}' is not a configuration entry (part of a quaternion rotation)",
            c.name
        ))
    })?;
    let mut data = Data::new(model);
    let mut q = model.default_configuration();
    let mut arms = vec![0.0; model.nv()];
    let [lo, hi] = c.range;
    (0..samples)
        .map(|i| {
            let value = lo + (hi - lo) * i as f64 / (samples - 1) as f64;
            q[q_index] = value;
            forward_kinematics(model, &mut data, &q)?;
            let length = muscle_length(model, &mut data, muscle);
            moment_arms(model, &mut data, muscle, &mut arms)?;
            let moment_arm = arms[c.v_index];
            let force = unit.equilibrium(length, 0.0, activation)?.tendon_force();
            Ok(MomentSample {
                coordinate_value: value,
                muscle_tendon_length: length,
                moment_arm,
                tendon_force: force,
                moment: moment_arm * force,
            })
        })
        .collect()
}
