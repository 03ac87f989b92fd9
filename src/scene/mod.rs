//! Scene files: the data model, loading with errors that name the place, validation, and
//! building the renderable [`Scene`].

pub mod desc;
pub mod error;
pub mod mesh;
mod world;

pub use desc::SceneDesc;
pub use error::SceneError;
pub use world::{Scene, Settings};

/// Load and validate a scene file (provisional: full validation lands with the loader).
pub fn load_and_validate(path: &std::path::Path) -> Result<SceneDesc, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::new("", format!("cannot read: {e}")).in_file(path.display().to_string())
    })?;
    serde_json::from_str(&text).map_err(|e| {
        let mut err = SceneError::new("", e.to_string()).in_file(path.display().to_string());
        err.line_col = Some((e.line(), e.column()));
        err
    })
}
