//! The NotesBook's planar 3R human arm (§4.2): shoulder, elbow and wrist pitch joints about +Z, with
//! straight-line biceps and triceps from the shoulder to the forearm; and the 1-dof elbow of §5.2 and
//! §6.2, the same arm with shoulder and wrist locked at 0.
//!
//! Segment data are the NotesBook's own where it prints them (its Appendix D, quoted in §4.2.1, §5.1
//! examples 3 and 5, §5.2 and §6.2): lengths, masses, centres of mass of forearm and hand, and their
//! inertias. Where it does not print a value the gap is filled from Winter (2009, *Biomechanics and
//! Motor Control of Human Movement*, Table 4.1), whose radii of gyration reproduce the book's forearm
//! and hand inertias: upper-arm centre of mass 0.436 L₁ from the shoulder (female; the male value
//! 13.7 cm is printed) and upper-arm radius of gyration 0.322 L₁ about the centre of mass.

use crate::model::{
    BodySpec, CoordinateSpec, JointKind, JointSpec, Model, ModelBuilder, MuscleCapacity,
    MuscleSpec, PointKind, PointSpec,
};
use crate::muscle::{
    ActivationDynamics, CurveSet, MusclePhysiology, MuscleTendonParameters, TendonModel,
};
use crate::spatial::{Mat3, Transform, Vec3};

/// The NotesBook's two subjects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NotesbookSubject {
    /// The adult male of the NotesBook's Appendix D.
    AdultMale,
    /// The (petite) adult female of the NotesBook's Appendix D.
    AdultFemale,
}

impl NotesbookSubject {
    /// Both subjects, male first.
    pub const ALL: [NotesbookSubject; 2] =
        [NotesbookSubject::AdultMale, NotesbookSubject::AdultFemale];

    /// `male` or `female`.
    pub fn name(self) -> &'static str {
        match self {
            NotesbookSubject::AdultMale => "male",
            NotesbookSubject::AdultFemale => "female",
        }
    }
}

/// Segment data of one NotesBook arm (m, kg, kg·m²); index 0 upper arm, 1 forearm, 2 hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmParameters {
    /// Segment lengths L₁, L₂, L₃ (§4.2.1 table).
    pub length: [f64; 3],
    /// Segment masses (§5.1 example 5 for the male; §6.2 for the female forearm and hand; the female
    /// upper arm from the 58.3 % / 31.6 % / 10.1 % arm mass split of §5.1 example 5).
    pub mass: [f64; 3],
    /// Centre-of-mass distance from the proximal joint (§5.1 example 3, §5.2 table).
    pub centre_of_mass: [f64; 3],
    /// Moment of inertia about the centre of mass, about Z (§6.2 table; upper arm from Winter).
    pub inertia: [f64; 3],
    /// Biceps insertion distance from the elbow along the forearm, r_B = 0.2 L₂ (§4.2.1, FPK.m).
    pub biceps_insertion: f64,
    /// Triceps insertion distance behind the elbow, r_T = 0.1 L₂ (§4.2.1, FPK.m).
    pub triceps_insertion: f64,
}

/// Winter (2009) Table 4.1: upper-arm centre of mass from the proximal end, fraction of length.
const WINTER_UPPER_ARM_COM: f64 = 0.436;
/// Winter (2009) Table 4.1: upper-arm radius of gyration about the centre of mass, fraction of length.
const WINTER_UPPER_ARM_GYRATION: f64 = 0.322;

/// The NotesBook's arm data for a subject.
pub fn arm_parameters(subject: NotesbookSubject) -> ArmParameters {
    let (length, mass, centre_of_mass, forearm_hand_inertia) = match subject {
        NotesbookSubject::AdultMale => (
            [0.315, 0.287, 0.105],
            [2.947, 1.696, 0.589],
            [0.137, 0.123, 0.049],
            [0.0128, 0.0005],
        ),
        NotesbookSubject::AdultFemale => {
            // §5.1 example 5: the female arm's mass splits 58.3 % / 31.6 % / 10.1 %; §6.2 prints forearm and hand.
            let forearm_hand = 0.712 + 0.227;
            let upper = forearm_hand * 0.583 / (0.316 + 0.101);
            let l1 = 0.272;
            (
                [l1, 0.252, 0.091],
                [upper, 0.712, 0.227],
                [WINTER_UPPER_ARM_COM * l1, 0.109, 0.043],
                [0.0042, 0.0002],
            )
        }
    };
    let k1 = WINTER_UPPER_ARM_GYRATION * length[0];
    ArmParameters {
        length,
        mass,
        centre_of_mass,
        inertia: [
            mass[0] * k1 * k1,
            forearm_hand_inertia[0],
            forearm_hand_inertia[1],
        ],
        biceps_insertion: 0.2 * length[1],
        triceps_insertion: 0.1 * length[1],
    }
}

/// Biceps capacity along its line, N: the book prints none, so the long and short heads' maximum
/// isometric forces of Holzbaur, Murray & Delp (2005, *Ann Biomed Eng* 33:829, Table 2, as in
/// OpenSim's arm26 model), 624.3 N and 435.56 N, both unpennated, are summed.
pub const BICEPS_MAX_FORCE: f64 = 624.3 + 435.56;

/// Hill-type parameters of the NotesBook biceps (its straight line from the shoulder point S to
/// r_B on the forearm): F₀ = [`BICEPS_MAX_FORCE`], unpennated, v_max = 10 l_M0/s, and the optimal
/// fibre length and tendon slack length of Holzbaur et al.'s (2005) long head (0.1157 m and
/// 0.2723 m, as in OpenSim's arm26 model) scaled together so that their sum equals this model's
/// biceps length at 90° elbow flexion, `√(L₁² + r_B²)` (the book's straight path is shorter than the
/// wrapped path of arm26; scaling both lengths by the path length is how OpenSim scales muscles).
pub fn biceps_parameters(subject: NotesbookSubject) -> MuscleTendonParameters {
    let p = arm_parameters(subject);
    let (optimal, slack) = (0.1157, 0.2723);
    let scale = p.length[0].hypot(p.biceps_insertion) / (optimal + slack);
    MuscleTendonParameters {
        max_isometric_force: BICEPS_MAX_FORCE,
        optimal_fibre_length: optimal * scale,
        tendon_slack_length: slack * scale,
        pennation_at_optimum: 0.0,
        max_contraction_velocity: 10.0,
    }
}

/// Hill-type parameters of the NotesBook triceps (its straight line from the shoulder point S to
/// r_T behind the elbow): F₀ the three heads' maximum isometric forces of Holzbaur, Murray & Delp
/// (2005, *Ann Biomed Eng* 33:829, Table 2, as in OpenSim's arm26 model) summed, 798.52 + 2 × 624.3
/// N, v_max = 10 l_M0/s, and the long head's pennation at optimum (12°), optimal fibre length and
/// tendon slack length (0.134 m and 0.143 m), the lengths scaled together, as
/// [`biceps_parameters`] does, so that their sum equals this model's triceps length at 90° elbow
/// flexion, `√(L₁² + r_T²)`. At optimal length the tendon carries F₀ cos 12° = 2002 N, within
/// 0.6 % of [`triceps_max_force`], which projects each head on its own pennation.
pub fn triceps_parameters(subject: NotesbookSubject) -> MuscleTendonParameters {
    let p = arm_parameters(subject);
    let (optimal, slack) = (0.134, 0.143);
    let scale = p.length[0].hypot(p.triceps_insertion) / (optimal + slack);
    MuscleTendonParameters {
        max_isometric_force: 798.52 + 2.0 * 624.3,
        optimal_fibre_length: optimal * scale,
        tendon_slack_length: slack * scale,
        pennation_at_optimum: 12f64.to_radians(),
        max_contraction_velocity: 10.0,
    }
}

/// The physiology the NotesBook arm and elbow attach to a muscle with these parameters: Thelen's
/// (2003) curves with the paper's parameters, a rigid tendon (the book's muscles are lines of
/// force, and a rigid tendon keeps a simulation free of the stiff fibre-length state), and Thelen
/// 2003 activation with OpenSim's time constants (τ_act 15 ms, τ_deact 50 ms).
pub fn notesbook_physiology(parameters: MuscleTendonParameters) -> MusclePhysiology {
    MusclePhysiology {
        parameters,
        curves: Some(CurveSet::thelen2003()),
        tendon: TendonModel::Rigid,
        activation: Some(ActivationDynamics::thelen_2003_default()),
    }
}

/// Triceps capacity along its line, N: the long, lateral and medial heads of Holzbaur et al. (2005),
/// 798.52, 624.3 and 624.3 N at pennation 12°, 9° and 9°, each projected on the tendon
/// (`F_t = F_f cos α`, NotesBook §3.2) and summed.
pub fn triceps_max_force() -> f64 {
    798.52 * 12f64.to_radians().cos() + 2.0 * 624.3 * 9f64.to_radians().cos()
}

/// The NotesBook's joint limits for the planar arm (§4.2.1, from its Appendix B), rad:
/// shoulder −140…90°, elbow 0…145°, wrist −70…90°.
pub const ARM_RANGES_DEG: [[f64; 2]; 3] = [[-140.0, 90.0], [0.0, 145.0], [-70.0, 90.0]];

/// Coordinate names of the arm, proximal to distal.
pub const ARM_COORDINATES: [&str; 3] = ["shoulder_flexion", "elbow_flexion", "wrist_flexion"];

/// The planar 3R arm, named `notesbook-arm (male)` or `notesbook-arm (female)`: segments `upper_arm`, `forearm`, `hand`, each with its frame at
/// the proximal joint and its +X along the segment; coordinates `shoulder_flexion` (θ₁, absolute),
/// `elbow_flexion` (θ₂) and `wrist_flexion` (θ₃, relative); points `hand_tip`, joint centres and the
/// muscle attachments; muscles `biceps` and `triceps` from the shoulder point S, each with its
/// physiology ([`biceps_parameters`], [`triceps_parameters`], [`notesbook_physiology`]).
pub fn notesbook_arm(subject: NotesbookSubject) -> Model {
    build(subject, false)
}

/// The 1-dof elbow (`notesbook-elbow (male)` or `(female)`, §5.2, §6.2): the same arm with shoulder and wrist locked at 0.
pub fn notesbook_elbow(subject: NotesbookSubject) -> Model {
    build(subject, true)
}

fn build(subject: NotesbookSubject, elbow_only: bool) -> Model {
    let p = arm_parameters(subject);
    let name = if elbow_only {
        "notesbook-elbow"
    } else {
        "notesbook-arm"
    };
    let mut b = ModelBuilder::new(format!("{name} ({})", subject.name()));
    let segments = ["upper_arm", "forearm", "hand"];
    let parents = ["ground", "upper_arm", "forearm"];
    let joints = ["shoulder", "elbow", "wrist"];
    for i in 0..3 {
        let izz = p.inertia[i];
        // The longitudinal moment is not used by planar analyses; a slender-segment value keeps the tensor valid.
        b.add_body(BodySpec {
            name: segments[i].into(),
            mass: p.mass[i],
            centre_of_mass: Vec3::new(p.centre_of_mass[i], 0.0, 0.0),
            inertia: Mat3::from_diagonal(&Vec3::new(0.2 * izz, izz, izz)),
        });
        let offset = if i == 0 { 0.0 } else { p.length[i - 1] };
        let range = ARM_RANGES_DEG[i].map(f64::to_radians);
        let mut coordinate = CoordinateSpec::new(ARM_COORDINATES[i], range);
        if elbow_only && i != 1 {
            coordinate = coordinate.locked();
        }
        if elbow_only && i == 1 {
            coordinate = coordinate.with_default(10f64.to_radians());
        }
        b.add_joint(
            JointSpec::new(
                joints[i],
                JointKind::Revolute { axis: Vec3::z() },
                parents[i],
                segments[i],
            )
            .at(Transform::from_translation(Vec3::new(offset, 0.0, 0.0)))
            .with_coordinates(vec![coordinate]),
        );
    }
    let point = |name: &str, body: &str, x: f64, kind: PointKind| PointSpec {
        name: name.into(),
        body: body.into(),
        location: Vec3::new(x, 0.0, 0.0),
        kind,
    };
    b.add_point(point("shoulder_centre", "ground", 0.0, PointKind::Landmark));
    b.add_point(point("elbow_centre", "forearm", 0.0, PointKind::Landmark));
    b.add_point(point("wrist_centre", "hand", 0.0, PointKind::Landmark));
    b.add_point(point("hand_tip", "hand", p.length[2], PointKind::Landmark));
    b.add_point(point(
        "biceps_origin",
        "ground",
        0.0,
        PointKind::MuscleAttachment,
    ));
    b.add_point(point(
        "biceps_insertion",
        "forearm",
        p.biceps_insertion,
        PointKind::MuscleAttachment,
    ));
    b.add_point(point(
        "triceps_origin",
        "ground",
        0.0,
        PointKind::MuscleAttachment,
    ));
    b.add_point(point(
        "triceps_insertion",
        "forearm",
        -p.triceps_insertion,
        PointKind::MuscleAttachment,
    ));
    for (name, force, parameters) in [
        ("biceps", BICEPS_MAX_FORCE, biceps_parameters(subject)),
        ("triceps", triceps_max_force(), triceps_parameters(subject)),
    ] {
        let path = vec![format!("{name}_origin"), format!("{name}_insertion")];
        b.add_muscle(
            MuscleSpec::new(name, path)
                .with_capacity(MuscleCapacity {
                    pcsa: None,
                    max_isometric_force: Some(force),
                    pennation_angle: 0.0,
                })
                .with_physiology(notesbook_physiology(parameters)),
        );
    }
    // Built from constants checked by the tests below: a failure here is a programming error.
    b.build().expect("the NotesBook arm is a valid model")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn male_segment_weights_are_the_books() {
        let p = arm_parameters(NotesbookSubject::AdultMale);
        // §5.1 example 3 prints the weights 28.91, 16.64 and 5.78 N.
        for (m, w) in p.mass.iter().zip([28.91, 16.64, 5.78]) {
            assert_relative_eq!(m * 9.81, w, epsilon = 0.005);
        }
    }

    #[test]
    fn female_arm_mass_split_is_the_books() {
        let p = arm_parameters(NotesbookSubject::AdultFemale);
        let total: f64 = p.mass.iter().sum();
        for (m, share) in p.mass.iter().zip([0.583, 0.316, 0.101]) {
            assert_relative_eq!(m / total, share, epsilon = 0.0015);
        }
    }

    #[test]
    fn male_upper_arm_inertia_uses_winters_radius_of_gyration() {
        // Winter's forearm radius of gyration 0.303 L reproduces the book's 0.0128 kg·m².
        let p = arm_parameters(NotesbookSubject::AdultMale);
        assert_relative_eq!(
            p.mass[1] * (0.303 * p.length[1]).powi(2),
            p.inertia[1],
            epsilon = 5e-5
        );
        assert_relative_eq!(
            p.inertia[0],
            2.947 * (0.322 * 0.315f64).powi(2),
            epsilon = 1e-12
        );
    }

    #[test]
    fn muscle_lengths_at_90_degrees_are_optimal_fibre_plus_tendon_slack() {
        use crate::kinematics::{forward_kinematics, muscle_length};
        for s in NotesbookSubject::ALL {
            let model = notesbook_elbow(s);
            let mut data = crate::model::Data::new(&model);
            forward_kinematics(&model, &mut data, &[0.0, 90f64.to_radians(), 0.0]).unwrap();
            for (name, p) in [
                ("biceps", biceps_parameters(s)),
                ("triceps", triceps_parameters(s)),
            ] {
                let length = muscle_length(&model, &mut data, model.muscle_id(name).unwrap());
                assert_relative_eq!(
                    length,
                    p.optimal_fibre_length + p.tendon_slack_length,
                    epsilon = 1e-12
                );
            }
        }
        let t = triceps_parameters(NotesbookSubject::AdultMale);
        assert_relative_eq!(
            t.max_isometric_force * t.pennation_at_optimum.cos(),
            triceps_max_force(),
            max_relative = 0.006
        );
    }

    #[test]
    fn the_muscles_carry_their_subjects_physiology() {
        for s in NotesbookSubject::ALL {
            for model in [notesbook_arm(s), notesbook_elbow(s)] {
                for (name, parameters) in [
                    ("biceps", biceps_parameters(s)),
                    ("triceps", triceps_parameters(s)),
                ] {
                    let muscle = model.muscle(model.muscle_id(name).unwrap());
                    let p = muscle
                        .physiology
                        .expect("a NotesBook muscle has its physiology");
                    assert_eq!(p.parameters, parameters);
                    assert_eq!(p.curves, Some(CurveSet::thelen2003()));
                    assert_eq!(p.tendon, TendonModel::Rigid);
                    assert_eq!(
                        p.activation,
                        Some(ActivationDynamics::thelen_2003_default())
                    );
                }
            }
        }
        // The male biceps: F₀ = 624.3 + 435.56 N, l_M0 + l_s = √(0.315² + 0.0574²) m.
        let p = notesbook_elbow(NotesbookSubject::AdultMale).muscles()[0]
            .physiology
            .unwrap();
        assert_relative_eq!(p.parameters.max_isometric_force, 1059.86, epsilon = 1e-9);
        assert_relative_eq!(
            p.parameters.optimal_fibre_length + p.parameters.tendon_slack_length,
            0.315f64.hypot(0.2 * 0.287),
            epsilon = 1e-12
        );
    }

    #[test]
    fn both_models_build_with_the_named_parts() {
        for s in NotesbookSubject::ALL {
            let arm = notesbook_arm(s);
            assert_eq!(arm.nv(), 3);
            assert!(arm.is_planar());
            for c in ARM_COORDINATES {
                assert!(arm.coordinate_id(c).is_some());
            }
            assert!(arm.point_id("hand_tip").is_some());
            assert!(arm.muscle_id("biceps").is_some() && arm.muscle_id("triceps").is_some());
            let elbow = notesbook_elbow(s);
            let locked: Vec<bool> = elbow.coordinates().iter().map(|c| c.locked).collect();
            assert_eq!(locked, vec![true, false, true]);
        }
    }
}
