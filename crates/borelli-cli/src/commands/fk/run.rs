//! `borelli fk`: the flags turned into a pose, its forward kinematics computed and rendered.

use anyhow::Result;
use borelli_io::tools::forward_kinematics::pose_kinematics;

use super::args::FkArgs;
use super::render::FkOutput;
use crate::coordinates::to_model_units;
use crate::output::{print, GlobalArgs};

pub fn run(args: &FkArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let values = to_model_units(&model, &args.set);
    let fk = pose_kinematics(&model, &values, args.point.as_deref())?;
    print(&FkOutput(&fk), global)
}
