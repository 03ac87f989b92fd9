//! `snell schema`: the JSON Schema of the scene file on stdout (docs/scene.schema.json is the
//! committed copy; `tests/schema.rs` keeps the two equal).

use super::CliError;
use std::io::Write;

/// The schema as printed: pretty JSON and a final newline.
pub fn text() -> String {
    let schema = snell_core::scene::format::scene_schema();
    let mut text = serde_json::to_string_pretty(&schema).expect("a JSON value always serialises");
    text.push('\n');
    text
}

pub fn run() -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text().as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| CliError::Input(format!("writing the schema to stdout: {e}")))
}
