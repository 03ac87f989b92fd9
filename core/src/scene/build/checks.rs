//! The checks every part of the builder shares: the named limits, finite and bounded numbers,
//! ranges, directions, parallelogram edges, and the render settings. Every error names the JSON
//! path of the offending value.
//!
//! Numbers must be finite and at most [`MAX_MAGNITUDE`] in magnitude everywhere, so later
//! arithmetic (and the tracer's f32 geometry) cannot overflow.

pub use crate::scene::format::limits::{
    MAX_DEPTH, MAX_GRID_N, MAX_MAGNITUDE, MAX_PIXELS, MAX_SAMPLES, MAX_SIDE, MAX_SPP,
};
use crate::scene::format::{SceneError, Settings, V3};

/// Two directions count as parallel when the sine of the angle between them is at most this
/// (camera `up` against the view direction, parallelogram edges).
pub const PARALLEL_TOLERANCE: f64 = 1e-9;
/// A composite transform whose [`hadamard_ratio`](super::transform::hadamard_ratio)
/// (`|det|` over the product of its column norms) is below this is "singular".
pub const SINGULAR_TOLERANCE: f64 = 1e-6;
/// Smallest length a composite transform may shrink a unit axis to.
pub const MIN_TRANSFORM_SCALE: f64 = 1e-9;
/// Deepest nesting of instances (an instance of a shape holding an instance of ...).
pub const MAX_INSTANCE_DEPTH: usize = 32;
/// Deepest nesting of CSG nodes.
pub const MAX_CSG_DEPTH: usize = 64;

pub(crate) fn err(path: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError::new(path, message)
}

/// Formats a number readably (exponent notation for very large or small magnitudes).
pub(crate) fn show(x: f64) -> String {
    if x == 0.0 || (1e-4..1e16).contains(&x.abs()) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(crate) fn show_v(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| show(*x)).collect();
    format!("[{}]", parts.join(", "))
}

/// A finite number of magnitude at most [`MAX_MAGNITUDE`].
pub(crate) fn num(path: &str, x: f64) -> Result<f64, SceneError> {
    if !x.is_finite() {
        Err(err(path, format!("must be a finite number, not {x}")))
    } else if x.abs() > MAX_MAGNITUDE {
        Err(err(
            path,
            format!(
                "{} is larger in magnitude than the limit of {MAX_MAGNITUDE:e}",
                show(x)
            ),
        ))
    } else {
        Ok(x)
    }
}

/// Every component passes [`num`]; errors name the component (`path[1]`).
pub(crate) fn vec3(path: &str, v: &V3) -> Result<(), SceneError> {
    for (i, x) in v.iter().enumerate() {
        num(&format!("{path}[{i}]"), *x)?;
    }
    Ok(())
}

/// A number that must be strictly positive.
pub(crate) fn positive(path: &str, x: f64, what: &str) -> Result<(), SceneError> {
    if num(path, x)? <= 0.0 {
        return Err(err(
            path,
            format!("{what} must be greater than 0; got {}", show(x)),
        ));
    }
    Ok(())
}

/// Components in `[lo, hi]`, or `(lo, hi]` when `open_lo`.
pub(crate) fn in_range(
    path: &str,
    v: &V3,
    lo: f64,
    hi: f64,
    open_lo: bool,
    what: &str,
) -> Result<(), SceneError> {
    vec3(path, v)?;
    for (i, x) in v.iter().enumerate() {
        let low_ok = if open_lo { *x > lo } else { *x >= lo };
        if !low_ok || *x > hi {
            let range = if open_lo { "(0, 1]" } else { "[0, 1]" };
            let message = format!("{what} components must be in {range}; got {}", show(*x));
            return Err(err(format!("{path}[{i}]"), message));
        }
    }
    Ok(())
}

pub(crate) fn nonnegative(path: &str, v: &V3) -> Result<(), SceneError> {
    vec3(path, v)?;
    for (i, x) in v.iter().enumerate() {
        if *x < 0.0 {
            return Err(err(
                format!("{path}[{i}]"),
                format!("must not be negative; got {}", show(*x)),
            ));
        }
    }
    Ok(())
}

/// The unit vector along `v`, or `None` for a zero vector (no overflow or underflow).
pub(crate) fn unit(v: &V3) -> Option<V3> {
    let big = v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return None;
    }
    let s = v.map(|x| x / big);
    let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    Some(s.map(|x| x / len))
}

pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Sine of the angle between two nonzero vectors.
pub(crate) fn sin_between(a: &V3, b: &V3) -> f64 {
    match (unit(a), unit(b)) {
        (Some(a), Some(b)) => {
            let c = cross(&a, &b);
            (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
        }
        _ => 0.0,
    }
}

/// Parallelogram edges: finite, nonzero and not parallel.
pub(crate) fn edges(path: &str, a: &V3, b: &V3) -> Result<(), SceneError> {
    vec3(&format!("{path}.edge_a"), a)?;
    vec3(&format!("{path}.edge_b"), b)?;
    for (name, e) in [("edge_a", a), ("edge_b", b)] {
        if unit(e).is_none() {
            return Err(err(
                format!("{path}.{name}"),
                "a zero edge; the parallelogram has no area",
            ));
        }
    }
    if sin_between(a, b) <= PARALLEL_TOLERANCE {
        let message = format!(
            "{} is parallel to edge_a {}; the parallelogram has no area",
            show_v(b),
            show_v(a)
        );
        return Err(err(format!("{path}.edge_b"), message));
    }
    // Edges of subnormal length (found by the hostile-scene fuzzer): the directions are fine
    // but the area |a × b| underflows to zero.
    let c = cross(a, b);
    let area2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if area2.is_nan() || area2 <= f64::MIN_POSITIVE {
        return Err(err(
            format!("{path}.edge_b"),
            "the edges are too short: the parallelogram's area underflows to zero",
        ));
    }
    Ok(())
}

/// The render settings are within the named limits, and `spp` suits the sampler.
pub(crate) fn settings(r: &Settings) -> Result<(), SceneError> {
    for (name, v) in [("width", r.width), ("height", r.height)] {
        if v == 0 {
            return Err(err(format!("render.{name}"), "must be at least 1 pixel"));
        }
        if v > MAX_SIDE {
            return Err(err(
                format!("render.{name}"),
                format!("{v} exceeds the limit of {MAX_SIDE} pixels"),
            ));
        }
    }
    let pixels = u64::from(r.width) * u64::from(r.height);
    if pixels > MAX_PIXELS {
        let message = format!(
            "width × height = {} × {} = {pixels} pixels exceeds the limit of {MAX_PIXELS} (2^26)",
            r.width, r.height
        );
        return Err(err("render", message));
    }
    if r.spp == 0 {
        return Err(err("render.spp", "must be at least 1 sample per pixel"));
    }
    if r.spp > MAX_SPP {
        return Err(err(
            "render.spp",
            format!(
                "{} exceeds the limit of {MAX_SPP} (2^20) samples per pixel",
                r.spp
            ),
        ));
    }
    let samples = pixels * u64::from(r.spp);
    if samples > MAX_SAMPLES {
        let message = format!(
            "width × height × spp = {samples} camera samples exceeds the limit of {MAX_SAMPLES} (2^40); \
             lower spp or the resolution"
        );
        return Err(err("render", message));
    }
    let root = u64::from(r.spp).isqrt();
    if r.sampler.is_stratified() && root * root != u64::from(r.spp) {
        let (lo, hi) = (root, root + 1);
        let message = format!(
            "{} is not a perfect square, which the {} sampler needs; use {} ({lo}×{lo}) or {} ({hi}×{hi}), \
             or the random sampler",
            r.spp,
            r.sampler.name(),
            lo * lo,
            hi * hi
        );
        return Err(err("render.spp", message));
    }
    if r.max_depth > MAX_DEPTH {
        return Err(err(
            "render.max_depth",
            format!("{} exceeds the limit of {MAX_DEPTH}", r.max_depth),
        ));
    }
    Ok(())
}
