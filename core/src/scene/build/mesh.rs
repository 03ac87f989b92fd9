//! Meshes of a scene: exactly one of an OBJ file or inline `positions` + `indices`, checked and
//! turned into triangles; and whether a mesh is closed, as a CSG operand must be.

use super::checks::{err, vec3};
use crate::scene::format::mesh::{MeshData, load_obj};
use crate::scene::format::{SceneError, V3};
use glam::DVec3;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// The triangles of the mesh at `place`, and what to call it in messages ("the inline mesh",
/// "the OBJ mesh"). OBJ paths are relative to `base`.
pub(super) fn mesh_data(
    place: &str,
    file: &Option<String>,
    positions: &Option<Vec<V3>>,
    indices: &Option<Vec<[u32; 3]>>,
    base: &Path,
) -> Result<(MeshData, &'static str), SceneError> {
    match (file, positions, indices) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => Err(err(
            place,
            "give either \"obj\" or \"positions\" and \"indices\", not both",
        )),
        (Some(f), None, None) if f.trim().is_empty() => {
            Err(err(format!("{place}.obj"), "an empty file name"))
        }
        (Some(f), None, None) => Ok((
            load_obj(&base.join(f), &format!("{place}.obj"))?,
            "the OBJ mesh",
        )),
        (None, None, None) => Err(err(
            place,
            "a mesh needs \"obj\", or \"positions\" and \"indices\"",
        )),
        (None, Some(_), None) => Err(err(
            format!("{place}.indices"),
            "required with \"positions\"",
        )),
        (None, None, Some(_)) => Err(err(
            format!("{place}.positions"),
            "required with \"indices\"",
        )),
        (None, Some(pos), Some(idx)) => {
            for (i, v) in pos.iter().enumerate() {
                vec3(&format!("{place}.positions[{i}]"), v)?;
            }
            if idx.is_empty() {
                return Err(err(format!("{place}.indices"), "the mesh has no triangles"));
            }
            for (t, tri) in idx.iter().enumerate() {
                for (k, v) in tri.iter().enumerate() {
                    if *v as usize >= pos.len() {
                        let message = format!(
                            "vertex index {v} is out of range; there are {} positions",
                            pos.len()
                        );
                        return Err(err(format!("{place}.indices[{t}][{k}]"), message));
                    }
                }
            }
            let data = MeshData {
                positions: pos.iter().map(|v| DVec3::from(*v).as_vec3a()).collect(),
                indices: idx.clone(),
            };
            Ok((data, "the inline mesh"))
        }
    }
}

/// Whether an object may be a CSG operand. `via` lists the instances it was reached through,
/// outermost first (` (an instance of shapes.a) (an instance of shapes.b)`).
#[derive(Clone)]
pub(super) enum Solidity {
    Solid,
    /// Not a solid: `what` names the kind ("a parallelogram").
    Not {
        what: &'static str,
        via: String,
    },
    /// A mesh, a solid when closed (checked only when it is an operand).
    Mesh {
        what: &'static str,
        vertices: usize,
        indices: Arc<Vec<[u32; 3]>>,
        via: String,
    },
}

impl Solidity {
    pub(super) fn not(what: &'static str) -> Self {
        Solidity::Not {
            what,
            via: String::new(),
        }
    }

    pub(super) fn mesh(what: &'static str, data: MeshData) -> Self {
        Solidity::Mesh {
            what,
            vertices: data.positions.len(),
            indices: Arc::new(data.indices),
            via: String::new(),
        }
    }

    /// The same, reached through an instance of `shapes[of]`.
    pub(super) fn through(&self, of: &str) -> Self {
        let mut s = self.clone();
        if let Solidity::Not { via, .. } | Solidity::Mesh { via, .. } = &mut s {
            via.insert_str(0, &format!(" (an instance of shapes.{of})"));
        }
        s
    }

    /// `Ok` for a solid; otherwise what is wrong, without the rule.
    pub(super) fn check(&self) -> Result<(), String> {
        match self {
            Solidity::Solid => Ok(()),
            Solidity::Not { what, via } => Err(format!("{what}{via} is not a solid")),
            Solidity::Mesh {
                what,
                vertices,
                indices,
                via,
            } => closed_mesh(what, *vertices, indices).map_err(|m| format!("{m}{via}")),
        }
    }
}

/// A mesh (`what`: "the inline mesh", ...) of `n` vertices is closed when every edge i→j is
/// matched by exactly one edge j→i.
pub(crate) fn closed_mesh(what: &str, n: usize, indices: &[[u32; 3]]) -> Result<(), String> {
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for [a, b, c] in indices {
        for e in [(*a, *b), (*b, *c), (*c, *a)] {
            if e.0 != e.1 {
                *count.entry(e).or_insert(0) += 1;
            }
        }
    }
    let mut open: Vec<(u32, u32)> = count
        .iter()
        .filter(|((a, b), c)| **c != 1 || count.get(&(*b, *a)) != Some(&1))
        .map(|(e, _)| *e)
        .collect();
    open.sort_unstable();
    match open.first() {
        None if n > 0 => Ok(()),
        None => Err(format!("{what} is empty")),
        Some((a, b)) => Err(format!(
            "{what} is not closed (edge {a}→{b} has no single matching edge {b}→{a})"
        )),
    }
}
