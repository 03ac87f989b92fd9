//! The scene file as written: the serde description ([`SceneDesc`] and its parts), reading and
//! parsing it with errors that name the place ([`SceneError`], [`locate`]), and reading OBJ
//! meshes ([`mesh`]), the numeric [`limits`] of the format, and (feature `schema`) its JSON
//! Schema (`scene_schema`).
//!
//! This layer knows nothing of the tracer's runtime types: it depends on no module outside
//! `scene::format` (only serde, serde_json, tobj and glam). `scene::build` turns a description
//! into the runtime [`Scene`](crate::scene::Scene), checking it as it goes.

mod desc;
mod error;
pub(crate) mod limits;
mod load;
pub mod mesh;
mod obj_prescan;
#[cfg(feature = "schema")]
mod schema;
mod settings;
mod spans;
mod tagged;

pub use desc::{
    CameraDesc, CsgOp, FresnelKind, LensDesc, LensShape, LightDesc, MaterialDesc, ObjectDesc,
    Projection, Rotation, Scale, SceneDesc, ShadowKind, SplitKind, TransformStep, V3,
};
pub use error::SceneError;
pub use load::{MAX_SCENE_FILE_BYTES, load_scene, parse_scene, read_scene_text};
#[cfg(feature = "schema")]
pub use schema::scene_schema;
pub use settings::{SamplerKind, Settings};
pub use spans::{find, find_or_parent, locate};
