//! `antialiasing.regular.exact`: the regular sampler is deterministic, so each edge pixel must
//! equal the exact fraction of its cell *centres* on the lit side (catches `regular-corner`).

use crate::validate::case::Case;
use crate::validate::scenes::{Pixels, build, light};
use serde_json::json;

/// A 64 × 64 orthographic view of a light covering the half-plane `n·(x, y) ≥ c` (black
/// elsewhere), regular sampler with 16 spp: pixel `(i, j)` must be exactly the fraction of
/// the raster points `(i + (p + ½)/4, j + (q + ½)/4)` on the lit side. Pixels with a point
/// within 1e-4 pixel of the edge (where f32 rounding may decide) are skipped.
pub(super) fn regular_exact() -> Case {
    let size = 64u32;
    let view = 2.0;
    let ang: f64 = 0.3719;
    let n = [ang.cos(), ang.sin()];
    let c = 0.0211;
    let e = [-n[1], n[0]];
    let p0 = [c * n[0], c * n[1]];
    let big = 100.0;
    let sc = build(json!({
        "render": {"width": size, "height": size, "spp": 16, "sampler": "regular", "max_depth": 0},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": view},
        "background": [0, 0, 0],
        "lights": [light([p0[0] - big * e[0], p0[1] - big * e[1], 0.0],
                         [2.0 * big * e[0], 2.0 * big * e[1], 0.0],
                         [big * n[0], big * n[1], 0.0], 1.0)]
    }));
    let px = Pixels::new(&sc);
    // World (u, v) of raster (x, y): u = (2x/W − 1) s, v = (1 − 2y/H) s, s = view/2.
    let s = view / 2.0;
    let world = |x: f64, y: f64| {
        [
            (2.0 * x / size as f64 - 1.0) * s,
            (1.0 - 2.0 * y / size as f64) * s,
        ]
    };
    let side = |x: f64, y: f64| {
        let w = world(x, y);
        n[0] * w[0] + n[1] * w[1] - c
    };
    let (mut bad, mut checked, mut worst) = (0u64, 0u64, (0.0f64, 0.0, 0.0));
    for j in 0..size {
        for i in 0..size {
            let pts: Vec<f64> = (0..16)
                .map(|k| {
                    side(
                        i as f64 + (k % 4) as f64 * 0.25 + 0.125,
                        j as f64 + (k / 4) as f64 * 0.25 + 0.125,
                    )
                })
                .collect();
            let lit = pts.iter().filter(|d| **d >= 0.0).count();
            if lit == 0 || lit == 16 || pts.iter().any(|d| d.abs() < 1e-4 * 2.0 * s / size as f64) {
                continue;
            }
            checked += 1;
            let want = lit as f64 / 16.0;
            let got = px.pixel(i, j).mean.x;
            let err = (got - want).abs();
            if err > worst.0 || err.is_nan() {
                worst = (err, want, got);
            }
            bad += (err > 1e-6 || err.is_nan()) as u64;
        }
    }
    Case::tolerance(worst.1, worst.2, bad as f64, 0.0)
        .samples(checked * 16)
        .note(format!(
            "{bad} of {checked} edge pixels differ from the cell-centre count"
        ))
}
