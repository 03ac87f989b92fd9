//! Reports written as JSON.

use crate::Error;
use snell_core::output::write_atomically;
use std::io::Write as _;
use std::path::Path;

/// Write a serialisable value as pretty JSON, atomically.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Input(format!("cannot encode JSON: {e}")))?;
    write_atomically(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| Error::Input(e.to_string()))
}
