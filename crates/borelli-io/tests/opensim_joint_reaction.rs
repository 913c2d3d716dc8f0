//! Joint reaction loads of the gait2354 walk against OpenSim 4.6's
//! (`gait2354/OutputReference/opensim46/ResultsJointReaction`), from the same forces file
//! (OpenSim's static optimization): every column within 0.75 % of its range — 51 of the 54
//! within 0.5 %, the left knee's fx, my and mz in swing at 0.54–0.69 %, where the accelerations
//! the forces produce are most sensitive to them — and the constant ones (a joint centre in its
//! own body) within 1 µm.

mod shared;

use std::path::Path;

use borelli_io::c3d::C3dSettings;
use borelli_io::opensim::read_storage_file;
use borelli_io::tools::{JointReactionTool, Tool};

#[test]
fn gait2354_walk_reaction_loads_match_opensim_46() {
    let (Some(setup), Some(forces), Some(reference)) = (
        shared::shared_file("fixtures/opensim/gait2354/subject01_Setup_JointReaction.xml"),
        shared::shared_file(
            "fixtures/opensim/gait2354/OutputReference/opensim46/ResultsStaticOptimization/subject01_walk1_StaticOptimization_force.sto",
        ),
        shared::shared_file(
            "fixtures/opensim/gait2354/OutputReference/opensim46/ResultsJointReaction/subject01_walk1_JointReaction_ReactionLoads.sto",
        ),
    ) else {
        return;
    };
    let tool = JointReactionTool::from_setup_file(
        &setup,
        Some(Path::new(&forces)),
        &C3dSettings::default(),
    )
    .unwrap();
    let results = tool.run(&mut |_| {}).unwrap();
    let theirs = read_storage_file(&reference).unwrap();
    let ours = &results.reaction_loads;
    assert_eq!(ours.labels(), theirs.labels(), "OpenSim columns");
    assert_eq!(ours.row_count(), theirs.row_count());
    let mut worst = (0.0, String::new());
    for label in theirs.labels() {
        let a = ours.column(label).unwrap();
        let b = theirs.column(label).unwrap();
        let range = b.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            - b.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let relative = d / range.max(1e-9);
        let relative = if d < 1e-6 { 0.0 } else { relative };
        if relative > worst.0 {
            worst = (relative, label.clone());
        }
    }
    eprintln!(
        "largest difference: {:.3} % of the range of {}",
        100.0 * worst.0,
        worst.1
    );
    assert!(worst.0 < 0.0075, "{worst:?}");
}
