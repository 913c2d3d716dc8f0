//! Muscle–tendon equilibrium per muscle, ns per call: rigid and compliant tendon, both curve sets,
//! on a grid of muscle–tendon lengths, velocities and activations (the biceps of the NotesBook arm).
//! And one evaluation of the muscle-driven equations of motion of the NotesBook elbow (one stage
//! of a Runge–Kutta step: kinematics, both muscles' paths and tendon forces, activation and fibre
//! rates, forward dynamics), beside the same elbow without muscles: the difference over two is the
//! cost per driven muscle.

use borelli_core::dynamics::integrate::EquationsOfMotion;
use borelli_core::dynamics::{ForwardDynamics, Inputs, LimitSprings, MuscleDrive};
use borelli_core::models::notesbook_arm::{biceps_parameters, notesbook_elbow, NotesbookSubject};
use borelli_core::muscle::{
    compliant_fibre_velocity, CurveSet, Excitation, HillTypeMuscle, TendonModel,
};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench_equilibrium(c: &mut Criterion) {
    let p = biceps_parameters(NotesbookSubject::AdultMale);
    let states: Vec<(f64, f64, f64)> = (0..64)
        .map(|i| {
            let x = i as f64 / 63.0;
            let lmt = p.tendon_slack_length + p.optimal_fibre_length * (0.6 + 0.8 * x);
            (lmt, 0.3 * (7.0 * x).sin(), 0.2 + 0.8 * x)
        })
        .collect();
    for curves in [CurveSet::thelen2003(), CurveSet::de_groote2016()] {
        for tendon in [TendonModel::Rigid, TendonModel::Compliant] {
            let name = format!("muscle/{}/{tendon:?}_equilibrium", curves.name());
            let mut i = 0;
            c.bench_function(&name, |b| {
                b.iter(|| {
                    let (lmt, vmt, a) = states[i % states.len()];
                    i += 1;
                    tendon
                        .equilibrium(&curves, &p, black_box(lmt), black_box(vmt), black_box(a))
                        .unwrap()
                })
            });
        }
        let mut i = 0;
        c.bench_function(&format!("muscle/{}/fibre_velocity", curves.name()), |b| {
            b.iter(|| {
                let (lmt, _, a) = states[i % states.len()];
                i += 1;
                let fibre = lmt - p.tendon_slack_length * 1.01;
                compliant_fibre_velocity(&curves, &p, black_box(lmt), black_box(fibre), a).unwrap()
            })
        });
    }
}

/// Elbow states from 20° to 130°, flexing and extending, with activations rising through (0, 1).
fn elbow_states(system: &mut ForwardDynamics) -> Vec<([f64; 3], [f64; 3], Vec<f64>)> {
    (0..32)
        .map(|i| {
            let x = i as f64 / 31.0;
            let q = [0.0, (20.0 + 110.0 * x).to_radians(), 0.0];
            let v = [0.0, 3.0 * (5.0 * x).sin(), 0.0];
            let mut aux = system.initial_states(&q, &v).unwrap();
            aux[0] = 0.1 + 0.8 * x;
            aux[1] = 0.9 - 0.8 * x;
            (q, v, aux)
        })
        .collect()
}

fn bench_muscle_driven_derivative(c: &mut Criterion) {
    let subject = NotesbookSubject::AdultMale;
    let model = notesbook_elbow(subject);
    let mut bench = |name: String, inputs: Inputs| {
        let mut system = ForwardDynamics::new(&model, inputs, LimitSprings::default()).unwrap();
        let states = elbow_states(&mut system);
        let mut a = [0.0; 3];
        let mut rates = vec![0.0; system.auxiliary_count()];
        let mut i = 0;
        c.bench_function(&name, |b| {
            b.iter(|| {
                let (q, v, aux) = &states[i % states.len()];
                i += 1;
                system
                    .evaluate(0.2, black_box(q), black_box(v), aux, &mut a, &mut rates)
                    .unwrap();
                a[1]
            })
        });
    };
    bench(
        "simulation/elbow/derivative_without_muscles".into(),
        Inputs::default(),
    );
    for curves in [CurveSet::thelen2003(), CurveSet::de_groote2016()] {
        for tendon in [TendonModel::Rigid, TendonModel::Compliant] {
            let muscles = model
                .muscles()
                .iter()
                .map(|m| {
                    MuscleDrive::new(
                        model.muscle_id(&m.name).unwrap(),
                        HillTypeMuscle {
                            parameters: m.physiology.unwrap().parameters,
                            curves,
                            tendon,
                        },
                        Excitation::step(0.1, 1.0).unwrap(),
                    )
                })
                .collect();
            let inputs = Inputs {
                muscles,
                ..Inputs::default()
            };
            let name = format!(
                "simulation/elbow/{}/{tendon:?}/derivative_2_muscles",
                curves.name()
            );
            bench(name, inputs);
        }
    }
}

criterion_group!(benches, bench_equilibrium, bench_muscle_driven_derivative);
criterion_main!(benches);
