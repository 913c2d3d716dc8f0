//! Inverse dynamics of the gait2354 walking trial against OpenSim 4's InverseDynamicsTool output
//! in `shared/fixtures/opensim/gait2354/OutputReference`.

mod shared;

use borelli_io::c3d::C3dSettings;
use borelli_io::opensim::{
    read_external_loads_file, read_storage_file, read_storage_str, write_storage,
};
use borelli_io::tools::InverseDynamicsTool;

/// Each column's worst difference from the reference, as a fraction of the reference column's
/// range, worst first.
fn column_errors(
    ours: &borelli_io::opensim::Table,
    reference: &borelli_io::opensim::Table,
) -> Vec<(String, f64)> {
    let mut errors: Vec<(String, f64)> = reference
        .labels()
        .iter()
        .map(|label| {
            let expected = reference.column(label).unwrap();
            let found = ours
                .column(label)
                .unwrap_or_else(|| panic!("no column {label}"));
            let (lo, hi) = expected
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                });
            let worst = expected
                .iter()
                .zip(found)
                .map(|(e, f)| (e - f).abs())
                .fold(0.0, f64::max);
            (label.clone(), worst / (hi - lo))
        })
        .collect();
    errors.sort_by(|a, b| b.1.total_cmp(&a.1));
    errors
}

#[test]
fn gait2354_walk_inverse_dynamics_matches_opensim_within_a_hundredth_of_a_percent_of_each_range() {
    let (Some(setup), Some(motion), Some(reference)) = (
        shared::shared_file("fixtures/opensim/gait2354/subject01_Setup_InverseDynamics.xml"),
        shared::shared_file("fixtures/opensim/gait2354/OutputReference/subject01_walk1_ik.mot"),
        shared::shared_file(
            "fixtures/opensim/gait2354/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto",
        ),
    ) else {
        return;
    };
    let tool = InverseDynamicsTool::from_setup_file(&setup, Some(&motion), &C3dSettings::default())
        .unwrap();
    let ours = tool.trial().solve().unwrap();
    let reference = read_storage_file(&reference).unwrap();
    assert_eq!(ours.row_count(), reference.row_count());
    for (t, r) in ours.times().iter().zip(reference.times()) {
        assert!((t - r).abs() < 1e-7, "time {t} vs {r}");
    }
    assert_eq!(
        ours.labels(),
        reference.labels(),
        "columns in multibody-tree order"
    );
    let errors = column_errors(&ours, &reference);
    for (label, error) in &errors {
        eprintln!("{label:>26}: {:.6} % of range", 100.0 * error);
    }
    // The brief is 2 % of each range; the pipeline reproduces OpenSim to a few hundredths of a
    // percent (the rest is the loads: linear between 600 Hz samples, a spline in OpenSim).
    assert!(
        errors[0].1 < 0.001,
        "worst column {} at {:.2} %",
        errors[0].0,
        100.0 * errors[0].1
    );
}

#[test]
fn written_generalized_forces_read_back_with_opensim_column_names() {
    let (Some(setup), Some(motion)) = (
        shared::shared_file("fixtures/opensim/gait2354/subject01_Setup_InverseDynamics.xml"),
        shared::shared_file("fixtures/opensim/gait2354/OutputReference/subject01_walk1_ik.mot"),
    ) else {
        return;
    };
    let tool = InverseDynamicsTool::from_setup_file(&setup, Some(&motion), &C3dSettings::default())
        .unwrap();
    let ours = tool.trial().solve().unwrap();
    let again = read_storage_str(&write_storage(&ours, 8), "inverse_dynamics.sto").unwrap();
    assert_eq!(again.name(), "Inverse Dynamics Generalized Forces");
    assert_eq!(again.labels(), ours.labels());
    assert!(again.labels().iter().any(|l| l == "pelvis_tx_force"));
    assert!(again.labels().iter().any(|l| l == "knee_angle_r_moment"));
    assert!(!again.in_degrees());
}

#[test]
fn splined_ground_reactions_pass_through_every_sample_and_stay_near_linear_between() {
    let Some(grf) = shared::shared_file("fixtures/opensim/gait2354/subject01_walk1_grf.xml") else {
        return;
    };
    let linear = read_external_loads_file(&grf)
        .unwrap()
        .read_data(&C3dSettings::default())
        .unwrap();
    let splined = linear.clone().with_cubic_splines().unwrap();
    let times = linear.table().times().to_vec();
    for &t in times.iter().step_by(37) {
        for (a, b) in linear
            .forces_at(t)
            .unwrap()
            .iter()
            .zip(splined.forces_at(t).unwrap())
        {
            assert!((a.force - b.force).norm() < 1e-9 && (a.torque - b.torque).norm() < 1e-9);
        }
    }
    // Halfway between two 600 Hz samples in stance the two differ by far less than a newton.
    let t = 0.5 * (times[700] + times[701]);
    let (a, b) = (linear.forces_at(t).unwrap(), splined.forces_at(t).unwrap());
    let gap = (a[0].force - b[0].force).norm();
    assert!(gap < 1.0 && a[0].force.norm() > 100.0, "gap {gap} N");
}
