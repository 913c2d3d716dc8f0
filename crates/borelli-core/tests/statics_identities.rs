//! Identities of the statics on random chains and trees: the joint torques that hold a pose are the
//! gradient of the potential energy (plus Jᵀ of the loads), every method's solution satisfies the
//! equilibrium equations it claims to, and the reactions do no work on the free coordinates.

mod common;

use borelli_core::kinematics::{centre_of_mass_position, forward_kinematics, point_jacobian};
use borelli_core::loads::{ExternalLoad, LoadFrame};
use borelli_core::model::{Data, JointKind, Model, MuscleId};
use borelli_core::spatial::Vec3;
use borelli_core::statics::*;
use nalgebra::DMatrix;

fn potential(model: &Model, data: &mut Data, q: &[f64], load: &ExternalLoad) -> f64 {
    forward_kinematics(model, data, q).unwrap();
    let com = centre_of_mass_position(model, data, &[]).unwrap_or_default();
    let (p, f, _) = load.in_ground(data);
    -(model.total_mass() * model.gravity().dot(&com)) - f.dot(&p)
}

#[test]
fn joint_torques_are_the_gradient_of_potential_energy_and_loads() {
    for seed in 0..30 {
        let model = common::random_model(seed + 500, 2 + (seed as usize % 5), seed % 2 == 0);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        let last = model.points().last().unwrap();
        let load = ExternalLoad {
            label: "push".into(),
            body: last.body,
            point: last.location,
            force: Vec3::new(3.0, -7.0, 2.0),
            torque: Vec3::zeros(),
            frame: LoadFrame::World,
        };
        forward_kinematics(&model, &mut data, &q).unwrap();
        let loads = joint_loads(&model, &data, std::slice::from_ref(&load), true).unwrap();
        let h = 1e-6;
        for jl in &loads {
            for &(c, tau) in &jl.torques {
                let mut e = vec![0.0; model.nv()];
                e[c.0] = 1.0;
                let (mut qp, mut qm) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
                model.integrate(&q, &e, h, &mut qp);
                model.integrate(&q, &e, -h, &mut qm);
                let dv = (potential(&model, &mut data, &qp, &load)
                    - potential(&model, &mut data, &qm, &load))
                    / (2.0 * h);
                assert!(
                    (tau - dv).abs() < 1e-5 * (1.0 + dv.abs()),
                    "seed {seed} coordinate {}: τ {tau} vs ∂V/∂q {dv}",
                    c.0
                );
            }
        }
    }
}

#[test]
fn every_method_satisfies_equilibrium_and_reactions_do_no_work() {
    for seed in 0..20 {
        let model = common::random_model(seed + 600, 3 + (seed as usize % 4), seed % 2 == 1);
        let mut data = Data::new(&model);
        let (q, _, _) = common::random_state(&model, seed);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let eq = equilibrium(&model, &data, &[], &EquilibriumOptions::default()).unwrap();
        for method in [
            MuscleForceMethod::Pseudoinverse,
            MuscleForceMethod::Single {
                muscle: MuscleId(0),
            },
        ] {
            let sol =
                solve_muscle_forces(&model, &eq, &method, ContractionType::Isometric).unwrap();
            let mut x = sol.tensions.clone();
            let unmet = sol
                .issues
                .iter()
                .any(|i| matches!(i, StaticsIssue::Unmet { .. }));
            // Rebuild x from the reported reactions: project each analysed joint's reaction on its basis.
            for aj in &eq.joints {
                let w = sol.reactions[aj.joint.0].reaction.components();
                for e in &aj.reaction_basis {
                    x.push(e.iter().zip(&w).map(|(a, b)| a * b).sum());
                }
            }
            let r = &eq.a * nalgebra::DVector::from_vec(x) - &eq.b;
            if !unmet {
                assert!(
                    r.amax() < 1e-7 * (1.0 + eq.b.amax()),
                    "seed {seed} {method:?}: residual {}",
                    r.amax()
                );
            }
            // A reaction does no work on its joint's free coordinates.
            for aj in &eq.joints {
                let joint = &model.joints()[aj.joint.0];
                let w = sol.reactions[aj.joint.0].reaction;
                for k in joint.v_range() {
                    let t = data
                        .body_pose(joint.child)
                        .act(data.motion_subspace_column(k));
                    let c = aj.centre;
                    let v = t.linear + t.angular.cross(&c);
                    let (f, m) = if eq.planar {
                        (
                            Vec3::new(w.force.x, w.force.y, 0.0),
                            Vec3::new(0.0, 0.0, w.moment.z),
                        )
                    } else {
                        (w.force, w.moment)
                    };
                    assert!(
                        (f.dot(&v) + m.dot(&t.angular)).abs()
                            < 1e-8 * (1.0 + w.force.norm() + w.moment.norm()),
                        "seed {seed}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_load_in_the_hand_needs_the_jacobian_transpose_torques() {
    let model = borelli_core::models::notesbook_arm::notesbook_arm(
        borelli_core::models::notesbook_arm::NotesbookSubject::AdultMale,
    );
    let mut data = Data::new(&model);
    let q = [-0.7, 1.1, 0.4];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let f = Vec3::new(5.0, -20.0, 0.0);
    let load = ExternalLoad::at_point(&model, "hand_tip", f).unwrap();
    let with = joint_loads(&model, &data, &[load], false).unwrap();
    let tip = model.point(model.point_id("hand_tip").unwrap());
    let mut j = DMatrix::zeros(3, 3);
    point_jacobian(&model, &data, tip.body, &tip.location, &mut j).unwrap();
    for (k, jl) in with.iter().enumerate() {
        let expected = -(j[(0, k)] * f.x + j[(1, k)] * f.y);
        assert!((jl.torques[0].1 - expected).abs() < 1e-12, "joint {k}");
        // The reaction of a hinge about Z carries the whole force and no moment about Z.
        assert!(jl.reaction.moment.z.abs() < 1e-12);
    }
    assert!(matches!(model.joints()[0].kind, JointKind::Revolute { .. }));
}

#[test]
fn the_elbow_is_singular_at_full_extension_and_says_so() {
    use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
    let model = notesbook_elbow(NotesbookSubject::AdultMale);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0, 0.0, 0.0]).unwrap();
    let load = ExternalLoad::at_point(&model, "hand_tip", Vec3::new(0.0, -22.24, 0.0)).unwrap();
    let eq = equilibrium(&model, &data, &[load], &EquilibriumOptions::default()).unwrap();
    let sol = solve_muscle_forces(
        &model,
        &eq,
        &MuscleForceMethod::Single {
            muscle: MuscleId(0),
        },
        ContractionType::Isometric,
    )
    .unwrap();
    assert!(sol.tensions.iter().all(|t| t.is_finite()));
    assert!(
        sol.issues
            .iter()
            .any(|i| matches!(i, StaticsIssue::Singular { .. })),
        "{:?}",
        sol.issues
    );
    assert!(!sol.is_physical());
}

/// A load that grows over the motion, `(1 + rate · t) · 22.24 N` down at the hand tip.
struct GrowingLoad {
    /// Growth per second, 1/s; 0 for a load that does not grow.
    rate: f64,
}

impl VaryingLoads for GrowingLoad {
    fn needs_accelerations(&self) -> bool {
        false
    }

    fn add_loads(
        &mut self,
        time: f64,
        model: &Model,
        _data: &Data,
        loads: &mut Vec<ExternalLoad>,
    ) -> Result<(), StaticsError> {
        let weight = 22.24 * (1.0 + self.rate * time);
        loads.push(ExternalLoad::at_point(
            model,
            "hand_tip",
            Vec3::new(0.0, -weight, 0.0),
        )?);
        Ok(())
    }
}

#[test]
fn a_load_supplied_at_each_instant_solves_as_the_same_load_fixed() {
    use borelli_core::models::notesbook_arm::{notesbook_elbow, NotesbookSubject};
    use borelli_core::notesbook::arm_statics::elbow_motion;
    let model = notesbook_elbow(NotesbookSubject::AdultMale);
    let motion = elbow_motion(&model, 10.0);
    let method = MuscleForceMethod::Pretension {
        antagonist_tension: 30.0,
    };
    let fixed = [ExternalLoad::at_point(&model, "hand_tip", Vec3::new(0.0, -22.24, 0.0)).unwrap()];
    let options = EquilibriumOptions::default();
    let iso = ContractionType::Isometric;
    let run = |loads: &[ExternalLoad], varying: Option<&mut dyn VaryingLoads>| {
        pseudostatics(&model, &motion, 21, loads, varying, &method, &options, iso).unwrap()
    };
    let constant = run(&[], Some(&mut GrowingLoad { rate: 0.0 }));
    assert_eq!(constant, run(&fixed, None));
    assert!(!constant.events.is_empty(), "the pre-tension roles switch");

    // A growing load: every sample is the static solution under the load of its instant.
    let growing = run(&[], Some(&mut GrowingLoad { rate: 0.1 }));
    let mut data = Data::new(&model);
    for s in &growing.samples {
        forward_kinematics(&model, &mut data, &s.q).unwrap();
        let load = Vec3::new(0.0, -22.24 * (1.0 + 0.1 * s.time), 0.0);
        let loads = [ExternalLoad::at_point(&model, "hand_tip", load).unwrap()];
        let eq = equilibrium(&model, &data, &loads, &options).unwrap();
        assert_eq!(
            s.solution,
            solve_muscle_forces(&model, &eq, &method, iso).unwrap(),
            "t = {} s",
            s.time
        );
    }
}
