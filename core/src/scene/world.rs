//! The renderable scene: geometry in an accelerator, materials, lights, camera and settings,
//! built from a validated [`SceneDesc`].

use super::SceneError;
use super::desc::{CsgOp, ObjectDesc, SamplerKind, SceneDesc};
use super::mesh::{self, MeshData};
use super::transform::compose;
use super::validate::closed_mesh;
use crate::accel::Accel;
use crate::camera::Camera;
use crate::geometry::{AaBox, MovingSphere, Parallelogram, Plane, Sphere, Triangle};
use crate::light::Light;
use crate::material::Material;
use crate::primitive::intervals::SetOp;
use crate::primitive::{Csg, CsgNode, Instance, MAX_LEVELS, Prim, Shape};
use glam::{DAffine3, DMat4, DVec3, Vec3};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;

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
    /// Number of triangles stored (each shared definition counted once).
    pub triangles: usize,
    /// Number of shared definitions (`shapes` entries in use).
    pub definitions: usize,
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
        let shutter = desc
            .camera
            .shutter
            .map_or([0.0, 0.0], |[a, b]| [a as f32, b as f32]);
        let mut b = Builder {
            base,
            materials: &index,
            shapes: &desc.shapes,
            shutter,
            defs: HashMap::new(),
            triangles: 0,
        };
        let mut parts = Parts::default();
        for (i, obj) in desc.objects.iter().enumerate() {
            b.object(&mut parts, obj, i as u32, &format!("objects[{i}]"), false)?;
        }
        let r = &desc.render;
        Ok(Scene {
            accel: parts.into_accel(),
            definitions: b.defs.len(),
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

/// Primitives with the instance and CSG tables they index, for one accelerator.
#[derive(Default)]
struct Parts {
    prims: Vec<Prim>,
    instances: Vec<Instance>,
    csgs: Vec<Csg>,
}

impl Parts {
    fn push(&mut self, shape: Shape, material: u32, object: u32, index: u32) {
        self.prims.push(Prim {
            shape,
            material,
            object,
            index,
        });
    }

    fn into_accel(self) -> Accel {
        Accel::with_parts(self.prims, self.instances, self.csgs)
    }
}

struct Builder<'a> {
    base: &'a Path,
    materials: &'a BTreeMap<&'a str, u32>,
    shapes: &'a BTreeMap<String, ObjectDesc>,
    shutter: [f32; 2],
    /// Definitions built so far, shared by every instance of them, with their nesting depth.
    defs: HashMap<String, (Arc<Accel>, usize)>,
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

    fn mesh(
        &self,
        obj: &Option<String>,
        positions: &Option<Vec<[f64; 3]>>,
        indices: &Option<Vec<[u32; 3]>>,
        place: &str,
    ) -> Result<MeshData, SceneError> {
        match (obj, positions, indices) {
            (Some(file), None, None) => {
                mesh::load_obj(&self.base.join(file), &format!("{place}.obj"))
            }
            (None, Some(p), Some(i)) => Ok(MeshData {
                positions: p.iter().map(|v| DVec3::from(*v).as_vec3a()).collect(),
                indices: i.clone(),
            }),
            _ => Err(SceneError::new(
                place,
                "a mesh needs either \"obj\" or both \"positions\" and \"indices\"",
            )),
        }
    }

    /// The shared accelerator of `shapes[name]`, built once, and its nesting depth.
    fn def(&mut self, name: &str, place: &str) -> Result<(Arc<Accel>, usize), SceneError> {
        if let Some(d) = self.defs.get(name) {
            return Ok(d.clone());
        }
        let obj = self.shapes.get(name).ok_or_else(|| {
            SceneError::new(format!("{place}.of"), format!("unknown shape \"{name}\""))
        })?;
        let mut parts = Parts::default();
        let levels = self.object(&mut parts, obj, 0, &format!("shapes.{name}"), false)?;
        let accel = Arc::new(parts.into_accel());
        self.defs.insert(name.to_owned(), (accel.clone(), levels));
        Ok((accel, levels))
    }

    /// Add `obj`'s primitives to `parts`. `solid` demands a closed solid (CSG operands).
    /// Returns the nesting depth a hit on it records: 1 for a leaf shape, one more per
    /// instance level, two more per CSG node (the node and the operand).
    fn object(
        &mut self,
        parts: &mut Parts,
        obj: &ObjectDesc,
        id: u32,
        place: &str,
        solid: bool,
    ) -> Result<usize, SceneError> {
        let mut levels = 1;
        match obj {
            ObjectDesc::Sphere {
                center,
                radius,
                material,
            } => {
                let m = self.material(material, place)?;
                parts.push(
                    Shape::Sphere(Sphere::new((*center).into(), *radius)),
                    m,
                    id,
                    0,
                );
            }
            ObjectDesc::MovingSphere {
                center0,
                center1,
                radius,
                material,
            } => {
                let m = self.material(material, place)?;
                let s = MovingSphere {
                    center0: (*center0).into(),
                    center1: (*center1).into(),
                    radius: *radius,
                    shutter: self.shutter,
                };
                parts.push(Shape::MovingSphere(s), m, id, 0);
            }
            ObjectDesc::Box { min, max, material } => {
                let m = self.material(material, place)?;
                parts.push(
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
                parts.push(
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
                parts.push(Shape::Parallelogram(p), m, id, 0);
            }
            ObjectDesc::Mesh {
                obj: file,
                positions,
                indices,
                material,
            } => {
                let m = self.material(material, place)?;
                let data = self.mesh(file, positions, indices, place)?;
                if solid {
                    closed_mesh(data.positions.len(), &data.indices).map_err(|e| {
                        SceneError::new(place, format!("{e}; CSG operands must be closed solids"))
                    })?;
                }
                for (k, t) in data.indices.iter().enumerate() {
                    let [a, b, c] = t.map(|i| data.positions[i as usize]);
                    parts.push(Shape::Triangle(Triangle::new(a, b, c)), m, id, k as u32);
                }
                self.triangles += data.indices.len();
            }
            ObjectDesc::Instance { of, transform } => {
                let (def, inner) = self.def(of, place)?;
                levels = 1 + inner;
                let m = compose(transform);
                let affine = DAffine3::from_mat4(DMat4::from_cols_array_2d(&m).transpose());
                parts.instances.push(Instance::new(def, affine));
                let i = (parts.instances.len() - 1) as u32;
                parts.push(Shape::Instance(i), 0, id, 0);
            }
            ObjectDesc::Csg { .. } => {
                let mut nodes = Vec::new();
                let mut leaves = Vec::new();
                let (root, inner) = self.csg_node(obj, id, place, &mut nodes, &mut leaves)?;
                levels = 2 + inner;
                parts.csgs.push(Csg::new(nodes, root, leaves));
                let i = (parts.csgs.len() - 1) as u32;
                parts.push(Shape::Csg(i), 0, id, 0);
            }
        }
        if levels > MAX_LEVELS {
            return Err(SceneError::new(
                place,
                format!(
                    "instances and CSG nodes nest {levels} levels deep here; at most {MAX_LEVELS} are supported"
                ),
            ));
        }
        Ok(levels)
    }

    fn csg_node(
        &mut self,
        obj: &ObjectDesc,
        id: u32,
        place: &str,
        nodes: &mut Vec<CsgNode>,
        leaves: &mut Vec<Accel>,
    ) -> Result<(u32, usize), SceneError> {
        let levels;
        let node = match obj {
            ObjectDesc::Csg { op, left, right } => {
                let (l, a) = self.csg_node(left, id, &format!("{place}.left"), nodes, leaves)?;
                let (r, b) = self.csg_node(right, id, &format!("{place}.right"), nodes, leaves)?;
                levels = a.max(b);
                let op = match op {
                    CsgOp::Union => SetOp::Union,
                    CsgOp::Intersection => SetOp::Intersection,
                    CsgOp::Difference => SetOp::Difference,
                };
                CsgNode::Op {
                    op,
                    left: l,
                    right: r,
                }
            }
            leaf => {
                let mut parts = Parts::default();
                levels = self.object(&mut parts, leaf, id, place, true)?;
                leaves.push(parts.into_accel());
                CsgNode::Leaf((leaves.len() - 1) as u32)
            }
        };
        nodes.push(node);
        Ok(((nodes.len() - 1) as u32, levels))
    }
}
