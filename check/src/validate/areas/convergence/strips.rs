//! The convergence test posed as images: a small orthographic view of parallel light strips
//! (one-sided parallelogram lights of radiance 1 facing the camera, black background,
//! `max_depth` 0), rendered once at each count of an spp ladder. A pixel's expected value is
//! the fraction of it the strips cover (`snell_oracle::antialias::rect_halfplane_area`, the
//! pixel square clipped by each edge's half-plane), and the RMSE over the pixels an edge crosses
//! must fall as `N^{-1/2}` (random) or `N^{-3/4}` (jittered) — the slope test of
//! [`super::slope_verdict`]. Fourteen edges cross the 64² view in 970 pixels, more than the
//! subset of a 1024² view that `.edge.*` renders, so one render per count is enough.

use super::{counts, slope_verdict};
use crate::validate::case::Case;
use crate::validate::scenes::{Posed, replicates};
use crate::validate::suite::Ctx;
use serde_json::{Value, json};
use snell_oracle::antialias::{Rect, rect_halfplane_area};

/// Image side (pixels) and the view's height (world units; the view is square).
const SIZE: u32 = 64;
const VIEW: f64 = 2.0;
/// Angle of the strips' normal from +x (radians): no edge is near a pixel diagonal or axis.
const ANGLE: f64 = 0.3217;
/// The strips: `n·(x, y) ∈ [c, c + WIDTH]` for `c = FIRST + k·PERIOD`, `k < STRIPS`
/// (world units; a pixel is `VIEW / SIZE` = 0.031 wide, so strips and gaps are ≥ 4 pixels and
/// no pixel meets two edges).
const STRIPS: usize = 7;
const FIRST: f64 = -1.13;
const PERIOD: f64 = 0.33;
const WIDTH: f64 = 0.17;
/// Half the strips' length along their edges: far past the view on both sides.
const HALF_LENGTH: f64 = 10.0;

/// The strips' unit normal `n` and edge direction `e` (`n × e = +z`, towards the camera).
fn frame() -> ([f64; 2], [f64; 2]) {
    let (s, c) = ANGLE.sin_cos();
    ([c, s], [-s, c])
}

/// The scene at `spp` samples per pixel.
fn scene(sampler: &str, spp: u32, seed: u64) -> Value {
    let (n, e) = frame();
    let lights: Vec<Value> = (0..STRIPS)
        .map(|k| {
            let c = FIRST + k as f64 * PERIOD;
            json!({"type": "parallelogram",
                   "corner": [c * n[0] - HALF_LENGTH * e[0], c * n[1] - HALF_LENGTH * e[1], 0.0],
                   "edge_a": [WIDTH * n[0], WIDTH * n[1], 0.0],
                   "edge_b": [2.0 * HALF_LENGTH * e[0], 2.0 * HALF_LENGTH * e[1], 0.0],
                   "radiance": [1, 1, 1]})
        })
        .collect();
    json!({
        "render": {"width": SIZE, "height": SIZE, "spp": spp, "sampler": sampler, "seed": seed,
                   "max_depth": 0},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": VIEW},
        "background": [0, 0, 0],
        "lights": lights,
        "objects": []
    })
}

/// The exact image: each pixel's covered fraction, the sum over strips of the pixel's area on
/// the far side of the strip's near edge minus that on the far side of its far edge (the
/// strips are disjoint and parallel). Raster `(i, j)` is world
/// `(x, y) = (−s + 2s·i/SIZE, s − 2s·j/SIZE)`, `s = VIEW/2` (docs/conventions.md#raster).
fn expected() -> Vec<f64> {
    let (n, _) = frame();
    let s = VIEW / 2.0;
    let h = SIZE as f64;
    let (alpha, beta, gamma, delta) = (2.0 * s / h, -s, -2.0 * s / h, s);
    let nr = [n[0] * alpha, n[1] * gamma];
    let raster = |c: f64| c - n[0] * beta - n[1] * delta;
    (0..SIZE * SIZE)
        .map(|k| {
            let px = Rect::pixel(k % SIZE, k / SIZE);
            (0..STRIPS)
                .map(|q| {
                    let c = FIRST + q as f64 * PERIOD;
                    rect_halfplane_area(px, nr, raster(c))
                        - rect_halfplane_area(px, nr, raster(c + WIDTH))
                })
                .sum()
        })
        .collect()
}

/// The ladder: one scene per count of the profile's sweep, each a sub-seed apart; `spp` is the
/// largest count (each scene carries its own).
pub(crate) fn strips_pose(ctx: &Ctx, sampler: &str) -> Posed {
    let ns = counts(ctx);
    let scenes = ns
        .iter()
        .enumerate()
        .map(|(k, &n)| scene(sampler, n, ctx.sub_seed(k as u64)))
        .collect();
    Posed {
        spp: *ns.iter().max().expect("a non-empty sweep"),
        size: SIZE,
        want: expected(),
        lit: None,
        tested: None,
        scenes,
        title: format!(
            "light strips, {sampler}, {} to {} spp",
            ns[0],
            ns[ns.len() - 1]
        ),
    }
}

/// The slope test on the RMSE over the edge pixels of each render of the ladder.
pub(super) fn ladder(ctx: &Ctx, sampler: &str, theory: f64, rival: f64) -> Case {
    let pose = strips_pose(ctx, sampler);
    let rep = replicates(&pose);
    let per = rep.estimate.len() / pose.scenes.len();
    let mut points = Vec::new();
    let mut total = 0u64;
    for (k, v) in pose.scenes.iter().enumerate() {
        let spp = v["render"]["spp"].as_u64().expect("spp") as f64;
        let range = k * per..(k + 1) * per;
        let mse = rep.estimate[range.clone()]
            .iter()
            .zip(&rep.oracle[range])
            .map(|(e, o)| (e - o).powi(2))
            .sum::<f64>()
            / per as f64;
        points.push((spp, mse.sqrt()));
        total += spp as u64 * per as u64;
    }
    slope_verdict(
        &format!("{sampler}: RMSE vs spp on the strips' edge pixels"),
        sampler,
        points,
        theory,
        rival,
        ctx.alpha,
        &format!("{per} edge pixels × {} counts", pose.scenes.len()),
    )
    .samples(total)
    .panel(rep.panel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_expected_image_is_the_strips_coverage_by_a_fine_grid() {
        // A 16×16 midpoint rule per pixel, from the strips' world inequality directly.
        let want = expected();
        let (n, _) = frame();
        let s = VIEW / 2.0;
        let mut edge_pixels = 0;
        for j in (0..SIZE).step_by(3) {
            for i in (0..SIZE).step_by(3) {
                let mut inside = 0;
                for b in 0..16 {
                    for a in 0..16 {
                        let x = -s + 2.0 * s * (i as f64 + (a as f64 + 0.5) / 16.0) / SIZE as f64;
                        let y = s - 2.0 * s * (j as f64 + (b as f64 + 0.5) / 16.0) / SIZE as f64;
                        let d = n[0] * x + n[1] * y;
                        let hit = (0..STRIPS).any(|q| {
                            let c = FIRST + q as f64 * PERIOD;
                            d >= c && d <= c + WIDTH
                        });
                        inside += usize::from(hit);
                    }
                }
                let w = want[(j * SIZE + i) as usize];
                // The midpoint rule's error on a straight edge through a pixel: at most the
                // cells the edge crosses (≤ 32 of the 256).
                assert!(
                    (w - inside as f64 / 256.0).abs() <= 1.0 / 8.0,
                    "({i}, {j}): {w}"
                );
                edge_pixels += usize::from(w > 1e-9 && w < 1.0 - 1e-9);
            }
        }
        assert!(edge_pixels > 40, "{edge_pixels} edge pixels in the sample");
    }

    #[test]
    fn the_fourteen_edges_cross_970_pixels() {
        let edge = expected()
            .iter()
            .filter(|&&w| w > 1e-9 && w < 1.0 - 1e-9)
            .count();
        assert_eq!(
            edge, 970,
            "the pixels the 14 edges cross (docs/conformance.md)"
        );
    }
}
