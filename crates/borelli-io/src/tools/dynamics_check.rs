//! Rigid-body dynamics on a batch of states ([`crate::dynamics_states`]), under the model's
//! gravity and no other load: inverse dynamics τ = RNEA(q, q̇, q̈), the mass matrix M(q) =
//! CRBA(q) and, where τ is given, forward dynamics q̈ = ABA(q, q̇, τ) (NotesBook ch. 6;
//! Featherstone 2008 ch. 5–7), with two checks per state that need no reference: ABA undoes
//! RNEA, `max |ABA(q, q̇, RNEA(q, q̇, q̈)) − q̈|`, and `max |M q̈ + RNEA(q, q̇, 0) − RNEA(q, q̇, q̈)|`.

use borelli_core::dynamics::{aba, crba, rnea};
use borelli_core::model::{Data, Model};
use nalgebra::DVector;
use serde::Serialize;

use super::{Progress, ToolError};
use crate::dynamics_states::DynamicsState;

/// The dynamics of every state of a batch.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsCheck {
    /// The model's name.
    pub model: String,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// Gravity in ground, m/s².
    pub gravity: [f64; 3],
    /// Where each joint's entries sit in q and v.
    pub joints: Vec<JointLayout>,
    /// The coordinates' names, in the model's order.
    pub coordinates: Vec<String>,
    /// Each state's results, in the batch's order.
    pub states: Vec<StateDynamics>,
    /// The worst of the checks over the batch.
    pub checks: BatchChecks,
}

/// A joint's place in q and v.
#[derive(Debug, Clone, Serialize)]
pub struct JointLayout {
    /// The joint.
    pub name: String,
    /// Its kind (`revolute`, `free`, …).
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Its first entry in q.
    pub q_index: usize,
    /// Its entries in q.
    pub nq: usize,
    /// Its first entry in v.
    pub v_index: usize,
    /// Its entries in v.
    pub nv: usize,
}

/// One state's dynamics.
#[derive(Debug, Clone, Serialize)]
pub struct StateDynamics {
    /// RNEA(q, q̇, q̈), N·m or N.
    pub tau: Vec<f64>,
    /// M(q), by rows (left out when not kept).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_matrix: Option<Vec<Vec<f64>>>,
    /// ABA(q, q̇, τ) for the state's τ, when it gave one; rad/s² or m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ddq: Option<Vec<f64>>,
    /// The state's consistency checks.
    pub checks: StateChecks,
}

/// Consistency between the algorithms in one state.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StateChecks {
    /// `max |ABA(q, q̇, RNEA(q, q̇, q̈)) − q̈|`, rad/s² or m/s².
    pub aba_of_rnea: f64,
    /// `max |M q̈ + RNEA(q, q̇, 0) − RNEA(q, q̇, q̈)|`, N·m or N.
    pub mass_matrix_residual: f64,
}

/// The worst checks of a batch.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BatchChecks {
    /// Largest [`StateChecks::aba_of_rnea`].
    pub aba_of_rnea_max: f64,
    /// Largest [`StateChecks::mass_matrix_residual`].
    pub mass_matrix_residual_max: f64,
}

/// The dynamics of every state of `states` on `model`; `keep_mass_matrices` keeps each M(q) in
/// the result (it is computed and checked either way). `progress` is told after each state. An
/// error names the state whose vectors do not fit the model.
pub fn check_dynamics(
    model: &Model,
    states: &[DynamicsState],
    keep_mass_matrices: bool,
    progress: &mut dyn FnMut(Progress),
) -> Result<DynamicsCheck, ToolError> {
    let mut data = Data::new(model);
    let mut results = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let r = state_dynamics(model, &mut data, s, keep_mass_matrices)
            .map_err(|e| ToolError::Invalid(format!("state {k}: {e}")))?;
        results.push(r);
        progress(Progress {
            done: k + 1,
            total: states.len(),
        });
    }
    let worst =
        |f: fn(&StateChecks) -> f64| results.iter().map(|r| f(&r.checks)).fold(0.0, f64::max);
    let g = model.gravity();
    Ok(DynamicsCheck {
        model: model.name().to_string(),
        nq: model.nq(),
        nv: model.nv(),
        gravity: [g.x, g.y, g.z],
        joints: model
            .joints()
            .iter()
            .map(|j| JointLayout {
                name: j.name.clone(),
                kind: j.kind.type_name(),
                q_index: j.q_start,
                nq: j.nq(),
                v_index: j.v_start,
                nv: j.nv(),
            })
            .collect(),
        coordinates: model.coordinates().iter().map(|c| c.name.clone()).collect(),
        checks: BatchChecks {
            aba_of_rnea_max: worst(|c| c.aba_of_rnea),
            mass_matrix_residual_max: worst(|c| c.mass_matrix_residual),
        },
        states: results,
    })
}

fn state_dynamics(
    model: &Model,
    data: &mut Data,
    s: &DynamicsState,
    keep_mass_matrix: bool,
) -> Result<StateDynamics, borelli_core::kinematics::KinematicsError> {
    let nv = model.nv();
    let tau = rnea(model, data, &s.q, &s.v, &s.a, &[])?.to_vec();
    let bias = rnea(model, data, &s.q, &s.v, &vec![0.0; nv], &[])?.to_vec();
    let m = crba(model, data, &s.q)?.clone();
    let ma = &m * DVector::from_column_slice(&s.a);
    let mass_matrix_residual = (0..nv)
        .map(|i| (ma[i] + bias[i] - tau[i]).abs())
        .fold(0.0, f64::max);
    let back = aba(model, data, &s.q, &s.v, &tau, &[])?.to_vec();
    let aba_of_rnea = back
        .iter()
        .zip(&s.a)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let ddq = match &s.tau {
        Some(t) => Some(aba(model, data, &s.q, &s.v, t, &[])?.to_vec()),
        None => None,
    };
    Ok(StateDynamics {
        tau,
        mass_matrix: keep_mass_matrix.then(|| {
            (0..nv)
                .map(|i| (0..nv).map(|j| m[(i, j)]).collect())
                .collect()
        }),
        ddq,
        checks: StateChecks {
            aba_of_rnea,
            mass_matrix_residual,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tools::centre_of_gravity::centre_of_gravity;
    use borelli_core::anatomy::Sex;
    use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
    use borelli_core::models::whole_body::whole_body;

    /// At rest the free root of the whole body carries its weight, 75 kg × 9.81 m/s².
    #[test]
    fn the_whole_body_at_rest_carries_its_weight_at_the_root() {
        let body = whole_body(Sex::Male, 1.78, 75.0).unwrap();
        let mut done = 0;
        let r = check_dynamics(&body, &[DynamicsState::at_rest(&body)], true, &mut |p| {
            done = p.done
        })
        .unwrap();
        assert_eq!(done, 1);
        let tau = &r.states[0].tau;
        let force = (tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]).sqrt();
        assert!((force - 75.0 * 9.81).abs() < 1e-6, "{force}");
        assert!(r.checks.aba_of_rnea_max < 1e-9 && r.checks.mass_matrix_residual_max < 1e-9);
        assert_eq!(r.states[0].mass_matrix.as_ref().unwrap().len(), body.nv());
    }

    /// The horizontal male arm at rest: the shoulder holds the arm's weight at its centre of
    /// gravity, 29.2 cm out (NotesBook §5.1 example 3), τ = M g d.
    #[test]
    fn the_shoulder_holds_the_horizontal_arms_weight_at_its_centre_of_gravity() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let cg = centre_of_gravity(&arm, &[], &[], None).unwrap();
        let r = check_dynamics(&arm, &[DynamicsState::at_rest(&arm)], false, &mut |_| {}).unwrap();
        let expected = cg.mass_kg * 9.81 * cg.centre_of_gravity_m[0];
        assert!((r.states[0].tau[0].abs() - expected).abs() < 1e-9);
        assert!(r.states[0].mass_matrix.is_none());
        let wrong = DynamicsState {
            q: vec![0.0; 2],
            ..DynamicsState::at_rest(&arm)
        };
        let e = check_dynamics(&arm, &[wrong], false, &mut |_| {}).unwrap_err();
        assert!(e.to_string().starts_with("state 0:"), "{e}");
    }
}
