//! The README's tour, command by command, as snapshots of what each prints in `table` and `json`
//! format: a change of any number or word a user reads shows up as a snapshot difference to be
//! reviewed. Every command runs in a fresh folder (what it writes stays there); paths of that folder
//! and of the shared fixtures are written `[TMP]` and `[SHARED]`, timings `[ms]`, and the numbers
//! of the JSON rounded to 10 significant digits, so that only what a reader would see as a change
//! is one.

mod common;

use std::path::{Path, PathBuf};

use common::{borelli_in, stderr, stdout};
use regex::Regex;
use serde_json::Value;

#[path = "../../borelli-io/tests/shared/gait_c3d.rs"]
mod gait_c3d;
#[path = "../../borelli-io/tests/shared/mod.rs"]
mod shared;

/// The folder of the shared fixtures (`[SHARED]` in the snapshots), when present.
fn shared_root() -> Option<PathBuf> {
    let probe = shared::shared_file("fixtures/opensim/README.md")?;
    Some(
        probe
            .ancestors()
            .nth(3)
            .expect("shared/fixtures/opensim/README.md has three ancestors")
            .canonicalize()
            .expect("the shared folder has a canonical path"),
    )
}

/// The arguments with `$SHARED` replaced by the shared folder.
fn expand(args: &[&str], shared: Option<&Path>) -> Vec<String> {
    args.iter()
        .map(|a| match shared {
            Some(root) => a.replace("$SHARED", &root.display().to_string()),
            None => a.to_string(),
        })
        .collect()
}

/// Text with the run's folders and timings replaced by placeholders.
fn redact(text: &str, tmp: &Path, shared: Option<&Path>) -> String {
    let mut text = text.replace(&tmp.display().to_string(), "[TMP]");
    if let Some(root) = shared {
        text = text.replace(&root.display().to_string(), "[SHARED]");
    }
    // A line that names a time per frame: the IK summary's rows.
    let rows = Regex::new(r"(?m)^(\s*(?:whole run, )?ms per frame\s+)\S+").unwrap();
    let text = rows.replace_all(&text, "${1}[ms]");
    // The ID summary's row under its header: frames, first, last, then the two timings, with the
    // padding before them, which a timing's width changes.
    let id_row =
        Regex::new(r"(?m)^(\s+\d+\s+-?\d+\.\d+\s+-?\d+\.\d+\s+)\d+\.\d+(\s+)\d+\.\d+").unwrap();
    let text = id_row.replace_all(&text, "${1}[ms]${2}[ms]");
    // A timing's width sets the ID summary's column widths: its header and row are compared
    // with their runs of spaces made one.
    let spaces = Regex::new(r" {2,}").unwrap();
    text.lines()
        .map(|line| {
            let header = line.contains("first s") && line.contains("ms per frame");
            if header || line.matches("[ms]").count() == 2 {
                spaces.replace_all(line.trim_start(), " ").into_owned()
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + if text.ends_with('\n') { "\n" } else { "" }
}

/// JSON keys whose values are timings.
const TIMING_KEYS: [&str; 3] = ["ms_per_frame", "run_ms_per_frame", "solve_time_s"];

/// `value` with every float rounded to 10 significant digits and timings redacted.
fn normalise(value: &mut Value) {
    match value {
        Value::Number(n) if !n.is_i64() && !n.is_u64() => {
            let x = n.as_f64().expect("a JSON number is an f64");
            let rounded: f64 = format!("{x:.9e}")
                .parse()
                .expect("a formatted f64 reads back");
            *value = serde_json::Number::from_f64(rounded).map_or(Value::Null, Value::Number);
        }
        Value::Array(items) => items.iter_mut().for_each(normalise),
        Value::Object(map) => {
            for (key, v) in map.iter_mut() {
                if TIMING_KEYS.contains(&key.as_str()) {
                    *v = Value::String("[ms]".into());
                } else {
                    normalise(v);
                }
            }
        }
        _ => {}
    }
}

/// Runs `borelli ARGS --format FORMAT` in a fresh folder (after `prepare` has put files there)
/// and returns what it printed (`None` when a fixture it needs is absent), redacted; JSON normalised and pretty-printed.
fn run(args: &[&str], format: &str, prepare: &dyn Fn(&Path) -> bool) -> Option<String> {
    let shared = if args.iter().any(|a| a.contains("$SHARED")) {
        Some(shared_root()?)
    } else {
        None
    };
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().canonicalize().unwrap();
    if !prepare(&tmp) {
        return None;
    }
    let mut all = expand(args, shared.as_deref());
    all.extend(["--format".to_string(), format.to_string()]);
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    let o = borelli_in(&tmp, &all);
    assert!(
        o.status.success(),
        "borelli {} failed: {}",
        all.join(" "),
        stderr(&o)
    );
    let text = redact(&stdout(&o), &tmp, shared.as_deref());
    if format != "json" {
        return Some(text);
    }
    match serde_json::from_str::<Value>(&text) {
        Ok(mut value) => {
            normalise(&mut value);
            Some(serde_json::to_string_pretty(&value).unwrap() + "\n")
        }
        // Not JSON (a command that ignores --format json): snapshot it as printed.
        Err(_) => Some(text),
    }
}

fn nothing(_: &Path) -> bool {
    true
}

/// Snapshots of one tour command in table and JSON format, named `NAME_table` and `NAME_json`.
macro_rules! tour {
    ($name:ident, [$($arg:expr),* $(,)?]) => {
        tour!($name, [$($arg),*], nothing);
    };
    ($name:ident, [$($arg:expr),* $(,)?], $prepare:expr) => {
        #[test]
        fn $name() {
            let args: &[&str] = &[$($arg),*];
            for format in ["table", "json"] {
                if let Some(text) = run(args, format, &$prepare) {
                    insta::assert_snapshot!(format!("{}_{format}", stringify!($name)), text);
                }
            }
        }
    };
}

/// A C3D of the gait2354 walk (Z-up lab, two force platforms) as `walk.c3d` in `dir`; false
/// when the walk's fixtures are absent.
fn walk_c3d(dir: &Path) -> bool {
    let fixture = |f: &str| shared::shared_file(&format!("fixtures/opensim/gait2354/{f}"));
    let (Some(trc), Some(grf)) = (
        fixture("subject01_walk1.trc"),
        fixture("subject01_walk1_grf.mot"),
    ) else {
        return false;
    };
    gait_c3d::write_gait_c3d(
        &trc,
        &grf,
        &dir.join("walk.c3d"),
        &[],
        gait_c3d::Storage::Float,
    );
    true
}

tour!(examples, ["examples"]);
tour!(examples_one, ["examples", "4.2-fpk-snapshot"]);
tour!(model_info, ["model", "info", "notesbook-arm"]);
tour!(model_mobility, ["model", "mobility", "notesbook-arm"]);
tour!(
    fk,
    [
        "fk",
        "notesbook-arm",
        "--set",
        "shoulder_flexion=-135",
        "--set",
        "elbow_flexion=90",
        "--set",
        "wrist_flexion=45"
    ]
);
tour!(
    ik_arm,
    [
        "ik",
        "notesbook-arm",
        "--target",
        "hand_tip=0.085,-0.426",
        "--orientation",
        "hand=0",
        "--subject",
        "female"
    ]
);
tour!(
    ik_setup,
    [
        "ik",
        "--setup",
        "$SHARED/fixtures/opensim/gait2354/subject01_Setup_IK.xml",
        "--output",
        "walk_ik.mot"
    ]
);
tour!(
    anatomy_muscles,
    ["anatomy", "muscles", "--joint", "knee", "--action", "flexion"]
);
tour!(
    anatomy_range_of_motion,
    ["anatomy", "range-of-motion", "elbow"]
);
tour!(
    anthropometry,
    [
        "anthropometry",
        "--subject",
        "male",
        "--height",
        "1.78",
        "--mass",
        "75",
        "--segment",
        "forearm"
    ]
);
tour!(simulate_default, ["simulate"]);
tour!(
    simulate_ipk,
    [
        "simulate",
        "notesbook-arm",
        "--subject",
        "female",
        "--trajectory",
        "ipk",
        "--output",
        "female-ipk"
    ]
);
tour!(
    cg,
    [
        "cg",
        "notesbook-arm",
        "--segment",
        "forearm",
        "--segment",
        "hand",
        "--set",
        "elbow_flexion=90"
    ]
);
tour!(
    statics_single,
    [
        "statics",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=30",
        "--load",
        "hand_tip=0,-22.24",
        "--method",
        "single",
        "--muscle",
        "biceps"
    ]
);
tour!(
    statics_static_opt,
    [
        "statics",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=30",
        "--load",
        "hand_tip=0,-22.24",
        "--method",
        "static-opt"
    ]
);
tour!(statics_study, ["statics", "--study", "notesbook-elbow"]);
tour!(
    model_info_urdf,
    [
        "model",
        "info",
        "$SHARED/bench/humanoid.urdf",
        "--freeflyer"
    ]
);
tour!(
    muscle_analyze_arm26,
    [
        "muscle",
        "analyze",
        "$SHARED/fixtures/opensim/arm26/arm26.osim",
        "--trajectory",
        "cycloidal:r_elbow_flex=0..130:1"
    ]
);
tour!(
    id_muscles,
    [
        "id",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=31",
        "--speed",
        "elbow_flexion=361.5",
        "--acceleration",
        "elbow_flexion=3192",
        "--load",
        "hand_tip=0,-22.24",
        "--method",
        "single",
        "--muscle",
        "biceps"
    ]
);
tour!(
    id_setup,
    [
        "id",
        "--setup",
        "$SHARED/fixtures/opensim/gait2354/subject01_Setup_InverseDynamics.xml",
        "--coordinates",
        "$SHARED/fixtures/opensim/gait2354/OutputReference/subject01_walk1_ik.mot",
        "--output",
        "inverse_dynamics.sto"
    ]
);
tour!(
    fd_falling_arm,
    [
        "fd",
        "notesbook-arm",
        "--set",
        "shoulder_flexion=-30",
        "--duration",
        "2",
        "--output",
        "falling-arm"
    ]
);
tour!(
    fd_excitation,
    [
        "fd",
        "notesbook-elbow",
        "--set",
        "elbow_flexion=90",
        "--excitation",
        "biceps=step:0.1:1",
        "--tendon",
        "compliant"
    ]
);
tour!(muscle_curves, ["muscle", "curves"]);
tour!(
    muscle_analyze_elbow,
    [
        "muscle",
        "analyze",
        "notesbook-elbow",
        "--trajectory",
        "cycloidal:elbow_flexion=0..145:2",
        "--activation",
        "1",
        "--tendon",
        "compliant"
    ]
);
tour!(model_export, ["model", "export", "notesbook-arm"]);
tour!(
    convert_c3d,
    [
        "convert",
        "walk.c3d",
        "--c3d-axes",
        "x:-90",
        "--c3d-threshold",
        "20",
        "--output",
        "walk"
    ],
    walk_c3d
);
tour!(
    muscle_analyze_walk,
    [
        "muscle",
        "analyze",
        "$SHARED/fixtures/opensim/gait2354/subject01_simbody.osim",
        "--motion",
        "$SHARED/fixtures/opensim/gait2354/OutputReference/subject01_walk1_ik.mot",
        "--lowpass",
        "6",
        "--time-range",
        "0.5",
        "1.5",
        "--output",
        "walk-muscles"
    ]
);
tour!(dynamics_check, ["dynamics-check", "whole-body"]);
