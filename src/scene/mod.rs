//! Scene files: the data model, loading with errors that name the place, validation.

pub mod desc;
pub mod error;

pub use desc::SceneDesc;
pub use error::SceneError;
