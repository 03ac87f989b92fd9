//! Where each JSON path starts in the text, so errors found after parsing (type errors inside
//! buffered objects, validation errors) can still give a line and column.
//!
//! A small, total scanner: it never fails and never panics, whatever the text. On malformed
//! JSON it records what it saw before the first surprise and stops. Positions follow
//! serde_json's convention: 1-based line, 1-based column counted in bytes. An object member is
//! located at its key's opening quote, an array element at its first byte.

use super::error::SceneError;
use std::collections::HashMap;

/// Map from JSON path (`objects[2].radius`, `""` for the document) to (line, column).
#[derive(Debug, Default)]
pub struct Spans {
    starts: HashMap<String, usize>,
    line_starts: Vec<usize>,
}

enum Frame {
    /// An object; `base` is the length of its own path.
    Object { base: usize },
    /// An array and the index of the current element.
    Array { base: usize, index: usize },
}

impl Spans {
    /// Scans `text` once.
    pub fn index(text: &str) -> Spans {
        let b = text.as_bytes();
        let mut spans = Spans {
            starts: HashMap::new(),
            line_starts: std::iter::once(0)
                .chain(
                    b.iter()
                        .enumerate()
                        .filter(|(_, c)| **c == b'\n')
                        .map(|(i, _)| i + 1),
                )
                .collect(),
        };
        let mut stack: Vec<Frame> = Vec::new();
        let mut path = String::new();
        let mut i = skip_ws(b, 0);
        spans.record(&path, i);
        // Loop invariant: `i` is at the start of a value whose path is `path`.
        'value: loop {
            match b.get(i) {
                Some(b'{') => {
                    stack.push(Frame::Object { base: path.len() });
                    i = skip_ws(b, i + 1);
                    if b.get(i) != Some(&b'}') {
                        let base = path.len();
                        match spans.member(b, i, &mut path, base) {
                            Some(next) => i = next,
                            None => break,
                        }
                        continue 'value;
                    }
                    i += 1;
                    stack.pop();
                }
                Some(b'[') => {
                    stack.push(Frame::Array {
                        base: path.len(),
                        index: 0,
                    });
                    i = skip_ws(b, i + 1);
                    if b.get(i) != Some(&b']') {
                        path.push_str("[0]");
                        spans.record(&path, i);
                        continue 'value;
                    }
                    i += 1;
                    stack.pop();
                }
                Some(b'"') => i = skip_string(b, i),
                Some(_) => i = skip_scalar(b, i),
                None => break,
            }
            // After a value: a comma or the end of the enclosing container(s).
            loop {
                i = skip_ws(b, i);
                match (stack.last_mut(), b.get(i)) {
                    (Some(Frame::Object { base }), Some(b',')) => {
                        let base = *base;
                        path.truncate(base);
                        match spans.member(b, skip_ws(b, i + 1), &mut path, base) {
                            Some(next) => i = next,
                            None => break 'value,
                        }
                        continue 'value;
                    }
                    (Some(Frame::Array { base, index }), Some(b',')) => {
                        *index += 1;
                        path.truncate(*base);
                        path.push_str(&format!("[{index}]"));
                        i = skip_ws(b, i + 1);
                        spans.record(&path, i);
                        continue 'value;
                    }
                    (Some(Frame::Object { base }), Some(b'}'))
                    | (Some(Frame::Array { base, .. }), Some(b']')) => {
                        path.truncate(*base);
                        stack.pop();
                        i += 1;
                    }
                    _ => break 'value,
                }
            }
        }
        spans
    }

    /// Reads `"key" :` at `i` (inside an object whose path has length `base`), records the key's
    /// position under the member's path, and returns the position of the member's value.
    fn member(&mut self, b: &[u8], i: usize, path: &mut String, base: usize) -> Option<usize> {
        if b.get(i) != Some(&b'"') {
            return None;
        }
        let end = skip_string(b, i);
        let key = unescape(b.get(i + 1..end.saturating_sub(1))?);
        path.truncate(base);
        if base > 0 {
            path.push('.');
        }
        path.push_str(&key);
        self.record(path, i);
        let colon = skip_ws(b, end);
        (b.get(colon) == Some(&b':')).then(|| skip_ws(b, colon + 1))
    }

    fn record(&mut self, path: &str, at: usize) {
        self.starts.entry(path.to_owned()).or_insert(at);
    }

    /// Line and column where `path` starts, if the scanner saw it.
    pub fn get(&self, path: &str) -> Option<(usize, usize)> {
        let at = *self.starts.get(path)?;
        let line = self.line_starts.partition_point(|s| *s <= at);
        let start = self.line_starts.get(line.checked_sub(1)?)?;
        Some((line, at - start + 1))
    }

    /// Line and column of `path`, or else of its nearest enclosing value that the scanner saw
    /// (a missing field is located at the object that lacks it).
    pub fn get_or_parent(&self, mut path: &str) -> Option<(usize, usize)> {
        loop {
            if let Some(lc) = self.get(path) {
                return Some(lc);
            }
            if path.is_empty() {
                return None;
            }
            let cut = path.rfind(['.', '[']).unwrap_or(0);
            path = &path[..cut];
        }
    }
}

/// Fills in `err.line_col` from `text` when it is missing, using the error's path.
pub fn locate(mut err: SceneError, text: &str) -> SceneError {
    if err.line_col.is_none() {
        err.line_col = Spans::index(text).get_or_parent(&err.path);
    }
    err
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while matches!(b.get(i), Some(b' ' | b'\t' | b'\n' | b'\r')) {
        i += 1;
    }
    i
}

/// From an opening quote to just past the closing quote (or the end of the text).
fn skip_string(b: &[u8], mut i: usize) -> usize {
    i += 1;
    while let Some(c) = b.get(i) {
        match c {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    b.len()
}

fn skip_scalar(b: &[u8], mut i: usize) -> usize {
    while let Some(c) = b.get(i) {
        if matches!(c, b',' | b']' | b'}' | b' ' | b'\t' | b'\n' | b'\r') {
            break;
        }
        i += 1;
    }
    i
}

/// Decodes a JSON string body (best effort: invalid escapes become U+FFFD).
fn unescape(raw: &[u8]) -> String {
    let raw = String::from_utf8_lossy(raw);
    if !raw.contains('\\') {
        return raw.into_owned();
    }
    let mut out = String::new();
    let mut chars = raw.chars();
    let mut pending_high: Option<u32> = None;
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let decoded = match chars.next() {
            Some('n') => '\n',
            Some('t') => '\t',
            Some('r') => '\r',
            Some('b') => '\u{8}',
            Some('f') => '\u{c}',
            Some('u') => {
                let hex: String = chars.by_ref().take(4).collect();
                let unit = u32::from_str_radix(&hex, 16).unwrap_or(0xFFFD);
                if (0xD800..0xDC00).contains(&unit) {
                    pending_high = Some(unit);
                    continue;
                }
                let code = match pending_high.take() {
                    Some(high) if (0xDC00..0xE000).contains(&unit) => {
                        0x10000 + ((high - 0xD800) << 10) + (unit - 0xDC00)
                    }
                    _ => unit,
                };
                char::from_u32(code).unwrap_or('\u{FFFD}')
            }
            Some(other) => other,
            None => '\u{FFFD}',
        };
        out.push(decoded);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Spans;

    #[test]
    fn finds_members_and_elements() {
        let text = "{\n  \"a\": [1, {\"b\": 2}],\n  \"c\\u0041\": {}\n}";
        let s = Spans::index(text);
        assert_eq!(s.get(""), Some((1, 1)));
        assert_eq!(s.get("a"), Some((2, 3)));
        assert_eq!(s.get("a[0]"), Some((2, 9)));
        assert_eq!(s.get("a[1]"), Some((2, 12)));
        assert_eq!(s.get("a[1].b"), Some((2, 13)));
        assert_eq!(s.get("cA"), Some((3, 3)));
        assert_eq!(s.get_or_parent("a[1].zz"), Some((2, 12)));
        assert_eq!(s.get("zz"), None);
    }

    #[test]
    fn total_on_garbage() {
        for text in [
            "",
            "{",
            "[",
            "{\"a",
            "{\"a\":",
            "[1,",
            "}}]]",
            "\"\\",
            "{\"a\" 1}",
            "[,,]",
        ] {
            let _ = Spans::index(text).get_or_parent("a[0].b");
        }
    }
}
