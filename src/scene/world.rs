//! The renderable scene: geometry in an accelerator, materials, lights, camera and settings,
//! built from a validated [`SceneDesc`].

use super::SceneError;
use super::desc::{ObjectDesc, SamplerKind, SceneDesc};
use super::mesh::{self, MeshData};
use crate::accel::{Accel, Prim, Shape};
use crate::camera::Camera;
use crate::geometry::{AaBox, Parallelogram, Plane, Sphere, Triangle};
use crate::light::Light;
use crate::material::Material;
use glam::{DVec3, Vec3};
use std::collections::BTreeMap;
use std::path::Path;

/// Render settings after command-line overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub sampler: SamplerKind,
    pub seed: u64,
    pub max_depth: u32,
}

#[derive(Debug)]
pub struct Scene {
    pub accel: Accel,
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub lights: Vec<Light>,
    pub background: Vec3,
    pub camera: Camera,
    pub settings: Settings,
    /// Number of triangles, for `snell plan` and benchmarks.
    pub triangles: usize,
}

impl Scene {
    /// Build from a validated description; `base` is the directory mesh paths are relative to.
    pub fn build(desc: &SceneDesc, base: &Path) -> Result<Scene, SceneError> {
        let material_names: Vec<String> = desc.materials.keys().cloned().collect();
        let index: BTreeMap<&str, u32> = desc
            .materials
            .keys()
            .map(String::as_str)
            .enumerate()
            .map(|(i, n)| (n, i as u32))
            .collect();
        let materials = desc.materials.values().map(Material::from_desc).collect();
        let mut b = Builder {
            base,
            materials: &index,
            prims: Vec::new(),
            triangles: 0,
        };
        for (i, obj) in desc.objects.iter().enumerate() {
            b.object(obj, i as u32, &format!("objects[{i}]"))?;
        }
        let r = &desc.render;
        Ok(Scene {
            accel: Accel::build(b.prims),
            materials,
            material_names,
            lights: desc.lights.iter().map(Light::from_desc).collect(),
            background: Vec3::from(desc.background.map(|x| x as f32)),
            camera: Camera::new(&desc.camera, r.width, r.height),
            settings: Settings {
                width: r.width,
                height: r.height,
                spp: r.spp,
                sampler: r.sampler,
                seed: r.seed,
                max_depth: r.max_depth,
            },
            triangles: b.triangles,
        })
    }
}

struct Builder<'a> {
    base: &'a Path,
    materials: &'a BTreeMap<&'a str, u32>,
    prims: Vec<Prim>,
    triangles: usize,
}

impl Builder<'_> {
    fn material(&self, name: &str, place: &str) -> Result<u32, SceneError> {
        self.materials.get(name).copied().ok_or_else(|| {
            SceneError::new(
                format!("{place}.material"),
                format!("unknown material \"{name}\""),
            )
        })
    }

    fn push(&mut self, shape: Shape, material: u32, object: u32, index: u32) {
        self.prims.push(Prim {
            shape,
            material,
            object,
            index,
        });
    }

    fn object(&mut self, obj: &ObjectDesc, id: u32, place: &str) -> Result<(), SceneError> {
        match obj {
            ObjectDesc::Sphere {
                center,
                radius,
                material,
            } => {
                let m = self.material(material, place)?;
                self.push(
                    Shape::Sphere(Sphere::new((*center).into(), *radius)),
                    m,
                    id,
                    0,
                );
            }
            ObjectDesc::Box { min, max, material } => {
                let m = self.material(material, place)?;
                self.push(
                    Shape::Box(AaBox::new((*min).into(), (*max).into())),
                    m,
                    id,
                    0,
                );
            }
            ObjectDesc::Plane {
                point,
                normal,
                material,
            } => {
                let m = self.material(material, place)?;
                self.push(
                    Shape::Plane(Plane::new((*point).into(), (*normal).into())),
                    m,
                    id,
                    0,
                );
            }
            ObjectDesc::Parallelogram {
                corner,
                edge_a,
                edge_b,
                material,
            } => {
                let m = self.material(material, place)?;
                let p = Parallelogram::new((*corner).into(), (*edge_a).into(), (*edge_b).into());
                self.push(Shape::Parallelogram(p), m, id, 0);
            }
            ObjectDesc::Mesh {
                obj,
                positions,
                indices,
                material,
            } => {
                let m = self.material(material, place)?;
                let data = match (obj, positions, indices) {
                    (Some(file), None, None) => {
                        mesh::load_obj(&self.base.join(file), &format!("{place}.obj"))?
                    }
                    (None, Some(p), Some(i)) => MeshData {
                        positions: p.iter().map(|v| DVec3::from(*v).as_vec3a()).collect(),
                        indices: i.clone(),
                    },
                    _ => {
                        return Err(SceneError::new(
                            place,
                            "a mesh needs either \"obj\" or both \"positions\" and \"indices\"",
                        ));
                    }
                };
                for (k, t) in data.indices.iter().enumerate() {
                    let [a, b, c] = t.map(|i| data.positions[i as usize]);
                    self.push(Shape::Triangle(Triangle::new(a, b, c)), m, id, k as u32);
                }
                self.triangles += data.indices.len();
            }
            ObjectDesc::MovingSphere { .. }
            | ObjectDesc::Instance { .. }
            | ObjectDesc::Csg { .. } => {
                return Err(SceneError::new(
                    place,
                    "this object type is not supported by this build of snell yet",
                ));
            }
        }
        Ok(())
    }
}
