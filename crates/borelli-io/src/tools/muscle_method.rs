//! How a load is shared among a model's muscles, with the muscle by name: the statics
//! muscle-force methods (NotesBook §5.2) or joint torques with no muscles.

use borelli_core::model::Model;
use borelli_core::statics::MuscleForceMethod;
use serde::Serialize;

use super::coordinates::name_list;
use super::ToolError;

/// A muscle-force method as a user names it; serialized as `{"name": "single", "muscle":
/// "biceps"}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "name", rename_all = "kebab-case")]
pub enum MuscleMethod {
    /// Joint torques and reactions, no muscles.
    Torques,
    /// One muscle pulls; the others are slack.
    Single {
        /// The muscle's name.
        muscle: String,
    },
    /// Minimum norm of tensions and reactions; muscles may push.
    Pinv,
    /// Non-negative least squares on the tensions; reactions free.
    Nnls,
    /// Antagonists held at a tension, agonists solved, roles switched as needed.
    Pretension {
        /// N, ≥ 0.
        #[serde(rename = "antagonist_tension_n")]
        antagonist_tension: f64,
    },
    /// Static optimization: minimum Σ (t/Fmax)^p within 0 ≤ t ≤ Fmax.
    StaticOpt {
        /// p ≥ 1.
        exponent: f64,
    },
}

impl MuscleMethod {
    /// The core method on `model` (`None` for joint torques); a model without muscles, an unknown
    /// muscle, a negative tension or an exponent below 1 is an error naming the muscles.
    pub fn resolve(&self, model: &Model) -> Result<Option<MuscleForceMethod>, ToolError> {
        let muscles = || name_list(model.muscles().iter().map(|m| m.name.as_str()));
        if *self != MuscleMethod::Torques && model.muscles().is_empty() {
            return Err(ToolError::Invalid(format!(
                "model '{}' has no muscles; use --method torques for the joint torques",
                model.name()
            )));
        }
        Ok(Some(match self {
            MuscleMethod::Torques => return Ok(None),
            MuscleMethod::Single { muscle } => {
                let muscle = model.muscle_id(muscle).ok_or_else(|| {
                    ToolError::Invalid(format!(
                        "model '{}' has no muscle named '{muscle}'; its muscles are: {}",
                        model.name(),
                        muscles()
                    ))
                })?;
                MuscleForceMethod::Single { muscle }
            }
            MuscleMethod::Pinv => MuscleForceMethod::Pseudoinverse,
            MuscleMethod::Nnls => MuscleForceMethod::Nnls,
            MuscleMethod::Pretension { antagonist_tension } => {
                let p = *antagonist_tension;
                if !(p.is_finite() && p >= 0.0) {
                    return Err(ToolError::Invalid(format!(
                        "the antagonist tension {p} must be a non-negative number of newtons"
                    )));
                }
                MuscleForceMethod::Pretension {
                    antagonist_tension: p,
                }
            }
            MuscleMethod::StaticOpt { exponent } => {
                let p = *exponent;
                if !(p.is_finite() && p >= 1.0) {
                    return Err(ToolError::Invalid(format!(
                        "the exponent {p} must be a number of at least 1"
                    )));
                }
                MuscleForceMethod::StaticOptimization { exponent: p }
            }
        }))
    }

    /// Its name as `--method` takes it (`single`, `pinv`, `static-opt`).
    pub fn short_name(&self) -> &'static str {
        match self {
            MuscleMethod::Torques => "torques",
            MuscleMethod::Single { .. } => "single",
            MuscleMethod::Pinv => "pinv",
            MuscleMethod::Nnls => "nnls",
            MuscleMethod::Pretension { .. } => "pretension",
            MuscleMethod::StaticOpt { .. } => "static-opt",
        }
    }

    /// The method in words, for a report's header.
    pub fn label(&self) -> String {
        match self {
            MuscleMethod::Torques => "joint torques (no muscles)".into(),
            MuscleMethod::Single { muscle } => format!("single muscle: {muscle} only"),
            MuscleMethod::Pinv => "pinv: minimum norm of tensions and reactions".into(),
            MuscleMethod::Pretension { antagonist_tension } => format!(
                "pretension: antagonists at {:.1} N, agonists solved",
                antagonist_tension
            ),
            MuscleMethod::Nnls => {
                "nnls: least squares, tensions non-negative, reactions free".into()
            }
            MuscleMethod::StaticOpt { exponent } => format!(
                "static optimization: minimum Σ (t/Fmax)^{:.1} within capacity",
                exponent
            ),
        }
    }

    /// A few words for a plot's title: `biceps only`, `pre-tension 80 N`.
    pub fn short_label(&self) -> String {
        match self {
            MuscleMethod::Torques => "joint torques".into(),
            MuscleMethod::Single { muscle } => format!("{muscle} only"),
            MuscleMethod::Pretension { antagonist_tension } => {
                format!("pre-tension {antagonist_tension:.0} N")
            }
            MuscleMethod::Pinv => "pinv".into(),
            MuscleMethod::Nnls => "nnls".into(),
            MuscleMethod::StaticOpt { .. } => "static-opt".into(),
        }
    }

    /// The antagonists' tension of the pre-tension method, N.
    pub fn antagonist_tension(&self) -> Option<f64> {
        match self {
            MuscleMethod::Pretension { antagonist_tension } => Some(*antagonist_tension),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};

    #[test]
    fn methods_resolve_by_muscle_name_and_serialize_with_their_parameters() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let single = MuscleMethod::Single {
            muscle: "biceps".into(),
        };
        assert!(matches!(
            single.resolve(&model).unwrap(),
            Some(MuscleForceMethod::Single { .. })
        ));
        assert_eq!(
            serde_json::to_string(&single).unwrap(),
            r#"{"name":"single","muscle":"biceps"}"#
        );
        let pre = MuscleMethod::Pretension {
            antagonist_tension: 80.0,
        };
        assert_eq!(
            serde_json::to_string(&pre).unwrap(),
            r#"{"name":"pretension","antagonist_tension_n":80.0}"#
        );
        assert_eq!(
            serde_json::to_string(&MuscleMethod::StaticOpt { exponent: 2.0 }).unwrap(),
            r#"{"name":"static-opt","exponent":2.0}"#
        );
        let e = MuscleMethod::Single {
            muscle: "brachialis".into(),
        }
        .resolve(&model)
        .unwrap_err();
        assert!(e.to_string().contains("biceps, triceps"), "{e}");
        assert!(MuscleMethod::StaticOpt { exponent: 0.5 }
            .resolve(&model)
            .is_err());
    }
}
