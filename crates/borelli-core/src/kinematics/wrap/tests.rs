use super::*;
use crate::spatial::rotation_about;
use approx::assert_relative_eq;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn sphere(radius: f64) -> WrapShape {
    WrapShape::Sphere { radius }
}

fn cylinder(radius: f64, length: f64) -> WrapShape {
    WrapShape::Cylinder { radius, length }
}

fn ellipsoid(a: f64, b: f64, c: f64) -> WrapShape {
    WrapShape::Ellipsoid {
        semi_axes: Vec3::new(a, b, c),
    }
}

/// Angle between two vectors, rad.
fn angle(u: &Vec3, v: &Vec3) -> f64 {
    (u.dot(v) / (u.norm() * v.norm())).clamp(-1.0, 1.0).acos()
}

/// Unit outward normal of a shape's surface at a point on it.
fn normal(shape: &WrapShape, x: &Vec3) -> Vec3 {
    match *shape {
        WrapShape::Sphere { .. } => x.normalize(),
        WrapShape::Cylinder { .. } => Vec3::new(x.x, x.y, 0.0).normalize(),
        WrapShape::Ellipsoid { semi_axes } => x
            .component_div(&semi_axes.component_mul(&semi_axes))
            .normalize(),
        WrapShape::Torus { outer_radius, .. } => {
            let xy = x.xy().normalize() * outer_radius;
            (x - Vec3::new(xy.x, xy.y, 0.0)).normalize()
        }
    }
}

/// How far a point is inside the solid (positive inside), m (exact for sphere and cylinder, the
/// level-set value scaled by the smallest semi-axis for an ellipsoid).
fn depth(shape: &WrapShape, x: &Vec3) -> f64 {
    match *shape {
        WrapShape::Sphere { radius } => radius - x.norm(),
        WrapShape::Cylinder { radius, .. } => radius - x.xy().norm(),
        WrapShape::Ellipsoid { semi_axes } => {
            (1.0 - x.component_div(&semi_axes).norm()) * semi_axes.min()
        }
        WrapShape::Torus {
            inner_radius,
            outer_radius,
        } => inner_radius - (x.xy().norm() - outer_radius).hypot(x.z),
    }
}

/// The checks every wrap must pass: tangent points on the surface, straight pieces tangent to it
/// (perpendicular to the normal) and outside it, and a path at least as long as the chord.
fn check_wrapping(shape: &WrapShape, p: &Vec3, s: &Vec3, w: &Wrapping) {
    for (end, t) in [(p, &w.first_tangent), (s, &w.last_tangent)] {
        assert!(
            depth(shape, t).abs() < 1e-12,
            "tangent point {t:?} off the surface"
        );
        let piece = (t - end).normalize();
        assert!(
            piece.dot(&normal(shape, t)).abs() < 1e-9,
            "straight piece {end:?} → {t:?} not tangent: {}",
            piece.dot(&normal(shape, t))
        );
        for i in 1..50 {
            let x = end + (i as f64 / 50.0) * (t - end);
            assert!(
                depth(shape, &x) < 1e-12,
                "straight piece passes inside at {x:?}"
            );
        }
    }
    assert!(w.arc_length >= 0.0);
    assert!(w.path_length(p, s) >= (s - p).norm() - 1e-12);
}

#[test]
fn sphere_symmetric_points_wrap_by_radius_times_angle() {
    let r = 0.02;
    let (l, y) = (0.1, 0.01);
    let (p, s) = (Vec3::new(-l, y, 0.0), Vec3::new(l, y, 0.0));
    let w = wrap_segment(&sphere(r), Quadrant::All, &p, &s).unwrap();
    // φ between p and s through the +y side; each tangent point is acos(r/|p|) from its end.
    let phi = PI - 2.0 * (y / l).atan();
    let alpha = (r / p.norm()).acos();
    assert_relative_eq!(w.arc_length, r * (phi - 2.0 * alpha), epsilon = 1e-15);
    assert_relative_eq!(w.first_tangent.y, w.last_tangent.y, epsilon = 1e-15);
    assert!(
        w.first_tangent.y > 0.0,
        "goes round the side the segment passes"
    );
    check_wrapping(&sphere(r), &p, &s, &w);
}

#[test]
fn sphere_missed_or_inside_gives_no_wrap() {
    let r = 0.02;
    let miss = wrap_segment(
        &sphere(r),
        Quadrant::All,
        &Vec3::new(-0.1, 0.03, 0.0),
        &Vec3::new(0.1, 0.03, 0.0),
    );
    assert_eq!(miss, None);
    let inside = classify(
        &sphere(r),
        Quadrant::All,
        &Vec3::new(0.0, 0.01, 0.0),
        &Vec3::new(0.1, 0.0, 0.0),
    );
    assert_eq!(inside, Outcome::Inside);
    // Both ends beyond the sphere on one side: the line meets it, the segment does not.
    let short = wrap_segment(
        &sphere(r),
        Quadrant::All,
        &Vec3::new(0.05, 0.0, 0.0),
        &Vec3::new(0.1, 0.001, 0.0),
    );
    assert_eq!(short, None);
}

#[test]
fn sphere_quadrant_sends_the_path_round_the_allowed_side() {
    let r = 0.02;
    let (p, s) = (Vec3::new(-0.1, -0.01, 0.0), Vec3::new(0.1, -0.01, 0.0));
    let near = wrap_segment(&sphere(r), Quadrant::Negative(1), &p, &s).unwrap();
    let far = wrap_segment(&sphere(r), Quadrant::Positive(1), &p, &s).unwrap();
    let phi = PI - 2.0 * (0.01f64 / 0.1).atan();
    let alpha = (r / p.norm()).acos();
    assert_relative_eq!(near.arc_length, r * (phi - 2.0 * alpha), epsilon = 1e-15);
    assert_relative_eq!(
        far.arc_length,
        r * (TAU - phi - 2.0 * alpha),
        epsilon = 1e-15
    );
    assert!(near.first_tangent.y < 0.0 && far.first_tangent.y > 0.0);
    check_wrapping(&sphere(r), &p, &s, &far);
}

#[test]
fn cylinder_helix_is_straight_on_the_unrolled_surface() {
    let r = 0.01;
    let (p, s) = (Vec3::new(-0.1, 0.005, -0.01), Vec3::new(0.1, 0.005, 0.02));
    let w = wrap_segment(&cylinder(r, 1.0), Quadrant::All, &p, &s).unwrap();
    let rho = p.xy().norm();
    let tangent = (rho * rho - r * r).sqrt();
    let turn = PI - 2.0 * (0.005f64 / 0.1).atan() - 2.0 * (r / rho).acos();
    let run = 2.0 * tangent + r * turn;
    assert_relative_eq!(w.path_length(&p, &s), run.hypot(0.03), epsilon = 1e-15);
    // The rise over the arc is its share of the run.
    assert_relative_eq!(
        w.last_tangent.z - w.first_tangent.z,
        0.03 * r * turn / run,
        epsilon = 1e-15
    );
    assert_relative_eq!(
        w.arc_length,
        (r * turn).hypot(0.03 * r * turn / run),
        epsilon = 1e-15
    );
    check_wrapping(&cylinder(r, 1.0), &p, &s, &w);
}

#[test]
fn cylinder_wraps_only_on_its_length() {
    let r = 0.01;
    let (p, s) = (Vec3::new(-0.1, 0.005, 0.04), Vec3::new(0.1, 0.005, 0.05));
    assert!(wrap_segment(&cylinder(r, 0.2), Quadrant::All, &p, &s).is_some());
    assert_eq!(
        wrap_segment(&cylinder(r, 0.05), Quadrant::All, &p, &s),
        None
    );
}

#[test]
fn cylinder_quadrant_rules() {
    let r = 0.01;
    let c = cylinder(r, 1.0);
    // Crossing the circle, ends on the +y side of the axis: +y quadrant wraps the short way,
    // −y sends it round the far side.
    let (p, s) = (Vec3::new(-0.1, 0.005, 0.0), Vec3::new(0.1, 0.005, 0.0));
    let plus = classify(&c, Quadrant::Positive(1), &p, &s);
    let Outcome::Mandatory(plus) = plus else {
        panic!("{plus:?}")
    };
    assert!(plus.first_tangent.y > 0.0);
    let minus = wrap_segment(&c, Quadrant::Negative(1), &p, &s).unwrap();
    assert!(minus.first_tangent.y < 0.0 && minus.arc_length > plus.arc_length);
    check_wrapping(&c, &p, &s, &minus);
    // From +x to −x, missing the circle but passing it on the forbidden −x side: a
    // non-mandatory wrap round +x.
    let (p, s) = (Vec3::new(0.03, -0.05, 0.0), Vec3::new(-0.05, 0.02, 0.0));
    assert_eq!(wrap_segment(&c, Quadrant::All, &p, &s), None);
    let Outcome::Wrapped(w) = classify(&c, Quadrant::Positive(0), &p, &s) else {
        panic!("expected a wrap");
    };
    assert!(w.first_tangent.x > 0.0 && w.last_tangent.x > 0.0);
    check_wrapping(&c, &p, &s, &w);
}

#[test]
fn ellipsoid_with_equal_semi_axes_is_the_sphere() {
    let r = 0.02;
    for (p, s) in [
        (Vec3::new(-0.1, 0.01, 0.003), Vec3::new(0.08, 0.012, -0.004)),
        (Vec3::new(0.01, -0.09, 0.005), Vec3::new(-0.02, 0.07, 0.003)),
        (Vec3::new(0.03, 0.02, -0.1), Vec3::new(-0.01, 0.005, 0.1)),
    ] {
        let a = wrap_segment(&sphere(r), Quadrant::All, &p, &s).unwrap();
        let b = wrap_segment(&ellipsoid(r, r, r), Quadrant::All, &p, &s).unwrap();
        assert_relative_eq!(a.arc_length, b.arc_length, epsilon = 1e-12);
        assert_relative_eq!(a.first_tangent, b.first_tangent, epsilon = 1e-12);
        assert_relative_eq!(a.last_tangent, b.last_tangent, epsilon = 1e-12);
    }
}

#[test]
fn ellipsoid_paths_are_tangent_and_outside() {
    let e = ellipsoid(0.035, 0.02, 0.025);
    for (p, s) in [
        (Vec3::new(-0.1, 0.01, 0.003), Vec3::new(0.08, 0.012, -0.004)),
        (Vec3::new(0.01, -0.09, 0.005), Vec3::new(-0.02, 0.07, 0.003)),
        (Vec3::new(0.03, 0.02, -0.1), Vec3::new(-0.01, 0.005, 0.1)),
        (Vec3::new(-0.06, -0.05, 0.01), Vec3::new(0.07, 0.04, -0.01)),
    ] {
        let w = wrap_segment(&e, Quadrant::All, &p, &s).unwrap();
        check_wrapping(&e, &p, &s, &w);
        let w = wrap_segment(&e, Quadrant::Positive(2), &p, &s).unwrap();
        check_wrapping(&e, &p, &s, &w);
    }
}

#[test]
fn torus_in_a_meridian_plane_wraps_the_tube_circle() {
    let (r, big_r) = (0.01, 0.05);
    let torus = WrapShape::Torus {
        inner_radius: r,
        outer_radius: big_r,
    };
    // Threading the ring at x = 0.045, the tube's inner side at x = 0.04 to 0.05.
    let (p, s) = (Vec3::new(0.045, 0.0, 0.05), Vec3::new(0.045, 0.0, -0.05));
    let w = wrap_segment(&torus, Quadrant::All, &p, &s).unwrap();
    let centre = Vec3::new(big_r, 0.0, 0.0);
    let (pc, sc) = (p - centre, s - centre);
    let expected = r * (angle(&pc, &sc) - 2.0 * (r / pc.norm()).acos());
    assert_relative_eq!(w.arc_length, expected, epsilon = 1e-15);
    assert!(w.first_tangent.x < big_r, "over the tube's inner side");
    check_wrapping(&torus, &p, &s, &w);
    // Through the hole clear of the tube: no wrap.
    assert_eq!(
        wrap_segment(
            &torus,
            Quadrant::All,
            &Vec3::new(0.03, 0.0, 0.05),
            &Vec3::new(0.03, 0.0, -0.05)
        ),
        None
    );
}

/// The wrapped length is 1-Lipschitz in p (moving p by δ changes the shortest path by at most
/// |δ|): no jumps as p sweeps across each shape.
#[test]
fn wrapped_length_is_continuous_as_p_moves() {
    let shapes = [
        sphere(0.02),
        cylinder(0.02, 1.0),
        ellipsoid(0.035, 0.02, 0.025),
    ];
    let s = Vec3::new(0.1, 0.004, 0.01);
    for shape in &shapes {
        let length = |p: &Vec3| {
            wrap_segment(shape, Quadrant::All, p, &s)
                .map_or((s - p).norm(), |w| w.path_length(p, &s))
        };
        let steps = 400;
        let mut last: Option<(Vec3, f64)> = None;
        for i in 0..=steps {
            let y = -0.015 + 0.03 * i as f64 / steps as f64;
            let p = Vec3::new(-0.1, y, -0.01);
            let l = length(&p);
            if let Some((q, m)) = last {
                assert!(
                    (l - m).abs() <= (p - q).norm() * (1.0 + 1e-6) + 1e-12,
                    "{shape:?} jumps at y = {y}: {m} → {l}"
                );
            }
            last = Some((p, l));
        }
    }
}

#[test]
fn path_wraps_the_segment_in_range_and_adds_the_arc() {
    let r = 0.01;
    let shape = cylinder(r, 1.0);
    let pose = Transform {
        rotation: rotation_about(&Vec3::x(), FRAC_PI_2),
        translation: Vec3::new(0.0, 0.2, 0.0),
    };
    // Cylinder axis along ground −Y... rotated: surface Z is ground −Y; the middle segment crosses it.
    let points = [
        Vec3::new(-0.1, 0.4, 0.005),
        Vec3::new(-0.1, 0.2, 0.005),
        Vec3::new(0.1, 0.2, 0.005),
        Vec3::new(0.1, 0.0, 0.005),
    ];
    let placed = [PlacedWrap {
        shape: &shape,
        quadrant: Quadrant::All,
        pose,
        range: None,
    }];
    let mut out = WrappedPath::with_capacity(points.len(), 1);
    let capacity = out.vertices.capacity();
    wrap_path(&points, &placed, &mut out);
    let local = |x: &Vec3| pose.inverse_transform_point(x);
    let w = wrap_segment(
        &shape,
        Quadrant::All,
        &local(&points[1]),
        &local(&points[2]),
    )
    .unwrap();
    let expected = 0.2 + w.path_length(&local(&points[1]), &local(&points[2])) + 0.2;
    assert_relative_eq!(out.length, expected, epsilon = 1e-15);
    assert_eq!(out.vertices.len(), 6);
    assert_eq!(out.vertices[1], PathVertex::Point(1));
    assert!(matches!(
        out.vertices[2],
        PathVertex::Tangent { wrap: 0, .. }
    ));
    assert!(matches!(
        out.vertices[3],
        PathVertex::Tangent { wrap: 0, .. }
    ));
    assert_relative_eq!(
        out.position(&points, 2),
        pose.transform_point(&w.first_tangent),
        epsilon = 1e-15
    );
    assert_relative_eq!(out.arc_length(0), w.arc_length, epsilon = 1e-15);
    // A range that leaves out the crossing segment: the straight polyline.
    let ranged = [PlacedWrap {
        range: Some([2, 3]),
        ..placed[0]
    }];
    wrap_path(&points, &ranged, &mut out);
    assert_eq!(out.vertices.len(), 4);
    assert_relative_eq!(out.length, 0.2 + 0.2 + 0.2, epsilon = 1e-15);
    assert_eq!(out.vertices.capacity(), capacity, "buffers are reused");
}

#[test]
fn path_with_two_wraps_sees_the_first_wraps_tangent_points() {
    // Two spheres in a row along the path: the second wraps the piece after the first's arc.
    let (a, b) = (sphere(0.02), sphere(0.02));
    let points = [Vec3::new(-0.2, 0.01, 0.0), Vec3::new(0.2, 0.01, 0.0)];
    let placed = [
        PlacedWrap {
            shape: &a,
            quadrant: Quadrant::All,
            pose: Transform::from_translation(Vec3::new(-0.05, 0.0, 0.0)),
            range: None,
        },
        PlacedWrap {
            shape: &b,
            quadrant: Quadrant::All,
            pose: Transform::from_translation(Vec3::new(0.05, 0.0, 0.0)),
            range: None,
        },
    ];
    let mut out = WrappedPath::with_capacity(2, 2);
    wrap_path(&points, &placed, &mut out);
    let kinds: Vec<Option<usize>> = out
        .vertices
        .iter()
        .map(|v| match v {
            PathVertex::Point(_) => None,
            PathVertex::Tangent { wrap, .. } => Some(*wrap),
        })
        .collect();
    assert_eq!(kinds, [None, Some(0), Some(0), Some(1), Some(1), None]);
    assert!(out.length > 0.4);
    assert!(out.arc_length(0) > 0.0 && out.arc_length(1) > 0.0);
}

mod random {
    use super::*;
    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = Vec3> {
        (-0.1..0.1f64, -0.1..0.1f64, -0.1..0.1f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn quadrant() -> impl Strategy<Value = Quadrant> {
        prop_oneof![
            Just(Quadrant::All),
            (0..3usize).prop_map(Quadrant::Positive),
            (0..3usize).prop_map(Quadrant::Negative),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Any wrap of any segment over any shape, with any quadrant: tangent points on the
        /// surface, straight pieces tangent to it and outside it, never shorter than the chord.
        #[test]
        fn every_wrap_is_tangent_outside_and_no_shorter_than_the_chord(
            p in point(), s in point(), q in quadrant(), k in 0..3usize,
        ) {
            let shapes = [sphere(0.03), cylinder(0.03, 0.12), ellipsoid(0.045, 0.025, 0.03)];
            let shape = shapes[k];
            if let Some(w) = wrap_segment(&shape, q, &p, &s) {
                prop_assert!(w.arc_length.is_finite());
                check_wrapping(&shape, &p, &s, &w);
            }
        }

        /// A segment threading a torus in a meridian plane (one holding the torus axis), turned
        /// about the axis: exact over the tube, and the ring's own circle when it wraps.
        #[test]
        fn torus_threads_in_meridian_planes(
            x1 in 0.0..0.08f64, z1 in 0.01..0.1f64, x2 in 0.0..0.08f64, z2 in -0.1..-0.01f64,
            turn in -PI..PI,
        ) {
            let torus = WrapShape::Torus { inner_radius: 0.015, outer_radius: 0.04 };
            let r = rotation_about(&Vec3::z(), turn);
            let (p, s) = (r * Vec3::new(x1, 0.0, z1), r * Vec3::new(x2, 0.0, z2));
            if let Some(w) = wrap_segment(&torus, Quadrant::All, &p, &s) {
                check_wrapping(&torus, &p, &s, &w);
                let centre = r * Vec3::new(0.04, 0.0, 0.0);
                let (pc, sc) = (p - centre, s - centre);
                let expected =
                    0.015 * (angle(&pc, &sc) - (0.015 / pc.norm()).acos() - (0.015 / sc.norm()).acos());
                prop_assert!((w.arc_length - expected).abs() < 1e-12);
            }
        }

        /// Without a quadrant a segment that misses the surface is never wrapped, and a segment
        /// through a sphere or an ellipsoid always is (both ends outside).
        #[test]
        fn wraps_exactly_the_segments_through_the_surface(p in point(), s in point(), k in 0..2usize) {
            let semi_axes = [Vec3::repeat(0.03), Vec3::new(0.045, 0.025, 0.03)][k];
            let shape = [sphere(0.03), ellipsoid(0.045, 0.025, 0.03)][k];
            prop_assume!(depth(&shape, &p) < 0.0 && depth(&shape, &s) < 0.0);
            // Scaled by the semi-axes the surface is the unit sphere and the segment a segment:
            // its closest approach to the centre, exactly, says whether it passes through.
            let (a, b) = (p.component_div(&semi_axes), s.component_div(&semi_axes));
            let t = (-a.dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            let closest = (a + t * (b - a)).norm();
            let wrapped = wrap_segment(&shape, Quadrant::All, &p, &s).is_some();
            if closest < 1.0 - 1e-9 {
                prop_assert!(wrapped || (p.normalize().dot(&s.normalize()) - 1.0).abs() < 1e-4);
            }
            if closest > 1.0 + 1e-9 {
                prop_assert!(!wrapped);
            }
        }
    }
}
