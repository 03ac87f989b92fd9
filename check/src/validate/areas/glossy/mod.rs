//! Glossy reflection (FCG 13.4.4): an orthographic camera looks at a glossy plane at a fixed
//! angle under a uniform background, so every camera ray has the same mirror direction `r`;
//! a perturbed ray either escapes (radiance `ρ·B`) or falls below the surface (0). The oracle
//! is the exact surviving fraction of the perturbation square for docs/conventions.md's basis
//! around `r`, computed by the oracle itself from the scene's geometry (`snell_oracle::glossy`).
//! `light.rs` adds a glossy plane under an area light: the in-plane spread of the perturbation.

mod light;

use crate::validate::case::Case;
use crate::validate::scenes::{build, render_all};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::json;
use snell_oracle::glossy::{frame, glossy_expected, glossy_fraction_vectors};
use snell_oracle::quadrature::V3;

const REFLECTANCE: f64 = 0.9;
const BACKGROUND: f64 = 2.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("glossy.background.blur0_8", Kind::Null, |c| {
            glossy(c, 0.8, 80.0, 0.0)
        }),
        CaseDef::new("glossy.background.blur1_2", Kind::Null, |c| {
            glossy(c, 1.2, 55.0, 0.0)
        }),
        CaseDef::new("glossy.area_light.corner", Kind::Null, |c| {
            light::under_light(c, light::CORNER)
        }),
        CaseDef::new("glossy.area_light.sheared", Kind::Null, |c| {
            light::under_light(c, light::SHEARED)
        }),
    ]
}

/// Pooled z over the image's pixels (independent streams). `perturb` scales the oracle.
pub fn glossy(ctx: &Ctx, blur: f64, theta_deg: f64, perturb: f64) -> Case {
    let size = ctx.pick(128u32, 384);
    let spp = 16;
    let (s, c) = theta_deg.to_radians().sin_cos();
    let eye = [-5.0 * s, 5.0 * c, 0.0];
    let scene = build(json!({
        "render": {"width": size, "height": size, "spp": spp, "sampler": "jittered",
                   "seed": ctx.seed, "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": eye, "look_at": [0, 0, 0],
                   "up": [0, 0, 1], "height": 0.5},
        "background": [BACKGROUND, BACKGROUND, BACKGROUND],
        "materials": {"g": {"type": "glossy", "reflectance": [REFLECTANCE, REFLECTANCE, REFLECTANCE], "blur": blur}},
        "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "g"}]
    }));
    let film = render_all(&scene);
    // The mirror direction of the camera direction `−eye/|eye|` about `n = y`, and its basis.
    let n = V3::new(0.0, 1.0, 0.0);
    let d = V3::from_array(eye) * (-1.0 / V3::from_array(eye).length());
    let r = d - n * (2.0 * d.dot(n));
    let (u, v) = frame(r);
    let frac = glossy_fraction_vectors(r, u, v, n, blur);
    let want = glossy_expected(REFLECTANCE, BACKGROUND, frac);
    let est: Vec<f64> = film.mean.iter().map(|p| p.x).collect();
    let orc = vec![want; est.len()];
    super::antialiasing::pooled(&est, &orc, 1.0 + perturb, ctx.alpha)
        .samples(est.len() as u64 * spp as u64)
        .note(format!(
            "blur {blur}, θ {theta_deg}°: surviving fraction {frac:.4}"
        ))
}
