//! The muscles a forward-dynamics simulation drives (NotesBook chapter 3: excitation →
//! activation → Hill-type tendon force): each muscle of the model with the physiology the model
//! gives it (its Hill-type parameters, curves, tendon and activation dynamics), any of curves,
//! tendon or activation replaced for every muscle when the caller chooses one, and where each
//! choice came from, so that a report can say what was simulated.

use borelli_core::dynamics::MuscleDrive;
use borelli_core::model::{Model, MuscleId};
use borelli_core::muscle::{
    ActivationDynamics, ActivationError, CurveSet, Excitation, HillTypeMuscle, TendonModel,
};
use serde::Serialize;

use super::coordinates::name_list;

/// Curves, tendon or activation dynamics that replace every muscle's own (`None` keeps each
/// muscle's).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhysiologyOverrides {
    /// The curve set every muscle is simulated with.
    pub curves: Option<CurveSet>,
    /// The tendon model every muscle is simulated with.
    pub tendon: Option<TendonModel>,
    /// The excitation-to-activation dynamics every muscle is simulated with.
    pub activation: Option<ActivationDynamics>,
}

/// Where a driven muscle's curves, tendon or activation dynamics came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChoiceSource {
    /// The muscle's physiology in the model.
    Model,
    /// The caller's [`PhysiologyOverrides`].
    Override,
}

/// How one driven muscle is simulated, and where each part came from.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivenMuscle {
    /// The muscle, its Hill-type unit, activation dynamics and excitation, for
    /// [`borelli_core::dynamics::simulate`].
    pub drive: MuscleDrive,
    /// Where the curves came from.
    pub curves_from: ChoiceSource,
    /// Where the tendon model came from.
    pub tendon_from: ChoiceSource,
    /// Where the activation dynamics came from.
    pub activation_from: ChoiceSource,
}

/// What a muscle lacks for a simulation to drive it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Missing {
    /// No physiology at all: no Hill-type parameters.
    Physiology,
    /// A curve set Borelli has (its source's curves are not one of Borelli's sets).
    Curves,
    /// An activation law Borelli has.
    Activation,
}

/// Why the muscles cannot be driven.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MuscleDriveError {
    /// The model has no muscles.
    #[error("model '{model}' has no muscles, so no Hill-type muscle parameters to drive")]
    NoMuscles {
        /// The model's name.
        model: String,
    },
    /// An excitation names a muscle the model lacks.
    #[error("model '{model}' has no muscle named '{muscle}'; its muscles are: {known}")]
    UnknownMuscle {
        /// The model's name.
        model: String,
        /// The name given.
        muscle: String,
        /// The model's muscles, comma separated.
        known: String,
    },
    /// Two excitations for one muscle.
    #[error("muscle '{muscle}' is given more than one excitation")]
    Twice {
        /// The muscle.
        muscle: String,
    },
    /// The resting excitation could not be made.
    #[error(transparent)]
    Excitation(#[from] ActivationError),
    /// A muscle lacks what the simulation needs, and no override supplies it.
    #[error("muscle '{muscle}' of model '{model}' {}", describe(*.missing))]
    Lacks {
        /// The model's name.
        model: String,
        /// The muscle.
        muscle: String,
        /// What it lacks.
        missing: Missing,
    },
}

fn describe(missing: Missing) -> &'static str {
    match missing {
        Missing::Physiology => {
            "carries no physiology (Hill-type parameters F₀, l_M0, l_s, α₀, v_max), which a \
             simulation of the muscles needs for every muscle of the model (those without an \
             excitation are simulated at rest); a model file gives it in the muscle's \
             [muscles.physiology] table"
        }
        Missing::Curves => {
            "has no curve set Borelli has (its source's curves, such as OpenSim's Millard 2012 \
             Bézier curves, are not Borelli's); choose one for the simulation"
        }
        Missing::Activation => {
            "has no activation dynamics Borelli has (its source's law is not one of Borelli's); \
             choose one for the simulation"
        }
    }
}

/// Every muscle of `model`, in the model's order, driven by its excitation in `excitations`
/// (muscle name → `u(t)`), or at rest (`u = 0`, the activation floor and the passive force) when
/// it has none, with its own physiology and `overrides` in place of its curves, tendon or
/// activation where given.
///
/// ```
/// use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
/// use borelli_core::muscle::{Excitation, TendonModel};
/// use borelli_io::tools::forward_dynamics::{muscle_drives, ChoiceSource, PhysiologyOverrides};
/// let model = notesbook_elbow(NotesbookSubject::AdultMale);
/// let biceps = Excitation::step(0.1, 1.0).unwrap();
/// let overrides = PhysiologyOverrides { tendon: Some(TendonModel::Compliant), ..Default::default() };
/// let driven = muscle_drives(&model, &[("biceps".into(), biceps)], &overrides).unwrap();
/// assert_eq!(driven.len(), 2); // the triceps at rest
/// assert_eq!(driven[0].drive.unit.tendon, TendonModel::Compliant);
/// assert_eq!((driven[0].tendon_from, driven[0].curves_from), (ChoiceSource::Override, ChoiceSource::Model));
/// ```
pub fn muscle_drives(
    model: &Model,
    excitations: &[(String, Excitation)],
    overrides: &PhysiologyOverrides,
) -> Result<Vec<DrivenMuscle>, MuscleDriveError> {
    if model.muscles().is_empty() {
        return Err(MuscleDriveError::NoMuscles {
            model: model.name().to_string(),
        });
    }
    for (k, (name, _)) in excitations.iter().enumerate() {
        if model.muscle_id(name).is_none() {
            return Err(MuscleDriveError::UnknownMuscle {
                model: model.name().to_string(),
                muscle: name.clone(),
                known: name_list(model.muscles().iter().map(|m| m.name.as_str())),
            });
        }
        if excitations[..k].iter().any(|(n, _)| n == name) {
            return Err(MuscleDriveError::Twice {
                muscle: name.clone(),
            });
        }
    }
    model
        .muscles()
        .iter()
        .enumerate()
        .map(|(m, muscle)| {
            let lacks = |missing| MuscleDriveError::Lacks {
                model: model.name().to_string(),
                muscle: muscle.name.clone(),
                missing,
            };
            let physiology = muscle
                .physiology
                .ok_or_else(|| lacks(Missing::Physiology))?;
            let (curves, curves_from) = chosen(physiology.curves, overrides.curves)
                .ok_or_else(|| lacks(Missing::Curves))?;
            let (tendon, tendon_from) = chosen(Some(physiology.tendon), overrides.tendon)
                .unwrap_or((physiology.tendon, ChoiceSource::Model));
            let (activation, activation_from) = chosen(physiology.activation, overrides.activation)
                .ok_or_else(|| lacks(Missing::Activation))?;
            let excitation = excitations
                .iter()
                .find(|(name, _)| *name == muscle.name)
                .map_or_else(|| Excitation::step(0.0, 0.0), |(_, e)| Ok(e.clone()))?;
            let unit = HillTypeMuscle {
                parameters: physiology.parameters,
                curves,
                tendon,
            };
            let mut drive = MuscleDrive::new(MuscleId(m), unit, excitation);
            drive.activation_dynamics = activation;
            Ok(DrivenMuscle {
                drive,
                curves_from,
                tendon_from,
                activation_from,
            })
        })
        .collect()
}

/// The caller's choice when given, else the muscle's own, with where it came from.
fn chosen<T>(own: Option<T>, given: Option<T>) -> Option<(T, ChoiceSource)> {
    match (given, own) {
        (Some(x), _) => Some((x, ChoiceSource::Override)),
        (None, Some(x)) => Some((x, ChoiceSource::Model)),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use borelli_core::models::notesbook_arm::{
        biceps_parameters, notesbook_elbow, NotesbookSubject,
    };
    use borelli_core::muscle::ActivationLaw;

    #[test]
    fn each_muscle_is_driven_with_its_own_physiology_unless_overridden() {
        let model = notesbook_elbow(NotesbookSubject::AdultMale);
        let step = Excitation::step(0.1, 1.0).unwrap();
        let own = muscle_drives(
            &model,
            &[("biceps".into(), step.clone())],
            &PhysiologyOverrides::default(),
        )
        .unwrap();
        let biceps = &own[0];
        assert_eq!(
            biceps.drive.unit.parameters,
            biceps_parameters(NotesbookSubject::AdultMale)
        );
        assert_eq!(biceps.drive.unit.tendon, TendonModel::Rigid);
        assert_eq!(biceps.drive.excitation, step);
        assert_eq!(
            biceps.drive.activation_dynamics.law(),
            ActivationLaw::Thelen2003
        );
        assert_eq!(own[1].drive.excitation, Excitation::step(0.0, 0.0).unwrap());
        let linear = ActivationDynamics::linear(0.04).unwrap();
        let overridden = muscle_drives(
            &model,
            &[],
            &PhysiologyOverrides {
                curves: Some(CurveSet::de_groote2016()),
                activation: Some(linear),
                ..Default::default()
            },
        )
        .unwrap();
        for d in &overridden {
            assert_eq!(d.drive.unit.curves, CurveSet::de_groote2016());
            assert_eq!(d.drive.activation_dynamics, linear);
            assert_eq!(
                (d.curves_from, d.tendon_from, d.activation_from),
                (
                    ChoiceSource::Override,
                    ChoiceSource::Model,
                    ChoiceSource::Override
                )
            );
        }
    }

    #[test]
    fn a_muscle_without_curves_or_an_unknown_name_is_an_error_naming_it() {
        let mut model = notesbook_elbow(NotesbookSubject::AdultMale);
        let err = muscle_drives(
            &model,
            &[("deltoid".into(), Excitation::step(0.0, 1.0).unwrap())],
            &PhysiologyOverrides::default(),
        )
        .unwrap_err();
        assert!(
            err.to_string()
                .contains("no muscle named 'deltoid'; its muscles are: biceps, triceps"),
            "{err}"
        );
        let text = crate::model_file::write_model(&model)
            .replace("curves = { type = \"thelen2003\"", "# curves = {");
        model = crate::model_file::read_model_str(&text, "elbow.toml").unwrap();
        let err = muscle_drives(&model, &[], &PhysiologyOverrides::default()).unwrap_err();
        assert!(
            matches!(err, MuscleDriveError::Lacks { missing: Missing::Curves, ref muscle, .. } if muscle == "biceps"),
            "{err}"
        );
    }
}
