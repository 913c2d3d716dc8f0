//! The NotesBook's worked examples computed by the library and checked against the values the
//! book prints ([`check_examples`]): each quantity agrees (within one unit of the book's last
//! printed digit), differs, is a known error of the book, or is computed only.

use borelli_core::notesbook::{self, Example, Quantity};
use serde::{Serialize, Serializer};

/// How one quantity compares with the book.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExampleStatus {
    /// Within one unit of the book's last printed digit.
    Agree,
    /// Farther from the book's value, without a known error of the book.
    Differs,
    /// The book's value is known to be wrong (the reason is given).
    BookError,
    /// The book prints no value.
    ComputedOnly,
}

impl ExampleStatus {
    /// How `q` compares with the book.
    pub fn of(q: &Quantity) -> Self {
        if q.book_error.is_some() {
            return ExampleStatus::BookError;
        }
        match q.agrees() {
            Some(true) => ExampleStatus::Agree,
            Some(false) => ExampleStatus::Differs,
            None => ExampleStatus::ComputedOnly,
        }
    }

    /// `agree`, `DIFFERS`, `book error` or `computed only`.
    pub fn name(self) -> &'static str {
        match self {
            ExampleStatus::Agree => "agree",
            ExampleStatus::Differs => "DIFFERS",
            ExampleStatus::BookError => "book error",
            ExampleStatus::ComputedOnly => "computed only",
        }
    }
}

impl Serialize for ExampleStatus {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A computed quantity beside the book's value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedQuantity {
    /// What it is (`t_f`, `male biceps length`).
    pub name: String,
    /// Unit as printed (`m/s`, `deg`).
    pub unit: &'static str,
    /// The value Borelli computes, in `unit`.
    pub computed: f64,
    /// The value the book prints, if it prints one.
    pub book: Option<f64>,
    /// Decimal places the book prints (negative for tens, hundreds).
    pub decimals: i32,
    /// How the two compare.
    pub status: ExampleStatus,
    /// When the book's value is wrong: why.
    pub book_error: Option<String>,
}

/// One worked example, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedExample {
    /// Identifier (`4.2-fpk-snapshot`).
    pub id: &'static str,
    /// NotesBook section (`4.2.1`).
    pub section: &'static str,
    /// One-line title.
    pub title: &'static str,
    /// Remarks (assumptions, how it was computed).
    pub notes: Vec<String>,
    /// Its quantities.
    pub quantities: Vec<CheckedQuantity>,
}

/// How many quantities fall under each status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct StatusCounts {
    /// Agree with the book.
    pub agree: usize,
    /// Differ without a known book error.
    pub differs: usize,
    /// Known errors of the book.
    pub book_errors: usize,
    /// Not printed in the book.
    pub computed_only: usize,
}

/// The examples checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExampleCheck {
    /// In book order.
    pub examples: Vec<CheckedExample>,
    /// The counts over every quantity.
    pub summary: StatusCounts,
}

impl ExampleCheck {
    /// The quantities that differ from the book without a known book error, `id: quantity`.
    pub fn differing(&self) -> Vec<String> {
        self.examples
            .iter()
            .flat_map(|e| {
                e.quantities
                    .iter()
                    .filter(|q| q.status == ExampleStatus::Differs)
                    .map(move |q| format!("{}: {}", e.id, q.name))
            })
            .collect()
    }
}

/// An example id that names no example and no section.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no NotesBook example '{id}'; the examples are:\n{known}")]
pub struct UnknownExample {
    /// The id given.
    pub id: String,
    /// Every example, one a line: id, section, title.
    pub known: String,
}

/// Computes the examples that `id` selects — one example by its id, or every example of a
/// section (`4.2` selects 4.2.1, 4.2.2, …; a leading `§` is allowed), or all when `None` — and
/// checks each quantity against the book.
///
/// ```
/// let check = borelli_io::tools::notesbook_examples::check_examples(Some("4.2-fpk-snapshot"))?;
/// assert_eq!(check.examples.len(), 1);
/// assert_eq!(check.summary.differs, 0);
/// # Ok::<(), borelli_io::tools::notesbook_examples::UnknownExample>(())
/// ```
pub fn check_examples(id: Option<&str>) -> Result<ExampleCheck, UnknownExample> {
    let chosen = select(notesbook::examples(), id)?;
    let mut summary = StatusCounts::default();
    let examples = chosen
        .into_iter()
        .map(|e| CheckedExample {
            id: e.id,
            section: e.section,
            title: e.title,
            notes: e.notes,
            quantities: e
                .quantities
                .into_iter()
                .map(|q| {
                    let status = ExampleStatus::of(&q);
                    *match status {
                        ExampleStatus::Agree => &mut summary.agree,
                        ExampleStatus::Differs => &mut summary.differs,
                        ExampleStatus::BookError => &mut summary.book_errors,
                        ExampleStatus::ComputedOnly => &mut summary.computed_only,
                    } += 1;
                    CheckedQuantity {
                        name: q.name,
                        unit: q.unit,
                        computed: q.computed,
                        book: q.book,
                        decimals: q.decimals,
                        status,
                        book_error: q.book_error,
                    }
                })
                .collect(),
        })
        .collect();
    Ok(ExampleCheck { examples, summary })
}

/// Examples whose id is `id` or whose section is or lies under `id`.
fn select(all: Vec<Example>, id: Option<&str>) -> Result<Vec<Example>, UnknownExample> {
    let Some(id) = id else { return Ok(all) };
    if all.iter().any(|e| e.id == id) {
        return Ok(all.into_iter().filter(|e| e.id == id).collect());
    }
    let section = id.trim_start_matches('§');
    let in_section = |s: &str| s == section || s.starts_with(&format!("{section}."));
    if !all.iter().any(|e| in_section(e.section)) {
        let known: Vec<String> = all
            .iter()
            .map(|e| format!("  {:<24} §{:<7} {}", e.id, e.section, e.title))
            .collect();
        return Err(UnknownExample {
            id: id.to_string(),
            known: known.join("\n"),
        });
    }
    Ok(all.into_iter().filter(|e| in_section(e.section)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_of_section_4_2_agrees_with_the_book_or_is_a_known_book_error() {
        let check = check_examples(Some("§4.2")).unwrap();
        assert!(!check.examples.is_empty());
        assert!(check.examples.iter().all(|e| e.section.starts_with("4.2")));
        assert!(check.differing().is_empty(), "{:?}", check.differing());
        let counted = check.summary.agree
            + check.summary.differs
            + check.summary.book_errors
            + check.summary.computed_only;
        let quantities: usize = check.examples.iter().map(|e| e.quantities.len()).sum();
        assert_eq!(counted, quantities);
    }

    #[test]
    fn an_unknown_id_lists_the_examples() {
        let e = check_examples(Some("9.9-nothing")).unwrap_err();
        assert!(e.to_string().contains("4.2-fpk-snapshot"), "{e}");
    }
}
