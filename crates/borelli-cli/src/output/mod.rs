//! Results on stdout in the format the user picks ([`render`]: every result a typed value with a
//! renderer), the options every command takes, notes and progress on stderr.

mod render;

pub use render::{files_table, note_replaced, print, print_text, Cell, CsvTable, Render};

use std::io::{self, IsTerminal, Write};

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

/// Options every command takes.
#[derive(Debug, Clone, Args)]
pub struct GlobalArgs {
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table, global = true)]
    pub format: Format,
    /// Print no notes or warnings on stderr (results still go to stdout).
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

impl GlobalArgs {
    /// A note for the user on stderr, unless `--quiet`.
    pub fn note(&self, message: impl std::fmt::Display) {
        if !self.quiet {
            eprintln!("note: {message}");
        }
    }
}

/// How results are written on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Aligned columns for reading.
    Table,
    /// One JSON document with every result (angles in degrees, keys ending in `_deg`).
    Json,
    /// Comma-separated values.
    Csv,
}

/// A titled table of already formatted cells.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Shown above the table (and as `# title` in multi-table CSV); empty for none.
    pub title: String,
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// Lines shown under the table (not in CSV).
    pub notes: Vec<String>,
}

impl Table {
    pub fn new(title: impl Into<String>, headers: &[&str]) -> Self {
        Table {
            title: title.into(),
            headers: headers.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn with_headers(title: impl Into<String>, headers: Vec<String>) -> Self {
        Table {
            title: title.into(),
            headers,
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }
}

impl Table {
    /// The table as aligned columns: numbers right-aligned, words left-aligned, its notes below.
    pub fn write_aligned(&self, out: &mut impl Write) -> io::Result<()> {
        write_aligned(self, out)
    }
}

fn write_aligned(table: &Table, out: &mut impl Write) -> io::Result<()> {
    if !table.title.is_empty() {
        writeln!(out, "{}", table.title)?;
    }
    let columns = table
        .rows
        .iter()
        .map(Vec::len)
        .chain([table.headers.len()])
        .max()
        .unwrap_or(0);
    let mut width = vec![0; columns];
    for row in table.rows.iter().chain([&table.headers]) {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let numeric: Vec<bool> = (0..columns)
        .map(|c| {
            table.rows.iter().all(|r| match r.get(c) {
                None => true,
                Some(s) => s.is_empty() || s == "-" || s.parse::<f64>().is_ok(),
            })
        })
        .collect();
    let line = |row: &[String]| {
        let mut s = String::from(" ");
        for (c, cell) in row.iter().enumerate() {
            let pad = width[c].saturating_sub(cell.chars().count());
            let last = c + 1 == row.len();
            s.push(' ');
            if numeric[c] {
                s.push_str(&" ".repeat(pad));
                s.push_str(cell);
            } else {
                s.push_str(cell);
                if !last {
                    s.push_str(&" ".repeat(pad));
                }
            }
            if !last {
                s.push(' ');
            }
        }
        s.trim_end().to_string()
    };
    if !table.headers.is_empty() {
        writeln!(out, "{}", line(&table.headers))?;
    }
    for row in &table.rows {
        writeln!(out, "{}", line(row))?;
    }
    for note in &table.notes {
        writeln!(out, "  {note}")?;
    }
    Ok(())
}

/// A number for a table cell with `decimals` places; `-` for NaN, `inf` for infinity.
pub fn num(x: f64, decimals: usize) -> String {
    if x.is_nan() {
        "-".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        borelli_io::tools::units::fixed(x, decimals)
    }
}

/// Column headers of a wrench: in-plane components for planar models, all six otherwise.
pub fn wrench_headers(planar: bool) -> Vec<String> {
    let h: &[&str] = if planar {
        &["Fx (N)", "Fy (N)", "Mz (N·m)"]
    } else {
        &[
            "Fx (N)",
            "Fy (N)",
            "Fz (N)",
            "Mx (N·m)",
            "My (N·m)",
            "Mz (N·m)",
        ]
    };
    h.iter().map(|s| s.to_string()).collect()
}

/// Cells of a wrench, matching [`wrench_headers`].
pub fn wrench_cells(planar: bool, w: &borelli_core::loads::Wrench) -> Vec<String> {
    let (f, m) = (&w.force, &w.moment);
    if planar {
        vec![num(f.x, 1), num(f.y, 1), num(m.z, 3)]
    } else {
        vec![
            num(f.x, 1),
            num(f.y, 1),
            num(f.z, 1),
            num(m.x, 3),
            num(m.y, 3),
            num(m.z, 3),
        ]
    }
}

/// A bar on stderr while the steps of a long run are worked through (`label` names the work: `IK`,
/// `ID`), only when stderr is a terminal and notes are wanted; cleared when dropped.
pub struct ProgressDisplay(ProgressBar);

impl ProgressDisplay {
    /// A bar for `label` counting `unit` (`frames`, `samples`).
    pub fn new(global: &GlobalArgs, label: &str, unit: &str) -> Self {
        if global.quiet || !io::stderr().is_terminal() {
            return ProgressDisplay(ProgressBar::hidden());
        }
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{label} {{bar:40}} {{pos}}/{{len}} {unit}, {{eta}} left"
            ))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        ProgressDisplay(bar)
    }

    /// `done` of `total` steps are done.
    pub fn update(&self, done: usize, total: usize) {
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
    }

    /// The callback the library's tools take.
    pub fn callback(&self) -> impl FnMut(borelli_io::tools::Progress) + '_ {
        move |p| self.update(p.done, p.total)
    }
}

impl Drop for ProgressDisplay {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// Prints every note on stderr (unless `--quiet`).
pub fn notes<T: std::fmt::Display>(global: &GlobalArgs, notes: impl IntoIterator<Item = T>) {
    for n in notes {
        global.note(n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_to_zero_without_a_minus_sign() {
        assert_eq!(num(-0.0001, 3), "0.000");
        assert_eq!(num(-0.426, 3), "-0.426");
        assert_eq!(num(f64::NAN, 3), "-");
    }

    #[test]
    fn tables_align_numbers_right() {
        let mut t = Table::new("t", &["name", "value"]);
        t.push(vec!["a".into(), "1.5".into()]);
        t.push(vec!["bb".into(), "-10.25".into()]);
        let mut out = Vec::new();
        write_aligned(&t, &mut out).unwrap();
        let s = String::from_utf8(out).unwrap();
        assert_eq!(s, "t\n  name   value\n  a        1.5\n  bb    -10.25\n");
    }
}
