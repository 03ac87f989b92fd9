//! Checks of instance transform lists: each step well-formed, the composite affine, bounded and
//! far from singular.

use super::{
    MAX_MAGNITUDE, MIN_TRANSFORM_SCALE, SINGULAR_TOLERANCE, err, num, show, show_v, unit, vec3,
};
use crate::scene::desc::{Scale, TransformStep};
use crate::scene::error::SceneError;
use crate::scene::transform::{compose, hadamard_ratio};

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
