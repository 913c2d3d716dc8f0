//! `borelli muscle curves` and `borelli muscle analyze` run as a user runs them: every file written,
//! plots that hold their curves, the biceps shortening as the elbow flexes, and the messages for bad
//! flags.

mod common;

use common::{borelli_in, json, stderr};

use std::path::Path;

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const FIGURES: [&str; 10] = [
    "force_velocity",
    "force_length",
    "tendon_force_strain",
    "tendon_force_pennation",
    "force_cross_section",
    "activation",
    "twitch",
    "tetanus",
    "recruitment",
    "moment_angle",
];

#[test]
fn muscle_curves_with_no_arguments_writes_every_plot_and_its_samples() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli_in(dir.path(), &["muscle", "curves"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    for name in FIGURES {
        let svg = read(
            &dir.path()
                .join("borelli-output/muscle-curves")
                .join(format!("{name}.svg")),
        );
        assert!(svg.trim_start().starts_with("<svg"), "{name}.svg");
        assert!(
            svg.trim_end().ends_with("</svg>"),
            "{name}.svg is cut short"
        );
        assert!(svg.contains("<polyline"), "{name}.svg draws no curve");
        let csv = read(
            &dir.path()
                .join("borelli-output/muscle-curves")
                .join(format!("{name}.csv")),
        );
        assert!(csv.lines().count() > 20, "{name}.csv has too few samples");
        assert!(table.contains(&format!("{name}.svg")), "{table}");
    }
    for text in [
        "velocity at maximum power",
        "fusion frequency",
        "angle of maximum moment",
    ] {
        assert!(table.contains(text), "the summary lacks {text}:\n{table}");
    }
    let fv = read(
        &dir.path()
            .join("borelli-output/muscle-curves/force_velocity.svg"),
    );
    assert!(fv.contains("maximum power") && fv.contains("isometric"));
    let pennation = read(
        &dir.path()
            .join("borelli-output/muscle-curves/tendon_force_pennation.svg"),
    );
    assert!(pennation.contains("Tendon force vs. pennation angle"));
    assert!(pennation.contains("maximal 90 N/cm²") && pennation.contains("concentric 24 N/cm²"));
}

#[test]
fn muscle_curves_key_numbers_put_the_maximum_moment_between_force_and_moment_arm() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli_in(
        dir.path(),
        &[
            "muscle",
            "curves",
            "--curves",
            "thelen2003",
            "--format",
            "json",
            "-o",
            "out",
        ],
    );
    let v = json(&o);
    let keys = v["key_numbers"].as_array().unwrap();
    let number = |name: &str| {
        keys.iter()
            .find(|k| k["name"] == name)
            .unwrap_or_else(|| panic!("no key number {name}: {keys:?}"))["value"]
            .as_f64()
            .unwrap()
    };
    // F₀ = 900 N, v₀ = 1 m/s, a/F₀ = 0.25: v_opt = (√5 − 1)/4 m/s.
    let v_opt = number("velocity at maximum power");
    assert!((v_opt - (5f64.sqrt() - 1.0) / 4.0).abs() < 1e-9, "{v_opt}");
    // Fusion of the 90 ms unit at 5 % ripple lies in (1/T, 1/(T √0.4)).
    let fusion = number("fusion frequency, slow unit (T = 90 ms)");
    assert!(
        fusion > 1.0 / 0.09 && fusion < 1.0 / (0.09 * 0.4f64.sqrt()),
        "{fusion}"
    );
    let arm = number("biceps angle of maximum moment arm");
    let force = number("biceps Thelen2003 angle of maximum force");
    let moment = number("biceps Thelen2003 angle of maximum moment");
    assert!((arm - 100.5).abs() < 1.0, "{arm}");
    assert!(
        moment > force.min(arm) && moment < force.max(arm),
        "{force} {moment} {arm}"
    );
    assert!(dir.path().join("out/moment_angle.svg").exists());
    assert_eq!(v["files"].as_array().unwrap().len(), 2 * FIGURES.len());
}

/// The column of `csv` named `name`, as numbers.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn muscle_analyze_elbow_biceps_shortens_monotonically_as_the_elbow_flexes() {
    let dir = tempfile::tempdir().unwrap();
    let o = borelli_in(
        dir.path(),
        &[
            "muscle",
            "analyze",
            "notesbook-elbow",
            "--trajectory",
            "cycloidal:elbow_flexion=0..145:2",
            "--curves",
            "thelen2003",
            "--format",
            "json",
        ],
    );
    let v = json(&o);
    let csv = read(
        &dir.path()
            .join("borelli-output/muscle-analyze/muscle_analysis.csv"),
    );
    let angle = column(&csv, "elbow_flexion_deg");
    let length = column(&csv, "biceps_length_m");
    assert_eq!(angle.len(), 101);
    // The cycloid starts and ends at rest, so the first and last steps move less than the CSV's
    // six decimals show: never longer, and strictly shorter wherever the elbow moves visibly.
    for i in 1..angle.len() {
        assert!(angle[i] >= angle[i - 1]);
        assert!(length[i] <= length[i - 1], "biceps lengthens at sample {i}");
        if angle[i] - angle[i - 1] > 0.1 {
            assert!(
                length[i] < length[i - 1],
                "biceps keeps its length at sample {i}"
            );
        }
    }
    assert!(
        length[0] - length[100] > 0.05,
        "{} to {}",
        length[0],
        length[100]
    );
    let arm = column(&csv, "biceps_moment_arm_elbow_flexion_m");
    assert!(
        arm[1..].iter().all(|&r| r > 0.0),
        "the biceps flexes the elbow"
    );
    let triceps = column(&csv, "triceps_moment_arm_elbow_flexion_m");
    assert!(
        triceps[1..].iter().all(|&r| r < 0.0),
        "the triceps extends it"
    );
    let force = column(&csv, "biceps_thelen2003_tendon_force_n");
    assert!(force.iter().all(|&f| f.is_finite() && f >= 0.0));
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .contains("biceps_thelen2003_fibre_length_m"));
    let triceps_force = column(&csv, "triceps_thelen2003_tendon_force_n");
    assert!(triceps_force.iter().all(|&f| f.is_finite() && f >= 0.0));
    let muscles = v["muscles"].as_array().unwrap();
    assert_eq!(muscles[0]["physiology"], true);
    assert_eq!(muscles[1]["name"], "triceps");
    assert_eq!(muscles[1]["physiology"], true);
    for file in ["muscle_lengths.svg", "moment_arms.svg", "tendon_forces.svg"] {
        assert!(
            read(&dir.path().join("borelli-output/muscle-analyze").join(file))
                .contains("<polyline")
        );
    }
}

#[test]
fn muscle_commands_name_the_bad_value() {
    let dir = tempfile::tempdir().unwrap();
    for (args, expected) in [
        (
            &[
                "muscle",
                "analyze",
                "notesbook-elbow",
                "--activation",
                "1.5",
            ][..],
            "1.5",
        ),
        (
            &["muscle", "curves", "--curves", "hill1938"][..],
            "hill1938",
        ),
        (&["muscle", "curves", "--tendon", "springy"][..], "springy"),
        (&["muscle", "curves", "--muscle", "deltoid"][..], "deltoid"),
        (&["muscle", "curves", "--coordinate", "knee"][..], "knee"),
        (
            &[
                "muscle",
                "analyze",
                "notesbook-elbow",
                "--trajectory",
                "cycloidal:knee=0..90:1",
            ][..],
            "knee",
        ),
        (
            &[
                "muscle",
                "analyze",
                "notesbook-elbow",
                "--trajectory",
                "wobbly",
            ][..],
            "wobbly",
        ),
    ] {
        let o = borelli_in(dir.path(), args);
        assert!(!o.status.success(), "{args:?} succeeded");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
    assert!(
        !dir.path().join("borelli-output/muscle-curves").exists(),
        "a failed run writes nothing"
    );
}
