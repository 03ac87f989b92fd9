//! A slanted edge posed as an image (`antialiasing.edge.image`): an orthographic camera looks
//! at a large black parallelogram (a mirror of reflectance 0) facing it on a white background
//! (radiance 1). The parallelogram's corner is inside the view and two of its edges cross the
//! image at angles to both axes, so the tested pixels are those two edges' and the corner's.
//! The corner is left of the view's centre and the parallelogram opens to the right, holding
//! the centre, with both edges leaving the image (through its top and bottom) before they reach
//! the centre's column. So camera mistakes move every tested pixel the same way, which a pooled
//! mean sees even though they scramble the edge: a mirrored image puts every edge pixel inside
//! the mirrored parallelogram (black), and a view twice too large shrinks the parallelogram
//! about the centre, inside itself, uncovering them.
//! A pixel's expected value is exactly 1 minus the fraction of it the parallelogram covers
//! (the pixel square clipped by the polygon, `snell_oracle::antialias::rect_convex_area`).
//!
//! Unlike `antialiasing.edge.{random,jittered}`, which render chosen pixels through the
//! tracer's own API, this one renders whole images (independent replicates), so any renderer
//! can be given it (`snell conformance export`).

use crate::validate::scenes::{Posed, silhouette_scene};
use crate::validate::suite::Ctx;
use serde_json::json;
use snell_oracle::antialias::{P2, Rect, rect_convex_area};

/// Image side (pixels): the two edges cross about 200 pixels per replicate.
pub(crate) const SIZE: u32 = 128;
/// World height of the view.
const VIEW: f64 = 2.0;
/// The parallelogram's corner in raster coordinates (inside the view, left of its centre).
const CORNER_PX: P2 = [21.3, 61.7];
/// The directions of its two edges from the corner, radians from the raster x axis towards
/// raster −y (up in the image): 56.3° up and 61.4° down to the right, 117.7° apart, so both
/// leave the image left of its centre column (x < 64).
const ANGLE_1: f64 = 0.9833;
const ANGLE_2: f64 = -1.0717;
/// Edge length in pixels: the far corners are far outside the view.
const LENGTH_PX: f64 = 1000.0;

/// An edge direction in raster coordinates (y down).
fn dir(angle: f64) -> P2 {
    [angle.cos(), -angle.sin()]
}

/// The parallelogram in raster coordinates.
pub(crate) fn polygon() -> [P2; 4] {
    let (c, a, b) = (CORNER_PX, dir(ANGLE_1), dir(ANGLE_2));
    let l = LENGTH_PX;
    [
        c,
        [c[0] + l * a[0], c[1] + l * a[1]],
        [c[0] + l * (a[0] + b[0]), c[1] + l * (a[1] + b[1])],
        [c[0] + l * b[0], c[1] + l * b[1]],
    ]
}

/// The exact image: 1 minus each pixel's covered fraction.
pub(crate) fn expected() -> Vec<f64> {
    let poly = polygon();
    (0..SIZE * SIZE)
        .map(|k| 1.0 - rect_convex_area(Rect::pixel(k % SIZE, k / SIZE), &poly))
        .collect()
}

/// The edge image's scenes (one per replicate) and exact image, for `sampler`.
pub(crate) fn edge_image_pose(ctx: &Ctx, sampler: &str) -> Posed {
    let spp = ctx.pick(64, 256);
    // Full: 8 replicates (3488 edge pixels, 17 s at 16) keep the case under 10 s there.
    let reps = ctx.pick(4u64, 8);
    let px = VIEW / SIZE as f64;
    let half = SIZE as f64 / 2.0;
    // docs/conventions.md's raster: world x = (x − W/2)·px, y = (H/2 − y)·px.
    let point = |p: P2| [(p[0] - half) * px, (half - p[1]) * px, 0.0];
    let vector = |v: P2| [v[0] * LENGTH_PX * px, -v[1] * LENGTH_PX * px, 0.0];
    let scenes = (0..reps)
        .map(|r| {
            silhouette_scene(
                ctx,
                r,
                SIZE,
                spp,
                sampler,
                json!({"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": VIEW}),
                json!([{"type": "parallelogram", "corner": point(CORNER_PX),
                        "edge_a": vector(dir(ANGLE_1)), "edge_b": vector(dir(ANGLE_2)),
                        "material": "black"}]),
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
        title: format!("slanted edges and a corner, {sampler} {spp} spp"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::scenes::partly_covered;

    /// The profile test wants ≥ 170 pixels in each of its 4 bins (profile.rs).
    const MIN_TESTED: usize = 4 * 170;

    #[test]
    fn the_edges_cross_enough_pixels_for_the_profile_test_and_the_rest_is_0_or_1() {
        let ctx = Ctx::quick(3);
        let pose = edge_image_pose(&ctx, "jittered");
        let edge = pose.want.iter().filter(|&&w| partly_covered(w)).count();
        let black = pose.want.iter().filter(|&&w| w < 1e-9).count();
        eprintln!("{edge} edge pixels, {black} black, of {}", pose.want.len());
        assert!(edge * pose.scenes.len() >= MIN_TESTED, "{edge}");
        // The corner is inside the view, so both edges are (and the black region is large),
        // and every edge pixel is left of the centre column (what makes a mirrored image
        // black there).
        assert!(black > 3000, "{black}");
        assert!(
            (0..pose.want.len())
                .all(|k| !partly_covered(pose.want[k]) || k as u32 % SIZE < SIZE / 2)
        );
        // Far from the corner a pixel on edge 1 is covered as by its half-plane alone.
        // Its inner normal points towards the other edge's direction.
        let (a, b) = (dir(ANGLE_1), dir(ANGLE_2));
        let s = (a[1] * b[0] - a[0] * b[1]).signum();
        let n = [s * a[1], -s * a[0]];
        let c = n[0] * CORNER_PX[0] + n[1] * CORNER_PX[1];
        let x = 40u32;
        let y = (CORNER_PX[1] + (x as f64 + 0.5 - CORNER_PX[0]) * a[1] / a[0]) as u32;
        let half = snell_oracle::antialias::rect_halfplane_area(Rect::pixel(x, y), n, c);
        let k = (y * SIZE + x) as usize;
        assert!(partly_covered(pose.want[k]));
        assert!(
            (pose.want[k] - (1.0 - half)).abs() < 1e-12,
            "{} vs {half}",
            pose.want[k]
        );
    }
}
