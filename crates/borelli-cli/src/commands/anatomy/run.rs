//! `borelli anatomy`: flags to the library's anatomy tables, printed.

use anyhow::Result;
use borelli_io::tools::anatomy::{
    accelerations, classification, joint, joints, muscle_actions, muscles_moving, ranges_of_motion,
};

use super::args::{AnatomyCommand, AnatomySubcommand};
use crate::output::{print, GlobalArgs};

/// Runs the subcommand and prints its result.
pub fn run(args: &AnatomyCommand, global: &GlobalArgs) -> Result<()> {
    match &args.command {
        AnatomySubcommand::Joints(_) => print(&joints(), global),
        AnatomySubcommand::Joint(a) => print(&joint(&a.name)?, global),
        AnatomySubcommand::RangeOfMotion(a) => print(
            &ranges_of_motion(a.joint.as_deref(), a.movement.as_deref(), a.all_sources)?,
            global,
        ),
        AnatomySubcommand::Muscles(a) => match &a.muscle {
            Some(name) => print(&muscle_actions(name)?, global),
            // clap requires --joint unless --muscle is given.
            None => print(
                &muscles_moving(a.joint.as_deref().unwrap_or_default(), a.action.as_deref())?,
                global,
            ),
        },
        AnatomySubcommand::Classification(_) => print(&classification(), global),
        AnatomySubcommand::Accelerations(a) => print(&accelerations(a.g)?, global),
    }
}
