//! Antialiasing (FCG 13.4.1): box-filtered pixels across a straight edge and a disk are
//! unbiased estimates of the exact covered area (`snell_oracle::antialias`).
//!
//! Edge scene: an orthographic camera looks at a two-sided light of radiance 1 covering the
//! half-plane on one side of a slanted line, on a black background, so a pixel's expected value
//! is the exact fraction of it the half-plane covers. Only pixels the edge crosses are rendered.
//! Edge image (`edge_image`): a black parallelogram with its corner in view, two slanted edges
//! crossing whole rendered images; the exact value of a pixel is 1 minus its covered fraction.
//! Disk scene: a black sphere (mirror of reflectance 0) on a white background; orthographically
//! its silhouette is a disk of its radius.

mod edge_image;
mod regular;

pub(crate) use edge_image::edge_image_pose;

use crate::validate::case::{Case, test};
use crate::validate::scenes::{
    Pixels, Posed, build, light, partly_covered, replicates_where, silhouette_scene,
};
use crate::validate::stat;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use rayon::prelude::*;
use serde_json::json;
use snell_core::scene::Scene;
use snell_oracle::antialias::{Rect, rect_disk_area, rect_halfplane_area};

/// Image side of the edge scene: the edge crosses about 1.3 × this many pixels.
const EDGE_IMAGE: u32 = 1024;
/// Angle of the edge's normal (radians): irrational against the pixel grid.
const EDGE_ANGLE: f64 = 0.4142;
/// World height of the orthographic view (so world units per pixel = this / image side).
const VIEW: f64 = 2.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("antialiasing.edge.random", Kind::Null, |c| {
            edge(c, "random", 0.0)
        }),
        CaseDef::new("antialiasing.edge.jittered", Kind::Null, |c| {
            edge(c, "jittered", 0.0)
        }),
        CaseDef::new("antialiasing.edge.image", Kind::Null, |c| {
            edge_image(c, "jittered", 0.0)
        }),
        CaseDef::new("antialiasing.edge.image_random", Kind::Null, |c| {
            edge_image(c, "random", 0.0)
        })
        .full_only(),
        CaseDef::new("antialiasing.disk.jittered", Kind::Null, |c| {
            disk(c, "jittered", 0.0)
        }),
        CaseDef::new("antialiasing.disk.random", Kind::Null, |c| {
            disk(c, "random", 0.0)
        })
        .full_only(),
        CaseDef::new("antialiasing.regular.exact", Kind::Deterministic, |_| {
            regular::regular_exact()
        }),
    ]
}

/// The edge scene and the exact coverage of each pixel the edge crosses.
pub(crate) struct EdgeSetup {
    pub(crate) scene: Scene,
    /// `(i, j, coverage)` for every pixel with `0 < coverage < 1`.
    pub(crate) pixels: Vec<(u32, u32, f64)>,
}

/// The slanted-edge scene with `spp` samples of `sampler`.
pub(crate) fn edge_setup(sampler: &str, spp: u32, seed: u64) -> EdgeSetup {
    let n = [EDGE_ANGLE.cos(), EDGE_ANGLE.sin()];
    let c = 0.0137; // offset of the line n·(x, y) = c from the view's centre
    let e = [-n[1], n[0]];
    let p0 = [c * n[0], c * n[1]];
    let big = 100.0;
    let scene = build(json!({
        "render": {"width": EDGE_IMAGE, "height": EDGE_IMAGE, "spp": spp, "sampler": sampler,
                   "seed": seed, "max_depth": 0},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": VIEW},
        "background": [0, 0, 0],
        "lights": [light([p0[0] - big * e[0], p0[1] - big * e[1], 0.0],
                         [2.0 * big * e[0], 2.0 * big * e[1], 0.0],
                         [big * n[0], big * n[1], 0.0], 1.0)]
    }));
    // World (u, v) = (α x + β, γ y + δ) in raster coordinates (docs/conventions.md's raster convention).
    let s = VIEW / 2.0;
    let h = EDGE_IMAGE as f64;
    let (alpha, beta, gamma, delta) = (2.0 * s / h, -s, -2.0 * s / h, s);
    let nr = [n[0] * alpha, n[1] * gamma];
    let cr = c - n[0] * beta - n[1] * delta;
    let norm = nr[0].hypot(nr[1]);
    let mut pixels = Vec::new();
    for j in 0..EDGE_IMAGE {
        for i in 0..EDGE_IMAGE {
            // Pixels farther than half a diagonal from the line are not crossed by it.
            let d = (nr[0] * (i as f64 + 0.5) + nr[1] * (j as f64 + 0.5) - cr) / norm;
            if d.abs() > 0.75 {
                continue;
            }
            let a = rect_halfplane_area(Rect::pixel(i, j), nr, cr);
            if a > 1e-9 && a < 1.0 - 1e-9 {
                pixels.push((i, j, a));
            }
        }
    }
    EdgeSetup { scene, pixels }
}

/// Render the listed pixels (grey means), in parallel, in order.
pub(crate) fn render_list(scene: &Scene, list: &[(u32, u32, f64)]) -> Vec<f64> {
    let px = Pixels::new(scene);
    list.par_iter()
        .map(|&(i, j, _)| px.pixel(i, j).mean.x)
        .collect()
}

/// Pooled z-test of `estimate − oracle` over pixels (independent streams, so the spread
/// between pixels estimates the variance of their mean).
pub(crate) fn pooled(est: &[f64], oracle: &[f64], scale: f64, alpha: f64) -> Case {
    let d: Vec<f64> = est.iter().zip(oracle).map(|(e, o)| e - o * scale).collect();
    let (md, se) = stat::mean_se(&d);
    let mo = oracle.iter().sum::<f64>() / oracle.len() as f64 * scale;
    Case::z(test::POOLED_Z, mo, mo + md, se, alpha)
}

/// Edge pixels: random or jittered estimates of coverage are unbiased. `perturb` scales the
/// oracle (power checks only).
pub fn edge(ctx: &Ctx, sampler: &str, perturb: f64) -> Case {
    let spp = ctx.pick(64, 256);
    let setup = edge_setup(sampler, spp, ctx.seed);
    let est = render_list(&setup.scene, &setup.pixels);
    let oracle: Vec<f64> = setup.pixels.iter().map(|p| p.2).collect();
    let n = est.len();
    pooled(&est, &oracle, 1.0 + perturb, ctx.alpha)
        .samples((n as u64) * spp as u64)
        .note(format!("{n} edge pixels × {spp} spp"))
}

/// The edge image: jittered or random coverage of a black parallelogram's two slanted edges and
/// corner over every pixel they cross, whole images (`edge_image`).
pub fn edge_image(ctx: &Ctx, sampler: &str, perturb: f64) -> Case {
    pooled_replicates(&edge_image_pose(ctx, sampler), perturb, ctx.alpha, "edge")
}

/// Disk scene side (pixels) and the silhouette radius in pixels.
const DISK_IMAGE: u32 = 96;
const DISK_RADIUS_PX: f64 = 37.3;

/// Disk: jittered or random coverage of a sphere's silhouette over every pixel it touches.
pub fn disk(ctx: &Ctx, sampler: &str, perturb: f64) -> Case {
    pooled_replicates(&disk_pose(ctx, sampler), perturb, ctx.alpha, "silhouette")
}

/// [`pooled`] over the partly covered pixels of every replicate of `pose` (`what` names them
/// in the note). `perturb` scales the oracle.
pub(crate) fn pooled_replicates(pose: &Posed, perturb: f64, alpha: f64, what: &str) -> Case {
    let keep: Vec<bool> = pose.want.iter().map(|&w| partly_covered(w)).collect();
    pooled_where(pose, &keep, perturb, alpha, what)
}

/// [`pooled`] over the pixels `k` with `keep[k]` of every replicate of `pose` (`what` names
/// them in the note). `perturb` scales the oracle.
pub(crate) fn pooled_where(
    pose: &Posed,
    keep: &[bool],
    perturb: f64,
    alpha: f64,
    what: &str,
) -> Case {
    let rep = replicates_where(pose, keep);
    let (n, spp) = (rep.estimate.len(), pose.spp);
    pooled(&rep.estimate, &rep.oracle, 1.0 + perturb, alpha)
        .samples(n as u64 * spp as u64)
        .note(format!("{n} {what} pixels × {spp} spp"))
        .panel(rep.panel)
}

/// The disk case's scenes (one per replicate) and exact image.
pub(crate) fn disk_pose(ctx: &Ctx, sampler: &str) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(4u64, 16);
    let px_world = VIEW / DISK_IMAGE as f64;
    let centre_px = [47.9, 48.35];
    let centre = [
        (centre_px[0] - DISK_IMAGE as f64 / 2.0) * px_world,
        (DISK_IMAGE as f64 / 2.0 - centre_px[1]) * px_world,
    ];
    let want: Vec<f64> = (0..DISK_IMAGE * DISK_IMAGE)
        .map(|k| {
            let pixel = Rect::pixel(k % DISK_IMAGE, k / DISK_IMAGE);
            1.0 - rect_disk_area(pixel, centre_px, DISK_RADIUS_PX)
        })
        .collect();
    let scenes = (0..reps)
        .map(|r| {
            silhouette_scene(
                ctx,
                r,
                DISK_IMAGE,
                spp,
                sampler,
                json!({"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": VIEW}),
                json!([{"type": "sphere", "center": [centre[0], centre[1], 0.0],
                        "radius": DISK_RADIUS_PX * px_world, "material": "black"}]),
            )
        })
        .collect();
    Posed {
        spp,
        size: DISK_IMAGE,
        want,
        lit: None,
        tested: None,
        scenes,
        title: format!("disk silhouette, {sampler} {spp} spp"),
    }
}
