//! The built-in models by name: what each is, which subjects it has, whether it scales to a
//! subject's height and mass, and how it is built. Every front-end (the command line, the
//! libraries that load a model by name or path) finds them here.

use crate::anatomy::{AnthropometryError, Sex};
use crate::model::{Model, ModelError};
use crate::models::notesbook_arm::{notesbook_arm, notesbook_elbow, NotesbookSubject};
use crate::models::two_link::{two_link, TwoLinkParameters};
use crate::models::whole_body::{whole_body, WholeBodyError};

/// A model Borelli builds by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltInModel {
    /// The name a user types (`notesbook-arm`).
    pub name: &'static str,
    /// One line on what it is and where it comes from.
    pub description: &'static str,
    /// Whether it has a female subject beside the male one.
    pub has_female: bool,
    /// Whether it is scaled to a subject's height and mass (de Leva 1996).
    pub scaled: bool,
}

/// Every built-in model, in the order they are listed.
pub const BUILT_IN_MODELS: [BuiltInModel; 5] = [
    BuiltInModel {
        name: "notesbook-arm",
        description: "NotesBook §4.2 planar 3R arm: shoulder, elbow, wrist; biceps and triceps",
        has_female: true,
        scaled: false,
    },
    BuiltInModel {
        name: "notesbook-elbow",
        description: "NotesBook §5.2 1-dof elbow: the arm with shoulder and wrist locked at 0°",
        has_female: true,
        scaled: false,
    },
    BuiltInModel {
        name: "two-link-arm",
        description: "NotesBook §6.1 planar 2R arm: upper arm and forearm-with-hand (male)",
        has_female: false,
        scaled: false,
    },
    BuiltInModel {
        name: "two-link-leg",
        description: "NotesBook §6.1 planar 2R leg: thigh and shank-with-foot, scaled from de Leva (1996) to the subject's height and mass",
        has_female: true,
        scaled: true,
    },
    BuiltInModel {
        name: "whole-body",
        description: "3D whole body, 15 segments, 36 dof, scaled from de Leva (1996) to the subject's height and mass",
        has_female: true,
        scaled: true,
    },
];

/// The subject of a built-in model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BuiltInSubject {
    /// Sex of the subject [default: male].
    pub sex: Option<Sex>,
    /// Stature, m, of a scaled model [default: de Leva's sample mean, [`de_leva_mean_subject`]].
    pub height: Option<f64>,
    /// Body mass, kg, of a scaled model [default: de Leva's sample mean].
    pub mass: Option<f64>,
}

/// Why a built-in model could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuiltInError {
    /// No built-in model has this name.
    #[error("unknown model '{name}'; the built-in models are: {known}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The built-in names, comma separated.
        known: String,
    },
    /// The model has a male subject only.
    #[error("model '{model}' has only a male subject; a female subject does not apply")]
    NoFemaleSubject {
        /// The model.
        model: &'static str,
    },
    /// A height or mass was given for a model with fixed segments.
    #[error("a height and a mass scale the whole-body and two-link-leg models only; model '{model}' has fixed segments")]
    NotScaled {
        /// The model.
        model: &'static str,
    },
    /// The subject's height or mass is not usable.
    #[error(transparent)]
    Subject(#[from] AnthropometryError),
    /// The whole-body model could not be assembled.
    #[error(transparent)]
    WholeBody(#[from] WholeBodyError),
    /// The assembled model did not validate.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// de Leva's (1996) sample means, a scaled model's subject when none is given: stature 1.741 m
/// and mass 73.0 kg (male), 1.735 m and 61.9 kg (female); (m, kg).
pub fn de_leva_mean_subject(sex: Sex) -> (f64, f64) {
    match sex {
        Sex::Male => (1.741, 73.0),
        Sex::Female => (1.735, 61.9),
    }
}

/// The built-in model named `name`, if there is one.
pub fn built_in_model(name: &str) -> Option<&'static BuiltInModel> {
    BUILT_IN_MODELS.iter().find(|m| m.name == name)
}

impl BuiltInModel {
    /// Builds the model for `subject`: the NotesBook's adult male or female for the arm models,
    /// de Leva's segments scaled to the subject's height and mass for the scaled ones.
    ///
    /// ```
    /// use borelli_core::models::registry::{built_in_model, BuiltInSubject};
    /// let arm = built_in_model("notesbook-arm").unwrap().build(&BuiltInSubject::default())?;
    /// assert_eq!(arm.nv(), 3);
    /// # Ok::<(), borelli_core::models::registry::BuiltInError>(())
    /// ```
    pub fn build(&self, subject: &BuiltInSubject) -> Result<Model, BuiltInError> {
        let sex = subject.sex.unwrap_or(Sex::Male);
        if sex == Sex::Female && !self.has_female {
            return Err(BuiltInError::NoFemaleSubject { model: self.name });
        }
        if !self.scaled && (subject.height.is_some() || subject.mass.is_some()) {
            return Err(BuiltInError::NotScaled { model: self.name });
        }
        let (mean_height, mean_mass) = de_leva_mean_subject(sex);
        let height = subject.height.unwrap_or(mean_height);
        let mass = subject.mass.unwrap_or(mean_mass);
        let notesbook = match sex {
            Sex::Male => NotesbookSubject::AdultMale,
            Sex::Female => NotesbookSubject::AdultFemale,
        };
        Ok(match self.name {
            "notesbook-arm" => notesbook_arm(notesbook),
            "notesbook-elbow" => notesbook_elbow(notesbook),
            "two-link-arm" => two_link(&TwoLinkParameters::notesbook_male_arm())?,
            "two-link-leg" => two_link(&TwoLinkParameters::leg(sex, height, mass)?)?,
            _ => whole_body(sex, height, mass)?,
        })
    }
}

/// Builds the built-in model named `name` for `subject` (see [`BuiltInModel::build`]).
pub fn build_built_in(name: &str, subject: &BuiltInSubject) -> Result<Model, BuiltInError> {
    built_in_model(name)
        .ok_or_else(|| BuiltInError::Unknown {
            name: name.to_string(),
            known: BUILT_IN_MODELS
                .iter()
                .map(|m| m.name)
                .collect::<Vec<_>>()
                .join(", "),
        })?
        .build(subject)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_model_builds_with_its_default_subject() {
        for m in &BUILT_IN_MODELS {
            let model = m.build(&BuiltInSubject::default()).unwrap();
            assert!(model.nv() > 0, "{}", m.name);
            if m.has_female {
                let female = BuiltInSubject {
                    sex: Some(Sex::Female),
                    ..Default::default()
                };
                m.build(&female).unwrap();
            }
        }
    }

    #[test]
    fn a_subject_a_model_does_not_have_is_refused_naming_the_model() {
        let female = BuiltInSubject {
            sex: Some(Sex::Female),
            ..Default::default()
        };
        let e = build_built_in("two-link-arm", &female).unwrap_err();
        assert!(e.to_string().contains("two-link-arm"), "{e}");
        let tall = BuiltInSubject {
            height: Some(1.9),
            ..Default::default()
        };
        assert!(matches!(
            build_built_in("notesbook-arm", &tall),
            Err(BuiltInError::NotScaled { .. })
        ));
        let e = build_built_in("notesbook-leg", &BuiltInSubject::default()).unwrap_err();
        assert!(e.to_string().contains("whole-body"), "{e}");
    }

    #[test]
    fn a_scaled_model_takes_the_subjects_mass() {
        let subject = BuiltInSubject {
            height: Some(1.8),
            mass: Some(80.0),
            ..Default::default()
        };
        let model = build_built_in("whole-body", &subject).unwrap();
        let mass: f64 = model.bodies().iter().map(|b| b.mass).sum();
        assert!((mass - 80.0).abs() < 1e-9, "{mass}");
    }
}
