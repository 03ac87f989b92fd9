//! Instances: the graph of shapes drawn through instances (no cycles, bounded nesting), and
//! transform lists (each step well-formed, the composite affine, bounded and far from singular).

use super::checks::{
    MAX_CSG_DEPTH, MAX_INSTANCE_DEPTH, MAX_MAGNITUDE, MIN_TRANSFORM_SCALE, SINGULAR_TOLERANCE, err,
    num, show, show_v, unit, vec3,
};
use super::transform::{compose, hadamard_ratio};
use crate::scene::format::{ObjectDesc, Scale, SceneDesc, SceneError, TransformStep};
use std::collections::HashMap;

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
pub(super) fn instance_graph(desc: &SceneDesc) -> Result<HashMap<&str, usize>, SceneError> {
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

/// Each step is well-formed and the composite is affine, bounded and far from singular.
pub(super) fn transform_steps(path: &str, steps: &[TransformStep]) -> Result<(), SceneError> {
    for (i, step) in steps.iter().enumerate() {
        let sp = format!("{path}[{i}]");
        match step {
            TransformStep::Scale(Scale::Uniform(s)) => nonzero(&format!("{sp}.scale"), *s)?,
            TransformStep::Scale(Scale::PerAxis(s)) => {
                for (k, x) in s.iter().enumerate() {
                    nonzero(&format!("{sp}.scale[{k}]"), *x)?;
                }
            }
            TransformStep::Rotate(r) => {
                vec3(&format!("{sp}.rotate.axis"), &r.axis)?;
                if unit(&r.axis).is_none() {
                    return Err(err(
                        format!("{sp}.rotate.axis"),
                        "must not be the zero vector",
                    ));
                }
                num(&format!("{sp}.rotate.degrees"), r.degrees)?;
            }
            TransformStep::Translate(t) => vec3(&format!("{sp}.translate"), t)?,
            TransformStep::Matrix(m) => {
                for (r, row) in m.iter().enumerate() {
                    for (c, x) in row.iter().enumerate() {
                        num(&format!("{sp}.matrix[{r}][{c}]"), *x)?;
                    }
                }
                if m[3] != [0.0, 0.0, 0.0, 1.0] {
                    let message = format!(
                        "the bottom row must be [0, 0, 0, 1] (affine transforms only); got {}",
                        show_v(&m[3])
                    );
                    return Err(err(format!("{sp}.matrix[3]"), message));
                }
            }
        }
    }
    let m = compose(steps);
    if let Some(x) = m
        .iter()
        .flatten()
        .find(|x| x.is_nan() || x.abs() > MAX_MAGNITUDE)
    {
        return Err(err(
            path,
            format!(
                "the composite transform has an entry {} beyond the limit of {MAX_MAGNITUDE:e}",
                show(*x)
            ),
        ));
    }
    for k in 0..3 {
        let len = m
            .iter()
            .take(3)
            .map(|row| row[k] * row[k])
            .sum::<f64>()
            .sqrt();
        if len < MIN_TRANSFORM_SCALE {
            let message = format!(
                "singular transform: it shrinks axis {k} to length {}, below {MIN_TRANSFORM_SCALE:e}",
                show(len)
            );
            return Err(err(path, message));
        }
    }
    let ratio = hadamard_ratio(&m);
    if ratio.is_nan() || ratio < SINGULAR_TOLERANCE {
        let message = format!(
            "singular transform: |det| is {} of the product of its column norms (tolerance {SINGULAR_TOLERANCE:e}); \
             it flattens the shape",
            show(ratio)
        );
        return Err(err(path, message));
    }
    Ok(())
}

fn nonzero(path: &str, x: f64) -> Result<(), SceneError> {
    if num(path, x)? == 0.0 {
        return Err(err(path, "a zero scale makes the transform singular"));
    }
    Ok(())
}
