//! A muscle's physiology: what turns its excitation and its path's length and speed into a tendon
//! force — the five Hill-type parameters (Zajac 1989, *Crit Rev Biomed Eng* 17:359), the normalized
//! curves, the tendon model and the excitation-to-activation dynamics (NotesBook chapter 3). It is
//! part of a model's muscle ([`crate::model::Muscle::physiology`]), read from a model file with the
//! muscle's path.
//!
//! A source may describe a muscle with curves or an activation law Borelli does not have: OpenSim's
//! `Millard2012EquilibriumMuscle` uses quintic Bézier curves (Millard et al. 2013, *J Biomech Eng*
//! 135:021005), its `Schutte1993Muscle_Deprecated` a two-parameter activation law. Such a muscle
//! keeps its parameters and tendon, with `curves` or `activation` `None`: a caller that needs them
//! chooses a published set or law in their place and says so.

use super::activation::ActivationDynamics;
use super::curves::CurveSet;
use super::equilibrium::{HillTypeMuscle, TendonModel};
use super::error::MuscleError;
use super::parameters::MuscleTendonParameters;

/// The Hill-type description of one muscle–tendon unit, SI units.
///
/// ```
/// use borelli_core::muscle::{ActivationDynamics, CurveSet, MusclePhysiology, MuscleTendonParameters, TendonModel};
/// let biceps = MusclePhysiology {
///     parameters: MuscleTendonParameters { max_isometric_force: 624.3, optimal_fibre_length: 0.1157,
///         tendon_slack_length: 0.2723, pennation_at_optimum: 0.0, max_contraction_velocity: 10.0 },
///     curves: Some(CurveSet::thelen2003()),
///     tendon: TendonModel::Rigid,
///     activation: Some(ActivationDynamics::thelen_2003_default()),
/// };
/// assert!(biceps.validate().is_ok());
/// // At optimal fibre length, fully active and isometric, the rigid tendon carries F₀.
/// let unit = biceps.hill_type_muscle(CurveSet::de_groote2016());
/// let force = unit.equilibrium(0.1157 + 0.2723, 0.0, 1.0).unwrap().tendon_force();
/// assert!((force - 624.3).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MusclePhysiology {
    /// F₀, l_M0, l_s, α₀ and v_max.
    pub parameters: MuscleTendonParameters,
    /// The normalized force–length, force–velocity and tendon curves; `None` when the source's
    /// class uses curves Borelli does not have (OpenSim's Millard 2012 quintic Bézier curves), so
    /// that a caller must choose a published set.
    pub curves: Option<CurveSet>,
    /// Rigid or compliant tendon.
    pub tendon: TendonModel,
    /// Excitation to activation; `None` when the source's class uses a law Borelli does not have
    /// (OpenSim's Schutte 1993 and Delp 1990 two-parameter laws, or activation taken equal to the
    /// excitation), so that a caller must choose one.
    pub activation: Option<ActivationDynamics>,
}

impl MusclePhysiology {
    /// Checks the parameters ([`MuscleTendonParameters::validate`]) and the curves' parameters
    /// (activation dynamics are checked when they are made).
    pub fn validate(&self) -> Result<(), MuscleError> {
        self.parameters.validate()?;
        match &self.curves {
            Some(curves) => curves.validate(),
            None => Ok(()),
        }
    }

    /// The Hill-type unit of these parameters and tendon with the muscle's own curves, or with
    /// `fallback` when it has none.
    pub fn hill_type_muscle(&self, fallback: CurveSet) -> HillTypeMuscle {
        HillTypeMuscle {
            parameters: self.parameters,
            curves: self.curves.unwrap_or(fallback),
            tendon: self.tendon,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::Thelen2003Curves;

    fn biceps(curves: Option<CurveSet>) -> MusclePhysiology {
        MusclePhysiology {
            parameters: MuscleTendonParameters {
                max_isometric_force: 624.3,
                optimal_fibre_length: 0.1157,
                tendon_slack_length: 0.2723,
                pennation_at_optimum: 0.0,
                max_contraction_velocity: 10.0,
            },
            curves,
            tendon: TendonModel::Compliant,
            activation: None,
        }
    }

    #[test]
    fn the_fallback_curves_stand_in_only_for_missing_ones() {
        let own = CurveSet::Thelen2003(Thelen2003Curves {
            active_shape: 0.5,
            ..Thelen2003Curves::default()
        });
        let fallback = CurveSet::de_groote2016();
        assert_eq!(biceps(Some(own)).hill_type_muscle(fallback).curves, own);
        let unit = biceps(None).hill_type_muscle(fallback);
        assert_eq!(unit.curves, fallback);
        assert_eq!(unit.tendon, TendonModel::Compliant);
        assert_eq!(unit.parameters.optimal_fibre_length, 0.1157);
    }

    #[test]
    fn validation_checks_the_parameters_and_the_curves() {
        let mut p = biceps(None);
        p.parameters.tendon_slack_length = -0.27;
        assert!(matches!(
            p.validate(),
            Err(MuscleError::OutOfRange {
                name: "tendon_slack_length",
                ..
            })
        ));
        let bad_curves = CurveSet::Thelen2003(Thelen2003Curves {
            lengthening_plateau: 0.9,
            ..Thelen2003Curves::default()
        });
        assert!(matches!(
            biceps(Some(bad_curves)).validate(),
            Err(MuscleError::OutOfRange {
                name: "lengthening_plateau",
                ..
            })
        ));
    }
}
