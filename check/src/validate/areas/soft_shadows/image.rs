//! The penumbra posed as an image (`soft_shadows.penumbra.image`): an orthographic camera looks
//! straight down at a diffuse floor lit by the one-sided *sheared* parallelogram light (edges
//! not perpendicular) and shadowed by a sheared parallelogram occluder parallel to it. The
//! camera sits between the floor and the occluder, so it sees the floor only (neither the
//! occluder nor the light). A pixel's expected value is the box-filtered floor radiance over
//! its footprint, `albedo/π · E_visible(x)` by Lambert's polygon formula
//! (`snell_oracle::penumbra`), integrated by Gauss–Legendre between the lines where the
//! integrand's derivative jumps ([`pixel`]).
//!
//! The test reads the penumbra only: pixels whose expected value differs from both the umbra's
//! (0) and the fully lit value of the same pixel (the image without the occluder) by more than
//! [`crate::validate::scenes::PENUMBRA_EPS`]. Its pixels depend on the light's area, shape and
//! position, the visibility estimate and the diffuse BRDF, at every penumbra depth at once.

use super::{ALBEDO, Edges, LIGHT_A, LIGHT_B_SHEARED, LIGHT_CORNER, RADIANCE, oracle_light, v3};
use crate::validate::areas::antialiasing::pooled_where;
use crate::validate::case::Case;
use crate::validate::scenes::{Posed, penumbra_pixels};
use crate::validate::suite::Ctx;
use rayon::prelude::*;
use serde_json::json;
use snell_oracle::penumbra::{ParallelogramLight, diffuse_radiance};
use snell_oracle::quadrature::{GaussLegendre, V3, integrate_breaks};

/// Image side (pixels) and the height of the orthographic view (world units).
pub(crate) const SIZE: u32 = 48;
const VIEW: f64 = 2.4;
/// The view's centre on the floor, left of the shadow's centre (x ≈ 0.3, under the light's
/// centre `c + (a + b)/2`): the view holds the shadow's left part only, so the penumbra it
/// tests is not symmetric about the shadow and a light moved sideways (sampled as the
/// rectangle on `a` and `b`'s perpendicular part, `light-edges-perpendicular`) changes the
/// pooled mean instead of raising one side as much as it lowers the other.
const CENTRE: [f64; 2] = [-0.4, 0.0];
/// The camera's height: below the occluder (y = 0.6), so camera rays start under it and see
/// the floor only.
const EYE_Y: f64 = 0.5;
/// The occluder: parallel to the light (in y = 0.6), its edges sheared like the light's but
/// by other angles, so no shadow edge is parallel to an image axis.
const OCC_CORNER: [f64; 3] = [-0.1, 0.6, -0.335];
const OCC_A: [f64; 3] = [0.7, 0.0, 0.12];
const OCC_B: [f64; 3] = [0.1, 0.0, 0.55];
/// Gauss–Legendre order per axis on each smooth piece of a pixel (see [`pixel`]); the unit
/// test shows the change from half this order is below 10⁻³ of a pixel's standard error
/// (measured: the order-4 rule is within 2·10⁻¹¹ of the order-8 one, 3·10⁻⁹ of a pixel's
/// standard error at the quick profile).
pub(crate) const ORDER: usize = 8;

fn light() -> ParallelogramLight {
    oracle_light(Edges::Sheared)
}

/// This view's own occluder (not the point cases'), for the oracle.
fn occluder() -> [V3; 4] {
    let (c, a, b) = (v3(OCC_CORNER), v3(OCC_A), v3(OCC_B));
    [c, c + a, c + a + b, c + b]
}

/// The floor point seen at raster point `(x, y)` (docs/conventions.md: raster x to the right,
/// y down; the camera looks down −y with up −z, so raster x is world +x and raster y world +z).
fn floor_point(x: f64, y: f64) -> V3 {
    let px = VIEW / SIZE as f64;
    let half = SIZE as f64 / 2.0;
    V3::new(
        CENTRE[0] + (x - half) * px,
        0.0,
        CENTRE[1] + (y - half) * px,
    )
}

const UP: V3 = V3 {
    x: 0.0,
    y: 1.0,
    z: 0.0,
};

/// Exact floor radiance at raster point `(x, y)`, with or without the occluder.
fn radiance_at(x: f64, y: f64, occluded: bool) -> f64 {
    let p = floor_point(x, y);
    let e = if occluded {
        light()
            .irradiance_occluded(p, UP, &occluder())
            .expect("occluder parallel to the light")
    } else {
        light().irradiance(p, UP)
    };
    diffuse_radiance(ALBEDO, e)
}

/// The occluder's corners seen from floor point `p` and projected onto the light's plane, in
/// the light's `(ξ1, ξ2)` coordinates (where the light is the unit square).
fn shadow_xi(p: V3) -> [[f64; 2]; 4] {
    let l = light();
    let (a, b) = (l.edge_a, l.edge_b);
    let nl = a.cross(b);
    let (aa, ab, bb) = (a.dot(a), a.dot(b), b.dot(b));
    let det = aa * bb - ab * ab;
    let h_l = (l.corner - p).dot(nl);
    occluder().map(|o| {
        let q = p + (o - p) * (h_l / (o - p).dot(nl));
        let d = q - l.corner;
        let (da, db) = (d.dot(a), d.dot(b));
        [(bb * da - ab * db) / det, (aa * db - ab * da) / det]
    })
}

/// Where, along the floor segment seen from raster point `from` to `to` (parameter `t ∈ [0, 1]`),
/// the visible part of the light changes shape: an occluder corner's projection crosses the
/// line of a light edge, or a light corner crosses the line of a projected occluder edge. The
/// floor, occluder and light are parallel, so along the segment the projected occluder only
/// translates (linearly in `t`) and every such event is one root of a linear function of `t`.
/// Between events the irradiance is analytic (Lambert's formula of a polygon whose vertices
/// move smoothly); at them only its derivative jumps. Returns `0`, the events, `1`.
fn breaks(from: [f64; 2], to: [f64; 2]) -> Vec<f64> {
    let (p0, p1) = (
        shadow_xi(floor_point(from[0], from[1])),
        shadow_xi(floor_point(to[0], to[1])),
    );
    let mut t = vec![0.0, 1.0];
    let mut root = |f0: f64, f1: f64| {
        if (f0 < 0.0) != (f1 < 0.0) && f0 != f1 {
            t.push(f0 / (f0 - f1));
        }
    };
    for i in 0..4 {
        for c in 0..2 {
            for level in [0.0, 1.0] {
                root(p0[i][c] - level, p1[i][c] - level);
            }
        }
        let e = [p0[(i + 1) % 4][0] - p0[i][0], p0[(i + 1) % 4][1] - p0[i][1]];
        for q in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
            let side = |p: [f64; 2]| e[0] * (q[1] - p[1]) - e[1] * (q[0] - p[0]);
            root(side(p0[i]), side(p1[i]));
        }
    }
    t
}

/// Pixel `(i, j)`'s box-filtered floor radiance: `∫∫ L dx dy` over the pixel as an outer
/// integral over rows `y` and an inner one over `x`, each split at [`breaks`] (the inner at the
/// row's events; the outer at the events along the pixel's left and right sides, where an
/// event line enters or leaves the row) and integrated piece by piece by Gauss–Legendre of
/// order `order`, so the rule never straddles a kink.
pub(crate) fn pixel(i: u32, j: u32, order: usize) -> f64 {
    let rule = GaussLegendre::new(order);
    let (x0, y0) = (i as f64, j as f64);
    let (x1, y1) = (x0 + 1.0, y0 + 1.0);
    let mut outer: Vec<f64> = breaks([x0, y0], [x0, y1]);
    outer.extend(breaks([x1, y0], [x1, y1]));
    let outer: Vec<f64> = outer.into_iter().map(|t| y0 + t).collect();
    integrate_breaks(&rule, &outer, |y| {
        let inner: Vec<f64> = breaks([x0, y], [x1, y])
            .into_iter()
            .map(|t| x0 + t)
            .collect();
        integrate_breaks(&rule, &inner, |x| radiance_at(x, y, true))
    })
}

/// The box-filtered image with the occluder ([`pixel`] at `order`).
pub(crate) fn expected(order: usize) -> Vec<f64> {
    (0..SIZE * SIZE)
        .into_par_iter()
        .map(|k| pixel(k % SIZE, k / SIZE, order))
        .collect()
}

/// The box-filtered image without the occluder (each pixel's fully lit value): the integrand
/// is analytic over the pixel, so Gauss–Legendre needs no breaks.
pub(crate) fn unoccluded() -> Vec<f64> {
    let rule = GaussLegendre::new(ORDER);
    let n = SIZE as usize;
    (0..n * n)
        .into_par_iter()
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            rule.integrate_2d([i, i + 1.0], [j, j + 1.0], |x, y| radiance_at(x, y, false))
        })
        .collect()
}

/// The penumbra image's scenes (one per replicate), exact image and fully lit image.
pub(crate) fn penumbra_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(16, 64);
    Posed {
        spp,
        size: SIZE,
        want: expected(ORDER),
        lit: Some(unoccluded()),
        tested: None,
        scenes: scenes(ctx, spp, true),
        title: format!("penumbra of a sheared light, jittered {spp} spp"),
    }
}

/// The same view without the occluder (`soft_shadows.unoccluded.image`): every pixel is lit
/// by the whole sheared light, its expected value the box-filtered `albedo/π · E` of Lambert's
/// formula ([`unoccluded`]); the test reads every pixel.
pub(crate) fn unoccluded_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(16, 64);
    Posed {
        spp,
        size: SIZE,
        want: unoccluded(),
        lit: None,
        tested: None,
        scenes: scenes(ctx, spp, false),
        title: format!("floor under a sheared light, jittered {spp} spp"),
    }
}

/// One scene per replicate, with or without the occluder.
fn scenes(ctx: &Ctx, spp: u32, occluded: bool) -> Vec<serde_json::Value> {
    let reps = ctx.pick(3u64, 8);
    let rgb = |v: f64| [v, v, v];
    (0..reps)
        .map(|r| {
            let mut objects = vec![
                json!({"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}),
            ];
            if occluded {
                objects.push(json!({"type": "parallelogram", "corner": OCC_CORNER,
                                    "edge_a": OCC_A, "edge_b": OCC_B, "material": "floor"}));
            }
            json!({
            "render": {"width": SIZE, "height": SIZE, "spp": spp, "sampler": "jittered",
                       "seed": ctx.sub_seed(r), "max_depth": 1},
            "camera": {"projection": "orthographic", "eye": [CENTRE[0], EYE_Y, CENTRE[1]],
                       "look_at": [CENTRE[0], 0.0, CENTRE[1]], "up": [0, 0, -1],
                       "height": VIEW},
            "background": [0, 0, 0],
            "materials": {"floor": {"type": "diffuse", "albedo": rgb(ALBEDO)}},
            "lights": [{"type": "parallelogram", "corner": LIGHT_CORNER, "edge_a": LIGHT_A,
                        "edge_b": LIGHT_B_SHEARED, "radiance": rgb(RADIANCE)}],
            "objects": objects
            })
        })
        .collect()
}

/// Pooled z over every pixel of every replicate of the unoccluded view. `perturb` scales the
/// oracle.
pub fn unoccluded_image(ctx: &Ctx, perturb: f64) -> Case {
    let pose = unoccluded_pose(ctx);
    let every = vec![true; pose.want.len()];
    pooled_where(&pose, &every, perturb, ctx.alpha, "lit")
}

/// Pooled z over the penumbra pixels of every replicate. `perturb` scales the oracle.
pub fn penumbra_image(ctx: &Ctx, perturb: f64) -> Case {
    let pose = penumbra_pose(ctx);
    pooled_where(
        &pose,
        &penumbra_pixels(&pose),
        perturb,
        ctx.alpha,
        "penumbra",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::scenes::{PENUMBRA_EPS, build, render_all};

    /// The quadrature's error (bounded by the change from half the order) must stay below this
    /// share of a tested pixel's standard error at the quick profile (the smallest the suite
    /// renders), so the expected image biases no test.
    const QUADRATURE_SHARE: f64 = 1e-3;

    #[test]
    fn the_unoccluded_image_is_converged_and_brighter_than_the_shadowed_one() {
        // Halving the order moves no pixel by more than a part in 10⁹ of its value (the
        // integrand is analytic over each pixel), and no shadowed pixel exceeds its lit value.
        let lit = unoccluded();
        let rule = GaussLegendre::new(ORDER / 2);
        let n = SIZE as usize;
        for k in (0..n * n).step_by(37) {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            let half =
                rule.integrate_2d([i, i + 1.0], [j, j + 1.0], |x, y| radiance_at(x, y, false));
            assert!(
                (half - lit[k]).abs() <= 1e-9 * lit[k],
                "pixel {k}: {half} vs {}",
                lit[k]
            );
        }
        let shadowed = expected(ORDER);
        assert!(shadowed.iter().zip(&lit).all(|(s, l)| *s <= l + 1e-12));
        assert!(lit.iter().all(|l| *l > 0.0), "the whole view is lit");
    }

    #[test]
    fn the_image_has_umbra_penumbra_and_fully_lit_pixels() {
        let pose = penumbra_pose(&Ctx::quick(7));
        let lit = pose.lit.as_ref().unwrap();
        let pen = penumbra_pixels(&pose).iter().filter(|&&b| b).count();
        let umbra = pose.want.iter().filter(|&&w| w <= PENUMBRA_EPS).count();
        let full = pose
            .want
            .iter()
            .zip(lit)
            .filter(|(w, l)| (*w - *l).abs() <= PENUMBRA_EPS)
            .count();
        eprintln!(
            "penumbra {pen}, umbra {umbra}, fully lit {full} of {}",
            pose.want.len()
        );
        assert!(
            pen > 400 && umbra > 20 && full > 500,
            "{pen} {umbra} {full}"
        );
    }

    #[test]
    fn the_quadrature_error_is_far_below_a_pixels_standard_error() {
        let pose = penumbra_pose(&Ctx::quick(7));
        let keep = penumbra_pixels(&pose);
        let coarse = expected(ORDER / 2);
        let change = pose
            .want
            .iter()
            .zip(&coarse)
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|((f, c), _)| (f - c).abs())
            .fold(0.0, f64::max);
        // A pixel's standard error at the quick profile: the spread of one replicate's
        // penumbra pixels about their expected values.
        let img = render_all(&build(pose.scenes[0].clone())).mean;
        let d: Vec<f64> = (0..keep.len())
            .filter(|&k| keep[k])
            .map(|k| img[k].x - pose.want[k])
            .collect();
        let sigma = (d.iter().map(|e| e * e).sum::<f64>() / d.len() as f64).sqrt();
        eprintln!(
            "max change order {ORDER} vs {}: {change:.3e}; pixel stderr {sigma:.3e}; ratio {:.3e}",
            ORDER / 2,
            change / sigma
        );
        assert!(change < QUADRATURE_SHARE * sigma, "{change} vs {sigma}");
    }

    /// The midpoint rule on 64² points is off by `O(64⁻²)` times the slope jumps at the kinks:
    /// measured 1.7·10⁻⁷ from the split rule here; this bounds it with room.
    const MIDPOINT_64_TOL: f64 = 1e-6;

    /// The midpoint rule on `sub²` points of pixel `(i, j)`: no breaks, error `O(sub⁻²)`.
    fn midpoint(i: u32, j: u32, sub: usize) -> f64 {
        let mut s = 0.0;
        for b in 0..sub {
            for a in 0..sub {
                let x = i as f64 + (a as f64 + 0.5) / sub as f64;
                let y = j as f64 + (b as f64 + 0.5) / sub as f64;
                s += radiance_at(x, y, true);
            }
        }
        s / (sub * sub) as f64
    }

    #[test]
    fn the_split_rule_agrees_with_a_fine_midpoint_rule() {
        let pose = penumbra_pose(&Ctx::quick(7));
        let keep = penumbra_pixels(&pose);
        // Every 7th penumbra pixel, against the midpoint rule on 64² points.
        let mut worst = 0.0f64;
        for k in (0..keep.len()).filter(|&k| keep[k]).step_by(7) {
            let m = midpoint(k as u32 % SIZE, k as u32 / SIZE, 64);
            worst = worst.max((m - pose.want[k]).abs());
        }
        eprintln!("max |midpoint 64² − split Gauss–Legendre|: {worst:.3e}");
        assert!(worst < MIDPOINT_64_TOL, "{worst}");
    }
}
