//! Scene files: the data model, loading with errors that name the place, validation.

pub mod desc;
pub mod error;
pub mod load;
pub mod spans;
mod tagged;

pub use desc::SceneDesc;
pub use error::SceneError;
pub use load::{load_scene, parse_scene};
