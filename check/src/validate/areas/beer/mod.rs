//! Beer's law (FCG 13.1) through a dielectric slab at normal incidence: an orthographic camera
//! looks straight through a glass box of thickness `d` with per-channel attenuation `a`; a light
//! of radiance `L_behind` lies behind it and one of radiance `L_front` behind the camera (seen
//! by rays that come back out of the front face). The oracle sums every reflect/refract path
//! that fits in `max_depth` exactly (`snell_oracle::beer::slab_radiance`).

use crate::validate::case::{Case, test};
use crate::validate::scenes::{Posed, build, grey, light, render_all};
use crate::validate::stat;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::{Value, json};
use snell_core::scene::Scene;
use snell_oracle::{beer, fresnel};

/// Per-channel attenuation after one unit of distance.
const ATTENUATION: [f64; 3] = [0.5, 0.8, 0.95];
const THICKNESS: f64 = 1.3;
const IOR: f64 = 1.5;
const L_BEHIND: f64 = 1.0;
const L_FRONT: f64 = 0.5;
/// Absolute radiance error allowed for the deterministic split: f32 `powf` and products along
/// at most eight interactions, each a few ulps of values below 1.
pub(crate) const TOL_RADIANCE: f64 = 1e-5;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("beer.slab.deterministic", Kind::Deterministic, |_| {
            deterministic()
        }),
        CaseDef::new("beer.slab.stochastic", Kind::Null, |c| stochastic(c, 0.0)),
    ]
}

fn scene(split: &str, max_depth: u32, size: u32, seed: u64) -> Scene {
    build(scene_json(split, max_depth, size, seed))
}

/// [`scene`] as its JSON description (what `snell conformance export` writes out).
fn scene_json(split: &str, max_depth: u32, size: u32, seed: u64) -> Value {
    let w = 400.0;
    json!({
        "render": {"width": size, "height": size, "spp": 1, "sampler": "random", "seed": seed,
                   "max_depth": max_depth},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": 1.0},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": IOR, "attenuation": ATTENUATION,
                                "split": split}},
        "lights": [
            light([-w / 2.0, -w / 2.0, -10.0], [w, 0.0, 0.0], [0.0, w, 0.0], L_BEHIND),
            light([-w / 2.0, -w / 2.0, 10.0], [w, 0.0, 0.0], [0.0, w, 0.0], L_FRONT)
        ],
        "objects": [{"type": "box", "min": [-100, -100, -THICKNESS], "max": [100, 100, 0],
                     "material": "glass"}]
    })
}

/// The oracle per channel for `max_depth`.
pub(crate) fn oracle(max_depth: u32) -> [f64; 3] {
    let r = fresnel::r0(IOR);
    ATTENUATION.map(|a| beer::slab_radiance(r, a, THICKNESS, L_BEHIND, L_FRONT, max_depth))
}

/// Deterministic split: every pixel equals the oracle, per channel and for depths 0–8.
fn deterministic() -> Case {
    let mut worst = (f64::NEG_INFINITY, 0.0, 0.0, 0);
    let mut n = 0;
    for depth in 0..=8 {
        let want = oracle(depth);
        let film = render_all(&scene("deterministic", depth, 2, 0));
        for p in &film.mean {
            for (g, w) in p.to_array().iter().zip(want) {
                n += 1;
                let e = (g - w).abs();
                if e > worst.0 || e.is_nan() {
                    worst = (e, w, *g, depth);
                }
            }
        }
    }
    let (e, w, g, depth) = worst;
    Case::tolerance(w, g, e, TOL_RADIANCE)
        .samples(n)
        .note(format!("worst at max_depth {depth}"))
}

/// Stochastic split at `max_depth` 8: the mean of one-sample pixels (grey) against the oracle,
/// z-test with the standard error from the spread of the pixels (independent streams).
/// `perturb` scales the oracle (power checks only).
pub fn stochastic(ctx: &Ctx, perturb: f64) -> Case {
    let pose = stochastic_pose(ctx);
    let film = render_all(&build(pose.scenes[0].clone()));
    let xs: Vec<f64> = film.mean.iter().map(|p| grey(*p)).collect();
    let (m, se) = stat::mean_se(&xs);
    let want = pose.want[0] * (1.0 + perturb);
    Case::z(test::Z, want, m, se, ctx.alpha)
        .samples(xs.len() as u64)
        .note("max_depth 8, one sample per pixel")
}

/// The stochastic case posed as an image (what `snell conformance export` writes): one
/// replicate of `size²` one-sample pixels at `max_depth` 8, each expected to be the grey
/// (mean of the channels) oracle.
pub fn stochastic_pose(ctx: &Ctx) -> Posed {
    let size = ctx.pick(384u32, 1024);
    let o = oracle(8);
    Posed {
        spp: 1,
        size,
        want: vec![(o[0] + o[1] + o[2]) / 3.0; (size * size) as usize],
        lit: None,
        tested: None,
        scenes: vec![scene_json("stochastic", 8, size, ctx.seed)],
        title: "Beer slab, max_depth 8, one sample per pixel".into(),
    }
}
