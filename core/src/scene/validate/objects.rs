//! Checks of `shapes` and `objects`: geometry, references, instance graphs, CSG operands.

use super::{MAX_CSG_DEPTH, MAX_INSTANCE_DEPTH, edges, err, positive, show, unit, vec3};
use crate::scene::desc::{ObjectDesc, SceneDesc};
use crate::scene::error::SceneError;
use std::collections::{BTreeMap, HashMap};

/// What object checks need to know about the rest of the scene.
struct Cx<'a> {
    desc: &'a SceneDesc,
    /// Instance nesting below each shape (0 for a shape with no instances in it).
    shape_depth: HashMap<&'a str, usize>,
}

/// Checks the shapes (instance graph first, then each shape) and the objects.
pub(super) fn objects(desc: &SceneDesc) -> Result<(), SceneError> {
    let cx = Cx {
        desc,
        shape_depth: instance_graph(desc)?,
    };
    for (name, shape) in &desc.shapes {
        object(&cx, &format!("shapes.{name}"), shape, 0)?;
    }
    for (i, obj) in desc.objects.iter().enumerate() {
        object(&cx, &format!("objects[{i}]"), obj, 0)?;
    }
    Ok(())
}

/// Every `of` reference inside `obj` (through CSG operands), with the path of its `of`.
fn refs<'a>(obj: &'a ObjectDesc, path: String, depth: usize, out: &mut Vec<(&'a str, String)>) {
    match obj {
        ObjectDesc::Instance { of, .. } => out.push((of, format!("{path}.of"))),
        ObjectDesc::Csg { left, right, .. } if depth < MAX_CSG_DEPTH => {
            refs(left, format!("{path}.left"), depth + 1, out);
            refs(right, format!("{path}.right"), depth + 1, out);
        }
        _ => {}
    }
}

/// Finds instance cycles among shapes and computes each shape's nesting depth, iteratively
/// (a long chain of shapes cannot overflow the stack).
fn instance_graph(desc: &SceneDesc) -> Result<HashMap<&str, usize>, SceneError> {
    let names: Vec<&str> = desc.shapes.keys().map(String::as_str).collect();
    let index: HashMap<&str, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    // Edges to existing shapes; missing names are reported later, by `object`.
    let edges: Vec<Vec<(usize, String)>> = desc
        .shapes
        .iter()
        .map(|(name, shape)| {
            let mut out = Vec::new();
            refs(shape, format!("shapes.{name}"), 0, &mut out);
            out.into_iter()
                .filter_map(|(of, p)| Some((*index.get(of)?, p)))
                .collect()
        })
        .collect();
    const WHITE: u8 = 0;
    const GREY: u8 = 1;
    let mut colour = vec![WHITE; names.len()];
    let mut depth = vec![0usize; names.len()];
    for root in 0..names.len() {
        if colour[root] != WHITE {
            continue;
        }
        colour[root] = GREY;
        let mut stack = vec![(root, 0usize)];
        while let Some(&mut (node, ref mut next)) = stack.last_mut() {
            if let Some((target, of_path)) = edges[node].get(*next) {
                *next += 1;
                match colour[*target] {
                    WHITE => {
                        colour[*target] = GREY;
                        stack.push((*target, 0));
                    }
                    GREY => {
                        let from = stack.iter().position(|(n, _)| n == target).unwrap_or(0);
                        let mut cycle: Vec<String> = stack[from..]
                            .iter()
                            .map(|(n, _)| format!("shapes.{}", names[*n]))
                            .collect();
                        cycle.push(format!("shapes.{}", names[*target]));
                        return Err(err(
                            of_path.clone(),
                            format!("instance cycle: {}", cycle.join(" → ")),
                        ));
                    }
                    _ => {}
                }
            } else {
                depth[node] = edges[node]
                    .iter()
                    .map(|(t, _)| depth[*t] + 1)
                    .max()
                    .unwrap_or(0);
                if depth[node] > MAX_INSTANCE_DEPTH {
                    let message = format!(
                        "instances nest {} deep below this shape; the limit is {MAX_INSTANCE_DEPTH}",
                        depth[node]
                    );
                    return Err(err(format!("shapes.{}", names[node]), message));
                }
                colour[node] = 2;
                stack.pop();
            }
        }
    }
    Ok(names.into_iter().zip(depth).collect())
}

fn material_ref(cx: &Cx, path: &str, name: &str) -> Result<(), SceneError> {
    if cx.desc.materials.contains_key(name) {
        return Ok(());
    }
    Err(err(
        format!("{path}.material"),
        format!(
            "no material named \"{name}\" in materials{}",
            known(&cx.desc.materials)
        ),
    ))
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

fn object(cx: &Cx, path: &str, obj: &ObjectDesc, csg_depth: usize) -> Result<(), SceneError> {
    let p = |field: &str| format!("{path}.{field}");
    match obj {
        ObjectDesc::Sphere {
            center,
            radius,
            material,
        } => {
            vec3(&p("center"), center)?;
            positive(&p("radius"), *radius, "the radius")?;
            material_ref(cx, path, material)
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
            material_ref(cx, path, material)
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
                    return Err(err(format!("{path}.max[{k}]"), message));
                }
            }
            material_ref(cx, path, material)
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
            material_ref(cx, path, material)
        }
        ObjectDesc::Parallelogram {
            corner,
            edge_a,
            edge_b,
            material,
        } => {
            vec3(&p("corner"), corner)?;
            edges(path, edge_a, edge_b)?;
            material_ref(cx, path, material)
        }
        ObjectDesc::Mesh { material, .. } => {
            mesh(path, obj)?;
            material_ref(cx, path, material)
        }
        ObjectDesc::Instance { of, transform } => {
            let Some(depth) = cx.shape_depth.get(of.as_str()) else {
                let message = format!(
                    "no shape named \"{of}\" in shapes{}",
                    known(&cx.desc.shapes)
                );
                return Err(err(p("of"), message));
            };
            if depth + 1 > MAX_INSTANCE_DEPTH {
                let message = format!(
                    "instances nest {} deep through shapes.{of}; the limit is {MAX_INSTANCE_DEPTH}",
                    depth + 1
                );
                return Err(err(p("of"), message));
            }
            super::transforms::transform_steps(&p("transform"), transform)
        }
        ObjectDesc::Csg { left, right, .. } => {
            if csg_depth >= MAX_CSG_DEPTH {
                return Err(err(
                    path,
                    format!("CSG nodes nest deeper than the limit of {MAX_CSG_DEPTH}"),
                ));
            }
            for (side, operand) in [("left", left), ("right", right)] {
                let op_path = p(side);
                object(cx, &op_path, operand, csg_depth + 1)?;
                solid(cx, &op_path, operand)?;
            }
            Ok(())
        }
    }
}

/// A mesh has exactly one of `obj` or inline `positions` + `indices`; inline data is in range.
fn mesh(path: &str, obj: &ObjectDesc) -> Result<(), SceneError> {
    let ObjectDesc::Mesh {
        obj: file,
        positions,
        indices,
        ..
    } = obj
    else {
        return Ok(());
    };
    match (file, positions, indices) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => Err(err(
            path,
            "give either \"obj\" or \"positions\" and \"indices\", not both",
        )),
        (Some(f), None, None) if f.trim().is_empty() => {
            Err(err(format!("{path}.obj"), "an empty file name"))
        }
        (Some(_), None, None) => Ok(()),
        (None, None, None) => Err(err(
            path,
            "a mesh needs \"obj\", or \"positions\" and \"indices\"",
        )),
        (None, Some(_), None) => Err(err(
            format!("{path}.indices"),
            "required with \"positions\"",
        )),
        (None, None, Some(_)) => Err(err(
            format!("{path}.positions"),
            "required with \"indices\"",
        )),
        (None, Some(pos), Some(idx)) => {
            for (i, v) in pos.iter().enumerate() {
                vec3(&format!("{path}.positions[{i}]"), v)?;
            }
            if idx.is_empty() {
                return Err(err(format!("{path}.indices"), "the mesh has no triangles"));
            }
            for (t, tri) in idx.iter().enumerate() {
                for (k, v) in tri.iter().enumerate() {
                    if *v as usize >= pos.len() {
                        let message = format!(
                            "vertex index {v} is out of range; there are {} positions",
                            pos.len()
                        );
                        return Err(err(format!("{path}.indices[{t}][{k}]"), message));
                    }
                }
            }
            Ok(())
        }
    }
}

/// Whether a CSG operand is a solid; follows instances to their shapes.
fn solid(cx: &Cx, path: &str, operand: &ObjectDesc) -> Result<(), SceneError> {
    let rule = "CSG operands must be solids (sphere, box, closed mesh, plane, an instance of a solid, csg)";
    let mut obj = operand;
    let mut via = String::new();
    // Bounded: `instance_graph` has already ruled out cycles.
    for _ in 0..=cx.desc.shapes.len() {
        let kind = match obj {
            ObjectDesc::Parallelogram { .. } => "a parallelogram",
            ObjectDesc::MovingSphere { .. } => "a moving sphere",
            ObjectDesc::Instance { of, .. } => match cx.desc.shapes.get(of) {
                Some(shape) => {
                    via.push_str(&format!(" (an instance of shapes.{of})"));
                    obj = shape;
                    continue;
                }
                None => return Ok(()),
            },
            ObjectDesc::Mesh {
                positions: Some(pos),
                indices: Some(idx),
                ..
            } => {
                return closed_mesh(pos.len(), idx)
                    .map_err(|m| err(path, format!("{m}{via}; {rule}")));
            }
            _ => return Ok(()),
        };
        return Err(err(path, format!("{kind}{via} is not a solid; {rule}")));
    }
    Ok(())
}

/// An inline mesh is closed when every edge i→j is matched by exactly one edge j→i.
pub(crate) fn closed_mesh(n: usize, indices: &[[u32; 3]]) -> Result<(), String> {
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
        None => Err("the inline mesh is empty".to_owned()),
        Some((a, b)) => Err(format!(
            "the inline mesh is not closed (edge {a}→{b} has no single matching edge {b}→{a})"
        )),
    }
}
