//! Scene files: the data model, loading with errors that name the place, validation, and
//! building the renderable [`Scene`].
//!
//! [`load_and_validate`] is the usual entry point: read the file, parse it ([`load`]) and check
//! it ([`validate`]). Every error is a [`SceneError`] naming the JSON path, with line:column where
//! known, and maps to exit status 2.

pub mod desc;
pub mod error;
pub mod load;
pub mod mesh;
mod overrides;
pub mod spans;
mod tagged;
pub mod transform;
pub mod validate;
mod world;

#[cfg(test)]
mod tests;

pub use desc::SceneDesc;
pub use error::SceneError;
pub use load::{load_scene, parse_scene, read_scene_text};
pub use overrides::load_with_overrides;
pub use spans::locate;
pub use transform::compose;
pub use validate::validate;
pub use world::{Scene, Settings};

use std::path::Path;

/// Reads, parses and validates the scene file at `path`. Errors name the file as given and, for
/// validation errors too, the line:column of the offending value.
pub fn load_and_validate(path: &Path) -> Result<SceneDesc, SceneError> {
    let file = path.display().to_string();
    let text = read_scene_text(path)?;
    let desc = parse_scene(&text).map_err(|e| e.in_file(&file))?;
    validate(&desc).map_err(|e| locate(e, &text).in_file(&file))?;
    Ok(desc)
}

/// Parses and validates scene text; validation errors are located in `text`.
pub fn parse_and_validate(text: &str) -> Result<SceneDesc, SceneError> {
    let desc = parse_scene(text)?;
    validate(&desc).map_err(|e| locate(e, text.strip_prefix('\u{feff}').unwrap_or(text)))?;
    Ok(desc)
}
