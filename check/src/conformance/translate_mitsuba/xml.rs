//! The JSON readers, 3-vector arithmetic and XML elements the translation is written with.

use serde_json::Value;
use std::fmt::Write as _;

pub(super) fn num(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| format!("{what}: not a number"))
}

pub(super) fn vec3(v: &Value, what: &str) -> Result<[f64; 3], String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| format!("{what}: not a 3-vector"))?;
    Ok([num(&a[0], what)?, num(&a[1], what)?, num(&a[2], what)?])
}

pub(super) fn xyz(name: &str, v: [f64; 3]) -> String {
    format!(r#"<{name} x="{}" y="{}" z="{}"/>"#, v[0], v[1], v[2])
}

pub(super) fn rgb(name: &str, v: [f64; 3]) -> String {
    format!(
        r#"<rgb name="{name}" value="{}, {}, {}"/>"#,
        v[0], v[1], v[2]
    )
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a · s`, with −0 written as 0 (`+ 0.0`).
pub(super) fn scaled(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| c * s + 0.0)
}

pub(super) fn unit(a: [f64; 3], what: &str) -> Result<[f64; 3], String> {
    let l = dot(a, a).sqrt();
    if l > 0.0 && l.is_finite() {
        Ok(scaled(a, 1.0 / l))
    } else {
        Err(format!("{what}: zero vector"))
    }
}

/// `to_world` from local axes (the columns `x`, `y`, `z`) and an origin.
pub(super) fn matrix(x: [f64; 3], y: [f64; 3], z: [f64; 3], o: [f64; 3]) -> String {
    let mut m = String::new();
    for r in 0..3 {
        let _ = write!(m, "{} {} {} {} ", x[r], y[r], z[r], o[r]);
    }
    format!(r#"<transform name="to_world"><matrix value="{m}0 0 0 1"/></transform>"#)
}

/// Mitsuba's `rectangle` spans [−1, 1]² in local x, y with normal +z: the parallelogram
/// `corner + ξ1 a + ξ2 b` with the normal `n` (unit, perpendicular to both, `(a × b)·n > 0`
/// or `< 0`; Mitsuba's normal is the local +z mapped by the inverse transpose, which is `n`
/// when `(x × y)·z > 0`, so the edges are swapped for the opposite orientation).
pub(super) fn rectangle(corner: [f64; 3], a: [f64; 3], b: [f64; 3], n: [f64; 3]) -> String {
    let centre = [0, 1, 2].map(|k| corner[k] + (a[k] + b[k]) / 2.0);
    let (x, y) = if dot(cross(a, b), n) > 0.0 {
        (a, b)
    } else {
        (b, a)
    };
    matrix(scaled(x, 0.5), scaled(y, 0.5), n, centre)
}
