//! Muscle tensions from inverse dynamics (NotesBook §6.2): the d'Alembert inertial loads
//! `−(I a + v ×* I v)` added to gravity and the external loads turn the Newton–Euler equations of
//! every analysed joint's subtree into the statics equilibrium equations, which the statics
//! muscle-force methods then solve.

use crate::kinematics::forward_kinematics_acceleration;
use crate::loads::{inertial_loads, ExternalLoad};
use crate::model::{Data, Model};
use crate::motion::JointTrajectory;
use crate::statics::{
    equilibrium, pseudostatics, solve_muscle_forces, ContractionType, EquilibriumOptions,
    MuscleForceMethod, MuscleForceSolution, Pseudostatics, StaticsError, VaryingLoads,
};

/// Muscle tensions and joint reactions that produce accelerations `a` at `(q, v)` under gravity and
/// `loads`, by `method`.
#[allow(clippy::too_many_arguments)]
pub fn dynamic_muscle_forces(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    loads: &[ExternalLoad],
    method: &MuscleForceMethod,
    options: &EquilibriumOptions,
    contraction: ContractionType,
) -> Result<MuscleForceSolution, StaticsError> {
    forward_kinematics_acceleration(model, data, q, v, a)?;
    let mut all = loads.to_vec();
    all.extend(inertial_loads(model, data));
    let eq = equilibrium(model, data, &all, options)?;
    solve_muscle_forces(model, &eq, method, contraction)
}

/// Muscle tensions from the inverse dynamics of a whole motion: [`dynamic_muscle_forces`] at
/// `samples` evenly spaced instants of `trajectory` (its velocities and accelerations included), with
/// the same events as [`crate::statics::pseudostatics`] located between samples: pseudostatics with
/// the motion's inertial loads added at every instant.
#[allow(clippy::too_many_arguments)]
pub fn dynamic_muscle_forces_over_motion(
    model: &Model,
    trajectory: &JointTrajectory,
    samples: usize,
    loads: &[ExternalLoad],
    method: &MuscleForceMethod,
    options: &EquilibriumOptions,
    contraction: ContractionType,
) -> Result<Pseudostatics, StaticsError> {
    pseudostatics(
        model,
        trajectory,
        samples,
        loads,
        Some(&mut InertialLoads),
        method,
        options,
        contraction,
    )
}

/// The d'Alembert inertial loads `−(I a + v ×* I v)` of the motion at each instant, after the fixed
/// loads (NotesBook §6.2): the loads that turn pseudostatics into inverse dynamics.
#[derive(Debug, Clone, Copy, Default)]
pub struct InertialLoads;

impl VaryingLoads for InertialLoads {
    fn needs_accelerations(&self) -> bool {
        true
    }

    fn add_loads(
        &mut self,
        _time: f64,
        model: &Model,
        data: &Data,
        loads: &mut Vec<ExternalLoad>,
    ) -> Result<(), StaticsError> {
        loads.extend(inertial_loads(model, data));
        Ok(())
    }
}
