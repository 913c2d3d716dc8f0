//! `borelli convert`: flags to the library's C3D conversion, printed.

use anyhow::Result;
use borelli_io::tools::c3d_conversion::convert_c3d;

use super::args::ConvertArgs;
use crate::output::{note_replaced, notes, print, GlobalArgs};

/// Converts the file, says what it replaced and prints the summary.
pub fn run(args: &ConvertArgs, global: &GlobalArgs) -> Result<()> {
    let (conversion, conversion_notes) =
        convert_c3d(&args.input, args.output.as_deref(), &args.c3d.settings())?;
    notes(global, &conversion_notes);
    note_replaced(&conversion.files, global);
    print(&conversion, global)
}
