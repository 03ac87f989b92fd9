//! Soft shadows (FCG 13.4.2): a diffuse floor under a one-sided square light, with and without a
//! thin occluder parallel to the light. A ray aimed straight down at receiver point `p` is
//! shaded by the tracer's integrator with its light sample sets; the oracle is Lambert's
//! polygon irradiance, exact also in the penumbra (`snell_oracle::penumbra`).
//!
//! Cases: pooled over many receiver points (one estimate each), per point over replicate seeds
//! (every point unbiased, Šidák over the points), and the grid ("N point lights")
//! approximation, which must show its bias where the distribution estimator shows none.
//!
//! The `sheared` cases use a light whose edges are *not* perpendicular (`b` leans 31° towards
//! `a`): its area `|a × b|` differs from `|a||b|` by 17 %, and sampling it as the rectangle on
//! `a` and `b`'s perpendicular part moves the light by 0.3 in x, which changes the irradiance
//! of points on either side of it by tens of per cent in opposite directions (the per-point
//! case sees that even where a pooled mean might partly cancel).
//!
//! `penumbra.image` (module `image`) poses the sheared light's penumbra as a box-filtered image
//! of the floor seen by an orthographic camera, the exact per-pixel values integrated from the
//! same oracle; `snell conformance` exports it to other renderers.

mod decorrelation;
mod image;
mod sides;

use crate::validate::case::{Case, Panel, test};
use crate::validate::scenes::{Pixels, build};
use crate::validate::stat;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use glam::Vec3A;
use rayon::prelude::*;
use serde_json::json;
use snell_core::math::Ray;
use snell_core::scene::Scene;
use snell_oracle::penumbra::{ParallelogramLight, diffuse_radiance};
use snell_oracle::quadrature::V3;

const ALBEDO: f64 = 0.8;
const RADIANCE: f64 = 3.0;
const LIGHT_CORNER: [f64; 3] = [-0.5, 2.0, -0.5];
const LIGHT_A: [f64; 3] = [1.0, 0.0, 0.0];
const LIGHT_B: [f64; 3] = [0.0, 0.0, 1.0];
/// The sheared light's second edge: same `a`, same height, `a × b` still straight down, so the
/// occluder stays parallel to it.
const LIGHT_B_SHEARED: [f64; 3] = [0.6, 0.0, 1.0];
const OCC_CORNER: [f64; 3] = [-0.2, 1.0, -3.0];
const OCC_A: [f64; 3] = [0.4, 0.0, 0.0];
const OCC_B: [f64; 3] = [0.0, 0.0, 6.0];
/// The grid approximation must be off by at least this fraction of the peak radiance somewhere
/// in the penumbra (a 2 × 2 grid is off by ~25%; a correct estimator by 0 in expectation).
pub(crate) const GRID_BIAS_MIN: f64 = 0.05;
/// Largest error the grid of point lights may have against its own exact value (the oracle's
/// midpoint sum), relative to the peak radiance: the tracer sums `g²` f32 terms, each good to a
/// few ulps (about 1e-6 in all at g = 3), while a misplaced, misweighted or missing cell moves
/// the sum by at least a few per cent of a cell's share (1/g² = 11 % of the light).
pub(crate) const GRID_TOLERANCE: f64 = 1e-4;
/// Receivers whose shadow segments pass closer than this to the occluder's edge are skipped:
/// there the tracer's f32 shadow ray may see a grid point on either side of the edge.
pub(crate) const GRID_MARGIN: f64 = 1e-4;

pub(crate) use image::{penumbra_pose, unoccluded_pose};

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("soft_shadows.unoccluded.pooled", Kind::Null, |c| {
            pooled(c, false, 0.0)
        }),
        CaseDef::new("soft_shadows.penumbra.pooled", Kind::Null, |c| {
            pooled(c, true, 0.0)
        }),
        CaseDef::new("soft_shadows.unoccluded.per_point", Kind::Null, |c| {
            per_point(c, false, 0.0)
        }),
        CaseDef::new("soft_shadows.penumbra.per_point", Kind::Null, |c| {
            per_point(c, true, 0.0)
        }),
        CaseDef::new("soft_shadows.sheared.pooled", Kind::Null, |c| {
            pooled_edges(c, Edges::Sheared, true, 0.0)
        }),
        CaseDef::new("soft_shadows.sheared.per_point", Kind::Null, |c| {
            per_point_edges(c, Edges::Sheared, true, 0.0)
        }),
        CaseDef::new("soft_shadows.unoccluded.image", Kind::Null, |c| {
            image::unoccluded_image(c, 0.0)
        }),
        CaseDef::new("soft_shadows.penumbra.image", Kind::Null, |c| {
            image::penumbra_image(c, 0.0)
        }),
        CaseDef::new(
            "soft_shadows.one_sided.behind",
            Kind::Deterministic,
            sides::behind_one_sided,
        ),
        CaseDef::new(
            "soft_shadows.two_sided.pooled",
            Kind::Null,
            sides::two_sided_pooled,
        ),
        CaseDef::new("soft_shadows.grid.biased", Kind::Deterministic, |_| {
            grid_biased(2)
        }),
        CaseDef::new("soft_shadows.grid.exact", Kind::Deterministic, |_| {
            grid_exact(3)
        }),
        CaseDef::new(
            "soft_shadows.sample_sets.decorrelated",
            Kind::Null,
            decorrelation::decorrelated,
        ),
    ]
}

fn v3(a: [f64; 3]) -> V3 {
    V3::from_array(a)
}

/// The light's edges: the unit square, or the parallelogram sheared along `a`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Edges {
    Rectangle,
    Sheared,
}

impl Edges {
    fn b(self) -> [f64; 3] {
        match self {
            Edges::Rectangle => LIGHT_B,
            Edges::Sheared => LIGHT_B_SHEARED,
        }
    }
}

/// The scene with the square light; `shadow` is `distribution` or `grid` (with `grid_n`).
pub(crate) fn scene(occluded: bool, shadow: &str, grid_n: u32, spp: u32, seed: u64) -> Scene {
    scene_edges(Edges::Rectangle, occluded, shadow, grid_n, spp, seed)
}

/// The scene with the light of `edges`.
fn scene_edges(
    edges: Edges,
    occluded: bool,
    shadow: &str,
    grid_n: u32,
    spp: u32,
    seed: u64,
) -> Scene {
    let mut objects = vec![
        json!({"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                                  "material": "floor"}),
    ];
    if occluded {
        objects.push(
            json!({"type": "parallelogram", "corner": OCC_CORNER, "edge_a": OCC_A,
                            "edge_b": OCC_B, "material": "floor"}),
        );
    }
    let mut l = json!({"type": "parallelogram", "corner": LIGHT_CORNER, "edge_a": LIGHT_A,
                       "edge_b": edges.b(), "radiance": [RADIANCE, RADIANCE, RADIANCE],
                       "shadow": shadow});
    if shadow == "grid" {
        l["grid_n"] = json!(grid_n);
    }
    build(json!({
        "render": {"width": 1, "height": 1, "spp": spp, "sampler": "jittered", "seed": seed,
                   "max_depth": 0},
        "camera": {"eye": [0, 5, 5], "look_at": [0, 0, 0]},
        "background": [0, 0, 0],
        "materials": {"floor": {"type": "diffuse", "albedo": [ALBEDO, ALBEDO, ALBEDO]}},
        "lights": [l],
        "objects": objects
    }))
}

/// Exact radiance leaving the floor at `p` toward any direction, under the square light.
pub(crate) fn oracle(p: V3, occluded: bool) -> f64 {
    oracle_edges(Edges::Rectangle, p, occluded)
}

/// The one-sided light of `edges`, for the oracle.
pub(crate) fn oracle_light(edges: Edges) -> ParallelogramLight {
    ParallelogramLight {
        corner: v3(LIGHT_CORNER),
        edge_a: v3(LIGHT_A),
        edge_b: v3(edges.b()),
        radiance: RADIANCE,
        two_sided: false,
    }
}

/// The occluder's corners, for the oracle.
pub(crate) fn occluder() -> [V3; 4] {
    let (c, a, b) = (v3(OCC_CORNER), v3(OCC_A), v3(OCC_B));
    [c, c + a, c + a + b, c + b]
}

/// Exact radiance leaving the floor at `p` under the light of `edges`.
fn oracle_edges(edges: Edges, p: V3, occluded: bool) -> f64 {
    let light = oracle_light(edges);
    let n = V3::new(0.0, 1.0, 0.0);
    let e = if occluded {
        light
            .irradiance_occluded(p, n, &occluder())
            .expect("occluder parallel to the light")
    } else {
        light.irradiance(p, n)
    };
    diffuse_radiance(ALBEDO, e)
}

/// An `n × n` grid of receiver points across the penumbra (x ∈ [−1.2, 1.2], z ∈ [−0.6, 0.6]).
fn points(n: usize) -> Vec<V3> {
    let mut v = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let x = -1.2 + 2.4 * (i as f64 + 0.5) / n as f64;
            let z = -0.6 + 1.2 * (j as f64 + 0.5) / n as f64;
            v.push(V3::new(x, 0.0, z));
        }
    }
    v
}

/// Estimates at each point of the floor, each seen by a ray going down into it.
fn estimate(scene: &Scene, pts: &[V3]) -> Vec<f64> {
    estimate_from(scene, pts, 1.0)
}

/// Estimates at each point (stream `pixel = index`), each seen by a vertical ray arriving from
/// above (`side = 1`) or from below (`side = −1`).
fn estimate_from(scene: &Scene, pts: &[V3], side: f32) -> Vec<f64> {
    let px = Pixels::new(scene);
    pts.par_iter()
        .enumerate()
        .map(|(k, p)| {
            let target = Vec3A::new(p.x as f32, p.y as f32, p.z as f32);
            let ray = Ray::new(
                target + Vec3A::new(0.0, 0.5 * side, 0.0),
                Vec3A::new(0.0, -0.5 * side, 0.0),
            );
            px.along(&ray, k as u64).x
        })
        .collect()
}

/// Pooled z over `n²` points, one estimate each, under the square light. `perturb` scales the
/// oracle.
pub fn pooled(ctx: &Ctx, occluded: bool, perturb: f64) -> Case {
    pooled_edges(ctx, Edges::Rectangle, occluded, perturb)
}

/// [`pooled`] under the light of `edges`.
fn pooled_edges(ctx: &Ctx, edges: Edges, occluded: bool, perturb: f64) -> Case {
    let n = ctx.pick(32, 64);
    let spp = ctx.pick(64, 256);
    let pts = points(n);
    let sc = scene_edges(edges, occluded, "distribution", 0, spp, ctx.seed);
    let est = estimate(&sc, &pts);
    let orc: Vec<f64> = pts
        .iter()
        .map(|p| oracle_edges(edges, *p, occluded))
        .collect();
    super::antialiasing::pooled(&est, &orc, 1.0 + perturb, ctx.alpha)
        .samples((pts.len() * spp as usize) as u64)
        .note(format!("{} points × {spp} spp", pts.len()))
        .panel(Panel {
            title: format!(
                "floor radiance at {n}×{n} points, {}{}",
                if occluded { "penumbra" } else { "unoccluded" },
                if edges == Edges::Sheared {
                    ", sheared light"
                } else {
                    ""
                }
            ),
            width: n as u32,
            height: n as u32,
            render: est,
            oracle: orc,
        })
}

/// Per point: `R` replicate estimates with independent seeds; a one-sample t-test per point
/// (R − 1 df) against its oracle, combined by Šidák: `p = 1 − (1 − p_min)^P`. Square light.
pub fn per_point(ctx: &Ctx, occluded: bool, perturb: f64) -> Case {
    per_point_edges(ctx, Edges::Rectangle, occluded, perturb)
}

/// [`per_point`] under the light of `edges`.
fn per_point_edges(ctx: &Ctx, edges: Edges, occluded: bool, perturb: f64) -> Case {
    let n = 8;
    let reps = ctx.pick(24u64, 64);
    let spp = 64;
    let pts = points(n);
    let runs: Vec<Vec<f64>> = (0..reps)
        .map(|r| {
            let sc = scene_edges(edges, occluded, "distribution", 0, spp, ctx.sub_seed(r));
            estimate(&sc, &pts)
        })
        .collect();
    let mut worst = (0.0f64, 1.0f64, 0.0, 0.0, 0.0);
    for (k, p) in pts.iter().enumerate() {
        let xs: Vec<f64> = runs.iter().map(|r| r[k]).collect();
        let (m, se) = stat::mean_se(&xs);
        let o = oracle_edges(edges, *p, occluded) * (1.0 + perturb);
        let t = if se > 0.0 { (m - o) / se } else { 0.0 };
        let pv = stat::t_two_sided_p(t, reps as f64 - 1.0);
        if pv < worst.1 {
            worst = (t, pv, o, m, se);
        }
    }
    let (t, p_min, o, m, se) = worst;
    let p = 1.0 - (1.0 - p_min).powi(pts.len() as i32);
    let mut c = Case::custom(test::PER_PIXEL_T);
    c.oracle = o;
    c.estimate = m;
    c.stderr = se;
    c.statistic = t;
    c.p_value = p;
    c.pass = p >= ctx.alpha;
    c.samples(pts.len() as u64 * reps * spp as u64)
        .note(format!(
            "{} points × {reps} replicates × {spp} spp; worst point shown",
            pts.len()
        ))
}

/// The grid of point lights against its exact value: the midpoint sum over the `g × g` cell
/// centres with visibility (`snell_oracle::penumbra::ParallelogramLight::grid_irradiance`),
/// which is what a correct grid estimator computes. Deterministic, so the largest error over
/// the receivers, relative to the peak, must be within [`GRID_TOLERANCE`]. `grid.biased` checks
/// that the grid is the biased method it is meant to be; this one checks it is the right
/// biased method (its weight `A/g²`, cell centres, radiance and cosines).
pub fn grid_exact(grid_n: u32) -> Case {
    let pts = points(16);
    let est = estimate(&scene(true, "grid", grid_n, 1, 0), &pts);
    let light = oracle_light(Edges::Rectangle);
    let occ = occluder();
    let up = V3::new(0.0, 1.0, 0.0);
    let grid: Vec<_> = pts
        .iter()
        .map(|p| light.grid_irradiance(*p, up, &occ, grid_n as usize))
        .collect();
    let orc: Vec<f64> = grid
        .iter()
        .map(|g| diffuse_radiance(ALBEDO, g.irradiance))
        .collect();
    let peak = orc.iter().fold(0.0f64, |a, b| a.max(*b));
    let mut skipped = 0;
    let (mut k, mut worst) = (0, 0.0f64);
    for (i, (e, o)) in est.iter().zip(&orc).enumerate() {
        if grid[i].margin < GRID_MARGIN {
            skipped += 1;
            continue;
        }
        let err = (e - o).abs() / peak;
        if err > worst || err.is_nan() {
            (k, worst) = (i, err);
        }
    }
    Case::tolerance(orc[k], est[k], worst, GRID_TOLERANCE)
        .samples((pts.len() - skipped) as u64)
        .note(format!(
            "{grid_n}×{grid_n} point lights against their midpoint sum, {} receivers \
             ({skipped} grazing an edge skipped); max error / peak, worst shown",
            pts.len() - skipped
        ))
}

/// The grid approximation in the penumbra: deterministic for a fixed ray, so its bias is the
/// plain difference from the oracle; it must exceed [`GRID_BIAS_MIN`] of the peak radiance.
pub fn grid_biased(grid_n: u32) -> Case {
    let pts = points(16);
    let est = estimate(&scene(true, "grid", grid_n, 1, 0), &pts);
    let orc: Vec<f64> = pts.iter().map(|p| oracle(*p, true)).collect();
    let peak = orc.iter().fold(0.0f64, |a, b| a.max(*b));
    let (k, bias) = est
        .iter()
        .zip(&orc)
        .map(|(e, o)| (e - o).abs() / peak)
        .enumerate()
        .fold((0, 0.0), |a, (k, b)| if b > a.1 { (k, b) } else { a });
    let mut c = Case::custom(test::BIAS_SHOWN);
    c.oracle = orc[k];
    c.estimate = est[k];
    c.statistic = bias;
    c.pass = bias >= GRID_BIAS_MIN;
    c.p_value = if c.pass { 0.0 } else { 1.0 };
    c.samples(pts.len() as u64).note(format!(
        "{grid_n}×{grid_n} point lights: max bias {:.1}% of peak (needs ≥ {:.0}%)",
        100.0 * bias,
        100.0 * GRID_BIAS_MIN
    ))
}
