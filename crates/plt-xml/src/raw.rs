//! First stage of loading: XML text → a tree of raw elements (tag, attribute strings, children,
//! location), with nothing interpreted yet. `$param` substitution, `<include>` and the integrator
//! override work on this tree before any value is typed (see [`crate::expand`]).

use crate::{Error, Location, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::path::PathBuf;
use std::sync::Arc;

/// Elements nested deeper than this are refused (real scenes nest < 10 deep; the limit keeps the
/// recursive stages of the loader from overflowing the stack on hostile input).
pub(crate) const MAX_NESTING: usize = 256;

/// One XML element as written.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    pub tag: String,
    /// Attributes in file order, entity references already unescaped.
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// Where the start tag's `<` is.
    pub location: Location,
    /// For an element spliced in by `<include>`: "\n  (in the file included at ...)", innermost
    /// include first, appended to errors about it.
    pub included_at: Option<Arc<String>>,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Byte offset → 1-based line and column (column counted in characters).
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    /// Byte offset of the start of each line.
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { text, starts }
    }

    pub fn line_col(&self, offset: usize) -> (u32, u32) {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let column = match self.text.get(start..offset) {
            Some(s) => s.chars().count(),
            None => offset - start, // not on a char boundary: count bytes
        };
        (line as u32 + 1, column as u32 + 1)
    }

    pub fn location(&self, file: &Arc<PathBuf>, offset: usize) -> Location {
        let (line, column) = self.line_col(offset);
        Location {
            file: file.clone(),
            line,
            column,
        }
    }
}

/// Decodes a file's bytes as UTF-8 (a leading byte-order mark is dropped); invalid bytes are an
/// error at their line:column.
pub(crate) fn decode_utf8(bytes: &[u8], file: &Arc<PathBuf>) -> Result<String> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s.to_string()),
        Err(e) => {
            let good = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or("");
            let loc = LineIndex::new(good).location(file, good.len());
            Err(Error::at(&loc, "the file is not valid UTF-8"))
        }
    }
}

/// Parses one XML document into its root element. Non-whitespace text between elements is a
/// warning (Mitsuba 0.6 warns "Unexpected character data" too).
pub(crate) fn parse_document(
    text: &str,
    file: &Arc<PathBuf>,
    warnings: &mut Vec<String>,
) -> Result<Element> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let index = LineIndex::new(text);
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;

    loop {
        let before = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(ev) => ev,
            Err(e) => {
                let loc = index.location(file, reader.error_position() as usize);
                return Err(Error::at(&loc, format!("malformed XML: {e}")));
            }
        };
        let loc = || index.location(file, before);
        match event {
            Event::Start(start) => {
                if stack.len() >= MAX_NESTING {
                    return Err(Error::at(
                        &loc(),
                        format!("elements are nested deeper than {MAX_NESTING} levels"),
                    ));
                }
                stack.push(element(&start, loc())?);
            }
            Event::Empty(start) => {
                let el = element(&start, loc())?;
                close(el, &mut stack, &mut root)?;
            }
            Event::End(_) => {
                let el = stack.pop().ok_or_else(|| {
                    Error::at(&loc(), "closing tag without a matching opening tag")
                })?;
                close(el, &mut stack, &mut root)?;
            }
            Event::Text(t) => {
                let raw = String::from_utf8_lossy(t.as_ref());
                if !raw.trim().is_empty() {
                    let lead = raw.len() - raw.trim_start().len();
                    warnings.push(format!(
                        "{}: unexpected character data \"{}\" (ignored)",
                        index.location(file, before + lead),
                        raw.trim()
                    ));
                }
            }
            Event::CData(_) | Event::GeneralRef(_) => {
                warnings.push(format!("{}: unexpected character data (ignored)", loc()));
            }
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        let end = index.location(file, text.len());
        return Err(Error::at(
            &end,
            format!(
                "unexpected end of file: <{}> opened at {} is not closed",
                open.tag, open.location
            ),
        ));
    }
    root.ok_or_else(|| {
        Error::at(
            &index.location(file, 0),
            "the file contains no XML element (expected <scene version=\"0.6.0\">)",
        )
    })
}

fn close(el: Element, stack: &mut [Element], root: &mut Option<Element>) -> Result<()> {
    match stack.last_mut() {
        Some(parent) => parent.children.push(el),
        None => {
            if let Some(first) = root {
                return Err(Error::at(
                    &el.location,
                    format!(
                        "a second top-level element <{}> (the document element is <{}> at {})",
                        el.tag, first.tag, first.location
                    ),
                ));
            }
            *root = Some(el);
        }
    }
    Ok(())
}

fn element(start: &BytesStart, location: Location) -> Result<Element> {
    let tag = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let mut attrs: Vec<(String, String)> = Vec::new();
    for attr in start.attributes() {
        let attr = attr.map_err(|e| Error::at(&location, format!("malformed attribute: {e}")))?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr.unescape_value().map_err(|e| {
            Error::at(
                &location,
                format!("malformed value of attribute \"{key}\": {e}"),
            )
        })?;
        attrs.push((key, value.into_owned()));
    }
    Ok(Element {
        tag,
        attrs,
        children: Vec::new(),
        location,
        included_at: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file() -> Arc<PathBuf> {
        Arc::new(PathBuf::from("t.xml"))
    }

    #[test]
    fn line_and_column_from_byte_offsets() {
        let text = "ab\ncdé\nf";
        let ix = LineIndex::new(text);
        assert_eq!(ix.line_col(0), (1, 1));
        assert_eq!(ix.line_col(2), (1, 3)); // the '\n' itself
        assert_eq!(ix.line_col(3), (2, 1));
        // 'é' is two bytes; the '\n' after it is column 4 in characters.
        assert_eq!(ix.line_col(7), (2, 4));
        assert_eq!(ix.line_col(8), (3, 1));
        assert_eq!(ix.line_col(999), (3, 2));
    }

    #[test]
    fn elements_carry_the_position_of_their_start_tag() {
        let mut w = Vec::new();
        let root = parse_document(
            "<?xml version='1.0'?>\n<scene version=\"0.6.0\">\n  <float name=\"a\" value=\"1\"/>\n</scene>",
            &file(),
            &mut w,
        )
        .unwrap();
        assert_eq!(root.tag, "scene");
        assert_eq!((root.location.line, root.location.column), (2, 1));
        let f = &root.children[0];
        assert_eq!(f.tag, "float");
        assert_eq!((f.location.line, f.location.column), (3, 3));
        assert_eq!(f.attr("value"), Some("1"));
        assert!(w.is_empty());
    }

    #[test]
    fn entities_are_unescaped_and_text_is_a_warning() {
        let mut w = Vec::new();
        let root =
            parse_document("<scene version=\"a&amp;b\">stray</scene>", &file(), &mut w).unwrap();
        assert_eq!(root.attr("version"), Some("a&b"));
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("t.xml:1:") && w[0].contains("stray"), "{w:?}");
    }

    #[test]
    fn malformed_xml_reports_line_and_column() {
        let mut w = Vec::new();
        let err = parse_document("<scene>\n  <a></b>\n</scene>", &file(), &mut w).unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with("t.xml:2:"), "{msg}");
        assert!(msg.contains("malformed XML"), "{msg}");

        let err = parse_document("<scene>\n<a>", &file(), &mut w).unwrap_err();
        assert!(err.to_string().contains("not closed"), "{err}");
        let err = parse_document("<a/><b/>", &file(), &mut w).unwrap_err();
        assert!(err.to_string().contains("second top-level"), "{err}");
        let err = parse_document("  ", &file(), &mut w).unwrap_err();
        assert!(err.to_string().contains("no XML element"), "{err}");
    }

    #[test]
    fn invalid_utf8_is_an_error_at_its_position() {
        let err = decode_utf8(b"<a>\n  \xff</a>", &file()).unwrap_err();
        assert!(err.to_string().starts_with("t.xml:2:3"), "{err}");
        assert_eq!(decode_utf8(b"\xEF\xBB\xBF<a/>", &file()).unwrap(), "<a/>");
    }

    #[test]
    fn deep_nesting_is_refused() {
        let text = "<a>".repeat(MAX_NESTING + 1);
        let mut w = Vec::new();
        let err = parse_document(&text, &file(), &mut w).unwrap_err();
        assert!(err.to_string().contains("nested deeper"), "{err}");
    }
}
