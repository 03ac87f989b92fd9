//! Which side of an area light emits: the area's light (one-sided, emitting down, `a × b ∝ −y`)
//! seen from a diffuse ceiling above it at `y = 4` facing down. One-sided, the ceiling is exactly
//! black (no sample may light it: deterministic); two-sided, the ceiling sees the mirror image of
//! what the floor sees, exact by Lambert's formula with `two_sided` (pooled z over the ceiling's
//! points, as `pooled`). Catch `light-always-two-sided` and `light-never-two-sided`.

use super::{ALBEDO, LIGHT_A, LIGHT_B, LIGHT_CORNER, RADIANCE, estimate_from, points, v3};
use crate::validate::case::Case;
use crate::validate::scenes::build;
use crate::validate::suite::Ctx;
use serde_json::json;
use snell_core::scene::Scene;
use snell_oracle::penumbra::{ParallelogramLight, diffuse_radiance};
use snell_oracle::quadrature::V3;

/// Height of the ceiling (the light is at `y = 2`).
const CEILING: f64 = 4.0;

fn scene(two_sided: bool, spp: u32, seed: u64) -> Scene {
    build(json!({
        "render": {"width": 1, "height": 1, "spp": spp, "sampler": "jittered", "seed": seed,
                   "max_depth": 0},
        "camera": {"eye": [0, 5, 5], "look_at": [0, 0, 0]},
        "background": [0, 0, 0],
        "materials": {"ceiling": {"type": "diffuse", "albedo": [ALBEDO, ALBEDO, ALBEDO]}},
        "lights": [{"type": "parallelogram", "corner": LIGHT_CORNER, "edge_a": LIGHT_A,
                    "edge_b": LIGHT_B, "radiance": [RADIANCE, RADIANCE, RADIANCE],
                    "two_sided": two_sided}],
        "objects": [{"type": "plane", "point": [0, CEILING, 0], "normal": [0, -1, 0],
                     "material": "ceiling"}]
    }))
}

/// Receiver points on the ceiling: the area's grid lifted to `y = 4`.
fn ceiling_points(n: usize) -> Vec<V3> {
    points(n)
        .into_iter()
        .map(|p| V3::new(p.x, CEILING, p.z))
        .collect()
}

/// Estimates at the ceiling points, each seen by a ray going up into it (stream = index).
fn estimate(scene: &Scene, pts: &[V3]) -> Vec<f64> {
    estimate_from(scene, pts, -1.0)
}

/// One-sided light seen from behind: every estimate must be exactly 0.
pub(super) fn behind_one_sided(ctx: &Ctx) -> Case {
    let spp = 16;
    let pts = ceiling_points(16);
    let est = estimate(&scene(false, spp, ctx.seed), &pts);
    let worst = est.iter().fold(0.0f64, |a, e| a.max(e.abs()));
    Case::tolerance(0.0, worst, worst, 0.0)
        .samples((pts.len() * spp as usize) as u64)
        .note(format!(
            "{} ceiling points behind a one-sided light × {spp} spp; largest radiance",
            pts.len()
        ))
}

/// Two-sided light seen from behind: pooled z against Lambert's formula.
pub(super) fn two_sided_pooled(ctx: &Ctx) -> Case {
    let n = ctx.pick(32, 64);
    let spp = ctx.pick(64, 256);
    let pts = ceiling_points(n);
    let est = estimate(&scene(true, spp, ctx.seed), &pts);
    let light = ParallelogramLight {
        corner: v3(LIGHT_CORNER),
        edge_a: v3(LIGHT_A),
        edge_b: v3(LIGHT_B),
        radiance: RADIANCE,
        two_sided: true,
    };
    let down = V3::new(0.0, -1.0, 0.0);
    let orc: Vec<f64> = pts
        .iter()
        .map(|p| diffuse_radiance(ALBEDO, light.irradiance(*p, down)))
        .collect();
    super::super::antialiasing::pooled(&est, &orc, 1.0, ctx.alpha)
        .samples((pts.len() * spp as usize) as u64)
        .note(format!(
            "{} ceiling points behind a two-sided light × {spp} spp",
            pts.len()
        ))
}
