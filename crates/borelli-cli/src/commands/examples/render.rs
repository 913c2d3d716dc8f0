//! `borelli examples`' result as tables, JSON and CSV.

use borelli_io::tools::notesbook_examples::{CheckedQuantity, ExampleCheck};

use crate::output::{num, Cell, CsvTable, Render, Table};

/// Decimals shown: the book's, plus `extra`.
fn decimals_shown(q: &CheckedQuantity, extra: i32) -> usize {
    (q.decimals + extra).max(0) as usize
}

impl Render for ExampleCheck {
    fn tables(&self) -> Vec<Table> {
        let mut tables = Vec::new();
        for e in &self.examples {
            let mut t = Table::new(
                format!("{}  (§{})  {}", e.id, e.section, e.title),
                &["quantity", "computed", "book", "unit", "status"],
            );
            for q in &e.quantities {
                // One digit more than the book prints shows how the value rounds.
                let extra = i32::from(q.book.is_some());
                t.push(vec![
                    q.name.clone(),
                    num(q.computed, decimals_shown(q, extra)),
                    q.book.map_or("-".into(), |b| num(b, decimals_shown(q, 0))),
                    q.unit.into(),
                    match &q.book_error {
                        Some(reason) => format!("book error: {reason}"),
                        None => q.status.name().to_string(),
                    },
                ]);
            }
            t.notes = e.notes.iter().map(|n| format!("note: {n}")).collect();
            tables.push(t);
        }
        let s = &self.summary;
        let mut summary = Table::new(
            "summary",
            &["agree", "DIFFERS", "book error", "computed only"],
        );
        summary.push(vec![
            s.agree.to_string(),
            s.differs.to_string(),
            s.book_errors.to_string(),
            s.computed_only.to_string(),
        ]);
        tables.push(summary);
        tables
    }

    fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            "example", "section", "quantity", "computed", "book", "unit", "status", "reason",
        ]);
        for e in &self.examples {
            for q in &e.quantities {
                t.push(vec![
                    e.id.into(),
                    e.section.into(),
                    q.name.as_str().into(),
                    q.computed.into(),
                    Cell::Number(q.book.unwrap_or(f64::NAN)),
                    q.unit.into(),
                    q.status.name().into(),
                    q.book_error.clone().unwrap_or_default().into(),
                ]);
            }
        }
        t
    }
}
