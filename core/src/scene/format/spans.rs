//! Where a JSON path starts in the text, so errors found after parsing (type errors inside
//! buffered objects, validation errors) can still give a line and column.
//!
//! A small, total scanner: it never fails and never panics, whatever the text. On malformed
//! JSON it goes as far as it can and stops. It stores nothing per value, so a pathological file
//! (say 100 000 nested arrays) costs time linear in its size times the length of the path asked
//! for. Positions follow serde_json's convention: 1-based line, 1-based column counted in
//! bytes. An object member is located at its key's opening quote, an array element at its first
//! byte, the document at its first non-blank byte.

use super::error::SceneError;

/// Line and column where the value at `path` (`objects[2].radius`, `""` for the document)
/// starts in `text`, if it is there.
pub fn find(text: &str, path: &str) -> Option<(usize, usize)> {
    match scan(text, path) {
        Some((len, at)) if len == path.len() => Some(line_col(text, at)),
        _ => None,
    }
}

/// Like [`find`], but falls back to the nearest enclosing value that is in the text (a missing
/// field is located at the object that lacks it).
pub fn find_or_parent(text: &str, path: &str) -> Option<(usize, usize)> {
    scan(text, path).map(|(_, at)| line_col(text, at))
}

/// Fills in `err.line_col` from `text` when it is missing, using the error's path.
pub fn locate(mut err: SceneError, text: &str) -> SceneError {
    if err.line_col.is_none() {
        err.line_col = find_or_parent(text, &err.path);
    }
    err
}

fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = text.as_bytes().get(..at).unwrap_or(text.as_bytes());
    let line = 1 + before.iter().filter(|c| **c == b'\n').count();
    let start = before
        .iter()
        .rposition(|c| *c == b'\n')
        .map_or(0, |p| p + 1);
    (line, at - start + 1)
}

enum Frame {
    /// An object; `base` is the length of its own path.
    Object { base: usize },
    /// An array and the index of the current element.
    Array { base: usize, index: usize },
}

/// The longest prefix of `target` (ending at a segment boundary) found in `text`: its length
/// and the byte offset where it starts. The first occurrence wins.
struct Best<'t> {
    target: &'t str,
    found: Option<(usize, usize)>,
}

impl Best<'_> {
    fn record(&mut self, path: &str, at: usize) {
        let t = self.target;
        let longer = self.found.is_none_or(|(len, _)| path.len() > len);
        let boundary =
            path.is_empty() || matches!(t.as_bytes().get(path.len()), None | Some(b'.' | b'['));
        if longer && path.len() <= t.len() && boundary && t.starts_with(path) {
            self.found = Some((path.len(), at));
        }
    }

    fn done(&self) -> bool {
        self.found.is_some_and(|(len, _)| len == self.target.len())
    }
}

fn scan(text: &str, target: &str) -> Option<(usize, usize)> {
    let b = text.as_bytes();
    let mut best = Best {
        target,
        found: None,
    };
    let mut stack: Vec<Frame> = Vec::new();
    let mut path = String::new();
    let mut i = skip_ws(b, 0);
    best.record(&path, i);
    // Loop invariant: `i` is at the start of a value whose path is `path`.
    'value: while !best.done() {
        match b.get(i) {
            Some(b'{') => {
                stack.push(Frame::Object { base: path.len() });
                i = skip_ws(b, i + 1);
                if b.get(i) != Some(&b'}') {
                    let base = path.len();
                    match member(b, i, &mut path, base, &mut best) {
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
                    best.record(&path, i);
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
                    match member(b, skip_ws(b, i + 1), &mut path, base, &mut best) {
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
                    best.record(&path, i);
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
    best.found
}

/// Reads `"key" :` at `i` (inside an object whose path has length `base`), records the key's
/// position under the member's path, and returns the position of the member's value.
fn member(b: &[u8], i: usize, path: &mut String, base: usize, best: &mut Best) -> Option<usize> {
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
    best.record(path, i);
    let colon = skip_ws(b, end);
    (b.get(colon) == Some(&b':')).then(|| skip_ws(b, colon + 1))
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
    use super::{find, find_or_parent};

    #[test]
    fn finds_members_and_elements() {
        let text = "{\n  \"a\": [1, {\"b\": 2}],\n  \"c\\u0041\": {}\n}";
        assert_eq!(find(text, ""), Some((1, 1)));
        assert_eq!(find(text, "a"), Some((2, 3)));
        assert_eq!(find(text, "a[0]"), Some((2, 9)));
        assert_eq!(find(text, "a[1]"), Some((2, 12)));
        assert_eq!(find(text, "a[1].b"), Some((2, 13)));
        assert_eq!(find(text, "cA"), Some((3, 3)));
        assert_eq!(find_or_parent(text, "a[1].zz"), Some((2, 12)));
        assert_eq!(find_or_parent(text, "a[1]z"), Some((2, 3)));
        assert_eq!(find(text, "zz"), None);
        assert_eq!(find_or_parent(text, "zz"), Some((1, 1)));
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
            let _ = find_or_parent(text, "a[0].b");
        }
        let deep = "[".repeat(1_000_000);
        assert_eq!(find_or_parent(&deep, "[0][0]"), Some((1, 3)));
        assert_eq!(find(&deep, "[1]"), None);
    }
}
