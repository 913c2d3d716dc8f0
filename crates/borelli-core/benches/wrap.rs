//! One straight segment wrapped over each wrap surface, ns per call: `wrap_segment` on arm26-sized
//! shapes (a 16 mm cylinder, a 35 × 20 × 20 mm ellipsoid with OpenSim's `hybrid` plane, once along
//! its long axis where the plane comes from one nearest point and once at 45° to it where it comes
//! from the 298-point fan, a 20 mm sphere, a torus with a 10 mm tube), cycling over 64 segments
//! that all wrap. And `wrap_path` over
//! a three-wrap path like arm26's TRIlong.

use borelli_core::kinematics::wrap::{wrap_path, wrap_segment, PlacedWrap, WrappedPath};
use borelli_core::model::{Quadrant, WrapShape};
use borelli_core::spatial::{Transform, Vec3};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

/// 64 segments crossing the origin's neighbourhood from −x to +x at varied heights and slants.
fn segments(reach: f64, offset: f64) -> Vec<(Vec3, Vec3)> {
    (0..64)
        .map(|i| {
            let u = i as f64 / 63.0;
            let p = Vec3::new(-reach, offset * (0.2 + 0.6 * u), 0.01 * (u - 0.5));
            let s = Vec3::new(reach, offset * (0.6 - 0.4 * u), 0.02 * (0.5 - u));
            (p, s)
        })
        .collect()
}

fn bench_segments(c: &mut Criterion) {
    let cases = [
        (
            "sphere",
            WrapShape::Sphere { radius: 0.02 },
            segments(0.1, 0.015),
        ),
        (
            "cylinder",
            WrapShape::Cylinder {
                radius: 0.016,
                length: 0.2,
            },
            segments(0.1, 0.012),
        ),
        (
            "ellipsoid",
            WrapShape::Ellipsoid {
                semi_axes: Vec3::new(0.035, 0.02, 0.02),
            },
            segments(0.1, 0.015),
        ),
        (
            "ellipsoid_fan",
            WrapShape::Ellipsoid {
                semi_axes: Vec3::new(0.035, 0.02, 0.02),
            },
            (0..64)
                .map(|i| {
                    let u = i as f64 / 63.0;
                    let across = Vec3::new(-0.006, 0.006, 0.004 * (u - 0.5)) * (0.5 + u);
                    (
                        Vec3::new(-0.07, -0.07, 0.0) + across,
                        Vec3::new(0.07, 0.07, 0.0) + across,
                    )
                })
                .collect(),
        ),
        (
            "torus",
            WrapShape::Torus {
                inner_radius: 0.01,
                outer_radius: 0.05,
            },
            (0..64)
                .map(|i| {
                    let u = i as f64 / 63.0;
                    (
                        Vec3::new(0.043 + 0.004 * u, 0.002, 0.05),
                        Vec3::new(0.045, -0.002 * u, -0.05),
                    )
                })
                .collect(),
        ),
    ];
    for (name, shape, segments) in &cases {
        assert!(segments
            .iter()
            .all(|(p, s)| wrap_segment(shape, Quadrant::All, p, s).is_some()));
        let mut i = 0;
        c.bench_function(&format!("wrap/segment/{name}"), |b| {
            b.iter(|| {
                let (p, s) = &segments[i % segments.len()];
                i += 1;
                wrap_segment(black_box(shape), Quadrant::All, black_box(p), black_box(s))
            })
        });
    }
}

fn bench_path(c: &mut Criterion) {
    let cylinder = WrapShape::Cylinder {
        radius: 0.016,
        length: 0.2,
    };
    let ellipsoid = WrapShape::Ellipsoid {
        semi_axes: Vec3::new(0.035, 0.02, 0.02),
    };
    let small = WrapShape::Cylinder {
        radius: 0.003,
        length: 0.2,
    };
    let points = [
        Vec3::new(-0.3, 0.012, 0.0),
        Vec3::new(-0.15, 0.01, 0.0),
        Vec3::new(0.0, 0.012, 0.0),
        Vec3::new(0.15, 0.011, 0.0),
        Vec3::new(0.3, 0.01, 0.0),
    ];
    let wraps = [
        PlacedWrap {
            shape: &cylinder,
            quadrant: Quadrant::All,
            pose: Transform::from_translation(Vec3::new(0.22, 0.0, 0.0)),
            range: None,
        },
        PlacedWrap {
            shape: &ellipsoid,
            quadrant: Quadrant::Positive(1),
            pose: Transform::from_translation(Vec3::new(-0.08, 0.0, 0.0)),
            range: None,
        },
        PlacedWrap {
            shape: &small,
            quadrant: Quadrant::Positive(1),
            pose: Transform::from_translation(Vec3::new(-0.22, 0.0, 0.0)),
            range: None,
        },
    ];
    let mut out = WrappedPath::with_capacity(points.len(), wraps.len());
    c.bench_function("wrap/path/three_wraps", |b| {
        b.iter(|| {
            wrap_path(black_box(&points), black_box(&wraps), &mut out);
            out.length
        })
    });
}

criterion_group!(benches, bench_segments, bench_path);
criterion_main!(benches);
