//! Motion blur (FCG 13.4.5): a black sphere (mirror of reflectance 0) moving linearly during
//! the shutter, seen orthographically on a white background. A pixel's expected value is
//! `1 −` the exact pixel-and-shutter average coverage by the moving disk
//! (`snell_oracle::motion::pixel_average_coverage`).

mod shadow;
mod shutter;

use crate::validate::case::Case;
use crate::validate::scenes::{Posed, silhouette_scene};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use rayon::prelude::*;
use serde_json::json;
use snell_oracle::antialias::Rect;
use snell_oracle::antialias::rect_disk_area;
use snell_oracle::quadrature::{GaussLegendre, integrate_panels};

const SIZE: u32 = 64;
const VIEW: f64 = 2.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("motion_blur.sphere.coverage", Kind::Null, |c| {
            coverage(c, 0.0)
        }),
        CaseDef::new("motion_blur.shutter.offset", Kind::Null, shutter::shutter),
        CaseDef::new("motion_blur.shadow.per_time", Kind::Deterministic, |_| {
            shadow::shadow_per_time()
        }),
    ]
}

/// Pooled z over every pixel the moving silhouette touches. `perturb` scales the oracle.
pub fn coverage(ctx: &Ctx, perturb: f64) -> Case {
    super::antialiasing::pooled_replicates(
        &coverage_pose(ctx),
        perturb,
        ctx.alpha,
        "partly covered",
    )
}

/// The moving sphere's scenes (one per replicate) and exact image.
pub(crate) fn coverage_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(2u64, 8);
    let px = VIEW / SIZE as f64;
    // Raster-space motion: centre from c0 to c1 (pixels), radius r (pixels).
    let (c0, c1, r) = ([20.3, 30.7], [41.9, 35.2], 11.6);
    let world = |c: [f64; 2]| {
        [
            (c[0] - SIZE as f64 / 2.0) * px,
            (SIZE as f64 / 2.0 - c[1]) * px,
            0.0,
        ]
    };
    let want: Vec<f64> = (0..SIZE * SIZE)
        .into_par_iter()
        .map(|k| {
            let (i, j) = (k % SIZE, k / SIZE);
            // Pixels farther than r + half a diagonal from the swept segment are never covered.
            if segment_distance([i as f64 + 0.5, j as f64 + 0.5], c0, c1) > r + 0.75 {
                return 1.0;
            }
            1.0 - shutter_average(Rect::pixel(i, j), c0, c1, r)
        })
        .collect();
    // Eight spheres behind the camera, never hit, so the BVH is more than one leaf and the
    // moving sphere's own box is tested (a one-leaf tree is visited without its boxes, and
    // `motion-bounds-t0` would have nothing to break).
    let mut objects = vec![json!({"type": "moving_sphere", "center0": world(c0),
                                  "center1": world(c1), "radius": r * px, "material": "black"})];
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        objects.push(
            json!({"type": "sphere", "center": [40.0 * a.cos(), 40.0 * a.sin(), 60.0],
                            "radius": 1.0, "material": "black"}),
        );
    }
    let scenes = (0..reps)
        .map(|rep| {
            silhouette_scene(
                ctx,
                rep,
                SIZE,
                spp,
                "jittered",
                json!({"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": VIEW, "shutter": [0.0, 1.0]}),
                json!(objects),
            )
        })
        .collect();
    Posed {
        spp,
        size: SIZE,
        want,
        lit: None,
        tested: None,
        scenes,
        title: format!("moving sphere, jittered {spp} spp"),
    }
}

/// Shutter panels for [`shutter_average`].
const PANELS: usize = 128;

/// `(1/|pixel|) ∫_0^1 |pixel ∩ disk(c(s), r)| ds` (Fubini, as in
/// `snell_oracle::motion::pixel_average_coverage`) by composite 8-point Gauss–Legendre on
/// [`PANELS`] panels. The integrand is C¹ with `(s − s_k)^{3/2}` contact points, so the error is
/// O(h^{2.5}) ≈ 1e-6 — far below the test's standard error (~3e-4). (The oracle's adaptive
/// version at tolerance 1e-13 is too slow for thousands of pixels.)
fn shutter_average(pixel: Rect, c0: [f64; 2], c1: [f64; 2], r: f64) -> f64 {
    let rule = GaussLegendre::new(8);
    let at = |s: f64| [c0[0] + s * (c1[0] - c0[0]), c0[1] + s * (c1[1] - c0[1])];
    integrate_panels(&rule, 0.0, 1.0, PANELS, |s| rect_disk_area(pixel, at(s), r)) / pixel.area()
}

/// Distance from `p` to the segment `a b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}
