//! The groundwork of the line-based readers: reading a file as text and placing a field of a line
//! in the file for an error message.

use std::path::Path;

use super::error::OpenSimFileError;
use crate::model_file::Location;

/// The text of the file at `path` and the name errors give it (the path as given).
pub(super) fn read_text(path: &Path) -> Result<(String, String), OpenSimFileError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|reason| OpenSimFileError::Io {
        file: file.clone(),
        reason,
    })?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok((text, file)),
        Err(e) => {
            let bytes = e.as_bytes();
            let valid = String::from_utf8_lossy(&bytes[..e.utf8_error().valid_up_to()]);
            Err(OpenSimFileError::NotText {
                at: Location::at_offset(file, &valid, valid.len()),
            })
        }
    }
}

/// One line of a text file: its 1-based number and its text without the line ending.
#[derive(Debug, Clone, Copy)]
pub(super) struct Line<'a> {
    pub number: usize,
    pub text: &'a str,
}

/// The lines of `text`, numbered from 1.
pub(super) fn lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    text.lines().enumerate().map(|(i, text)| Line {
        number: i + 1,
        text,
    })
}

impl<'a> Line<'a> {
    /// The place of `field`, a slice of this line's text, in file `origin`.
    pub fn at(&self, origin: &str, field: &str) -> Location {
        let offset = (field.as_ptr() as usize)
            .saturating_sub(self.text.as_ptr() as usize)
            .min(self.text.len());
        let offset = (0..=offset)
            .rev()
            .find(|&i| self.text.is_char_boundary(i))
            .unwrap_or(0);
        Location {
            file: origin.to_string(),
            line_column: Some((self.number, self.text[..offset].chars().count() + 1)),
        }
    }

    /// The start of this line in file `origin`.
    pub fn start(&self, origin: &str) -> Location {
        Location {
            file: origin.to_string(),
            line_column: Some((self.number, 1)),
        }
    }

    /// The fields between tabs, untrimmed.
    pub fn tab_fields(&self) -> impl Iterator<Item = &'a str> {
        self.text.split('\t')
    }
}

/// The end of `text`, where something that never came was expected.
pub(super) fn end_of(origin: &str, text: &str) -> Location {
    Location::at_offset(origin, text, text.len())
}

/// A field as an error message quotes it: `'abc'`, cut short if long, or `an empty field`.
pub(super) fn found(field: &str) -> String {
    const MAX: usize = 40;
    let field = field.trim();
    if field.is_empty() {
        "an empty field".to_string()
    } else if field.chars().count() <= MAX {
        format!("'{field}'")
    } else {
        format!("'{}…'", field.chars().take(MAX).collect::<String>())
    }
}

/// `field` (trimmed) read as a number, or an error placing it on `line` and saying what it was
/// expected to be. Parsed by `fast-float2` (Lemire's algorithm, the same correctly rounded
/// values and syntax as `str::parse::<f64>`, with less work per digit): data tables are mostly
/// numbers.
pub(super) fn number(
    line: &Line,
    origin: &str,
    field: &str,
    expected: impl FnOnce() -> String,
) -> Result<f64, OpenSimFileError> {
    fast_float2::parse::<f64, _>(field.trim()).map_err(|_| OpenSimFileError::Invalid {
        at: line.at(origin, field),
        expected: expected(),
        found: found(field),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_the_standard_parser_reads_them() {
        let line = Line {
            number: 7,
            text: "",
        };
        for field in [
            "0",
            "-0",
            "101.5119767",
            " 0.37898285\t",
            "-7.46931508",
            "1e-5",
            "1E+3",
            "+.5",
            "5.",
            "-1.23456789012345678e-300",
            "2.2250738585072011e-308",
            "1.7976931348623157e308",
            "inf",
            "-infinity",
            "NaN",
            "0.1000000000000000055511151231257827",
        ] {
            let ours = number(&line, "t.sto", field, String::new).unwrap();
            let std: f64 = field.trim().parse().unwrap();
            assert!(
                ours.to_bits() == std.to_bits() || (ours.is_nan() && std.is_nan()),
                "{field}: {ours} vs {std}"
            );
        }
        for field in ["", "1.2.3", "1e", "abc", "1,5", "0x10", "--1"] {
            assert!(field.trim().parse::<f64>().is_err());
            assert!(
                number(&line, "t.sto", field, String::new).is_err(),
                "{field}"
            );
        }
    }
}
