//! Stepping a simulation allocates nothing once its equations of motion and integrator workspace
//! exist (RK4 and Dormand–Prince, free and locked coordinates, muscle tensions and loads, muscles
//! driven by their excitations with rigid and compliant tendons).

mod counting_allocator;
use counting_allocator::allocations;

mod common;

use borelli_core::dynamics::integrate::advance;
use borelli_core::dynamics::{
    DormandPrinceSettings, Drive, ForwardDynamics, Inputs, Integrator, IntegratorWorkspace,
    LimitSprings, MuscleDrive, Rk4Settings, WORK_STATES,
};
use borelli_core::loads::ExternalLoad;
use borelli_core::models::notesbook_arm::{
    biceps_parameters, notesbook_elbow, triceps_parameters, NotesbookSubject,
};
use borelli_core::muscle::{CurveSet, Excitation, HillTypeMuscle, TendonModel};
use borelli_core::spatial::Vec3;

fn integrators() -> [Integrator; 2] {
    [
        Integrator::Rk4(Rk4Settings { step: 1e-3 }),
        Integrator::DormandPrince(DormandPrinceSettings::default()),
    ]
}

#[test]
fn stepping_random_models_allocates_nothing() {
    for seed in [3u64, 8, 14, 21] {
        let model = common::random_model(seed + 3100, 2 + (seed as usize % 5), seed % 2 == 0);
        let (q0, v0, _) = common::random_state(&model, seed);
        for integrator in integrators() {
            let mut system =
                ForwardDynamics::new(&model, Inputs::default(), LimitSprings::default()).unwrap();
            let mut ws = IntegratorWorkspace::new(&model, WORK_STATES);
            let (mut q, mut v, mut work) = (q0.clone(), v0.clone(), [0.0; WORK_STATES]);
            let mut t = 0.0;
            let before = allocations();
            advance(
                &model,
                &mut ws,
                &mut system,
                &integrator,
                &mut t,
                0.05,
                &mut q,
                &mut v,
                &mut work,
            )
            .unwrap();
            assert_eq!(
                allocations() - before,
                0,
                "seed {seed}, {}",
                integrator.name()
            );
            assert!(ws.stats.steps > 0);
        }
    }
}

#[test]
fn stepping_the_elbow_with_locks_tensions_and_loads_allocates_nothing() {
    let model = notesbook_elbow(NotesbookSubject::AdultMale);
    for integrator in integrators() {
        let inputs = Inputs {
            torques: Some(Drive::Constant(vec![0.0, 1.0, 0.0])),
            tensions: Some(Drive::Constant(vec![120.0, 30.0])),
            loads: vec![
                ExternalLoad::at_point(&model, "hand_tip", Vec3::new(0.0, -22.24, 0.0)).unwrap(),
            ],
            ..Inputs::default()
        };
        let mut system = ForwardDynamics::new(&model, inputs, LimitSprings::default()).unwrap();
        let mut ws = IntegratorWorkspace::new(&model, WORK_STATES);
        let (mut q, mut v, mut work) = ([0.0, 0.5, 0.0], [0.0; 3], [0.0; WORK_STATES]);
        let mut t = 0.0;
        let before = allocations();
        advance(
            &model,
            &mut ws,
            &mut system,
            &integrator,
            &mut t,
            0.2,
            &mut q,
            &mut v,
            &mut work,
        )
        .unwrap();
        assert_eq!(allocations() - before, 0, "{}", integrator.name());
        assert!(work[0] != 0.0);
    }
}

/// Both tendons and curve sets; with De Groote's compliant tendon, Dormand–Prince rejects a trial
/// step at the excitation onset whose stage throws the fibre out of its unit, without allocating.
#[test]
fn stepping_the_muscle_driven_elbow_allocates_nothing() {
    let subject = NotesbookSubject::AdultMale;
    let model = notesbook_elbow(subject);
    for integrator in integrators() {
        for curves in [CurveSet::thelen2003(), CurveSet::de_groote2016()] {
            for tendon in [TendonModel::Rigid, TendonModel::Compliant] {
                let muscle = |name: &str, parameters, excitation| {
                    MuscleDrive::new(
                        model.muscle_id(name).unwrap(),
                        HillTypeMuscle {
                            parameters,
                            curves,
                            tendon,
                        },
                        excitation,
                    )
                };
                let table = Excitation::piecewise_linear(vec![0.0, 0.05, 0.1], vec![0.0, 1.0, 0.2])
                    .unwrap();
                let inputs = Inputs {
                    muscles: vec![
                        muscle(
                            "biceps",
                            biceps_parameters(subject),
                            Excitation::step(0.02, 1.0).unwrap(),
                        ),
                        muscle("triceps", triceps_parameters(subject), table),
                    ],
                    ..Inputs::default()
                };
                let mut system =
                    ForwardDynamics::new(&model, inputs, LimitSprings::default()).unwrap();
                let (mut q, mut v) = ([0.0, 1.2, 0.0], [0.0; 3]);
                let mut aux = system.initial_states(&q, &v).unwrap();
                let mut ws = system.workspace();
                let mut t = 0.0;
                let label = format!("{} {} {tendon:?}", integrator.name(), curves.name());
                let before = allocations();
                advance(
                    &model,
                    &mut ws,
                    &mut system,
                    &integrator,
                    &mut t,
                    0.1,
                    &mut q,
                    &mut v,
                    &mut aux,
                )
                .unwrap();
                assert_eq!(allocations() - before, 0, "{label}");
                assert!(aux[0] > 0.9, "{label}: biceps activation {}", aux[0]);
                assert!(aux[system.state_count() + 2] != 0.0, "{label}: muscle work");
            }
        }
    }
}
