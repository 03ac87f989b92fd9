//! Numerical stability: the same scene at scales 1e-3 … 1e4 (and moved far from the origin)
//! renders the same image, and no render path produces a NaN or infinite sample.

use crate::validate::case::Case;
use crate::validate::scenes::{build, render_all};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::{Value, json};

/// Scales of the scale-invariance case (scene and camera scaled, light intensity by s²).
const SCALES: [f64; 5] = [1e-3, 1e-1, 1e2, 1e3, 1e4];
/// Mean absolute pixel difference allowed against the unit-scale image, relative to its mean:
/// only silhouette and shadow-edge pixels may differ (f32 rounding moves the sub-pixel sample
/// positions' classification), a few in ten thousand.
pub(crate) const TOL_SCALE: f64 = 5e-4;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("stability.scale_invariance", Kind::Deterministic, scale),
        CaseDef::new("stability.no_nan", Kind::Deterministic, no_nan),
    ]
}

/// Diffuse sphere on a floor under a point light, glass and mirror spheres, at scale `s`,
/// translated by `offset · s`.
fn scene_at(s: f64, offset: [f64; 3], size: u32, seed: u64) -> Value {
    let p = |v: [f64; 3]| {
        [
            (v[0] + offset[0]) * s,
            (v[1] + offset[1]) * s,
            (v[2] + offset[2]) * s,
        ]
    };
    json!({
        "render": {"width": size, "height": size, "spp": 4, "sampler": "jittered", "seed": seed,
                   "max_depth": 4},
        "camera": {"eye": p([0.0, 1.5, 5.0]), "look_at": p([0.0, 0.5, 0.0]), "vfov": 45},
        "background": [0.2, 0.3, 0.4],
        "materials": {"white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
                      "glass": {"type": "dielectric", "ior": 1.5},
                      "chrome": {"type": "mirror", "reflectance": [0.9, 0.9, 0.9]}},
        "lights": [{"type": "point", "position": p([2.0, 4.0, 3.0]),
                    "intensity": [20.0 * s * s, 20.0 * s * s, 20.0 * s * s]}],
        "objects": [
            {"type": "plane", "point": p([0.0, 0.0, 0.0]), "normal": [0, 1, 0], "material": "white"},
            {"type": "sphere", "center": p([-1.2, 0.7, 0.0]), "radius": 0.7 * s, "material": "white"},
            {"type": "sphere", "center": p([0.3, 0.6, 0.8]), "radius": 0.6 * s, "material": "glass"},
            {"type": "sphere", "center": p([1.5, 0.5, -0.5]), "radius": 0.5 * s, "material": "chrome"}
        ]
    })
}

fn scale(ctx: &Ctx) -> Case {
    let size = ctx.pick(64, 160);
    let base = render_all(&build(scene_at(1.0, [0.0; 3], size, 0)));
    let mean = base.average();
    let mut worst = (0.0f64, 1.0);
    let mut non_finite = base.non_finite;
    for &s in &SCALES {
        for offset in [[0.0; 3], [30.0, -20.0, 10.0]] {
            let f = render_all(&build(scene_at(s, offset, size, 0)));
            non_finite += f.non_finite;
            let d: f64 = f
                .mean
                .iter()
                .zip(&base.mean)
                .map(|(a, b)| (*a - *b).abs().element_sum() / 3.0)
                .sum::<f64>()
                / f.mean.len() as f64
                / mean;
            if d > worst.0 || d.is_nan() {
                worst = (d, s);
            }
        }
    }
    let err = if non_finite > 0 {
        f64::INFINITY
    } else {
        worst.0
    };
    Case::tolerance(0.0, worst.0, err, TOL_SCALE)
        .samples((size * size) as u64 * 11)
        .note(format!(
            "worst at scale {:.0e}; {non_finite} non-finite samples",
            worst.1
        ))
}

/// Grazing views of glass, mirror and diffuse objects with depth, lens and shutter: count of
/// non-finite samples must be zero.
fn no_nan(ctx: &Ctx) -> Case {
    let size = ctx.pick(48, 128);
    let mut v = scene_at(1.0, [0.0; 3], size, ctx.seed);
    v["camera"] = json!({"eye": [0.0, 0.02, 6.0], "look_at": [0.0, 0.0, 0.0], "vfov": 60,
                         "lens": {"shape": "disk", "size": 0.05, "focus_distance": 6.0}});
    v["render"]["max_depth"] = json!(12);
    let f = render_all(&build(v));
    Case::tolerance(0.0, f.non_finite as f64, f.non_finite as f64, 0.0)
        .samples((size * size * 4) as u64)
        .note("grazing camera, glass/mirror to depth 12, thin lens")
}
