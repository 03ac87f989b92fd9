//! The failure of a checking command, with its exit status.

use std::fmt;

/// A failure with its exit status.
#[derive(Debug)]
pub enum Error {
    /// Bad input or usage: exit 2.
    Input(String),
    /// A check failed: exit 1.
    Failed(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) | Error::Failed(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

impl From<snell_core::scene::SceneError> for Error {
    fn from(e: snell_core::scene::SceneError) -> Self {
        Error::Input(e.to_string())
    }
}
