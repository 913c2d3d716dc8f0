//! The flags of `borelli examples`.

use clap::Args;

/// Run the NotesBook's worked examples and compare every quantity with the book's printed value.
///
/// Each quantity is marked `agree` (within one unit of the book's last printed digit), `DIFFERS`, or
/// `book error` when the book's value is known to be wrong (with the reason). The exit code is 0 when
/// every quantity agrees or is a marked book error, and 1 when any other quantity differs.
///
/// --format csv: one row per quantity of every example, the computed value at full precision.
#[derive(Debug, Args)]
#[command(after_help = "Examples:
  borelli examples                      # every example
  borelli examples 4.2-fpk-snapshot     # one example by id
  borelli examples 4.2                  # every example of a section
  borelli examples --format json")]
pub struct ExamplesArgs {
    /// An example id, or a NotesBook section whose examples to run (e.g. 4.2) [default: all].
    #[arg(value_name = "ID")]
    pub id: Option<String>,
}
