//! Glossy reflection (FCG 13.4.4): an orthographic camera looks at a glossy plane at a fixed
//! angle under a uniform background, so every camera ray has the same mirror direction `r`;
//! a perturbed ray either escapes (radiance `ρ·B`) or falls below the surface (0). The oracle
//! is the exact surviving fraction of the perturbation square for docs/conventions.md's basis
//! around `r`, computed by the oracle itself from the scene's geometry (`snell_oracle::glossy`).
//! `light.rs` adds a glossy plane under an area light: the in-plane spread of the perturbation.

mod light;

use crate::validate::case::Case;
use crate::validate::scenes::{Posed, replicates_where};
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
    let pose = glossy_pose(ctx, blur, theta_deg);
    let every = vec![true; pose.want.len()];
    let rep = replicates_where(&pose, &every);
    super::antialiasing::pooled(&rep.estimate, &rep.oracle, 1.0 + perturb, ctx.alpha)
        .samples(rep.estimate.len() as u64 * pose.spp as u64)
        .note(format!(
            "blur {blur}, θ {theta_deg}°: surviving fraction {:.4}",
            surviving_fraction(blur, theta_deg)
        ))
        .panel(rep.panel)
}

/// The eye of the glossy view at `theta_deg` from the plane's normal `y` (looking at the origin).
fn eye(theta_deg: f64) -> [f64; 3] {
    let (s, c) = theta_deg.to_radians().sin_cos();
    [-5.0 * s, 5.0 * c, 0.0]
}

/// The exact surviving fraction of the perturbation square for the view at `theta_deg`: the
/// mirror direction of the camera direction `−eye/|eye|` about `n = y`, its basis computed by
/// the oracle (`snell_oracle::glossy::frame`), and the half-plane of the square above the plane.
fn surviving_fraction(blur: f64, theta_deg: f64) -> f64 {
    let n = V3::new(0.0, 1.0, 0.0);
    let e = V3::from_array(eye(theta_deg));
    let d = e * (-1.0 / e.length());
    let r = d - n * (2.0 * d.dot(n));
    let (u, v) = frame(r);
    glossy_fraction_vectors(r, u, v, n, blur)
}

/// The glossy case's scene (one render: every pixel has the same expected value and draws from
/// its own streams, so the pixels are independent replicates of it) and its exact image.
pub(crate) fn glossy_pose(ctx: &Ctx, blur: f64, theta_deg: f64) -> Posed {
    let size = ctx.pick(128u32, 384);
    let spp = 16;
    let scene = json!({
        "render": {"width": size, "height": size, "spp": spp, "sampler": "jittered",
                   "seed": ctx.seed, "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": eye(theta_deg), "look_at": [0, 0, 0],
                   "up": [0, 0, 1], "height": 0.5},
        "background": [BACKGROUND, BACKGROUND, BACKGROUND],
        "materials": {"g": {"type": "glossy", "reflectance": [REFLECTANCE, REFLECTANCE, REFLECTANCE], "blur": blur}},
        "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "g"}]
    });
    let want = glossy_expected(REFLECTANCE, BACKGROUND, surviving_fraction(blur, theta_deg));
    Posed {
        spp,
        size,
        want: vec![want; (size * size) as usize],
        lit: None,
        tested: None,
        scenes: vec![scene],
        title: format!("glossy plane, blur {blur}, θ {theta_deg}°, {spp} spp"),
    }
}
