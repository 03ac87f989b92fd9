//! `csg.lens_bite.mask_image`: the orthographic silhouettes of two CSG objects, black against
//! the constant background of radiance 1 (like the other silhouette cases): the intersection
//! of two spheres whose centres share one depth (silhouette: the lens of their two disks) and a
//! sphere minus a box whose z extent covers the sphere's (silhouette: the disk with the box's
//! rectangle bitten out of its right side, two concave corners inside the disk). A pixel's
//! expected value is 1 minus the covered area (`snell_oracle::csg::silhouette`, exact by
//! Green's theorem); the test pools `render − expected` over the partly covered pixels of
//! every replicate. Neither outline is symmetric about the image's axes or centre, so a
//! mirrored or rescaled view moves the pooled mean.

use crate::validate::areas::antialiasing::pooled_replicates;
use crate::validate::case::Case;
use crate::validate::scenes::{Posed, silhouette_scene};
use crate::validate::suite::Ctx;
use serde_json::{Value, json};
use snell_oracle::antialias::Rect;
use snell_oracle::csg::silhouette::{Disk, rect_disk_minus_rect_area, rect_lens_area};

/// Image side (pixels) and the orthographic view's height (world units).
pub(crate) const SIZE: u32 = 96;
const VIEW: f64 = 2.4;
/// The lens's two disks (raster pixels: centre, radius).
const LENS_A: Disk = Disk {
    c: [30.3, 34.7],
    r: 22.4,
};
const LENS_B: Disk = Disk {
    c: [45.1, 28.2],
    r: 17.9,
};
/// The bitten sphere's disk and the box's rectangle (raster pixels; the box runs past the
/// image's right border).
const BITTEN: Disk = Disk {
    c: [64.5, 70.2],
    r: 23.1,
};
const BITE: Rect = Rect::new(58.9, 62.6, 200.0, 76.3);
/// The spheres' centres' z, and the box's z extent (past the bitten sphere's, ±0.58).
const LENS_Z: f64 = 0.1;
const BITTEN_Z: f64 = -0.2;
const BOX_Z: [f64; 2] = [-1.5, 1.5];

fn px() -> f64 {
    VIEW / f64::from(SIZE)
}

/// Raster point → world `(x, y)` (docs/conventions.md: raster y down; the camera looks down
/// −z with up +y, so raster x is world +x and raster y world −y).
fn world(p: [f64; 2]) -> [f64; 2] {
    let half = f64::from(SIZE) / 2.0;
    [(p[0] - half) * px(), (half - p[1]) * px()]
}

fn sphere(d: Disk, z: f64) -> Value {
    let w = world(d.c);
    json!({"type": "sphere", "center": [w[0], w[1], z], "radius": d.r * px(),
           "material": "black"})
}

/// The exact image: 1 minus each pixel's covered area (the two silhouettes never share a
/// pixel, checked by the unit test).
pub(crate) fn expected() -> Vec<f64> {
    (0..SIZE * SIZE)
        .map(|k| {
            let p = Rect::pixel(k % SIZE, k / SIZE);
            1.0 - rect_lens_area(p, LENS_A, LENS_B) - rect_disk_minus_rect_area(p, BITTEN, BITE)
        })
        .collect()
}

/// The case's scenes (one per replicate) and exact image.
pub(crate) fn mask_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(3u64, 12);
    let (lo, hi) = (world([BITE.x0, BITE.y1]), world([BITE.x1, BITE.y0]));
    let scenes = (0..reps)
        .map(|r| {
            silhouette_scene(
                ctx,
                r,
                SIZE,
                spp,
                "jittered",
                json!({"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": VIEW}),
                json!([
                    {"type": "csg", "op": "intersection", "left": sphere(LENS_A, LENS_Z),
                     "right": sphere(LENS_B, LENS_Z)},
                    {"type": "csg", "op": "difference", "left": sphere(BITTEN, BITTEN_Z),
                     "right": {"type": "box", "min": [lo[0], lo[1], BOX_Z[0]],
                               "max": [hi[0], hi[1], BOX_Z[1]], "material": "black"}}
                ]),
            )
        })
        .collect();
    Posed {
        spp,
        size: SIZE,
        want: expected(),
        lit: None,
        tested: None,
        scenes,
        title: format!("CSG lens and bitten disk, jittered {spp} spp"),
    }
}

/// Pooled z over the partly covered pixels of every replicate. `perturb` scales the oracle.
pub fn mask_image(ctx: &Ctx, perturb: f64) -> Case {
    pooled_replicates(&mask_pose(ctx), perturb, ctx.alpha, "CSG silhouette")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::scenes::{build, partly_covered, render_all};

    #[test]
    fn the_silhouettes_share_no_pixel_and_have_enough_edge_pixels() {
        let (mut lens, mut bitten, mut both) = (0, 0, 0);
        for k in 0..SIZE * SIZE {
            let p = Rect::pixel(k % SIZE, k / SIZE);
            let (a, b) = (
                rect_lens_area(p, LENS_A, LENS_B),
                rect_disk_minus_rect_area(p, BITTEN, BITE),
            );
            lens += usize::from(a > 0.0 && a < 1.0);
            bitten += usize::from(b > 0.0 && b < 1.0);
            both += usize::from(a > 0.0 && b > 0.0);
        }
        eprintln!("edge pixels: lens {lens}, bitten disk {bitten}");
        assert_eq!(both, 0);
        // ≥ 170 per profile bin over 4 bins at the quick profile's 3 replicates.
        assert!(3 * (lens + bitten) >= 680, "{lens} {bitten}");
        // The bite's concave corners lie inside the disk, so the outline is not convex.
        for corner in [[BITE.x0, BITE.y0], [BITE.x0, BITE.y1]] {
            assert!((corner[0] - BITTEN.c[0]).hypot(corner[1] - BITTEN.c[1]) < BITTEN.r - 2.0);
        }
    }

    #[test]
    fn the_scene_renders_the_expected_image() {
        let ctx = Ctx::quick(5);
        let pose = mask_pose(&ctx);
        let img = render_all(&build(pose.scenes[0].clone())).mean;
        let d: Vec<f64> = (0..pose.want.len())
            .filter(|&k| partly_covered(pose.want[k]))
            .map(|k| img[k].x - pose.want[k])
            .collect();
        let (m, se) = crate::validate::stat::mean_se(&d);
        eprintln!("edge residual {m:.3e} ± {se:.3e} over {} pixels", d.len());
        assert!(m.abs() < 4.0 * se, "{m} ± {se}");
        // Every other pixel is exactly 0 or 1 in the render too.
        let off = (0..pose.want.len())
            .filter(|&k| !partly_covered(pose.want[k]) && img[k].x != pose.want[k])
            .count();
        assert_eq!(off, 0);
    }
}
