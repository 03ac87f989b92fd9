//! `glossy.area_light.*`: a glossy plane under a parallelogram light, seen along one fixed ray.
//! The light is placed across the perturbation square (off-centre, not aligned with `u`, `v`),
//! so the chance that a glossy ray hits it is the exact area of a parallelogram inside the
//! square (`snell_oracle::glossy::square_parallelogram_fraction`): it moves with every part of
//! the in-plane spread — the square's orientation (the frame of docs/conventions.md), its
//! centre, its extent along each tangent — which the uniform-background cases see only through
//! the component along the normal.
//!
//! Expected value along the ray: `ρ (L f_light + B (f_above − f_light))`, `f_above` the
//! fraction above the surface (every light direction is above it: the light is).

use crate::validate::case::Case;
use crate::validate::scenes::{Pixels, build};
use crate::validate::stat;
use crate::validate::suite::Ctx;
use glam::Vec3A;
use rayon::prelude::*;
use serde_json::json;
use snell_core::math::Ray;
use snell_oracle::antialias::P2;
use snell_oracle::glossy::{frame, glossy_fraction_vectors, square_parallelogram_fraction};
use snell_oracle::quadrature::V3;

const REFLECTANCE: f64 = 0.8;
const RADIANCE: f64 = 4.0;
const BACKGROUND: f64 = 0.5;
const BLUR: f64 = 0.6;
/// Distance along `r` from the shaded point to the light's plane.
const DISTANCE: f64 = 3.0;
/// Samples per stream (jittered 4×4); streams are independent, so the spread of the stream
/// means is an honest standard error of their mean.
const SPP: u32 = 16;

/// A light as a parallelogram of the perturbation plane: `(s0, t0)`, edge `a`, edge `b`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Placement {
    pub(crate) name: &'static str,
    pub(crate) p0: P2,
    pub(crate) a: P2,
    pub(crate) b: P2,
}

/// A rectangle over one corner of the square (`s < −0.05`, `t < 0.1`, past the square's edges
/// on the side where the light stays well above the plane).
pub(crate) const CORNER: Placement = Placement {
    name: "corner",
    p0: [-0.5, -0.45],
    a: [0.45, 0.0],
    b: [0.0, 0.55],
};

/// A sheared, rotated parallelogram cutting the square off-centre.
pub(crate) const SHEARED: Placement = Placement {
    name: "sheared",
    p0: [-0.05, -0.3],
    a: [0.35, 0.1],
    b: [-0.1, 0.4],
};

/// The shaded point, the unit incoming direction (elevation 25°, azimuth 30°: `r_z` is far
/// from the frame's `w_z = 0` seam) and the plane's normal.
fn geometry() -> (V3, V3, V3) {
    let (el, az) = (25f64.to_radians(), 30f64.to_radians());
    let d = V3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
    (V3::new(0.3, -0.2, 0.0), d, V3::new(0.0, 0.0, 1.0))
}

pub(crate) fn under_light(ctx: &Ctx, place: Placement) -> Case {
    let streams = ctx.pick(4096u64, 16384);
    let (p, d, n) = geometry();
    let r = d - n * (2.0 * d.dot(n));
    let (u, v) = frame(r);
    let at = |s: f64, t: f64| p + (r + u * s + v * t) * DISTANCE;
    let corner = at(place.p0[0], place.p0[1]);
    let ea = (u * place.a[0] + v * place.a[1]) * DISTANCE;
    let eb = (u * place.b[0] + v * place.b[1]) * DISTANCE;
    for q in [corner, corner + ea, corner + eb, corner + ea + eb] {
        assert!(
            q.z > 0.1,
            "suite bug: the light must be above the glossy plane"
        );
    }
    let scene = build(json!({
        "render": {"width": 1, "height": 1, "spp": SPP, "sampler": "jittered",
                   "seed": ctx.seed, "max_depth": 1},
        "camera": {"eye": [0, -5, 3], "look_at": [0, 0, 0]},
        "background": [BACKGROUND, BACKGROUND, BACKGROUND],
        "materials": {"g": {"type": "glossy", "blur": BLUR,
                            "reflectance": [REFLECTANCE, REFLECTANCE, REFLECTANCE]}},
        "lights": [{"type": "parallelogram", "corner": corner.to_array(), "edge_a": ea.to_array(),
                    "edge_b": eb.to_array(), "radiance": [RADIANCE, RADIANCE, RADIANCE],
                    "two_sided": true}],
        "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "g"}]
    }));
    let f_light = square_parallelogram_fraction(BLUR, place.p0, place.a, place.b);
    let f_above = glossy_fraction_vectors(r, u, v, n, BLUR);
    let want = REFLECTANCE * (RADIANCE * f_light + BACKGROUND * (f_above - f_light));
    let origin = p - d * 4.0;
    let ray = Ray::new(
        Vec3A::new(origin.x as f32, origin.y as f32, origin.z as f32),
        Vec3A::new(d.x as f32, d.y as f32, d.z as f32),
    );
    let px = Pixels::new(&scene);
    let means: Vec<f64> = (0..streams)
        .into_par_iter()
        .map(|k| px.along(&ray, k).x)
        .collect();
    let (est, se) = stat::mean_se(&means);
    Case::z(crate::validate::case::test::Z, want, est, se, ctx.alpha)
        .samples(streams * SPP as u64)
        .note(format!(
            "{}: light fraction {f_light:.4}, above {f_above:.4}; {streams} streams × {SPP}",
            place.name
        ))
}
