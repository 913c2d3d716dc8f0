//! NotesBook §5.2: pseudostatics of the 1-dof elbow (`notesbook-elbow`: shoulder and wrist locked at
//! 0, a 22.24 N (5 lb) load at the hand tip), solved through the general equilibrium equations with
//! the book's muscle-force methods, male and female.

use super::{Example, Quantity};
use crate::kinematics::{forward_kinematics, muscle_angle};
use crate::loads::{ExternalLoad, LoadFrame};
use crate::model::{Data, Model, MuscleId};
use crate::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
use crate::motion::{JointTrajectory, ProfileKind};
use crate::spatial::Vec3;
use crate::statics::{
    equilibrium, pseudostatics, solve_muscle_forces, ContractionType, EquilibriumOptions,
    MuscleForceMethod, MuscleForceSolution, Pseudostatics, PseudostaticsEvent, StaticsError,
};

/// The end load of §5.2, N (5 lb, downward at the hand tip).
pub const END_LOAD: f64 = 22.24;
/// The §5.2 motion: elbow from 10° to 145° (avoiding the singularity at 0) over 10 s, cycloidal.
pub const ELBOW_MOTION_DEG: [f64; 2] = [10.0, 145.0];
/// Duration of the §5.2 motion, s.
pub const ELBOW_MOTION_DURATION: f64 = 10.0;
/// The antagonist pre-tensions of §5.2, N: 80 (male) and 60 (female).
pub fn antagonist_pretension(subject: NotesbookSubject) -> f64 {
    match subject {
        NotesbookSubject::AdultMale => 80.0,
        NotesbookSubject::AdultFemale => 60.0,
    }
}

const BICEPS: MuscleId = MuscleId(0);
const TRICEPS: MuscleId = MuscleId(1);

/// The 22.24 N end load, down at the hand tip of `model`.
pub(crate) fn load(model: &Model) -> ExternalLoad {
    ExternalLoad::at_point(model, "hand_tip", Vec3::new(0.0, -END_LOAD, 0.0))
        .expect("the elbow model has hand_tip")
}

/// Solves the elbow at `elbow_deg` with `method`; returns the solution and the muscle angles (rad).
fn snapshot(
    model: &Model,
    elbow_deg: f64,
    method: &MuscleForceMethod,
    loads: &[ExternalLoad],
    gravity: bool,
) -> Result<(MuscleForceSolution, [f64; 2]), StaticsError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &[0.0, elbow_deg.to_radians(), 0.0])?;
    let eq = equilibrium(
        model,
        &data,
        loads,
        &EquilibriumOptions {
            gravity,
            joints: None,
        },
    )?;
    let angles = [BICEPS, TRICEPS].map(|m| muscle_angle(model, &mut data, m).unwrap_or(f64::NAN));
    Ok((
        solve_muscle_forces(model, &eq, method, ContractionType::Isometric)?,
        angles,
    ))
}

/// The book's cycloidal elbow motion on `model`, from 10° to 145° over `duration` s (10 s in §5.2,
/// 0.5 s in §6.2).
pub fn elbow_motion(model: &Model, duration: f64) -> JointTrajectory {
    let [a, b] = ELBOW_MOTION_DEG.map(f64::to_radians);
    let profile = ProfileKind::Cycloidal
        .build(a, b, duration)
        .expect("a valid cycloid");
    JointTrajectory::new(model, vec![("elbow_flexion".into(), profile)])
        .expect("the elbow model has elbow_flexion")
}

/// Pseudostatics of the §5.2 motion with `method`, sampled `samples` times.
pub fn elbow_pseudostatics(
    subject: NotesbookSubject,
    method: &MuscleForceMethod,
    samples: usize,
) -> Result<Pseudostatics, StaticsError> {
    let model = notesbook_elbow(subject);
    pseudostatics(
        &model,
        &elbow_motion(&model, ELBOW_MOTION_DURATION),
        samples,
        &[load(&model)],
        None,
        method,
        &EquilibriumOptions::default(),
        ContractionType::Isometric,
    )
}

fn fail(e: StaticsError) -> Example {
    Example {
        id: "5.2-elbow",
        section: "5.2",
        title: "elbow pseudostatics",
        quantities: vec![],
        notes: vec![format!("computation failed: {e}")],
    }
}

/// §5.2 snapshots: biceps only at θ₂ = 30°, triceps only at 100°, and the pseudoinverse at 30°.
pub fn elbow_snapshots() -> Example {
    let mut quantities = Vec::new();
    let mut notes = vec![
        "Equilibrium of the forearm and hand about the elbow (Fx, Fy, Mz), unknowns the muscle tensions and \
         the elbow reaction F_E (force on the forearm from the upper arm, ground axes); gravity 9.81 m/s² on \
         the model's segment masses and 22.24 N down at the hand tip."
            .to_string(),
    ];
    // Printed: (subject, biceps-only t_B, φ_B, F_E; triceps-only t_T, φ_T, F_E; pinv t_B, t_T, φ_T, F_E).
    let printed = [
        (
            NotesbookSubject::AdultMale,
            [445.3, -175.5, 443.9, 79.6],
            [79.6, 175.0, 79.3, 37.7],
            [289.1, -248.0, 177.2, 40.5, 79.6],
        ),
        (
            NotesbookSubject::AdultFemale,
            [361.8, -175.4, 360.7, 60.2],
            [64.6, 174.9, 64.3, 25.7],
            [329.5, -283.0, 177.1, 45.9, 85.1],
        ),
    ];
    for (subject, bic, tri, pinv) in printed {
        let model = notesbook_elbow(subject);
        let loads = [load(&model)];
        let s = subject.name();
        let single = |m| MuscleForceMethod::Single { muscle: m };
        let (b, ang30) = match snapshot(&model, 30.0, &single(BICEPS), &loads, true) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        let fe = b.reactions[1].reaction.force;
        let mut tb = Quantity::new(
            format!("{s} biceps only, θ₂ = 30°: t_B"),
            "N",
            b.tensions[0],
            bic[0],
            1,
        );
        if subject == NotesbookSubject::AdultFemale && tb.agrees() == Some(false) {
            // Investigate: the statics table's weights (W₂ = 6.98 N, W₃ = 2.22 N) against m·g of the mass table.
            let arm = crate::models::notesbook_arm::arm_parameters(subject);
            let fa = model.body_id("forearm").expect("forearm");
            let hand_cg = arm.length[1] + arm.centre_of_mass[2];
            let printed_weights =
                [(6.98, arm.centre_of_mass[1]), (2.22, hand_cg)].map(|(w, x)| ExternalLoad {
                    label: "printed weight".into(),
                    body: fa,
                    point: Vec3::new(x, 0.0, 0.0),
                    force: Vec3::new(0.0, -w, 0.0),
                    torque: Vec3::zeros(),
                    frame: LoadFrame::World,
                });
            let all = [
                loads[0].clone(),
                printed_weights[0].clone(),
                printed_weights[1].clone(),
            ];
            if let Ok((alt, _)) = snapshot(&model, 30.0, &single(BICEPS), &all, false) {
                tb = tb.book_error(format!(
                    "the book's statics table weighs the female hand W₃ = 2.22 N, but its mass table's 0.227 kg weighs \
                     2.227 N; with the printed weights t_B = {:.2} N",
                    alt.tensions[0]
                ));
            }
        }
        quantities.push(tb);
        quantities.push(Quantity::new(
            format!("{s} biceps only, θ₂ = 30°: φ_B"),
            "deg",
            ang30[0].to_degrees(),
            bic[1],
            1,
        ));
        quantities.push(Quantity::new(
            format!("{s} biceps only, θ₂ = 30°: F_Ex"),
            "N",
            fe.x,
            bic[2],
            1,
        ));
        quantities.push(Quantity::new(
            format!("{s} biceps only, θ₂ = 30°: F_Ey"),
            "N",
            fe.y,
            bic[3],
            1,
        ));

        let (t, ang100) = match snapshot(&model, 100.0, &single(TRICEPS), &loads, true) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        let fe = t.reactions[1].reaction.force;
        quantities.push(Quantity::new(
            format!("{s} triceps only, θ₂ = 100°: t_T"),
            "N",
            t.tensions[1],
            tri[0],
            1,
        ));
        quantities.push(Quantity::new(
            format!("{s} triceps only, θ₂ = 100°: φ_T"),
            "deg",
            ang100[1].to_degrees(),
            tri[1],
            1,
        ));
        quantities.push(Quantity::new(
            format!("{s} triceps only, θ₂ = 100°: F_Ex"),
            "N",
            fe.x,
            tri[2],
            1,
        ));
        quantities.push(Quantity::new(
            format!("{s} triceps only, θ₂ = 100°: F_Ey"),
            "N",
            fe.y,
            tri[3],
            1,
        ));

        let (p, _) = match snapshot(
            &model,
            30.0,
            &MuscleForceMethod::Pseudoinverse,
            &loads,
            true,
        ) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        let fe = p.reactions[1].reaction.force;
        let mut rows = vec![
            Quantity::new(
                format!("{s} pinv, θ₂ = 30°: t_B"),
                "N",
                p.tensions[0],
                pinv[0],
                1,
            ),
            Quantity::new(
                format!("{s} pinv, θ₂ = 30°: t_T"),
                "N",
                p.tensions[1],
                pinv[1],
                1,
            ),
            Quantity::new(
                format!("{s} pinv, θ₂ = 30°: φ_T"),
                "deg",
                ang30[1].to_degrees(),
                pinv[2],
                1,
            ),
            Quantity::new(format!("{s} pinv, θ₂ = 30°: F_Ex"), "N", fe.x, pinv[3], 1),
            Quantity::new(format!("{s} pinv, θ₂ = 30°: F_Ey"), "N", fe.y, pinv[4], 1),
        ];
        if subject == NotesbookSubject::AdultFemale {
            // The y force balance F_Ey = W₂₃ + W_L − t_B sin φ_B − t_T sin φ_T, with the book's printed
            // tensions and reaction, tells what weight the book's computation carried.
            let implied = pinv[4] + pinv[0] * ang30[0].sin() + pinv[1] * ang30[1].sin();
            let female = model.bodies().iter().map(|b| b.mass).sum::<f64>() * 9.81
                - model
                    .body(model.body_id("upper_arm").expect("upper arm"))
                    .mass
                    * 9.81
                + END_LOAD;
            let reason = format!(
                "not reproducible with the female data: the printed tensions and F_Ey balance the vertical forces only \
                 with W₂₃ + W_L = {implied:.1} N, the male value (22.42 + 22.24 N), not the female {female:.1} N"
            );
            rows = rows
                .into_iter()
                .map(|q| q.book_error_if_disagrees(reason.clone()))
                .collect();
        }
        quantities.extend(rows);
        if p.tensions[1] < 0.0 {
            notes.push(format!("{s} pinv: the triceps would push ({:.1} N), physically impossible: the pseudoinverse ignores that muscles only pull.", p.tensions[1]));
        }
    }
    Example {
        id: "5.2-elbow-snapshots",
        section: "5.2",
        title: "Elbow pseudostatics snapshots: biceps only, triceps only, pseudoinverse",
        quantities,
        notes,
    }
}

/// §5.2 over the motion: where the biceps-only solution turns impossible (θ₂ = 90°, t ≈ 5.5 s) and
/// where the pre-tension method swaps agonist and antagonist.
pub fn elbow_motion_events() -> Example {
    let mut quantities = Vec::new();
    let mut notes = vec![format!(
        "Cycloidal θ₂ from {}° to {}° over {} s; events located between 201 samples by bisection in time.",
        ELBOW_MOTION_DEG[0], ELBOW_MOTION_DEG[1], ELBOW_MOTION_DURATION
    )];
    for subject in NotesbookSubject::ALL {
        let s = subject.name();
        let run = match elbow_pseudostatics(
            subject,
            &MuscleForceMethod::Single { muscle: BICEPS },
            201,
        ) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        if let Some(PseudostaticsEvent::NegativeTension { start_time, start_q, .. }) =
            run.events.iter().find(|e| matches!(e, PseudostaticsEvent::NegativeTension { muscle, .. } if *muscle == BICEPS))
        {
            quantities.push(Quantity::new(format!("{s} biceps only: tension turns negative at θ₂"), "deg", start_q[1].to_degrees(), 90.0, 0));
            quantities.push(Quantity::new(format!("{s} biceps only: … at t"), "s", *start_time, 5.5, 1));
        }
        let p = antagonist_pretension(subject);
        let run = match elbow_pseudostatics(
            subject,
            &MuscleForceMethod::Pretension {
                antagonist_tension: p,
            },
            201,
        ) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        for e in &run.events {
            if let PseudostaticsEvent::RoleSwitch { time, q, .. } = e {
                let angle = q[1].to_degrees();
                let mut qa = Quantity::new(
                    format!("{s} pre-tension {p} N: roles switch at θ₂"),
                    "deg",
                    angle,
                    83.4,
                    1,
                );
                let mut qt =
                    Quantity::new(format!("{s} pre-tension {p} N: … at t"), "s", *time, 5.3, 1);
                let on_cycloid = elbow_motion(&notesbook_elbow(subject), ELBOW_MOTION_DURATION);
                let mut qq = vec![0.0; 3];
                let (mut v, mut a) = (vec![0.0; 3], vec![0.0; 3]);
                // When the book's own cycloid reaches 83.4°.
                let (mut lo, mut hi) = (0.0, ELBOW_MOTION_DURATION / 2.0 + 0.5);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    on_cycloid.evaluate(mid, &mut qq, &mut v, &mut a).ok();
                    if qq[1].to_degrees() < 83.4 {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let reason = format!(
                    "the agonist's tension falls to the antagonist's {p} N, where the roles can swap with every tension \
                     at least {p} N, at θ₂ = {angle:.1}° (t = {time:.2} s); the book's cycloid reaches its 83.4° at \
                     t = {lo:.2} s, so its 83.4° and 5.3 s agree with each other but not with that switch"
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
        let slack = run
            .samples
            .iter()
            .all(|x| x.solution.tensions.iter().all(|&t| t >= p - 1e-6));
        notes.push(format!("{s}: with {p} N pre-tension every tension stays at or above {p} N over the motion: {slack}."));
    }
    notes.push("Biceps only, the tension turns negative where gravity's torque changes sign, θ₂ = 90°: the biceps would have to push.".into());
    Example {
        id: "5.2-elbow-motion",
        section: "5.2",
        title:
            "Elbow pseudostatics over the cycloidal motion: impossible tensions and role switching",
        quantities,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(e: &Example) {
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
    }

    #[test]
    fn elbow_snapshots_reproduce_the_book_or_explain_why_not() {
        let e = elbow_snapshots();
        check(&e);
        let get = |n: &str| {
            e.quantities
                .iter()
                .find(|q| q.name == n)
                .map(|q| q.computed)
                .unwrap()
        };
        assert!((get("male biceps only, θ₂ = 30°: t_B") - 445.3).abs() < 0.05);
        assert!((get("male biceps only, θ₂ = 30°: F_Ex") - 443.9).abs() < 0.05);
        assert!((get("male triceps only, θ₂ = 100°: t_T") - 79.6).abs() < 0.05);
        assert!((get("male pinv, θ₂ = 30°: t_B") - 289.1).abs() < 0.05);
        assert!((get("male pinv, θ₂ = 30°: t_T") + 248.0).abs() < 0.05);
        assert!((get("female triceps only, θ₂ = 100°: t_T") - 64.6).abs() < 0.05);
    }

    #[test]
    fn elbow_motion_finds_the_impossible_biceps_and_the_role_switch() {
        let e = elbow_motion_events();
        check(&e);
        let get = |n: &str| {
            e.quantities
                .iter()
                .find(|q| q.name == n)
                .map(|q| q.computed)
                .unwrap()
        };
        assert!((get("male biceps only: tension turns negative at θ₂") - 90.0).abs() < 1e-6);
        let switch = get("male pre-tension 80 N: roles switch at θ₂");
        assert!(switch > 75.0 && switch < 90.0, "{switch}");
    }
}
