//! A batch of dynamics states as JSON, to exchange with other dynamics engines: `{"states":
//! [STATE, ...]}` (or a bare array of states), each STATE an object with `q` (required) and `v`,
//! `a`, `tau` (optional; `v` and `a` default to zero).
//!
//! Each entry is either an array in the model's order (len nq for `q`, nv for the others) or an
//! object from joint name to that joint's entries (an array, or a number for a 1-dof joint);
//! joints left out keep their default configuration or zero. Values are SI in the core's
//! conventions: rad, m, rad/s, m/s, rad/s², m/s², N·m, N; a free joint's `q` is
//! `[x y z qx qy qz qw]` and its `v` the linear then the angular velocity of the child frame in
//! its own axes (Pinocchio's free-flyer).

use std::fmt;
use std::path::Path;

use borelli_core::model::Model;
use serde::Serialize;
use serde_json::Value;

use crate::tools::coordinates::name_list;

/// One state of a batch, in the model's order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsState {
    /// Configuration, len nq (rad and m).
    pub q: Vec<f64>,
    /// Velocity, len nv (rad/s and m/s).
    pub v: Vec<f64>,
    /// Acceleration, len nv (rad/s² and m/s²).
    pub a: Vec<f64>,
    /// Generalized forces, len nv (N·m and N), when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau: Option<Vec<f64>>,
}

impl DynamicsState {
    /// The model's default configuration at rest, no forces given.
    pub fn at_rest(model: &Model) -> Self {
        DynamicsState {
            q: model.default_configuration(),
            v: vec![0.0; model.nv()],
            a: vec![0.0; model.nv()],
            tau: None,
        }
    }
}

/// A batch that does not read, with where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct DynamicsStatesError {
    /// The file (or `stdin`).
    pub file: String,
    /// The state, 0-based, when the fault is in one.
    pub state: Option<usize>,
    /// What is wrong, and what was expected.
    pub reason: String,
}

impl fmt::Display for DynamicsStatesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.state {
            Some(k) => write!(f, "{}: state {k}: {}", self.file, self.reason),
            None => write!(f, "{}: {}", self.file, self.reason),
        }
    }
}

/// Reads a batch of states for `model` from the JSON `text`; `source` names it in errors.
pub fn read_dynamics_states(
    model: &Model,
    text: &str,
    source: &str,
) -> Result<Vec<DynamicsState>, DynamicsStatesError> {
    let error = |state, reason: String| DynamicsStatesError {
        file: source.to_string(),
        state,
        reason,
    };
    let value: Value =
        serde_json::from_str(text).map_err(|e| error(None, format!("not valid JSON: {e}")))?;
    let list = match &value {
        Value::Array(a) => a,
        Value::Object(o) => match o.get("states") {
            Some(Value::Array(a)) => a,
            _ => {
                return Err(error(
                    None,
                    "expected {\"states\": [...]} or an array of states".into(),
                ))
            }
        },
        _ => {
            return Err(error(
                None,
                "expected {\"states\": [...]} or an array of states".into(),
            ))
        }
    };
    list.iter()
        .enumerate()
        .map(|(k, s)| parse_state(model, s).map_err(|reason| error(Some(k), reason)))
        .collect()
}

/// Reads a batch of states for `model` from the file at `path`.
pub fn read_dynamics_states_file(
    model: &Model,
    path: &Path,
) -> Result<Vec<DynamicsState>, DynamicsStatesError> {
    let text = std::fs::read_to_string(path).map_err(|e| DynamicsStatesError {
        file: path.display().to_string(),
        state: None,
        reason: format!("cannot read the states file: {e}"),
    })?;
    read_dynamics_states(model, &text, &path.display().to_string())
}

/// The batch as JSON, `{"states": [...]}`, every entry an array in the model's order (what
/// [`read_dynamics_states`] reads back).
pub fn write_dynamics_states(states: &[DynamicsState]) -> String {
    #[derive(Serialize)]
    struct Batch<'a> {
        states: &'a [DynamicsState],
    }
    // Plain vectors of finite numbers always serialize.
    serde_json::to_string_pretty(&Batch { states }).unwrap_or_default() + "\n"
}

/// Which part of a state a vector is: decides its length and its default.
#[derive(Clone, Copy)]
enum Part {
    Configuration,
    Velocity,
}

fn parse_state(model: &Model, value: &Value) -> Result<DynamicsState, String> {
    let Value::Object(o) = value else {
        return Err("a state is an object with q, and optionally v, a and tau".into());
    };
    if let Some(key) = o
        .keys()
        .find(|k| !["q", "v", "a", "tau"].contains(&k.as_str()))
    {
        return Err(format!("unknown key '{key}' (a state has q, v, a and tau)"));
    }
    let part = |key: &str, kind: Part| -> Result<Option<Vec<f64>>, String> {
        o.get(key)
            .map(|v| parse_vector(model, v, kind).map_err(|e| format!("'{key}': {e}")))
            .transpose()
    };
    let q = part("q", Part::Configuration)?.ok_or("a state needs 'q'")?;
    let zero = || vec![0.0; model.nv()];
    Ok(DynamicsState {
        q,
        v: part("v", Part::Velocity)?.unwrap_or_else(zero),
        a: part("a", Part::Velocity)?.unwrap_or_else(zero),
        tau: part("tau", Part::Velocity)?,
    })
}

fn numbers(value: &Value) -> Result<Vec<f64>, String> {
    match value {
        Value::Number(n) => Ok(vec![n.as_f64().ok_or("not a finite number")?]),
        Value::Array(a) => a
            .iter()
            .map(|x| x.as_f64().ok_or_else(|| "expected numbers".to_string()))
            .collect(),
        _ => Err("expected a number or an array of numbers".into()),
    }
}

fn parse_vector(model: &Model, value: &Value, kind: Part) -> Result<Vec<f64>, String> {
    let n = match kind {
        Part::Configuration => model.nq(),
        Part::Velocity => model.nv(),
    };
    match value {
        Value::Array(_) => {
            let v = numbers(value)?;
            if v.len() != n {
                return Err(format!(
                    "expected {n} values in the model's order, found {}",
                    v.len()
                ));
            }
            Ok(v)
        }
        Value::Object(by_joint) => {
            let mut out = match kind {
                Part::Configuration => model.default_configuration(),
                Part::Velocity => vec![0.0; n],
            };
            for (name, entries) in by_joint {
                let Some(id) = model.joint_id(name) else {
                    return Err(format!(
                        "model '{}' has no joint named '{name}'; its joints are: {}",
                        model.name(),
                        name_list(model.joints().iter().map(|j| j.name.as_str()))
                    ));
                };
                let joint = &model.joints()[id.0];
                let range = match kind {
                    Part::Configuration => joint.q_range(),
                    Part::Velocity => joint.v_range(),
                };
                let v = numbers(entries).map_err(|e| format!("joint '{name}': {e}"))?;
                if v.len() != range.len() {
                    return Err(format!(
                        "joint '{name}' takes {} values here, found {}",
                        range.len(),
                        v.len()
                    ));
                }
                out[range].copy_from_slice(&v);
            }
            Ok(out)
        }
        _ => Err("expected an array in the model's order or an object by joint name".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};

    #[test]
    fn states_by_joint_name_read_as_the_same_states_in_model_order() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let by_name = r#"{"states": [{"q": {"elbow": 0.5}, "v": {"shoulder": 1.0},
            "a": {"wrist": -2.0}, "tau": {"elbow": 3.0}}]}"#;
        let ordered = r#"[{"q": [0, 0.5, 0], "v": [1, 0, 0], "a": [0, 0, -2], "tau": [0, 3, 0]}]"#;
        let a = read_dynamics_states(&arm, by_name, "by_name.json").unwrap();
        let b = read_dynamics_states(&arm, ordered, "ordered.json").unwrap();
        assert_eq!(a, b);
        assert_eq!(a[0].q, vec![0.0, 0.5, 0.0]);
    }

    #[test]
    fn a_written_batch_reads_back_unchanged() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let states = vec![
            DynamicsState::at_rest(&arm),
            DynamicsState {
                q: vec![0.1, 0.2, -0.3],
                v: vec![1.0 / 3.0, 0.0, 2.5],
                a: vec![0.0, -9.81, 0.0],
                tau: Some(vec![1.0, 2.0, 3.0]),
            },
        ];
        let text = write_dynamics_states(&states);
        assert_eq!(read_dynamics_states(&arm, &text, "t").unwrap(), states);
    }

    #[test]
    fn faults_name_the_source_the_state_and_what_was_expected() {
        let arm = notesbook_arm(NotesbookSubject::AdultMale);
        let e = read_dynamics_states(&arm, r#"{"states": [{"q": {"knee": 0.1}}]}"#, "s.json")
            .unwrap_err();
        let text = e.to_string();
        assert!(text.starts_with("s.json: state 0: 'q':"), "{text}");
        assert!(text.contains("'knee'") && text.contains("elbow"), "{text}");
        let e = read_dynamics_states(&arm, r#"[{"q": [0, 1]}]"#, "s.json").unwrap_err();
        assert!(e.to_string().contains("expected 3 values"), "{e}");
        let e = read_dynamics_states(&arm, r#"[{"v": [0, 1, 2]}]"#, "s.json").unwrap_err();
        assert!(e.to_string().contains("needs 'q'"), "{e}");
        assert!(read_dynamics_states(&arm, "{", "s.json").is_err());
    }
}
