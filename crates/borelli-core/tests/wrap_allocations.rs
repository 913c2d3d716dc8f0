//! Wrapping allocates nothing per call: `wrap_segment` on every shape, and `wrap_path` into a
//! `WrappedPath` made once.

mod counting_allocator;
use counting_allocator::allocations;

use borelli_core::kinematics::wrap::{wrap_path, wrap_segment, PlacedWrap, WrappedPath};
use borelli_core::model::{Quadrant, WrapShape};
use borelli_core::spatial::{Transform, Vec3};

#[test]
fn wrapping_allocates_nothing() {
    let sphere = WrapShape::Sphere { radius: 0.02 };
    let cylinder = WrapShape::Cylinder {
        radius: 0.016,
        length: 0.2,
    };
    let ellipsoid = WrapShape::Ellipsoid {
        semi_axes: Vec3::new(0.035, 0.02, 0.02),
    };
    let torus = WrapShape::Torus {
        inner_radius: 0.01,
        outer_radius: 0.05,
    };
    let points = [
        Vec3::new(-0.3, 0.012, 0.0),
        Vec3::new(-0.15, 0.01, 0.0),
        Vec3::new(0.0, 0.012, 0.0),
        Vec3::new(0.3, 0.01, 0.0),
    ];
    let wraps = [
        PlacedWrap {
            shape: &cylinder,
            quadrant: Quadrant::All,
            pose: Transform::from_translation(Vec3::new(0.15, 0.0, 0.0)),
            range: None,
        },
        PlacedWrap {
            shape: &ellipsoid,
            quadrant: Quadrant::Positive(1),
            pose: Transform::from_translation(Vec3::new(-0.08, 0.0, 0.0)),
            range: Some([0, 2]),
        },
    ];
    let mut out = WrappedPath::with_capacity(points.len(), wraps.len());
    wrap_path(&points, &wraps, &mut out);
    let mut total = 0.0;
    let before = allocations();
    for i in 0..20 {
        let y = 0.002 * i as f64;
        let (p, s) = (Vec3::new(-0.1, y, 0.001), Vec3::new(0.1, y, -0.001));
        for shape in [&sphere, &cylinder, &ellipsoid] {
            total += wrap_segment(shape, Quadrant::All, &p, &s).map_or(0.0, |w| w.arc_length);
        }
        let (p, s) = (Vec3::new(0.045, y, 0.05), Vec3::new(0.045, 0.0, -0.05));
        total += wrap_segment(&torus, Quadrant::All, &p, &s).map_or(0.0, |w| w.arc_length);
        wrap_path(&points, &wraps, &mut out);
        total += out.length;
    }
    assert_eq!(allocations() - before, 0);
    assert!(total > 0.0);
}
