//! `depth_of_field.disk.edge_image`: a defocused straight edge posed as a whole image (what
//! `snell conformance export` hands other renderers). A perspective thin-lens camera with a
//! disk aperture (diameter 1.6, focused at 3.2) looks down −z at a black parallelogram (a mirror
//! of reflectance 0) lying in the plane z = 0, at depth 5, in front of the constant background
//! of radiance 1. Its straight edge leans 4.4° from the image's vertical and lies near the left
//! border, the black side to the left. A pixel's expected value is 1 minus the box-filtered
//! fraction of the lens through which it sees the black side (`snell_oracle::dof::edge_image`);
//! the test pools `render − expected` over the partly covered pixels of every replicate.
//!
//! Why this placement: a straight edge's defocus profile is antisymmetric about the edge, so
//! any change of the blur's *width* (lens size, focus distance, the disk's radial density)
//! raises one side of a symmetric band exactly as much as it lowers the other, and a pooled
//! mean over that band cannot see it (the existing columns cases test per column for that
//! reason). Here the left border cuts the band's black side (the edge's image runs from raster
//! x ≈ 1 at the top to x ≈ 6 at the bottom, the blur's half-width is 7.9 pixels), so only the
//! bright side's change is fully in view and a wider blur raises the pooled mean; and the edge
//! is off the optical axis, so a wrong vfov moves it sideways (an edge through the centre would
//! stay put). The unit test `each_camera_error_moves_the_pooled_mean` measures both.

use crate::validate::areas::antialiasing::pooled_replicates;
use crate::validate::case::Case;
use crate::validate::scenes::{Posed, silhouette_scene};
use crate::validate::suite::Ctx;
use rayon::prelude::*;
use serde_json::json;
use snell_oracle::dof::edge_image::{DefocusedEdge, HalfPlane, View};
use snell_oracle::dof::{LensShape, RasterCamera, ThinLens};
use snell_oracle::quadrature::V3;

/// Image side (pixels), vertical field of view (degrees) and the lens.
pub(crate) const SIZE: u32 = 64;
const VFOV: f64 = 40.0;
/// Lens diameter (snell's `size`; Mitsuba's `aperture_radius` is half of it).
const LENS_SIZE: f64 = 1.6;
/// The focus distance. Not half the depth: at `F = z/2` the blur factor `1/F − 1/z` equals
/// `1/z`, the blur of lens rays kept parallel to the pinhole ray (focus at infinity,
/// `lens-focus-after-offset`), and a disk's blur cannot tell `±k` apart.
const FOCUS: f64 = 3.2;
/// The eye looks from z = 5 at the origin: the plane z = 0 is at depth 5, where
/// `k = 1/3.2 − 1/5 = 0.1125` and the circle of confusion is 0.18 image-plane units (15.8
/// pixels).
const EYE: [f64; 3] = [0.0, 0.0, 5.0];
/// The edge: through `EDGE_POINT` along `EDGE_DIR` in z = 0, the black side towards −x.
const EDGE_POINT: [f64; 3] = [-1.76, 1.8, 0.0];
const EDGE_DIR: [f64; 3] = [0.28, -3.6, 0.0];
/// How far the black parallelogram reaches along the edge (each way, in units of `EDGE_DIR`)
/// and away from it: well past what any lens ray of the view reaches in z = 0 (|x|, |y| < 2.4).
const ALONG: f64 = 3.0;
const ACROSS: f64 = 6.0;

fn v3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

/// The oracle's camera, lens and half-plane; `scale` multiplies (lens size, focus distance,
/// vfov) for the sensitivity test.
fn defocused(scale: [f64; 3]) -> DefocusedEdge {
    let view = View {
        eye: v3(EYE),
        look_at: V3::new(0.0, 0.0, 0.0),
        up: V3::new(0.0, 1.0, 0.0),
        raster: RasterCamera {
            width: SIZE,
            height: SIZE,
            vfov_deg: VFOV * scale[2],
        },
    };
    let lens = ThinLens {
        shape: LensShape::Disk,
        size: LENS_SIZE * scale[0],
        focus_distance: FOCUS * scale[1],
    };
    let hp = HalfPlane {
        point: v3(EDGE_POINT),
        dir: v3(EDGE_DIR),
        inside: V3::new(-3.0, 0.0, 0.0),
    };
    DefocusedEdge::new(view, lens, &hp).expect("the edge's plane faces the camera")
}

/// The exact image (row-major): 1 minus the covered fraction of each pixel.
fn expected(scale: [f64; 3]) -> Vec<f64> {
    let img = defocused(scale);
    (0..SIZE * SIZE)
        .into_par_iter()
        .map(|k| 1.0 - img.pixel(k % SIZE, k / SIZE))
        .collect()
}

/// The black parallelogram: `ALONG` edge lengths each way along the edge, `ACROSS` units to
/// the black side.
fn parallelogram() -> serde_json::Value {
    let (p, d) = (EDGE_POINT, EDGE_DIR);
    let len = d[0].hypot(d[1]);
    let left = [d[1] / len * ACROSS, -d[0] / len * ACROSS, 0.0];
    // (d_y, −d_x) is d turned a quarter clockwise: towards −x for this downward edge.
    assert!(left[0] < 0.0);
    json!({"type": "parallelogram",
           "corner": [p[0] - ALONG * d[0], p[1] - ALONG * d[1], 0.0],
           "edge_a": [2.0 * ALONG * d[0], 2.0 * ALONG * d[1], 0.0],
           "edge_b": left, "material": "black"})
}

/// The case's scenes (one per replicate) and exact image.
pub(crate) fn edge_image_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(2u64, 8);
    let scenes = (0..reps)
        .map(|r| {
            silhouette_scene(
                ctx,
                r,
                SIZE,
                spp,
                "jittered",
                json!({"eye": EYE, "look_at": [0, 0, 0], "up": [0, 1, 0], "vfov": VFOV,
                       "lens": {"shape": "disk", "size": LENS_SIZE, "focus_distance": FOCUS}}),
                json!([parallelogram()]),
            )
        })
        .collect();
    Posed {
        spp,
        size: SIZE,
        want: expected([1.0; 3]),
        lit: None,
        tested: None,
        scenes,
        title: format!("defocused edge, disk lens, jittered {spp} spp"),
    }
}

/// Pooled z over the partly covered pixels of every replicate. `perturb` scales the oracle.
pub fn edge_image(ctx: &Ctx, perturb: f64) -> Case {
    pooled_replicates(&edge_image_pose(ctx), perturb, ctx.alpha, "defocused-edge")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::scenes::{build, partly_covered, render_all};

    #[test]
    fn the_band_is_cut_by_the_left_border_and_has_enough_pixels() {
        let want = expected([1.0; 3]);
        let n = want.iter().filter(|&&w| partly_covered(w)).count();
        // The profile test's 4 bins need ≥ 170 pixels each at one replicate.
        assert!(n >= 680, "{n}");
        // Column 0 is in the band (partly covered) in every row: the border cuts the band's
        // black side everywhere; the right of the image is background.
        for j in 0..SIZE {
            assert!(partly_covered(want[(SIZE * j) as usize]), "row {j}");
            assert_eq!(want[(SIZE * j + SIZE - 1) as usize], 1.0);
        }
    }

    #[test]
    fn the_scene_renders_the_expected_image() {
        // One replicate, every pixel: the mean residual over the band is within 4 standard
        // errors (the case's own test at a loose level), and outside the band exact.
        let pose = edge_image_pose(&Ctx::quick(3));
        let img = render_all(&build(pose.scenes[0].clone())).mean;
        let d: Vec<f64> = (0..pose.want.len())
            .filter(|&k| partly_covered(pose.want[k]))
            .map(|k| img[k].x - pose.want[k])
            .collect();
        let (m, se) = crate::validate::stat::mean_se(&d);
        eprintln!("band residual {m:.3e} ± {se:.3e} over {} pixels", d.len());
        assert!(m.abs() < 4.0 * se, "{m} ± {se}");
        let off = (0..pose.want.len())
            .filter(|&k| !partly_covered(pose.want[k]))
            .filter(|&k| (img[k].x - pose.want[k]).abs() > 1e-6)
            .count();
        assert_eq!(off, 0);
    }

    /// A 5 % error in the lens size, the focus distance or the vfov (or the focus at infinity)
    /// moves the pooled mean
    /// over the band by more than this many standard errors of the quick profile's pooled mean
    /// (2 replicates).
    const MIN_SHIFT_Z: f64 = 5.0;

    #[test]
    fn each_camera_error_moves_the_pooled_mean() {
        let want = expected([1.0; 3]);
        let band: Vec<usize> = (0..want.len())
            .filter(|&k| partly_covered(want[k]))
            .collect();
        let pose = edge_image_pose(&Ctx::quick(3));
        let img = render_all(&build(pose.scenes[0].clone())).mean;
        let d: Vec<f64> = band.iter().map(|&k| img[k].x - want[k]).collect();
        let (_, se1) = crate::validate::stat::mean_se(&d);
        let se = se1 / 2f64.sqrt();
        for (what, scale) in [
            ("lens size", [1.05, 1.0, 1.0]),
            ("focus distance", [1.0, 1.05, 1.0]),
            ("vfov", [1.0, 1.0, 1.05]),
            // Lens rays parallel to the pinhole ray (`lens-focus-after-offset`).
            ("focus at infinity", [1.0, f64::INFINITY, 1.0]),
        ] {
            let w = expected(scale);
            let shift = band.iter().map(|&k| w[k] - want[k]).sum::<f64>() / band.len() as f64;
            eprintln!("{what}: pooled shift {shift:.3e} = {:.1} se", shift / se);
            assert!(shift.abs() > MIN_SHIFT_Z * se, "{what}: {shift} vs se {se}");
        }
    }
}
