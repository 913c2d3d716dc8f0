//! `borelli examples`: the library's check of the worked examples, printed; exit code 1 when a
//! quantity differs from the book without a known book error.

use anyhow::{bail, Result};
use borelli_io::tools::notesbook_examples::check_examples;

use super::args::ExamplesArgs;
use crate::output::{print, GlobalArgs};

/// Checks the examples the id selects and prints them.
pub fn run(args: &ExamplesArgs, global: &GlobalArgs) -> Result<()> {
    let check = check_examples(args.id.as_deref())?;
    print(&check, global)?;
    let differing = check.differing();
    if !differing.is_empty() {
        bail!(
            "{} quantit{} differ{} from the book without a known book error: {}",
            differing.len(),
            if differing.len() == 1 { "y" } else { "ies" },
            if differing.len() == 1 { "s" } else { "" },
            differing.join("; ")
        );
    }
    Ok(())
}
