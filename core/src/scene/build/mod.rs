//! Description → runtime scene: [`Scene::build`] checks every part of a [`SceneDesc`] as it
//! converts it, so the first error it meets is returned with the JSON path of the offending
//! value (the callers in `scene` add the file and line:column).
//!
//! Parts are checked and built in document order: render settings, camera, background,
//! materials, lights, then the instance graph, the shapes (each once, in name order) and the
//! objects. Each kind of material, light and object has one `match` arm that checks it and
//! builds it (`materials.rs`, `lights.rs`, `objects.rs`); the named limits are in `checks.rs`.

mod camera;
mod checks;
mod instances;
mod lights;
mod materials;
mod mesh;
mod objects;
pub(crate) mod transform;

pub(crate) use checks::settings as check_settings;
pub use checks::{
    MAX_CSG_DEPTH, MAX_DEPTH, MAX_GRID_N, MAX_INSTANCE_DEPTH, MAX_MAGNITUDE, MAX_PIXELS,
    MAX_SAMPLES, MAX_SIDE, MAX_SPP, MIN_TRANSFORM_SCALE, PARALLEL_TOLERANCE, SINGULAR_TOLERANCE,
};

use super::format::{SceneDesc, SceneError};
use super::world::Scene;
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::Path;

impl Scene {
    /// Checks and builds `desc`; `base` is the directory mesh paths are relative to. The error
    /// names the JSON path of the first problem; [`locate`](crate::scene::format::locate) finds
    /// its line:column in the text.
    pub fn build(desc: &SceneDesc, base: &Path) -> Result<Scene, SceneError> {
        let r = desc.render;
        checks::settings(&r)?;
        let camera = camera::camera(&desc.camera, r.width, r.height)?;
        checks::nonnegative("background", &desc.background)?;
        let materials = desc
            .materials
            .iter()
            .map(|(name, m)| materials::material(&format!("materials.{name}"), m))
            .collect::<Result<Vec<_>, _>>()?;
        let lights = desc
            .lights
            .iter()
            .enumerate()
            .map(|(i, l)| lights::light(&format!("lights[{i}]"), l))
            .collect::<Result<Vec<_>, _>>()?;
        let index: BTreeMap<&str, u32> = desc
            .materials
            .keys()
            .map(String::as_str)
            .enumerate()
            .map(|(i, n)| (n, i as u32))
            .collect();
        let geometry = objects::geometry(desc, base, &index)?;
        Ok(Scene {
            accel: geometry.accel,
            materials,
            material_names: desc.materials.keys().cloned().collect(),
            lights,
            background: Vec3::from(desc.background.map(|x| x as f32)),
            camera,
            settings: r,
            triangles: geometry.triangles,
            definitions: geometry.definitions,
        })
    }
}
