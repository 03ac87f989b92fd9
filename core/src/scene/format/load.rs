//! Reading scene files: JSON syntax and types, with errors that name the place.
//!
//! - Syntax errors (and numbers too large for an f64, and nesting deeper than serde_json's
//!   limit of 128) carry the parser's line:column, and the path of the value being read.
//! - Type errors, unknown and missing fields, unknown `type` variants carry the JSON path of the
//!   innermost offending value (`objects[1].transform[0].rotate.degrees`) and the line:column
//!   where that value (for an object member: its key) starts in the text.
//!
//! Semantic checks (ranges, references) are `scene::build`'s job.

use super::desc::SceneDesc;
use super::error::SceneError;
use super::spans;
use super::tagged::{decode_inner_path, join_paths, path_string};
use serde_json::error::Category;
use std::io::Read;
use std::path::Path;

/// Largest scene file `load_scene` reads (256 MiB); inline meshes of millions of triangles fit.
pub const MAX_SCENE_FILE_BYTES: u64 = 256 << 20;

/// Parses a scene from JSON text. Does not check values; `scene::build` does.
pub fn parse_scene(text: &str) -> Result<SceneDesc, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    not_an_object(text)?;
    let mut de = serde_json::Deserializer::from_str(text);
    let desc: SceneDesc = serde_path_to_error::deserialize(&mut de).map_err(|err| {
        let path = path_string(err.path());
        json_error(path, err.into_inner(), text)
    })?;
    de.end()
        .map_err(|err| json_error(String::new(), err, text))?;
    Ok(desc)
}

/// A document that is a JSON value but not an object (`[...]`, `5`) is refused as such, not with
/// serde's view of it ("expected struct SceneDesc with 7 elements").
fn not_an_object(text: &str) -> Result<(), SceneError> {
    let Some(at) = text.find(|c: char| !c.is_ascii_whitespace()) else {
        return Ok(());
    };
    let what = match text.as_bytes()[at] {
        b'[' => "an array",
        b'"' => "a string",
        b'-' | b'0'..=b'9' => "a number",
        b't' | b'f' => "a boolean",
        b'n' => "null",
        _ => return Ok(()),
    };
    let message = format!(
        "the scene must be a JSON object ({{\"camera\": ..., \"objects\": [...]}}), not {what}"
    );
    let mut err = SceneError::new("", message);
    err.line_col = spans::find(text, "");
    Err(err)
}

/// Reads and parses the scene file at `path`. Errors name the file as given.
pub fn load_scene(path: &Path) -> Result<SceneDesc, SceneError> {
    let text = read_scene_text(path)?;
    parse_scene(&text).map_err(|err| err.in_file(path.display().to_string()))
}

/// Reads a scene file as UTF-8 text (without a leading byte-order mark), refusing files larger
/// than [`MAX_SCENE_FILE_BYTES`]. Errors name the file as given.
pub fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    let file = path.display().to_string();
    let io_error = |e: std::io::Error| {
        SceneError::new("", format!("cannot read the scene file: {e}")).in_file(&file)
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SCENE_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(io_error)?;
    if bytes.len() as u64 > MAX_SCENE_FILE_BYTES {
        let message = format!(
            "the scene file is larger than the limit of {} MiB",
            MAX_SCENE_FILE_BYTES >> 20
        );
        return Err(SceneError::new("", message).in_file(&file));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(match text.strip_prefix('\u{feff}') {
            Some(rest) => rest.to_owned(),
            None => text,
        }),
        Err(e) => {
            let bytes = e.as_bytes();
            let bad = e.utf8_error().valid_up_to();
            let before = bytes.get(..bad).unwrap_or(bytes);
            let line = 1 + before.iter().filter(|c| **c == b'\n').count();
            let line_start = before
                .iter()
                .rposition(|c| *c == b'\n')
                .map_or(0, |p| p + 1);
            let mut err = SceneError::new("", "the scene file is not valid UTF-8").in_file(&file);
            err.line_col = Some((line, bad - line_start + 1));
            Err(err)
        }
    }
}

/// What a parser message that would mislead means in the scene's terms: a `NaN` or `Infinity`
/// literal, a transform step with two keys, a triangle with more than three indices.
fn plainer(path: &str, message: &str, line: usize, column: usize, text: &str) -> Option<String> {
    let last = path.rsplit('.').next().unwrap_or(path);
    match message {
        "expected value" | "invalid number" => {
            let at = text.lines().nth(line.checked_sub(1)?)?;
            let from = at
                .get(..column.saturating_sub(1))?
                .trim_end_matches('-')
                .len();
            let word: String = at
                .get(from..)?
                .trim_start_matches('-')
                .chars()
                .take(8)
                .collect();
            let word = word.to_ascii_lowercase();
            if ["nan", "inf"].iter().any(|w| word.starts_with(w)) {
                return Some(
                    "NaN and Infinity are not JSON numbers; every number in a scene must be finite"
                        .to_owned(),
                );
            }
            (last.starts_with("transform[") && last.ends_with(']')).then(|| {
                "a transform step has exactly one key (scale, rotate, translate or matrix); \
                 write each step as its own object in the list"
                    .to_owned()
            })
        }
        "trailing characters" if last.starts_with("indices[") => Some(
            "a triangle has exactly 3 vertex indices; split polygons into triangles".to_owned(),
        ),
        "trailing characters" if !path.is_empty() => {
            Some("the array has more elements than this value holds".to_owned())
        }
        _ => None,
    }
}

/// Turns a serde_json error met at `path` into a `SceneError`.
fn json_error(path: String, err: serde_json::Error, text: &str) -> SceneError {
    let mut message = err.to_string();
    if err.line() > 0 {
        let suffix = format!(" at line {} column {}", err.line(), err.column());
        if let Some(stripped) = message.strip_suffix(&suffix) {
            message = stripped.to_owned();
        }
    }
    // Errors from inside a buffered tagged object carry their inner path in the message.
    let (path, mut message, buffered) = match decode_inner_path(&message) {
        Some((inner, msg)) => (join_paths(&path, inner), msg.to_owned(), true),
        None => (path, message, false),
    };
    if message == "number out of range" {
        message.push_str(" (too large for a 64-bit float)");
    }
    if let Some(better) = plainer(&path, &message, err.line(), err.column(), text) {
        message = better;
    }
    // Name the missing field itself; it is located at the object that lacks it.
    let path = match message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        Some(field) => {
            let path = join_paths(&path, field);
            message = "required field is missing".to_owned();
            path
        }
        None => path,
    };
    let parser_pos = (err.line() > 0).then(|| (err.line(), err.column().max(1)));
    let line_col = match err.classify() {
        // The parser's position is just past the value; point at the value (or key) instead.
        // A buffered object's errors are reported at its end by the parser, so never use that.
        Category::Data => {
            spans::find_or_parent(text, &path).or(if buffered { None } else { parser_pos })
        }
        Category::Syntax | Category::Eof | Category::Io => parser_pos,
    };
    SceneError {
        file: None,
        path,
        line_col,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A syntax error is placed at the parser's line and column (1-based); a data error at its
    /// value's place in the text.
    #[test]
    fn errors_carry_the_line_and_column_of_the_problem() {
        let e = parse_scene("{\n  \"render\": {\"spp\": 4,,}\n}").unwrap_err();
        assert_eq!(e.line_col.map(|(l, _)| l), Some(2), "{e}");
        assert!(e.line_col.unwrap().1 > 1, "{e}");
        let e = parse_scene("{\n\n  \"render\": {\"spp\": \"four\"}\n}").unwrap_err();
        assert_eq!(e.path, "render.spp", "{e}");
        assert_eq!(e.line_col.map(|(l, _)| l), Some(3), "{e}");
    }
}
