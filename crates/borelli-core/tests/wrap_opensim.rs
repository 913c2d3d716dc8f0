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
        "torus" => WrapShape::Torus {
            inner_radius: v["inner_radius"].as_f64().unwrap(),
            outer_radius: v["outer_radius"].as_f64().unwrap(),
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
    /// Worst length error over the poses where OpenSim's path does not touch TRIlonghh, m.
    worst_length_without_hh: f64,
    worst_length: f64,
    worst_tangent: f64,
    worst_longer: f64,
    wrapped_poses: usize,
    /// Per pose: elbow angle (rad), Borelli's and OpenSim's lengths (m), and how many tangent
    /// points each has.
    per_pose: Vec<(f64, f64, f64, usize, usize)>,
}

fn reference() -> Value {
    serde_json::from_str(include_str!("data/arm26_wrap_reference.json")).unwrap()
}

/// Every wrapped muscle of one model in the reference file (`data` is the file or its
/// `sphere_variant`).
fn compare(data: &Value) -> Vec<Comparison> {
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
        let mut worst_length_without_hh: f64 = 0.0;
        let mut per_pose = Vec::new();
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
            if !theirs.iter().any(|v| v["wrap"] == "TRIlonghh") {
                worst_length_without_hh = worst_length_without_hh.max(error);
            }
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
            per_pose.push((
                p["r_elbow_flex"].as_f64().unwrap(),
                path.length,
                expected,
                ours.len(),
                tangents.len(),
            ));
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
            worst_length_without_hh,
            worst_length,
            worst_tangent,
            worst_longer,
            wrapped_poses,
            per_pose,
        });
    }
    out
}

fn comparison(muscle: &str) -> Comparison {
    comparison_in(&reference(), muscle)
}

fn comparison_in(data: &Value, muscle: &str) -> Comparison {
    let all = compare(data);
    for c in &all {
        eprintln!(
            "{}: worst length error {:.2e} m, worst tangent point {:.2e} m, {} wrapped poses, \
             Borelli longer by at most {:.2e} m",
            c.muscle, c.worst_length, c.worst_tangent, c.wrapped_poses, c.worst_longer
        );
    }
    all.into_iter().find(|c| c.muscle == muscle).unwrap()
}

/// arm26 with TRIlat and TRImed over an 18 mm sphere in place of TRI (unrestricted, and restricted
/// to its +x side): OpenSim's great circles are exact too, and the two agree to rounding.
#[test]
fn arm26_sphere_variant_lengths_match_opensim() {
    let data = reference();
    for muscle in ["TRIlat", "TRImed"] {
        let c = comparison_in(&data["sphere_variant"], muscle);
        assert!(
            c.wrapped_poses >= 20,
            "{muscle}: {} wrapped poses",
            c.wrapped_poses
        );
        assert!(
            c.worst_tangent < 1e-9,
            "{muscle}: tangent points {:.2e} m apart",
            c.worst_tangent
        );
        assert!(c.worst_length < 1e-9, "{muscle}: {:.2e} m", c.worst_length);
    }
}

/// arm26 with TRIlat threading a torus (8 mm tube, 20 mm centre circle) in place of TRI: where
/// both wrap (elbow 0.4 to 2.0 rad) the lengths agree to 1e-7 m. At 2.26 rad the last segment
/// crosses the torus plane 0.6 mm outside the centre circle: OpenSim still wraps it over the inner
/// side, Borelli counts it as not threading the ring.
#[test]
fn arm26_torus_variant_lengths_match_opensim() {
    let c = comparison_in(&reference()["torus_variant"], "TRIlat");
    let mut both = 0;
    for &(elbow, ours, theirs, n_ours, n_theirs) in &c.per_pose {
        if elbow < 2.2 {
            assert_eq!(n_ours, n_theirs, "elbow {elbow}: wraps differ");
            assert!(
                (ours - theirs).abs() < 1e-7,
                "elbow {elbow}: {:.2e} m",
                ours - theirs
            );
            both += usize::from(n_ours > 0);
        } else {
            assert_eq!((n_ours, n_theirs), (0, 2), "elbow {elbow}");
        }
    }
    assert!(both >= 25, "{both} poses wrapped by both");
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

/// TRIlong wraps over TRI, TRIlonghh (ellipsoid, quadrant z) and TRIlongglen (cylinder, quadrant x)
/// in turn, with repeated passes. Same wraps in every pose as OpenSim, and to 1e-5 m while
/// TRIlonghh is not touched. Where it is (shoulder 1.5 rad), OpenSim's tangent point from the
/// TRIlongglen side stops its iteration unconverged (the straight piece meets the surface 9° off
/// tangent, see `opensim_trilonghh_tangent_point_is_not_tangent`), and its path is 3.6 mm longer
/// than Borelli's exactly tangent one; never shorter.
#[test]
fn arm26_three_wrap_path_matches_opensim() {
    let c = comparison("TRIlong");
    assert!(c.wrapped_poses >= 20, "{} wrapped poses", c.wrapped_poses);
    assert!(
        c.worst_tangent.is_finite(),
        "wraps in other poses than OpenSim"
    );
    assert!(
        c.worst_length_without_hh < 1e-5,
        "{:.2e} m",
        c.worst_length_without_hh
    );
    assert!(c.worst_length < 4e-3, "{:.2e} m", c.worst_length);
    assert!(
        c.worst_longer < 1e-12,
        "longer than OpenSim by {:.2e} m",
        c.worst_longer
    );
}

/// The reason for the gap above, in OpenSim's own output: the piece from TRIlongglen's last
/// tangent point to TRIlonghh's first is not tangent to the ellipsoid there (cosine to the surface
/// normal about −0.16), while Borelli's pieces are tangent to 1e-9.
#[test]
fn opensim_trilonghh_tangent_point_is_not_tangent() {
    let data = reference();
    let semi_axes = vec3(&data["wrap_objects"]["TRIlonghh"]["semi_axes"]);
    let mut worst: f64 = 0.0;
    for p in data["poses"].as_array().unwrap() {
        let path = p["muscles"]["TRIlong"]["path"].as_array().unwrap();
        let Some(i) = path.iter().position(|v| v["wrap"] == "TRIlonghh") else {
            continue;
        };
        let frame = pose(&p["wrap_poses"]["TRIlonghh"]);
        let tangent = frame.inverse_transform_point(&vec3(&path[i]["position"]));
        let before = frame.inverse_transform_point(&vec3(&path[i - 1]["position"]));
        let normal = tangent
            .component_div(&semi_axes.component_mul(&semi_axes))
            .normalize();
        worst = worst.max(normal.dot(&(before - tangent).normalize()).abs());
    }
    assert!(
        worst > 0.1,
        "OpenSim's tangent point is tangent after all: cosine {worst}"
    );
}
