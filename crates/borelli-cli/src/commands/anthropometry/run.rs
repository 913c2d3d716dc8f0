//! `borelli anthropometry`: flags to the library's segment tables, printed.

use anyhow::Result;
use borelli_core::anatomy::SegmentTable;
use borelli_io::tools::anthropometry::{subject_segments, Subject};

use super::args::{AnthropometryArgs, Source};
use crate::output::{print, GlobalArgs};

/// Scales the table to the subject and prints the segments.
pub fn run(args: &AnthropometryArgs, global: &GlobalArgs) -> Result<()> {
    let table = match args.table {
        Source::DeLeva => SegmentTable::DeLeva,
        Source::Winter => SegmentTable::Winter,
    };
    let subject = Subject {
        sex: args.subject.map(|s| s.anatomy()),
        height: args.height,
        mass: args.mass,
    };
    print(
        &subject_segments(table, &subject, args.segment.as_deref())?,
        global,
    )
}
