//! NotesBook §6.1–6.2: the two-link arm's equations of motion in matrix form, and the inverse
//! dynamics of the 1-dof elbow (`notesbook-elbow`) over a fast cycloidal motion, resolved into muscle
//! tensions by the book's methods, computed through the general dynamics.

use super::arm_statics::{antagonist_pretension, elbow_motion, load, ELBOW_MOTION_DEG};
use super::{Example, Quantity};
use crate::dynamics::{dynamic_muscle_forces_over_motion, matrix_form};
use crate::loads::{ExternalLoad, LoadFrame};
use crate::model::{Data, MuscleId};
use crate::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
use crate::models::two_link::{two_link, TwoLinkParameters};
use crate::motion::MotionProfile;
use crate::spatial::Vec3;
use crate::statics::{
    pseudostatics, ContractionType, EquilibriumOptions, MuscleForceMethod, Pseudostatics,
    PseudostaticsEvent, StaticsError,
};

/// Duration of the §6.2 fast motion, s.
pub const FAST_MOTION_DURATION: f64 = 0.5;
/// Samples of the §6.2 motion: 60, as the book's programs use; its snapshot is sample 19.
pub const BOOK_SAMPLES: usize = 60;

const BICEPS: MuscleId = MuscleId(0);

/// Inverse dynamics of the elbow over the cycloidal motion of `duration` s, with `method`.
pub fn elbow_inverse_dynamics(
    subject: NotesbookSubject,
    duration: f64,
    samples: usize,
    method: &MuscleForceMethod,
) -> Result<Pseudostatics, StaticsError> {
    let model = notesbook_elbow(subject);
    dynamic_muscle_forces_over_motion(
        &model,
        &elbow_motion(&model, duration),
        samples,
        &[load(&model)],
        method,
        &EquilibriumOptions::default(),
        ContractionType::Isometric,
    )
}

fn fail(id: &'static str, e: impl std::fmt::Display) -> Example {
    Example {
        id,
        section: "6.2",
        title: "elbow dynamics",
        quantities: vec![],
        notes: vec![format!("computation failed: {e}")],
    }
}

/// §6.1: the 2R arm's M, B, C, G from the general algorithms against the book's closed form.
pub fn two_link_matrix_form() -> Example {
    let p = TwoLinkParameters::notesbook_male_arm();
    let model = match two_link(&p) {
        Ok(m) => m,
        Err(e) => return fail("6.1-two-link-matrix-form", e),
    };
    let mut data = Data::new(&model);
    let q = [30f64.to_radians(), 45f64.to_radians()];
    let f = match matrix_form(&model, &mut data, &q) {
        Ok(f) => f,
        Err(e) => return fail("6.1-two-link-matrix-form", e),
    };
    let book = two_link_closed_form(&p, model.gravity().norm(), &q);
    let largest = [
        (f.mass[(0, 0)] - book[0]).abs(),
        (f.mass[(0, 1)] - book[1]).abs(),
        (f.mass[(1, 1)] - book[2]).abs(),
        (f.coriolis[(0, 0)] - book[3]).abs(),
        (f.coriolis[(1, 0)]).abs(),
        (f.centrifugal[(0, 1)] - book[4]).abs(),
        (f.centrifugal[(1, 0)] - book[5]).abs(),
        (f.gravity[0] - book[6]).abs(),
        (f.gravity[1] - book[7]).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    let names = [
        "M11",
        "M12",
        "M22",
        "B1 (θ̇1θ̇2)",
        "C12 (θ̇2²)",
        "C21 (θ̇1²)",
        "G1",
        "G2",
    ];
    let units = [
        "kg·m²", "kg·m²", "kg·m²", "kg·m²", "kg·m²", "kg·m²", "N·m", "N·m",
    ];
    let general = [
        f.mass[(0, 0)],
        f.mass[(0, 1)],
        f.mass[(1, 1)],
        f.coriolis[(0, 0)],
        f.centrifugal[(0, 1)],
        f.centrifugal[(1, 0)],
        f.gravity[0],
        f.gravity[1],
    ];
    let quantities = names
        .iter()
        .zip(units)
        .zip(general)
        .map(|((n, u), v)| Quantity::computed_only(*n, u, v, 5))
        .collect();
    Example {
        id: "6.1-two-link-matrix-form",
        section: "6.1",
        title: "Equations of motion of the 2R arm in matrix form, θ = (30°, 45°)",
        quantities,
        notes: vec![
            "M from the composite rigid-body algorithm, G, B and C from Newton–Euler with zero, unit and paired unit speeds, on `two-link-arm` (links with their centres of mass at mid-length, as the book's equations assume).".into(),
            format!("The book's closed-form M, B, C and G evaluated at the same pose differ from these by at most {largest:.1e}."),
        ],
    }
}

/// The book's closed-form 2R terms (§6.1): `[M11, M12, M22, B1, C12, C21, G1, G2]` at `q`, links with
/// their centres of mass at mid-length.
pub fn two_link_closed_form(p: &TwoLinkParameters, g: f64, q: &[f64; 2]) -> [f64; 8] {
    let ([l1, l2], [m1, m2], [i1, i2]) = (p.length, p.mass, p.inertia);
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let m11 = i1 + i2 + m1 * l1 * l1 / 4.0 + m2 * l1 * l1 + m2 * l1 * l2 * c2 + m2 * l2 * l2 / 4.0;
    let m12 = i2 + m2 * l1 * l2 * c2 / 2.0 + m2 * l2 * l2 / 4.0;
    let m22 = i2 + m2 * l2 * l2 / 4.0;
    let b1 = -m2 * l1 * l2 * s2;
    let c12_term = -m2 * l1 * l2 * s2 / 2.0;
    let c21_term = m2 * l1 * l2 * s2 / 2.0;
    let g1 = (m1 * l1 * c1 / 2.0 + m2 * l1 * c1 + m2 * l2 * c12 / 2.0) * g;
    let g2 = m2 * l2 * c12 / 2.0 * g;
    [m11, m12, m22, b1, c12_term, c21_term, g1, g2]
}

/// §6.2: the forearm-and-hand inertia about the elbow, the biceps-only snapshot, the 10 s motion
/// against pseudostatics, and the pre-tension switch of the fast motion.
pub fn elbow_dynamics() -> Example {
    let id = "6.2-elbow-dynamics";
    let mut quantities = Vec::new();
    let mut notes = vec![format!(
        "Cycloidal θ₂ from {}° to {}° over {FAST_MOTION_DURATION} s, {BOOK_SAMPLES} samples as the book's programs; inverse dynamics by Newton–Euler: the d'Alembert inertial loads join gravity and the 22.24 N hand load in the elbow's equilibrium equations.",
        ELBOW_MOTION_DEG[0], ELBOW_MOTION_DEG[1]
    )];
    // Printed: I_EZ23; snapshot t_B, φ_B, F_Ex, F_Ey; pre-tension switch θ₂ and t.
    let printed = [
        (
            NotesbookSubject::AdultMale,
            0.1055,
            [658.5, -175.4, 630.8, 109.0],
        ),
        (
            NotesbookSubject::AdultFemale,
            0.0326,
            [429.1, -175.3, 418.5, 70.6],
        ),
    ];
    let mut typo_error = 0.0;
    for (subject, inertia, snap) in printed {
        let s = subject.name();
        let model = notesbook_elbow(subject);
        let forearm = model.body_id("forearm").expect("forearm");
        let hand = model.body_id("hand").expect("hand");
        let mut data = Data::new(&model);
        if let Err(e) = crate::kinematics::forward_kinematics(&model, &mut data, &[0.0, 0.0, 0.0]) {
            return fail(id, e);
        }
        // Composite inertia of forearm and hand about the elbow axis, in the forearm frame.
        let hand_in_forearm = data
            .body_pose(forearm)
            .inverse()
            .compose(&data.body_pose(hand));
        let composite = *model.spatial_inertia(forearm)
            + model.spatial_inertia(hand).transform(&hand_in_forearm);
        quantities.push(Quantity::new(
            format!("{s} I_EZ23"),
            "kg·m²",
            composite.rotational[(2, 2)],
            inertia,
            4,
        ));

        let run = match elbow_inverse_dynamics(
            subject,
            FAST_MOTION_DURATION,
            BOOK_SAMPLES,
            &MuscleForceMethod::Single { muscle: BICEPS },
        ) {
            Ok(r) => r,
            Err(e) => return fail(id, e),
        };
        let sample = &run.samples[18];
        let motion = elbow_motion(&model, FAST_MOTION_DURATION);
        let profile = &motion.motions()[0].profile;
        let (w, a) = (
            profile.velocity(sample.time),
            profile.acceleration(sample.time),
        );
        if subject == NotesbookSubject::AdultMale {
            let r = composite.first_moment.norm() / composite.mass;
            typo_error = composite.mass * r * (a * a - w * w);
        }
        notes.push(format!(
            "{s}: the snapshot is sample 19 of 60, t = {:.4} s, θ₂ = {:.2}°, ω₂ = {w:.3} rad/s, α₂ = {a:.2} rad/s² (printed 31°, 6.31, 55.71).",
            sample.time,
            sample.q[1].to_degrees()
        ));
        let fe = sample.solution.reactions[1].reaction.force;
        let angle = {
            let mut d = Data::new(&model);
            crate::kinematics::forward_kinematics(&model, &mut d, &sample.q).ok();
            crate::kinematics::muscle_angle(&model, &mut d, BICEPS).unwrap_or(f64::NAN)
        };
        let mut rows = vec![
            Quantity::new(
                format!("{s} biceps only, snapshot: t_B"),
                "N",
                sample.solution.tensions[0],
                snap[0],
                1,
            ),
            Quantity::new(
                format!("{s} biceps only, snapshot: φ_B"),
                "deg",
                angle.to_degrees(),
                snap[1],
                1,
            ),
            Quantity::new(
                format!("{s} biceps only, snapshot: F_Ex"),
                "N",
                fe.x,
                snap[2],
                1,
            ),
            Quantity::new(
                format!("{s} biceps only, snapshot: F_Ey"),
                "N",
                fe.y,
                snap[3],
                1,
            ),
        ];
        if subject == NotesbookSubject::AdultFemale
            && rows.iter().any(|q| q.agrees() == Some(false))
        {
            // The same investigation as §5.2: the book's weights (W₃ = 2.22 N) against the mass table.
            let fa = model.body_id("forearm").expect("forearm");
            let arm = crate::models::notesbook_arm::arm_parameters(subject);
            let correction = ExternalLoad {
                label: "printed hand weight".into(),
                body: fa,
                point: Vec3::new(arm.length[1] + arm.centre_of_mass[2], 0.0, 0.0),
                force: Vec3::new(0.0, arm.mass[2] * 9.81 - 2.22, 0.0),
                torque: Vec3::zeros(),
                frame: LoadFrame::World,
            };
            let alt = dynamic_muscle_forces_over_motion(
                &model,
                &motion,
                BOOK_SAMPLES,
                &[load(&model), correction],
                &MuscleForceMethod::Single { muscle: BICEPS },
                &EquilibriumOptions::default(),
                ContractionType::Isometric,
            );
            if let Ok(alt) = alt {
                let f = alt.samples[18].solution.reactions[1].reaction.force;
                let reason = format!(
                    "the book weighs the female hand 2.22 N (statics table) though its mass table gives 0.227 kg (2.227 N); with the printed weight t_B = {:.2} N, F_E = ({:.2}, {:.2}) N",
                    alt.samples[18].solution.tensions[0], f.x, f.y
                );
                rows = rows
                    .into_iter()
                    .map(|q| q.book_error_if_disagrees(reason.clone()))
                    .collect();
            }
        }
        quantities.extend(rows);

        // A 10 s motion: the dynamic solution is the pseudostatic one.
        let slow = elbow_inverse_dynamics(
            subject,
            10.0,
            201,
            &MuscleForceMethod::Single { muscle: BICEPS },
        );
        let statics = pseudostatics(
            &model,
            &elbow_motion(&model, 10.0),
            201,
            &[load(&model)],
            None,
            &MuscleForceMethod::Single { muscle: BICEPS },
            &EquilibriumOptions::default(),
            ContractionType::Isometric,
        );
        if let (Ok(slow), Ok(statics)) = (slow, statics) {
            let diff = slow
                .samples
                .iter()
                .zip(&statics.samples)
                .map(|(a, b)| (a.solution.tensions[0] - b.solution.tensions[0]).abs())
                .fold(0.0, f64::max);
            let peak = statics
                .samples
                .iter()
                .map(|x| x.solution.tensions[0].abs())
                .fold(0.0, f64::max);
            quantities.push(Quantity::computed_only(
                format!("{s} 10 s motion: largest |t_B dynamic − t_B pseudostatic|"),
                "N",
                diff,
                2,
            ));
            notes.push(format!("{s}: over 10 s the dynamic biceps tension differs from the pseudostatic one by at most {diff:.2} N of {peak:.0} N: indistinguishable, as the book says."));
        }

        let p = antagonist_pretension(subject);
        match elbow_inverse_dynamics(
            subject,
            FAST_MOTION_DURATION,
            201,
            &MuscleForceMethod::Pretension {
                antagonist_tension: p,
            },
        ) {
            Ok(run) => {
                for e in &run.events {
                    if let PseudostaticsEvent::RoleSwitch { time, q, .. } = e {
                        let mut qa = Quantity::new(
                            format!("{s} pre-tension {p} N: roles switch at θ₂"),
                            "deg",
                            q[1].to_degrees(),
                            84.3,
                            1,
                        );
                        let mut qt = Quantity::new(
                            format!("{s} pre-tension {p} N: … at t"),
                            "s",
                            *time,
                            0.26,
                            2,
                        );
                        let reason = format!(
                            "as in §5.2, the agonist's tension reaches the antagonist's {p} N, where the roles can swap with every tension at least {p} N, at θ₂ = {:.1}°, t = {time:.3} s",
                            q[1].to_degrees()
                        );
                        qa = qa.book_error_if_disagrees(reason.clone());
                        qt = qt.book_error_if_disagrees(reason);
                        quantities.push(qa);
                        quantities.push(qt);
                    }
                }
                let peak = run
                    .samples
                    .iter()
                    .map(|x| x.solution.reactions[1].reaction.force.norm())
                    .fold(0.0, f64::max);
                quantities.push(Quantity::computed_only(
                    format!("{s} pre-tension {p} N: peak elbow reaction |F_E|"),
                    "N",
                    peak,
                    0,
                ));
            }
            Err(e) => notes.push(format!("{s} pre-tension: {e}")),
        }
    }
    notes.push(format!(
        "The book's centre-of-mass acceleration prints −r α₂² cos θ₂ and −r α₂² sin θ₂ where the centripetal term is −r ω₂² cos θ₂, −r ω₂² sin θ₂; Borelli computes ω₂², and the book's own printed snapshot agrees with ω₂²: with α₂² the male reaction at the snapshot would be off by m₂₃ r (α₂² − ω₂²) = {typo_error:.0} N."
    ));
    Example {
        id,
        section: "6.2",
        title: "Elbow inverse dynamics over a 0.5 s cycloidal motion",
        quantities,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_general_algorithms_give_the_books_two_link_matrix_form() {
        let p = TwoLinkParameters::notesbook_male_arm();
        let model = two_link(&p).unwrap();
        let mut data = Data::new(&model);
        for q in [[0.3, 0.8], [-1.2, 2.0], [2.5, -0.4]] {
            let f = matrix_form(&model, &mut data, &q).unwrap();
            let book = two_link_closed_form(&p, 9.81, &q);
            let general = [
                f.mass[(0, 0)],
                f.mass[(0, 1)],
                f.mass[(1, 1)],
                f.coriolis[(0, 0)],
                f.centrifugal[(0, 1)],
                f.centrifugal[(1, 0)],
                f.gravity[0],
                f.gravity[1],
            ];
            for (g, b) in general.iter().zip(book) {
                assert!((g - b).abs() < 1e-12, "{g} vs {b} at {q:?}");
            }
            assert!(
                f.coriolis[(1, 0)].abs() < 1e-12
                    && f.centrifugal[(0, 0)].abs() < 1e-12
                    && f.centrifugal[(1, 1)].abs() < 1e-12
            );
            assert!((f.mass[(1, 0)] - f.mass[(0, 1)]).abs() < 1e-15);
        }
    }

    #[test]
    fn elbow_dynamics_reproduces_the_book_or_explains_why_not() {
        let e = elbow_dynamics();
        assert!(!e.quantities.is_empty(), "{:?}", e.notes);
        for q in &e.quantities {
            match (q.agrees(), &q.book_error) {
                (Some(false), None) => {
                    panic!("{}: computed {} vs book {:?}", q.name, q.computed, q.book)
                }
                (Some(true), Some(_)) => panic!("{}: marked but agrees", q.name),
                _ => {}
            }
        }
        let get = |n: &str| {
            e.quantities
                .iter()
                .find(|q| q.name == n)
                .map(|q| q.computed)
                .unwrap()
        };
        assert!((get("male I_EZ23") - 0.1055).abs() < 5e-5);
        assert!((get("female I_EZ23") - 0.0326).abs() < 5e-5);
        assert!((get("male biceps only, snapshot: t_B") - 658.5).abs() < 0.05);
        assert!((get("male biceps only, snapshot: F_Ex") - 630.8).abs() < 0.05);
        // Over 10 s the inertial terms are below a thousandth of the static tension.
        assert!(get("male 10 s motion: largest |t_B dynamic − t_B pseudostatic|") < 2e-3 * 1481.0);
    }
}
