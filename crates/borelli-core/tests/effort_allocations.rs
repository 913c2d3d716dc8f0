//! A least-effort solve on a prepared workspace allocates nothing, cold or warm, for the
//! exponents 2 and 3 (a static optimization solves every frame of a trial in one workspace).

mod counting_allocator;
use counting_allocator::allocations;

mod statics_common;

use borelli_core::statics::solvers::{minimize_effort, EffortWorkspace};
use nalgebra::DMatrix;

#[test]
fn a_solve_on_a_prepared_workspace_allocates_nothing() {
    for (seed, muscles, joints) in [(1u64, 6, 2), (2, 40, 10), (5, 12, 4)] {
        let p = statics_common::limb_problem(seed, muscles, joints);
        // Muscles between a floor of 0.01 and 1, and an unbounded reserve on every row, so that
        // every right-hand side can be met.
        let rows = p.a.nrows();
        let mut a = DMatrix::zeros(rows, muscles + rows);
        a.columns_mut(0, muscles)
            .copy_from(&p.a.columns(0, muscles));
        for k in 0..rows {
            a[(k, muscles + k)] = 1.0;
        }
        let mut lower = vec![0.01; muscles];
        let mut upper = vec![1.0; muscles];
        lower.extend(std::iter::repeat_n(f64::NEG_INFINITY, rows));
        upper.extend(std::iter::repeat_n(f64::INFINITY, rows));
        for exponent in [2.0, 3.0] {
            let mut ws = EffortWorkspace::new(rows, a.ncols());
            for _ in 0..2 {
                let before = allocations();
                let s = minimize_effort(&a, &p.b, &lower, &upper, exponent, &mut ws).unwrap();
                let after = allocations();
                assert_eq!(after - before, 0, "seed {seed}, p = {exponent}: {s:?}");
                assert!(s.residual < 1e-6 * p.b.amax().max(1.0), "{s:?}");
            }
        }
        std::hint::black_box(vec![0u8; 16]);
        assert!(allocations() > 0);
    }
}
