//! A guard run before the XML parser: the parser and the deserialiser behind
//! `urdf-rs` recurse once per nested element, so a document nested thousands
//! of levels deep would overflow the stack (an abort, not a panic). Real
//! URDF documents nest fewer than ten levels.

use crate::error::{Error, Result};

/// The deepest element nesting accepted.
pub(super) const MAX_DEPTH: usize = 100;

/// Rejects a document whose elements nest deeper than [`MAX_DEPTH`].
///
/// A lenient scan: comments, CDATA sections, processing instructions and
/// declarations are skipped, quoted attribute values may hold `>`, and
/// anything malformed is left for the parser to report.
pub(super) fn check_depth(xml: &str) -> Result<()> {
    let bytes = xml.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(offset) = bytes[i..].iter().position(|&b| b == b'<') {
        let start = i + offset;
        let rest = &bytes[start..];
        i = if rest.starts_with(b"<!--") {
            skip_past(bytes, start + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            skip_past(bytes, start + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            skip_past(bytes, start + 2, b"?>")
        } else if rest.starts_with(b"<!") || rest.starts_with(b"</") {
            depth = depth.saturating_sub(usize::from(rest.starts_with(b"</")));
            skip_past(bytes, start + 2, b">")
        } else {
            let (end, self_closing) = tag_end(bytes, start + 1);
            if !self_closing {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(Error::Urdf {
                        reason: format!(
                            "malformed document: elements nest deeper than {MAX_DEPTH} levels"
                        ),
                    });
                }
            }
            end
        };
    }
    Ok(())
}

/// Index just past the first `pattern` at or after `from` (the end if none).
fn skip_past(bytes: &[u8], from: usize, pattern: &[u8]) -> usize {
    bytes
        .get(from..)
        .and_then(|rest| rest.windows(pattern.len()).position(|w| w == pattern))
        .map_or(bytes.len(), |p| from + p + pattern.len())
}

/// End of a start tag beginning at `from` (just past `>`), and whether it
/// closes itself (`/>`); quoted values are skipped whole.
fn tag_end(bytes: &[u8], from: usize) -> (usize, bool) {
    let mut quote = None;
    let mut previous = 0u8;
    for (k, &b) in bytes.iter().enumerate().skip(from) {
        match quote {
            Some(q) if b == q => quote = None,
            Some(_) => {}
            None if b == b'"' || b == b'\'' => quote = Some(b),
            None if b == b'>' => return (k + 1, previous == b'/'),
            None => {}
        }
        previous = b;
    }
    (bytes.len(), true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nested(depth: usize) -> String {
        format!(
            "<robot>{}{}</robot>",
            "<x a='>'>".repeat(depth),
            "</x>".repeat(depth)
        )
    }

    #[test]
    fn counts_open_elements_only() {
        assert!(check_depth(&nested(MAX_DEPTH - 1)).is_ok());
        assert!(check_depth(&nested(MAX_DEPTH)).is_err());
        let flat = format!(
            "<?xml version=\"1.0\"?><!-- <a><b> --><robot>{}</robot>",
            "<link name=\"l\"/><j><![CDATA[<<<]]></j>".repeat(10 * MAX_DEPTH)
        );
        assert!(check_depth(&flat).is_ok());
        assert!(check_depth("<<<\"").is_ok());
    }
}
