//! The renderable scene: geometry in an accelerator, materials, lights, camera and settings.
//! `scene::build` makes one from a description; the tracer reads it.

use super::format::Settings;
use crate::accel::Accel;
use crate::camera::Camera;
use crate::light::Light;
use crate::material::Material;
use glam::Vec3;

#[derive(Debug)]
pub struct Scene {
    pub accel: Accel,
    pub(crate) materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub lights: Vec<Light>,
    pub(crate) background: Vec3,
    pub camera: Camera,
    /// The render settings, after command-line overrides.
    pub settings: Settings,
    /// Number of triangles stored (each shared definition counted once).
    pub triangles: usize,
    /// Number of shared definitions (`shapes` entries in use).
    pub definitions: usize,
}
