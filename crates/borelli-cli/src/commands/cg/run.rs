//! `borelli cg`: the flags turned into a pose and a choice of segments, their centre of gravity
//! computed and rendered.

use anyhow::Result;
use borelli_io::tools::centre_of_gravity::centre_of_gravity;

use super::args::CgArgs;
use super::render::CgOutput;
use crate::coordinates::to_model_units;
use crate::output::{notes, print, GlobalArgs};

pub fn run(args: &CgArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let values = to_model_units(&model, &args.set);
    let cg = centre_of_gravity(&model, &values, &args.segments, args.frame.as_deref())?;
    notes(global, &cg.warnings);
    print(&CgOutput(&cg), global)
}
