//! `shapes` and `objects`: each kind's checks and its primitives, in one match
//! ([`Builder::object`]); shared definitions built once ([`Builder::def`]); CSG trees with their
//! operands checked to be solids.

use super::checks::{MAX_CSG_DEPTH, MAX_INSTANCE_DEPTH, edges, err, positive, show, unit, vec3};
use super::instances::{instance_graph, transform_steps};
use super::mesh::{Solidity, mesh_data};
use super::transform::compose;
use crate::accel::Accel;
use crate::geometry::{AaBox, MovingSphere, Parallelogram, Plane, Sphere, Triangle};
use crate::primitive::intervals::SetOp;
use crate::primitive::{Csg, CsgNode, Instance, MAX_LEVELS, Prim, Shape};
use crate::scene::format::{CsgOp, ObjectDesc, SceneDesc, SceneError};
use glam::{DAffine3, DMat4};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;

/// What the CSG operand rule says, at the end of every operand error.
const SOLID_RULE: &str =
    "CSG operands must be solids (sphere, box, closed mesh, plane, an instance of a solid, csg)";

/// The built geometry of a scene: its accelerator and what `Scene` reports about it.
pub(super) struct Geometry {
    pub(crate) accel: Accel,
    /// Triangles stored, each shared definition in use counted once.
    pub(crate) triangles: usize,
    /// Shared definitions in use (reachable from `objects`).
    pub(crate) definitions: usize,
}

/// Checks and builds every shape (in the file's order, each once) and every object.
pub(super) fn geometry(
    desc: &SceneDesc,
    base: &Path,
    materials: &BTreeMap<&str, u32>,
) -> Result<Geometry, SceneError> {
    let shutter = desc
        .camera
        .shutter
        .map_or([0.0, 0.0], |[a, b]| [a as f32, b as f32]);
    let mut b = Builder {
        desc,
        base,
        materials,
        shape_depth: instance_graph(desc)?,
        shutter,
        defs: HashMap::new(),
        built: Built::default(),
    };
    for name in desc.shapes.keys() {
        b.def(name, "")?;
    }
    let mut parts = Parts::default();
    for (i, obj) in desc.objects.iter().enumerate() {
        b.object(&mut parts, obj, i as u32, &format!("objects[{i}]"))?;
    }
    // Definitions in use: those reachable from the objects through instances.
    let mut used: Vec<&str> = b.built.uses.iter().map(String::as_str).collect();
    let mut seen = std::collections::HashSet::new();
    let mut triangles = b.built.triangles;
    while let Some(name) = used.pop() {
        if seen.insert(name) {
            let def = &b.defs[name];
            triangles += def.built.triangles;
            used.extend(def.built.uses.iter().map(String::as_str));
        }
    }
    Ok(Geometry {
        accel: parts.into_accel(),
        triangles,
        definitions: seen.len(),
    })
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

/// What building one definition (or the top level) stored: triangles and the shapes it
/// instances directly.
#[derive(Default)]
struct Built {
    triangles: usize,
    uses: Vec<String>,
}

/// A shared definition: `shapes[name]` built once.
struct Def {
    accel: Arc<Accel>,
    /// Nesting depth a hit on it records.
    levels: usize,
    /// Whether it may be a CSG operand, and through which instances it was reached.
    solidity: Solidity,
    built: Built,
}

/// One object as built: the nesting depth a hit on it records, and whether it is a solid.
struct Object {
    levels: usize,
    solidity: Solidity,
}

struct Builder<'a> {
    desc: &'a SceneDesc,
    base: &'a Path,
    materials: &'a BTreeMap<&'a str, u32>,
    /// Instance nesting below each shape (0 for a shape with no instances in it).
    shape_depth: HashMap<&'a str, usize>,
    shutter: [f32; 2],
    defs: HashMap<String, Def>,
    /// What the definition (or top level) being built has stored so far.
    built: Built,
}

impl Builder<'_> {
    fn material(&self, name: &str, place: &str) -> Result<u32, SceneError> {
        if let Some(m) = self.materials.get(name) {
            return Ok(*m);
        }
        let message = format!(
            "no material named \"{name}\" in materials{}",
            known(&self.desc.materials)
        );
        Err(err(format!("{place}.material"), message))
    }

    /// The shared definition `shapes[name]`, built (and checked) the first time it is asked
    /// for. `of_place` is the `of` field that names it, for the error when there is none.
    fn def(&mut self, name: &str, of_place: &str) -> Result<&Def, SceneError> {
        if !self.defs.contains_key(name) {
            let Some(obj) = self.desc.shapes.get(name) else {
                let message = format!(
                    "no shape named \"{name}\" in shapes{}",
                    known(&self.desc.shapes)
                );
                return Err(err(of_place, message));
            };
            let outer = std::mem::take(&mut self.built);
            let mut parts = Parts::default();
            let built = self.object(&mut parts, obj, 0, &format!("shapes.{name}"));
            let inner = std::mem::replace(&mut self.built, outer);
            let Object { levels, solidity } = built?;
            let def = Def {
                accel: Arc::new(parts.into_accel()),
                levels,
                solidity,
                built: inner,
            };
            self.defs.insert(name.to_owned(), def);
        }
        Ok(&self.defs[name])
    }

    /// Checks `obj` and adds its primitives to `parts`; `place` is its JSON path.
    fn object(
        &mut self,
        parts: &mut Parts,
        obj: &ObjectDesc,
        id: u32,
        place: &str,
    ) -> Result<Object, SceneError> {
        let p = |field: &str| format!("{place}.{field}");
        let mut levels = 1;
        let mut solidity = Solidity::Solid;
        match obj {
            ObjectDesc::Sphere {
                center,
                radius,
                material,
            } => {
                vec3(&p("center"), center)?;
                positive(&p("radius"), *radius, "the radius")?;
                let m = self.material(material, place)?;
                let s = Sphere::new((*center).into(), *radius);
                parts.push(Shape::Sphere(s), m, id, 0);
            }
            ObjectDesc::MovingSphere {
                center0,
                center1,
                radius,
                material,
            } => {
                vec3(&p("center0"), center0)?;
                vec3(&p("center1"), center1)?;
                positive(&p("radius"), *radius, "the radius")?;
                let m = self.material(material, place)?;
                let s = MovingSphere {
                    center0: (*center0).into(),
                    center1: (*center1).into(),
                    radius: *radius,
                    shutter: self.shutter,
                };
                parts.push(Shape::MovingSphere(s), m, id, 0);
                solidity = Solidity::not("a moving sphere");
            }
            ObjectDesc::Box { min, max, material } => {
                vec3(&p("min"), min)?;
                vec3(&p("max"), max)?;
                for k in 0..3 {
                    if min[k] >= max[k] {
                        let message = format!(
                            "{} must be greater than min[{k}] = {}",
                            show(max[k]),
                            show(min[k])
                        );
                        return Err(err(format!("{place}.max[{k}]"), message));
                    }
                }
                let m = self.material(material, place)?;
                let b = AaBox::new((*min).into(), (*max).into());
                parts.push(Shape::Box(b), m, id, 0);
            }
            ObjectDesc::Plane {
                point,
                normal,
                material,
            } => {
                vec3(&p("point"), point)?;
                vec3(&p("normal"), normal)?;
                if unit(normal).is_none() {
                    return Err(err(p("normal"), "must not be the zero vector"));
                }
                let m = self.material(material, place)?;
                let s = Plane::new((*point).into(), (*normal).into());
                parts.push(Shape::Plane(s), m, id, 0);
            }
            ObjectDesc::Parallelogram {
                corner,
                edge_a,
                edge_b,
                material,
            } => {
                vec3(&p("corner"), corner)?;
                edges(place, edge_a, edge_b)?;
                let m = self.material(material, place)?;
                let s = Parallelogram::new((*corner).into(), (*edge_a).into(), (*edge_b).into());
                parts.push(Shape::Parallelogram(s), m, id, 0);
                solidity = Solidity::not("a parallelogram");
            }
            ObjectDesc::Mesh {
                obj: file,
                positions,
                indices,
                material,
            } => {
                let (data, what) = mesh_data(place, file, positions, indices, self.base)?;
                let m = self.material(material, place)?;
                for (k, t) in data.indices.iter().enumerate() {
                    let [a, b, c] = t.map(|i| data.positions[i as usize]);
                    parts.push(Shape::Triangle(Triangle::new(a, b, c)), m, id, k as u32);
                }
                self.built.triangles += data.indices.len();
                solidity = Solidity::mesh(what, data);
            }
            ObjectDesc::Instance { of, transform } => {
                if let Some(depth) = self.shape_depth.get(of.as_str())
                    && depth + 1 > MAX_INSTANCE_DEPTH
                {
                    let message = format!(
                        "instances nest {} deep through shapes.{of}; the limit is {MAX_INSTANCE_DEPTH}",
                        depth + 1
                    );
                    return Err(err(p("of"), message));
                }
                if self.desc.shapes.contains_key(of) {
                    transform_steps(&p("transform"), transform)?;
                }
                let def = self.def(of, &p("of"))?;
                levels = 1 + def.levels;
                solidity = def.solidity.through(of);
                let def = def.accel.clone();
                let m = compose(transform);
                let affine = DAffine3::from_mat4(DMat4::from_cols_array_2d(&m).transpose());
                parts.instances.push(Instance::new(def, affine));
                let i = (parts.instances.len() - 1) as u32;
                parts.push(Shape::Instance(i), 0, id, 0);
                self.built.uses.push(of.clone());
            }
            ObjectDesc::Csg { .. } => {
                let mut nodes = Vec::new();
                let mut leaves = Vec::new();
                let (root, inner) = self.csg_node(obj, id, place, 0, &mut nodes, &mut leaves)?;
                levels = 2 + inner;
                parts.csgs.push(Csg::new(nodes, root, leaves));
                let i = (parts.csgs.len() - 1) as u32;
                parts.push(Shape::Csg(i), 0, id, 0);
            }
        }
        if levels > MAX_LEVELS {
            return Err(err(
                place,
                format!(
                    "instances and CSG nodes nest {levels} levels deep here; at most {MAX_LEVELS} are supported"
                ),
            ));
        }
        Ok(Object { levels, solidity })
    }

    /// Builds the CSG node `obj` (`depth` nodes below the top one) into `nodes`, its non-CSG
    /// operands into `leaves`, each checked to be a solid. Returns the node's index and the
    /// deepest nesting its leaves record.
    fn csg_node(
        &mut self,
        obj: &ObjectDesc,
        id: u32,
        place: &str,
        depth: usize,
        nodes: &mut Vec<CsgNode>,
        leaves: &mut Vec<Accel>,
    ) -> Result<(u32, usize), SceneError> {
        let levels;
        let node = match obj {
            ObjectDesc::Csg { op, left, right } => {
                if depth >= MAX_CSG_DEPTH {
                    return Err(err(
                        place,
                        format!("CSG nodes nest deeper than the limit of {MAX_CSG_DEPTH}"),
                    ));
                }
                let l_place = format!("{place}.left");
                let (l, a) = self.csg_node(left, id, &l_place, depth + 1, nodes, leaves)?;
                let r_place = format!("{place}.right");
                let (r, b) = self.csg_node(right, id, &r_place, depth + 1, nodes, leaves)?;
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
                let built = self.object(&mut parts, leaf, id, place)?;
                built
                    .solidity
                    .check()
                    .map_err(|m| err(place, format!("{m}; {SOLID_RULE}")))?;
                levels = built.levels;
                leaves.push(parts.into_accel());
                CsgNode::Leaf((leaves.len() - 1) as u32)
            }
        };
        nodes.push(node);
        Ok(((nodes.len() - 1) as u32, levels))
    }
}

/// ` (known: a, b, c)`, or ` (there are none)`, listing at most ten names.
fn known<V>(map: &BTreeMap<String, V>) -> String {
    if map.is_empty() {
        return " (there are none)".to_owned();
    }
    let mut names: Vec<&str> = map.keys().take(10).map(String::as_str).collect();
    if map.len() > 10 {
        names.push("...");
    }
    format!(" (known: {})", names.join(", "))
}
