//! The groundwork of the XML readers: parsing, finding the tool element of an
//! `<OpenSimDocument>`, and reading an element's text as a number, flag or path, with every error
//! placed in the file.

use std::borrow::Cow;
use std::cell::OnceCell;
use std::path::{Path, PathBuf};

use crate::xml_tree::{Document, Node};

use super::error::OpenSimFileError;
use super::text::found;
use crate::model_file::Location;

/// An XML document and what errors need to place its nodes.
pub(super) struct Xml<'a> {
    pub text: &'a str,
    pub origin: &'a str,
    pub document: Document<'a>,
    /// Byte offsets at which the lines begin, found on the first [`Xml::at`]: a model with many
    /// warnings places each by a binary search instead of counting lines from the start.
    line_starts: OnceCell<Vec<usize>>,
}

impl<'a> Xml<'a> {
    /// Parses `text`; `origin` names it in errors.
    pub fn parse(text: &'a str, origin: &'a str) -> Result<Xml<'a>, OpenSimFileError> {
        Self::parse_skipping(text, origin, |_, _| false)
    }

    /// Parses `text`, keeping the elements for which `skip(name, parent)` holds without their
    /// content (see [`Document::parse_skipping`]); `origin` names it in errors.
    pub fn parse_skipping(
        text: &'a str,
        origin: &'a str,
        skip: impl Fn(&str, Node<'_, 'a>) -> bool,
    ) -> Result<Xml<'a>, OpenSimFileError> {
        let document = Document::parse_skipping(text, skip).map_err(|e| OpenSimFileError::Xml {
            at: Location::at_offset(origin, text, e.offset),
            message: e.message,
        })?;
        Ok(Xml {
            text,
            origin,
            document,
            line_starts: OnceCell::new(),
        })
    }

    /// Where `node` begins: 1-based line and column (in characters).
    pub fn at(&self, node: Node) -> Location {
        let starts = self.line_starts.get_or_init(|| {
            let newlines = self.text.bytes().enumerate().filter(|&(_, b)| b == b'\n');
            std::iter::once(0)
                .chain(newlines.map(|(i, _)| i + 1))
                .collect()
        });
        let offset = node.offset();
        let line = starts.partition_point(|&start| start <= offset);
        let column = self.text[starts[line - 1]..offset].chars().count() + 1;
        Location {
            file: self.origin.to_string(),
            line_column: Some((line, column)),
        }
    }

    /// The element `<tag>`: the root, or a child of the root `<OpenSimDocument>`.
    pub fn tool<'d>(&'d self, tag: &str) -> Result<Node<'d, 'a>, OpenSimFileError> {
        let root = self.document.root_element();
        let element = if root.has_tag_name("OpenSimDocument") {
            child(root, tag)
        } else {
            Some(root).filter(|r| r.has_tag_name(tag))
        };
        element.ok_or_else(|| {
            // Name the tool the file holds, not the document wrapped around it: a ScaleTool
            // setup is told apart from an InverseKinematicsTool one by its first element.
            let found = if root.has_tag_name("OpenSimDocument") {
                root.children().find(|c| c.is_element()).map_or_else(
                    || "OpenSimDocument".to_string(),
                    |c| c.tag_name().to_string(),
                )
            } else {
                root.tag_name().to_string()
            };
            OpenSimFileError::WrongDocument {
                at: self.at(root),
                expected: format!("<{tag}> (alone or inside <OpenSimDocument>)"),
                found,
            }
        })
    }

    /// The trimmed text of child `<tag>` of `node`; `None` when the child is absent or empty.
    pub fn text_of<'d>(
        &self,
        node: Node<'d, 'a>,
        tag: &str,
    ) -> Option<(Node<'d, 'a>, Cow<'d, str>)> {
        let element = child(node, tag)?;
        let text = text(element);
        (!text.is_empty()).then_some((element, text))
    }

    /// The trimmed text of child `<tag>` of `node`, which must be there and not empty.
    pub fn required(
        &self,
        node: Node<'_, 'a>,
        tag: &str,
        item: &str,
    ) -> Result<String, OpenSimFileError> {
        self.text_of(node, tag)
            .map(|(_, text)| text.into_owned())
            .ok_or_else(|| OpenSimFileError::Missing {
                at: self.at(node),
                what: format!("<{tag}> of {item}"),
            })
    }

    /// Child `<tag>` of `node` read as a number.
    pub fn number(&self, node: Node<'_, 'a>, tag: &str) -> Result<Option<f64>, OpenSimFileError> {
        self.text_of(node, tag)
            .map(|(element, text)| {
                text.parse().map_err(|_| OpenSimFileError::Invalid {
                    at: self.at(element),
                    expected: format!("a number in <{tag}>"),
                    found: found(&text),
                })
            })
            .transpose()
    }

    /// Child `<tag>` of `node` read as two numbers (`<time_range> 0.4 1.6</time_range>`).
    pub fn pair(
        &self,
        node: Node<'_, 'a>,
        tag: &str,
    ) -> Result<Option<(f64, f64)>, OpenSimFileError> {
        self.text_of(node, tag)
            .map(|(element, text)| {
                let numbers: Vec<f64> = text
                    .split_whitespace()
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .unwrap_or_default();
                match numbers[..] {
                    [a, b] => Ok((a, b)),
                    _ => Err(OpenSimFileError::Invalid {
                        at: self.at(element),
                        expected: format!("two numbers in <{tag}>"),
                        found: found(&text),
                    }),
                }
            })
            .transpose()
    }

    /// Child `<tag>` of `node` read as `true` or `false` (any case).
    pub fn flag(&self, node: Node<'_, 'a>, tag: &str) -> Result<Option<bool>, OpenSimFileError> {
        self.text_of(node, tag)
            .map(|(element, text)| {
                if text.eq_ignore_ascii_case("true") {
                    Ok(true)
                } else if text.eq_ignore_ascii_case("false") {
                    Ok(false)
                } else {
                    Err(OpenSimFileError::Invalid {
                        at: self.at(element),
                        expected: format!("true or false in <{tag}>"),
                        found: found(&text),
                    })
                }
            })
            .transpose()
    }

    /// Child `<tag>` of `node` read as a file path, resolved against `base` when relative, as
    /// OpenSim's tools resolve paths against the folder of the file that names them; `None` when
    /// absent, empty or `Unassigned` (OpenSim's word for an empty setting).
    pub fn path(&self, node: Node<'_, 'a>, tag: &str, base: &Path) -> Option<PathBuf> {
        self.text_of(node, tag)
            .filter(|(_, text)| text != "Unassigned")
            .map(|(_, text)| {
                // `./results/ik.mot` names the same file as `results/ik.mot`; say it that way.
                base.join(&*text)
                    .components()
                    .filter(|c| !matches!(c, std::path::Component::CurDir))
                    .collect()
            })
    }
}

/// The first child element `<tag>` of `node`.
pub(super) fn child<'d, 'a>(node: Node<'d, 'a>, tag: &str) -> Option<Node<'d, 'a>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// The text of `node` (every text child, comments left out), trimmed: borrowed from the
/// document when it is one text child, as it is but for elements with comments inside.
fn text<'d>(node: Node<'d, '_>) -> Cow<'d, str> {
    let mut texts = node
        .children()
        .filter(|c| c.is_text())
        .filter_map(|c| c.text());
    match (texts.next(), texts.next()) {
        (None, _) => Cow::Borrowed(""),
        (Some(only), None) => Cow::Borrowed(only.trim()),
        (Some(first), Some(second)) => {
            let mut all = String::from(first);
            all.push_str(second);
            all.extend(texts);
            Cow::Owned(all.trim().to_string())
        }
    }
}

/// The folder against which the relative paths of the file at `path` resolve.
pub(super) fn folder_of(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_are_placed_at_the_line_and_character_column_they_begin() {
        let text = "<a>\n  <b>é</b><c/>\n\n\t<d x=\"1\">\n</d></a>";
        let xml = Xml::parse(text, "t.xml").unwrap();
        let place = |tag: &str| {
            let node = xml
                .document
                .descendants()
                .find(|n| n.has_tag_name(tag))
                .unwrap();
            xml.at(node).line_column.unwrap()
        };
        assert_eq!(place("a"), (1, 1));
        assert_eq!(place("b"), (2, 3));
        // After the two-byte é: columns count characters.
        assert_eq!(place("c"), (2, 11));
        assert_eq!(place("d"), (4, 2));
        for node in xml.document.descendants() {
            let counted = Location::at_offset("t.xml", text, node.offset());
            assert_eq!(xml.at(node), counted);
        }
    }
}
