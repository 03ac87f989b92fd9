//! `motion_blur.shadow.per_time`: the shadow of a moving occluder on a lit floor, at every time
//! of the shutter. A diffuse floor under a point light; a sphere crosses the shadow rays of the
//! receiver points mid-shutter. For a fixed camera ray at a fixed time the tracer's answer is
//! deterministic: `(albedo/π) I cosθ / d²` while the shadow ray is clear and exactly 0 while the
//! sphere (at that time) blocks it. The blocked times are exact from the oracle
//! (`snell_oracle::motion::ray_covered_interval`: the centre's perpendicular offset from the
//! shadow ray moves linearly), so the shutter average of this is `(1 − f) E` with `f` the
//! oracle's covered fraction. The camera's own time sampling is `motion_blur.shutter.offset`'s
//! business; this case checks that shading follows the ray's time into its shadow rays
//! (catches `shadow-time-zero`).

use crate::validate::case::Case;
use crate::validate::scenes::{Pixels, build};
use glam::Vec3A;
use serde_json::json;
use snell_core::math::Ray;
use snell_oracle::motion::ray_covered_interval;
use snell_oracle::quadrature::V3;
use std::f64::consts::PI;

const ALBEDO: f64 = 0.8;
const INTENSITY: f64 = 10.0;
const LIGHT: [f64; 3] = [0.0, 4.0, 0.0];
const C0: [f64; 3] = [-1.5, 2.0, 0.0];
const C1: [f64; 3] = [1.5, 2.0, 0.0];
const RADIUS: f64 = 0.4;
/// Times per receiver point, at the midpoints of equal steps of the shutter.
const TIMES: u32 = 64;
/// Times closer than this (normalised shutter time) to an end of a covered interval are
/// skipped: there the f32 geometry (relative error ~1e-6) may round either way; a wrong time
/// moves the shadow by a whole covered interval (≥ 0.1 of the shutter).
const EDGE_MARGIN: f64 = 1e-3;
/// Relative tolerance on the lit value: f32 shading of an exact f64 expression (~1e-7); a bug
/// of interest is off by 100 % (lit where it must be dark or the reverse).
pub(crate) const SHADOW_REL_TOL: f64 = 1e-5;

/// Receiver points on the floor (`y = 0`): the last one's shadow ray passes beside the sphere's
/// path and is never blocked.
const POINTS: [[f64; 2]; 7] = [
    [-0.6, 0.0],
    [-0.2, 0.0],
    [0.3, 0.0],
    [0.7, 0.0],
    [0.1, 0.25],
    [-0.4, 0.3],
    [0.2, 1.2],
];

pub(super) fn shadow_per_time() -> Case {
    let scene = build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular", "seed": 0,
                   "max_depth": 1},
        "camera": {"eye": [0, 5, 5], "look_at": [0, 0, 0], "shutter": [0.0, 1.0]},
        "background": [0, 0, 0],
        "materials": {"floor": {"type": "diffuse", "albedo": [ALBEDO, ALBEDO, ALBEDO]},
                      "ball": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "lights": [{"type": "point", "position": LIGHT,
                    "intensity": [INTENSITY, INTENSITY, INTENSITY]}],
        "objects": [
            {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
            {"type": "moving_sphere", "center0": C0, "center1": C1, "radius": RADIUS,
             "material": "ball"}
        ]
    }));
    let px = Pixels::new(&scene);
    let light = V3::from_array(LIGHT);
    let (mut worst, mut checked, mut dark) = ((0.0, 0.0, -1.0f64), 0u64, 0u64);
    for [x, z] in POINTS {
        let p = V3::new(x, 0.0, z);
        let w = light - p;
        let d2 = w.dot(w);
        let lit = ALBEDO / PI * INTENSITY * (w.y / d2.sqrt()) / d2;
        let covered = ray_covered_interval(p, w, V3::from_array(C0), V3::from_array(C1), RADIUS)
            .expect("the sphere is between the floor and the light all shutter long");
        for k in 0..TIMES {
            let s = (k as f64 + 0.5) / TIMES as f64;
            let blocked = match covered {
                Some((lo, hi)) if (s - lo).abs() < EDGE_MARGIN || (s - hi).abs() < EDGE_MARGIN => {
                    continue;
                }
                Some((lo, hi)) => s > lo && s < hi,
                None => false,
            };
            let target = Vec3A::new(x as f32, 0.0, z as f32);
            let ray = Ray::new(
                target + Vec3A::new(0.0, 0.5, 0.0),
                Vec3A::new(0.0, -0.5, 0.0),
            )
            .with_time(s as f32);
            let got = px.along(&ray, 0).x;
            let want = if blocked { 0.0 } else { lit };
            let err = (got - want).abs() / lit;
            checked += 1;
            dark += u64::from(blocked);
            if err > worst.2 {
                worst = (want, got, err);
            }
        }
    }
    let (want, got, err) = worst;
    Case::tolerance(want, got, err, SHADOW_REL_TOL)
        .samples(checked)
        .note(format!(
            "{} receiver points × {TIMES} times, {dark} of {checked} in the moving shadow; \
             error relative to the lit value",
            POINTS.len()
        ))
}
