//! `borelli dynamics-check`: the states read, their dynamics checked and rendered.

use std::io::Read;

use anyhow::{Context, Result};
use borelli_io::dynamics_states::{read_dynamics_states, read_dynamics_states_file, DynamicsState};
use borelli_io::tools::dynamics_check::check_dynamics;

use super::args::DynamicsCheckArgs;
use super::render::DynamicsCheckOutput;
use crate::output::{print, GlobalArgs, ProgressDisplay};

pub fn run(args: &DynamicsCheckArgs, global: &GlobalArgs) -> Result<()> {
    let model = args.model.load()?;
    let states = match &args.states {
        Some(path) if path.as_os_str() == "-" => {
            let mut text = String::new();
            std::io::stdin()
                .read_to_string(&mut text)
                .context("cannot read the states from stdin")?;
            read_dynamics_states(&model, &text, "stdin")?
        }
        Some(path) => read_dynamics_states_file(&model, path)?,
        None => vec![DynamicsState::at_rest(&model)],
    };
    let check = {
        let progress = ProgressDisplay::new(global, "dynamics", "states");
        let check = check_dynamics(
            &model,
            &states,
            !args.no_mass_matrix,
            &mut progress.callback(),
        )?;
        check
    };
    print(&DynamicsCheckOutput(&check), global)
}
