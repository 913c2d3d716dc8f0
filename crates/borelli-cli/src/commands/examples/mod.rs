//! `borelli examples`: the NotesBook's worked examples, computed by the library and set beside the
//! values the book prints ([`borelli_io::tools::notesbook_examples`]).

mod args;
mod render;
mod run;

pub use args::ExamplesArgs;
pub use run::run;
