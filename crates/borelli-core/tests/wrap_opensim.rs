//! Wrapped muscle lengths against OpenSim 4.6 on arm26 (OpenSim arm26, Holzbaur et al. 2005,
//! CC BY 3.0): `tests/data/arm26_wrap_reference.json`, written by
//! `bench/opensim_wrap_reference.py`, holds for a grid of shoulder and elbow angles the ground
//! positions of each wrapped muscle's path points, the wrap surfaces' poses in ground and OpenSim's
//! path lengths and tangent points. `wrap_path` is fed the same inputs.

use borelli_core::kinematics::wrap::{wrap_path, PathVertex, PlacedWrap, WrappedPath};
use borelli_core::model::{Quadrant, WrapShape};
use borelli_core::spatial::{Mat3, Transform, Vec3};
use serde_json::Value;

fn vec3(v: &Value) -> Vec3 {
    Vec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn quadrant(name: &str) -> Quadrant {
    let axis = |c: char| "xyz".find(c).unwrap();
    match name {
        "all" => Quadrant::All,
        _ if name.starts_with('-') => Quadrant::Negative(axis(name.chars().nth(1).unwrap())),
        _ => Quadrant::Positive(axis(name.trim_start_matches('+').chars().next().unwrap())),
    }
}

fn shape(v: &Value) -> WrapShape {
    match v["shape"].as_str().unwrap() {
        "cylinder" => WrapShape::Cylinder {
            radius: v["radius"].as_f64().unwrap(),
            length: v["length"].as_f64().unwrap(),
        },
        "ellipsoid" => WrapShape::Ellipsoid {
            semi_axes: vec3(&v["semi_axes"]),
        },
        "sphere" => WrapShape::Sphere {
            radius: v["radius"].as_f64().unwrap(),
        },
        other => panic!("unknown shape {other}"),
    }
}

fn pose(v: &Value) -> Transform {
    let r = &v["rotation"];
    let rotation = Mat3::from_fn(|i, j| r[i][j].as_f64().unwrap());
    Transform {
        rotation,
        translation: vec3(&v["translation"]),
    }
}

struct Comparison {
    muscle: String,
    worst_length: f64,
    worst_tangent: f64,
    worst_longer: f64,
    wrapped_poses: usize,
}

fn compare() -> Vec<Comparison> {
    let text = include_str!("data/arm26_wrap_reference.json");
    let data: Value = serde_json::from_str(text).unwrap();
    let objects = data["wrap_objects"].as_object().unwrap();
    let shapes: Vec<(String, WrapShape, Quadrant)> = objects
        .iter()
        .map(|(name, v)| {
            (
                name.clone(),
                shape(v),
                quadrant(v["quadrant"].as_str().unwrap()),
            )
        })
        .collect();
    let mut out = Vec::new();
    for (muscle, wraps) in data["muscles"].as_object().unwrap() {
        let wraps = wraps.as_array().unwrap();
        let mut worst_length: f64 = 0.0;
        let mut worst_tangent: f64 = 0.0;
        let mut wrapped_poses = 0;
        let mut worst_longer = f64::NEG_INFINITY;
        for p in data["poses"].as_array().unwrap() {
            let m = &p["muscles"][muscle];
            let points: Vec<Vec3> = m["points"].as_array().unwrap().iter().map(vec3).collect();
            let placed: Vec<PlacedWrap> = wraps
                .iter()
                .map(|w| {
                    let name = w["object"].as_str().unwrap();
                    let (_, shape, quadrant) = shapes.iter().find(|s| s.0 == name).unwrap();
                    let range = &w["range"];
                    let (a, b) = (range[0].as_i64().unwrap(), range[1].as_i64().unwrap());
                    PlacedWrap {
                        shape,
                        quadrant: *quadrant,
                        pose: pose(&p["wrap_poses"][name]),
                        range: (a >= 1 && b >= 1).then(|| [a as usize - 1, b as usize - 1]),
                    }
                })
                .collect();
            let mut path = WrappedPath::with_capacity(points.len(), placed.len());
            wrap_path(&points, &placed, &mut path);
            let expected = m["length"].as_f64().unwrap();
            let error = (path.length - expected).abs();
            worst_length = worst_length.max(error);
            worst_longer = worst_longer.max(path.length - expected);
            let theirs = m["path"].as_array().unwrap();
            let tangents: Vec<Vec3> = theirs
                .iter()
                .filter(|v| v.get("wrap").is_some())
                .map(|v| vec3(&v["position"]))
                .collect();
            let ours: Vec<Vec3> = path
                .vertices
                .iter()
                .filter_map(|v| match v {
                    PathVertex::Tangent { position, .. } => Some(*position),
                    PathVertex::Point(_) => None,
                })
                .collect();
            if !tangents.is_empty() {
                wrapped_poses += 1;
            }
            if std::env::var("WRAP_DEBUG").is_ok() {
                eprintln!(
                    "{muscle} {} {}: ours {:.9} theirs {expected:.9} ({:+.2e}); tangents {} vs {}",
                    p["r_shoulder_elev"],
                    p["r_elbow_flex"],
                    path.length,
                    path.length - expected,
                    ours.len(),
                    tangents.len()
                );
            }
            if ours.len() == tangents.len() {
                for (a, b) in ours.iter().zip(&tangents) {
                    worst_tangent = worst_tangent.max((a - b).norm());
                }
            } else {
                worst_tangent = f64::INFINITY;
            }
        }
        out.push(Comparison {
            muscle: muscle.clone(),
            worst_length,
            worst_tangent,
            worst_longer,
            wrapped_poses,
        });
    }
    out
}

fn comparison(muscle: &str) -> Comparison {
    let all = compare();
    for c in &all {
        eprintln!(
            "{}: worst length error {:.2e} m, worst tangent point {:.2e} m, {} wrapped poses, \
             Borelli longer by at most {:.2e} m",
            c.muscle, c.worst_length, c.worst_tangent, c.wrapped_poses, c.worst_longer
        );
    }
    all.into_iter().find(|c| c.muscle == muscle).unwrap()
}

/// TRIlat, TRImed and BRA wrap over the TRI cylinder only. Borelli's helices are exactly tangent;
/// OpenSim 4.6 keeps its first guess of the tangent points for a path with one wrap (up to 0.9 mm
/// off), so its paths are slightly longer, never shorter, and wrap in the same poses.
#[test]
fn arm26_cylinder_wrapped_lengths_match_opensim() {
    for muscle in ["TRIlat", "TRImed", "BRA"] {
        let c = comparison(muscle);
        assert!(
            c.wrapped_poses >= 10,
            "{muscle}: {} wrapped poses",
            c.wrapped_poses
        );
        assert!(
            c.worst_tangent.is_finite(),
            "{muscle}: wraps in other poses than OpenSim"
        );
        assert!(c.worst_length < 3e-5, "{muscle}: {:.2e} m", c.worst_length);
        assert!(
            c.worst_longer < 1e-12,
            "{muscle}: longer than OpenSim by {:.2e} m",
            c.worst_longer
        );
    }
}

/// BIClong wraps over the BIClonghh ellipsoid (`hybrid`, range 2 3): the same wrapping plane as
/// OpenSim, with the exact section arc where OpenSim sums 1 mm chords.
#[test]
fn arm26_ellipsoid_wrapped_lengths_match_opensim() {
    let c = comparison("BIClong");
    assert!(c.wrapped_poses >= 20, "{} wrapped poses", c.wrapped_poses);
    assert!(
        c.worst_tangent < 1e-5,
        "tangent points {:.2e} m apart",
        c.worst_tangent
    );
    assert!(c.worst_length < 5e-6, "{:.2e} m", c.worst_length);
}
