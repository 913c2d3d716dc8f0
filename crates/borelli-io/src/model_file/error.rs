//! What can be wrong with a model file, always with the file and, where the text tells, the line
//! and column.

use std::fmt;

use borelli_core::model::ModelError;

/// Where in a model file a problem lies: the file name as the user gave it and, when known, the
/// 1-based line and column (column counted in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file name or origin label (`models/planar-leg.toml`, `<stdin>`).
    pub file: String,
    /// 1-based line and column, when the problem has a place in the text.
    pub line_column: Option<(usize, usize)>,
}

impl Location {
    /// The whole file, no particular place in it.
    pub fn file(file: impl Into<String>) -> Self {
        Location {
            file: file.into(),
            line_column: None,
        }
    }

    /// The place of byte offset `offset` in `text`.
    pub fn at_offset(file: impl Into<String>, text: &str, offset: usize) -> Self {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        Location {
            file: file.into(),
            line_column: Some((line, column)),
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line_column {
            Some((line, column)) => write!(f, "{}:{line}:{column}", self.file),
            None => write!(f, "{}", self.file),
        }
    }
}

/// Why a model file could not be read. Every variant names the file; the message reads
/// `file:line:column: item: what is wrong`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelFileError {
    /// The file could not be opened or read.
    #[error("{file}: cannot read the model file: {reason}")]
    Io {
        /// The path as given.
        file: String,
        /// The operating system's reason (in the message, not chained, so it is printed once).
        reason: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error("{at}: the model file is not UTF-8 text")]
    NotText {
        /// The first byte that is not UTF-8.
        at: Location,
    },
    /// TOML syntax, or a field of the wrong name, type or value for the schema
    /// (unknown field, unknown joint type, missing field).
    #[error("{at}: {}{message}", item_prefix(.item))]
    Toml {
        /// Where the parser stopped.
        at: Location,
        /// The entry the problem lies in (`joint 'hip'`, `body #2`), when it lies in one.
        item: Option<String>,
        /// What was expected and what was found.
        message: String,
    },
    /// A value the schema accepts but that does not fit its entry (a range in degrees on a
    /// translation, an `axis` on a spherical joint, a custom-joint axis reading an unknown coordinate).
    #[error("{at}: {item}: {what}")]
    Invalid {
        /// The entry.
        at: Location,
        /// The item at fault (`coordinate 'knee_flexion' of joint 'knee'`).
        item: String,
        /// What is wrong.
        what: String,
    },
    /// The entries are well formed but do not make a valid model (a cycle, a negative mass, an
    /// unknown parent body): the core's error, which names the item.
    #[error("{at}: {reason}")]
    Model {
        /// The entry of the item at fault, when it can be found.
        at: Location,
        /// What the model builder found (boxed: it is the largest of the variants).
        reason: Box<ModelError>,
    },
}

fn item_prefix(item: &Option<String>) -> String {
    item.as_ref().map(|i| format!("{i}: ")).unwrap_or_default()
}

impl ModelFileError {
    /// Where the problem lies (for [`ModelFileError::Io`], the file only).
    pub fn location(&self) -> Location {
        match self {
            ModelFileError::Io { file, .. } => Location::file(file.clone()),
            ModelFileError::NotText { at }
            | ModelFileError::Toml { at, .. }
            | ModelFileError::Invalid { at, .. }
            | ModelFileError::Model { at, .. } => at.clone(),
        }
    }
}
