//! A muscle's physiology in a model file: `write_model` writes every muscle's Hill-type parameters,
//! curves, tendon and activation dynamics, and the reader gives back the same physiology (the
//! NotesBook arm, OpenSim's arm26 and a Millard muscle without Borelli curves); the reader's
//! defaults and its errors, which name the file, the line, the muscle and the value.

use borelli_core::model::Model;
use borelli_core::models::notesbook_arm::{notesbook_arm, NotesbookSubject};
use borelli_core::muscle::{ActivationDynamics, CurveSet, MusclePhysiology, TendonModel};
use borelli_io::model_file::{read_model_str, write_model};
use borelli_io::opensim::read_osim_file;

mod shared;

/// Every muscle of `model` and of `again` has the same physiology; the pennation angle, written in
/// degrees, to 1e-15 rad.
fn assert_same_physiology(model: &Model, again: &Model) {
    assert_eq!(model.muscles().len(), again.muscles().len());
    for (m, n) in model.muscles().iter().zip(again.muscles()) {
        assert_eq!(m.name, n.name);
        let (Some(mut a), Some(b)) = (m.physiology, n.physiology) else {
            panic!(
                "muscle '{}': physiology {:?} read back as {:?}",
                m.name, m.physiology, n.physiology
            );
        };
        let alpha = a.parameters.pennation_at_optimum;
        assert!(
            (b.parameters.pennation_at_optimum - alpha).abs() <= 1e-15,
            "{}",
            m.name
        );
        a.parameters.pennation_at_optimum = b.parameters.pennation_at_optimum;
        assert_eq!(a, b, "muscle '{}'", m.name);
    }
}

#[test]
fn the_notesbook_arms_muscles_read_back_with_their_physiology() {
    let model = notesbook_arm(NotesbookSubject::AdultMale);
    let text = write_model(&model);
    assert!(
        text.contains("[muscles.physiology]\nmax_isometric_force = "),
        "{text}"
    );
    let again = read_model_str(&text, "notesbook-arm.toml").unwrap();
    assert_same_physiology(&model, &again);
    let biceps = again.muscles()[0].physiology.unwrap();
    assert_eq!(biceps.tendon, TendonModel::Rigid);
    assert_eq!(
        biceps.activation,
        Some(ActivationDynamics::thelen_2003_default())
    );
}

#[test]
fn arm26s_muscles_read_back_with_their_physiology() {
    let Some(path) = shared::shared_file("fixtures/opensim/arm26/arm26.osim") else {
        return;
    };
    let osim = read_osim_file(path).unwrap();
    let text = write_model(&osim.model);
    let again = read_model_str(&text, "arm26.toml").unwrap();
    assert_same_physiology(&osim.model, &again);
    // <Thelen2003Muscle name="BIClong">: F₀ 624.3 N, l_M0 0.1157 m, l_s 0.2723 m, α₀ 0, compliant
    // tendon, τ_act 0.01 s and τ_deact 0.04 s.
    let biceps = again
        .muscle(again.muscle_id("BIClong").unwrap())
        .physiology
        .unwrap();
    assert_eq!(biceps.parameters.max_isometric_force, 624.3);
    assert_eq!(biceps.parameters.tendon_slack_length, 0.2723);
    assert_eq!(biceps.tendon, TendonModel::Compliant);
    assert_eq!(
        biceps.activation.unwrap().deactivation_time_constant(),
        0.04
    );
}

#[test]
fn a_millard_muscle_without_borelli_curves_reads_back_without_them() {
    let Some(path) =
        shared::shared_file("fixtures/opensim-corpus/Models/Tug_of_War/Tug_of_War_Millard.osim")
    else {
        return;
    };
    let osim = read_osim_file(path).unwrap();
    let text = write_model(&osim.model);
    assert!(text.contains("# curves: the source's are not one of Borelli's sets"));
    let again = read_model_str(&text, "tug.toml").unwrap();
    assert_same_physiology(&osim.model, &again);
    assert_eq!(again.muscles()[0].physiology.unwrap().curves, None);
}

/// A hinge with one muscle from ground to the link; `physiology` is its `[muscles.physiology]`
/// table, whose header is line 25.
fn hinge(physiology: &str) -> String {
    format!(
        r#"name = "hinge"
[[bodies]]
name = "link"
mass = 1.0
inertia = [0.1, 0.1, 0.1]
[[joints]]
name = "elbow"
type = "revolute"
parent = "ground"
child = "link"
axis = [0.0, 0.0, 1.0]
[[points]]
name = "origin"
body = "ground"
location = [0.0, 0.3, 0.0]
kind = "muscle_attachment"
[[points]]
name = "insertion"
body = "link"
location = [0.05, 0.0, 0.0]
kind = "muscle_attachment"
[[muscles]]
name = "flexor"
path = ["origin", "insertion"]
[muscles.physiology]
{physiology}"#
    )
}

const PARAMETERS: &str = "max_isometric_force = 500.0\noptimal_fibre_length = 0.1\n\
                          tendon_slack_length = 0.2\n";

fn flexor(text: &str) -> MusclePhysiology {
    read_model_str(text, "hinge.toml").unwrap().muscles()[0]
        .physiology
        .unwrap()
}

#[test]
fn left_out_curve_parameters_and_time_constants_take_the_published_values() {
    let p = flexor(&hinge(&format!(
        "{PARAMETERS}pennation_at_optimum_deg = 30.0\ntendon = \"compliant\"\n\
         curves = {{ type = \"degroote2016\" }}\nactivation = {{ law = \"degroote2016\" }}\n"
    )));
    assert_eq!(p.parameters.max_contraction_velocity, 10.0);
    assert!((p.parameters.pennation_at_optimum - std::f64::consts::FRAC_PI_6).abs() < 1e-15);
    assert_eq!(p.curves, Some(CurveSet::de_groote2016()));
    assert_eq!(
        p.activation,
        Some(ActivationDynamics::de_groote_2016_default())
    );
    // Neither curves nor activation: the simulation must choose them.
    let bare = flexor(&hinge(&format!("{PARAMETERS}tendon = \"rigid\"\n")));
    assert_eq!((bare.curves, bare.activation), (None, None));
    let linear = flexor(&hinge(&format!(
        "{PARAMETERS}tendon = \"rigid\"\nactivation = {{ law = \"linear\", time_constant = 0.04 }}\n"
    )));
    assert_eq!(
        linear.activation,
        Some(ActivationDynamics::linear(0.04).unwrap())
    );
}

#[test]
fn a_bad_physiology_value_is_an_error_naming_the_file_line_muscle_and_value() {
    let err = |physiology: &str| {
        read_model_str(&hinge(physiology), "hinge.toml")
            .unwrap_err()
            .to_string()
    };
    let slack = err(&format!(
        "{}tendon = \"rigid\"\n",
        PARAMETERS.replace("0.2", "-0.2")
    ));
    assert!(
        slack.starts_with("hinge.toml:25:1: muscle 'flexor': physiology: "),
        "{slack}"
    );
    assert!(slack.contains("tendon_slack_length = -0.2"), "{slack}");
    let tau = err(&format!(
        "{PARAMETERS}tendon = \"rigid\"\nactivation = {{ law = \"thelen2003\", activation_time_constant = -0.01 }}\n"
    ));
    assert!(tau.starts_with("hinge.toml:25:1: muscle 'flexor'"), "{tau}");
    assert!(
        tau.contains("activation time constant must be positive, found -0.01"),
        "{tau}"
    );
    let plateau = err(&format!(
        "{PARAMETERS}tendon = \"rigid\"\ncurves = {{ type = \"thelen2003\", lengthening_plateau = 0.9 }}\n"
    ));
    assert!(plateau.contains("lengthening_plateau = 0.9"), "{plateau}");
    // The schema's own errors: an unknown tendon, a missing parameter, an unknown key.
    let tendon = err(&format!("{PARAMETERS}tendon = \"elastic\"\n"));
    assert!(tendon.starts_with("hinge.toml:29:10:"), "{tendon}");
    assert!(
        tendon.contains("elastic") && tendon.contains("compliant"),
        "{tendon}"
    );
    let missing = err("max_isometric_force = 500.0\ntendon = \"rigid\"\n");
    assert!(
        missing.starts_with("hinge.toml:25:1: missing field `optimal_fibre_length`"),
        "{missing}"
    );
    let unknown = err(&format!("{PARAMETERS}tendon = \"rigid\"\nslack = 0.2\n"));
    assert!(unknown.contains("unknown field `slack`"), "{unknown}");
}
