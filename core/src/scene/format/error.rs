//! Errors in user input that name the place: a JSON path, and line:column where the parser knows.

use std::fmt;

/// A problem with a scene file. Displayed as `FILE:LINE:COL: PATH: MESSAGE` (parts omitted when
/// unknown). Always maps to exit status 2.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    /// The scene file (as given by the user), if known.
    pub file: Option<String>,
    /// JSON path of the offending value, like `objects[2].radius`; empty for the whole document.
    pub path: String,
    /// 1-based line and column, where the JSON parser knows them.
    pub line_col: Option<(usize, usize)>,
    /// What is wrong, without the place (which the other fields give).
    pub message: String,
}

impl SceneError {
    /// An error at `path` with no file or position yet.
    pub(crate) fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError {
            file: None,
            path: path.into(),
            line_col: None,
            message: message.into(),
        }
    }

    /// Attach the file name.
    pub fn in_file(mut self, file: impl Into<String>) -> Self {
        self.file = Some(file.into());
        self
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}:")?;
            if let Some((l, c)) = self.line_col {
                write!(f, "{l}:{c}:")?;
            }
            write!(f, " ")?;
        } else if let Some((l, c)) = self.line_col {
            write!(f, "line {l} column {c}: ")?;
        }
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for SceneError {}

#[cfg(test)]
mod tests {
    use super::*;

    /// `FILE:LINE:COL: PATH: MESSAGE`, each part left out when unknown.
    #[test]
    fn display_names_the_place_then_the_problem() {
        let mut e = SceneError::new("render.spp", "must be square");
        assert_eq!(e.to_string(), "render.spp: must be square");
        e.line_col = Some((3, 7));
        assert_eq!(e.to_string(), "line 3 column 7: render.spp: must be square");
        e.file = Some("a.json".into());
        assert_eq!(e.to_string(), "a.json:3:7: render.spp: must be square");
        e.path.clear();
        assert_eq!(e.to_string(), "a.json:3:7: must be square");
    }
}
