//! `borelli fd --excitation` as a user runs it: muscles of the NotesBook elbow and of OpenSim's
//! arm26 driven by their excitations with the physiology their models give them flex and extend
//! the elbow, the files gain the muscles' columns and plots, and bad patterns are clear errors.

mod common;
#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

use common::{borelli_in, json, stderr, stdout};

use serde_json::{json, Value};

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{v} is not an array"))
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn a_biceps_excitation_step_flexes_the_elbow_and_writes_the_muscles() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "fd",
            "notesbook-elbow",
            "--excitation",
            "biceps=step:0.1:1",
            "--duration",
            "1",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    let out = tmp.path().join("out");
    for file in [
        "fd.csv",
        "coordinates.svg",
        "energy.svg",
        "muscle_forces.svg",
        "activations.svg",
        "animation.svg",
    ] {
        assert!(out.join(file).exists(), "{file} written");
    }
    let elbow = numbers(&v["series"]["coordinates"]["elbow_flexion_deg"]);
    // From the model's 10° onto the 145° limit (the spring lets it 1–2° past).
    assert_eq!(elbow[0], 10.0);
    let end = *elbow.last().unwrap();
    assert!((144.0..148.0).contains(&end), "{end}");
    let biceps = &v["series"]["muscles"]["biceps"];
    let activation = numbers(&biceps["activation"]);
    let excitation = numbers(&biceps["excitation"]);
    assert_eq!((excitation[9], activation[9]), (0.0, 0.0));
    assert_eq!(excitation[10], 1.0);
    assert!(activation[30] > 0.99, "{}", activation[30]);
    let force = numbers(&biceps["tendon_force_n"]);
    assert!(force.iter().copied().fold(0.0, f64::max) > 800.0);
    assert_eq!(
        numbers(&v["series"]["muscles"]["triceps"]["excitation"]),
        vec![0.0; 101]
    );
    assert_eq!(v["inputs"]["excitations"]["biceps"], "step:0.1:1");
    assert_eq!(v["inputs"]["excitations"]["triceps"], "rest");
    // The NotesBook muscles' own physiology: rigid tendons, Thelen 2003 curves and activation.
    for muscle in ["biceps", "triceps"] {
        let setup = &v["settings"]["muscles"][muscle];
        assert_eq!(setup["tendon"], "rigid");
        assert_eq!(setup["curves"], "Thelen2003");
        assert_eq!(setup["activation"], "Thelen2003");
        assert_eq!(setup["activation_time_constant_s"], 0.015);
        assert_eq!(
            (&setup["curves_from"], &setup["tendon_from"]),
            (&json!("model"), &json!("model"))
        );
    }
    let muscle_work = numbers(&v["series"]["muscle_work_j"]);
    assert!(*muscle_work.last().unwrap() > 5.0);
    let drift = v["energy_drift"]["relative_per_second"].as_f64().unwrap();
    assert!(drift.abs() < 1e-6, "{drift}");

    let csv = std::fs::read_to_string(out.join("fd.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "biceps_excitation",
        "biceps_activation",
        "biceps_tendon_force_n",
        "biceps_fibre_length_m",
        "triceps_tendon_force_n",
        "muscle_work_j",
        "energy_balance_j",
    ] {
        assert!(header.contains(&column), "{column} in {header:?}");
    }
    assert_eq!(csv.lines().count(), 102);
}

#[test]
fn a_triceps_excitation_extends_the_elbow_with_a_compliant_tendon() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "fd",
            "--set",
            "elbow_flexion=90",
            "--excitation",
            "triceps=pulse:0.1:0.4:1",
            "--tendon",
            "compliant",
            "--curves",
            "degroote2016",
            "--duration",
            "0.4",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    let elbow = numbers(&v["series"]["coordinates"]["elbow_flexion_deg"]);
    assert!((elbow[10] - 90.0).abs() < 1.0, "{}", elbow[10]);
    let end = *elbow.last().unwrap();
    assert!(end < 5.0, "{end}");
    let fibre = numbers(&v["series"]["muscles"]["triceps"]["fibre_length_m"]);
    // The triceps shortens from about its optimal length as the elbow extends.
    assert!(fibre[0] > fibre[40], "{} → {}", fibre[0], fibre[40]);
    let triceps = &v["settings"]["muscles"]["triceps"];
    assert_eq!(triceps["curves"], "DeGroote2016");
    assert_eq!(triceps["curves_from"], "override");
    assert_eq!(
        (&triceps["tendon"], &triceps["tendon_from"]),
        (&json!("compliant"), &json!("override"))
    );
}

/// The tendon force of `muscle` of the model at `path` with the elbow at `elbow_deg`, at rest and
/// at the 1 % activation floor, from the muscle's parameters, curves and tendon in the file:
/// the compliant tendon's equilibrium a simulation starts from.
fn hill_force_at_rest(path: &std::path::Path, muscle: &str, elbow_deg: f64) -> f64 {
    use borelli_core::dynamics::MINIMUM_ACTIVATION;
    use borelli_core::kinematics::{forward_kinematics, muscle_length};
    use borelli_core::model::Data;
    let model = borelli_io::load_model(&path.display().to_string(), &Default::default())
        .unwrap()
        .model;
    let mut q = model.default_configuration();
    let elbow = model.coordinate(model.coordinate_id("r_elbow_flex").unwrap());
    q[elbow.q_index.unwrap()] = elbow_deg.to_radians();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let id = model.muscle_id(muscle).unwrap();
    let length = muscle_length(&model, &mut data, id);
    let unit = model
        .muscle(id)
        .physiology
        .unwrap()
        .hill_type_muscle(borelli_core::muscle::CurveSet::thelen2003());
    unit.equilibrium(length, 0.0, MINIMUM_ACTIVATION)
        .unwrap()
        .tendon_force()
}

#[test]
fn arm26s_long_biceps_driven_with_its_own_physiology_pulls_harder_and_flexes_the_elbow() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let model = path.display().to_string();
    let args = [
        "fd",
        model.as_str(),
        "--set",
        "r_elbow_flex=90",
        "--excitation",
        "BIClong=step:0.1:1",
        "--duration",
        "0.2",
        "--output",
        "out",
    ];
    let v = json(&borelli_in(
        tmp.path(),
        &[&args[..], &["--format", "json"]].concat(),
    ));
    let biceps = &v["series"]["muscles"]["BIClong"];
    let force = numbers(&biceps["tendon_force_n"]);
    let activation = numbers(&biceps["activation"]);
    // Passive before the step (6 N at 90°, 11 N once gravity has extended the elbow to 78°), then
    // about 480 N at full activation, falling as the fibres shorten fast.
    assert!(
        activation[9] == 0.0 && activation[10] < 1e-6 && activation[20] > 0.99,
        "{activation:?}"
    );
    assert!((5.0..7.0).contains(&force[0]), "{force:?}");
    let hill = hill_force_at_rest(&path, "BIClong", 90.0);
    assert!(
        (force[0] - hill).abs() <= 1e-9 * hill,
        "{} against {hill}",
        force[0]
    );
    assert!((9.0..13.0).contains(&force[10]), "{force:?}");
    let peak = force.iter().copied().fold(0.0, f64::max);
    assert!((400.0..560.0).contains(&peak), "{force:?}");
    let elbow = numbers(&v["series"]["coordinates"]["r_elbow_flex_deg"]);
    let lowest = elbow.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(lowest < 80.0 && *elbow.last().unwrap() > 100.0, "{elbow:?}");
    // Every muscle is simulated with arm26's own curves, compliant tendon and time constants.
    for muscle in ["BIClong", "TRIlong", "BRA"] {
        let setup = &v["settings"]["muscles"][muscle];
        assert_eq!(setup["curves"], "Thelen2003", "{muscle}");
        assert_eq!(setup["tendon"], "compliant", "{muscle}");
        assert_eq!(setup["activation_time_constant_s"], 0.01, "{muscle}");
        assert_eq!(setup["deactivation_time_constant_s"], 0.04, "{muscle}");
        assert_eq!(setup["activation_from"], "model", "{muscle}");
    }
    // The table says what was used, and where it came from.
    let table = stdout(&borelli_in(tmp.path(), &args));
    assert!(
        table.contains(
            "Thelen2003 curves (model), compliant tendon (model), Thelen2003 activation, \
             τ_act 0.01 s, τ_deact 0.04 s (model)"
        ),
        "{table}"
    );
}

#[test]
fn linear_activation_reaches_63_percent_at_one_time_constant() {
    let tmp = tempfile::tempdir().unwrap();
    let v = json(&borelli_in(
        tmp.path(),
        &[
            "fd",
            "--set",
            "elbow_flexion=90",
            "--excitation",
            "biceps=table:0,0;0.1,0;0.1001,1;1,1",
            "--activation",
            "linear",
            "--activation-time-constant",
            "0.04",
            "--duration",
            "0.2",
            "--output",
            "out",
            "--format",
            "json",
        ],
    ));
    let activation = numbers(&v["series"]["muscles"]["biceps"]["activation"]);
    // One τ after the 0.1 ms ramp: 1 − e⁻¹ of the step, less the ramp's 0.05 ms of lag.
    let expected = 1.0 - (-(0.04 - 0.00005) / 0.04f64).exp();
    assert!(
        (activation[14] - expected).abs() < 1e-4,
        "{}",
        activation[14]
    );
    assert!((activation[14] - 0.632).abs() < 2e-3);
}

#[test]
fn bad_excitations_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fails_with = |args: &[&str], words: &str| {
        let o = borelli_in(dir, args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = stderr(&o);
        assert!(
            e.contains(words),
            "{args:?}: stderr does not say '{words}':\n{e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    };
    fails_with(
        &["fd", "--excitation", "biceps=step:x:1"],
        "'x' (the ONSET of 'step:x:1') is not a finite number",
    );
    fails_with(
        &["fd", "--excitation", "biceps=sine:0.1:1"],
        "'sine' is not an excitation pattern; use step:ONSET:LEVEL",
    );
    fails_with(
        &["fd", "--excitation", "biceps=step:0.1:2"],
        "'step:0.1:2': step level must lie in [0, 1], found 2",
    );
    fails_with(
        &["fd", "--excitation", "biceps=pulse:0.1:1"],
        "pulse takes pulse:ONSET:OFFSET:LEVEL (3 values), found 2",
    );
    fails_with(
        &["fd", "--excitation", "deltoid=step:0.1:1"],
        "no muscle named 'deltoid'; its muscles are: biceps, triceps",
    );
    fails_with(
        &[
            "fd",
            "--excitation",
            "biceps=step:0.1:1",
            "--tension",
            "triceps=10",
        ],
        "give one of them",
    );
    fails_with(
        &["fd", "two-link-arm", "--excitation", "biceps=step:0.1:1"],
        "no Hill-type muscle parameters",
    );
    if let Some(millard) =
        shared::shared_file("fixtures/opensim-corpus/Models/Tug_of_War/Tug_of_War_Millard.osim")
    {
        let millard = millard.display().to_string();
        fails_with(
            &["fd", &millard, "--excitation", "RightMuscle=step:0.1:1"],
            "muscle 'RightMuscle' of model 'Tug_of_War_Millard' has no curve set Borelli has",
        );
    }
    fails_with(
        &["fd", "--tendon", "compliant"],
        "give --excitation MUSCLE=PATTERN",
    );
    fails_with(
        &[
            "fd",
            "--set",
            "elbow_flexion=90",
            "--excitation",
            "biceps=step:0.1:1",
            "--tendon",
            "compliant",
            "--integrator",
            "rk4",
            "--duration",
            "0.5",
        ],
        "a compliant tendon is stiff: use --integrator dopri5 or a smaller --step",
    );
}
