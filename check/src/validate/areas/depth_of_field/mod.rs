//! Depth of field (FCG 13.4.3): a perspective thin-lens camera focused at distance 3 looks at a
//! straight emitting edge at distance 5 (a light covering `x ≥ 0` on a black background). Each
//! pixel's expected value is the exact defocused edge-spread profile integrated over the pixel
//! (`snell_oracle::dof::ThinLens::pixel_edge_spread`), for square and disk apertures.
//!
//! `disk.edge_image` (module `image`) poses a black parallelogram's defocused edge, oblique and
//! cut by the image's left border, as a whole image with its exact expected values; `snell
//! conformance` exports it to other renderers.

mod columns;
mod image;

pub(crate) use image::edge_image_pose;

use crate::validate::case::{Case, Panel};
use crate::validate::scenes::{Pixels, build, light};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use rayon::prelude::*;
use serde_json::json;
use snell_core::scene::Scene;
use snell_oracle::antialias::Rect;
use snell_oracle::dof::{LensShape, RasterCamera, ThinLens};

/// Image side in pixels.
pub(crate) const SIZE: u32 = 64;
const VFOV: f64 = 40.0;
const APERTURE: f64 = 1.5;
const FOCUS: f64 = 3.0;
const DEPTH: f64 = 5.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("depth_of_field.edge.disk", Kind::Null, |c| {
            edge(c, "disk", 0.0)
        }),
        CaseDef::new("depth_of_field.edge.square", Kind::Null, |c| {
            edge(c, "square", 0.0)
        }),
        CaseDef::new("depth_of_field.edge.per_column", Kind::Null, |c| {
            columns::dof_columns(c, "square")
        }),
        CaseDef::new("depth_of_field.edge.disk_per_column", Kind::Null, |c| {
            columns::dof_columns(c, "disk")
        }),
        CaseDef::new("depth_of_field.disk.edge_image", Kind::Null, |c| {
            image::edge_image(c, 0.0)
        }),
    ]
}

/// The exact pixel-integrated edge-spread profile of this area's scene, per column (the edge
/// is vertical: x = 0 at depth 5, so a pixel's expectation depends on its column; image-plane
/// normal m = (1, 0), line m·q = 0, covered side u ≥ 0), and the columns the blur reaches
/// (profile strictly inside (0, 1)).
pub(crate) fn edge_profile(shape: &str) -> (Vec<f64>, Vec<u32>) {
    let lens = ThinLens {
        shape: if shape == "disk" {
            LensShape::Disk
        } else {
            LensShape::Square
        },
        size: APERTURE,
        focus_distance: FOCUS,
    };
    let cam = RasterCamera {
        width: SIZE,
        height: SIZE,
        vfov_deg: VFOV,
    };
    let profile: Vec<f64> = (0..SIZE)
        .into_par_iter()
        .map(|i| lens.pixel_edge_spread(&cam, Rect::pixel(i, 0), DEPTH, [1.0, 0.0], 0.0))
        .collect();
    let cols = (0..SIZE)
        .filter(|&i| profile[i as usize] > 1e-9 && profile[i as usize] < 1.0 - 1e-9)
        .collect();
    (profile, cols)
}

/// This area's scene: the emitting half-plane `x ≥ 0` behind a `shape` thin lens, jittered.
pub(crate) fn edge_scene(shape: &str, spp: u32, seed: u64) -> Scene {
    let big = 100.0;
    build(json!({
        "render": {"width": SIZE, "height": SIZE, "spp": spp, "sampler": "jittered",
                   "seed": seed, "max_depth": 0},
        "camera": {"eye": [0, 0, DEPTH], "look_at": [0, 0, 0], "vfov": VFOV,
                   "lens": {"shape": shape, "size": APERTURE, "focus_distance": FOCUS}},
        "background": [0, 0, 0],
        "lights": [light([0.0, -big, 0.0], [big, 0.0, 0.0], [0.0, 2.0 * big, 0.0], 1.0)]
    }))
}

/// The defocused edge: pooled z over the pixels of the columns the blur reaches, with
/// `reps` independent renders. `perturb` scales the oracle (power checks only).
pub fn edge(ctx: &Ctx, shape: &str, perturb: f64) -> Case {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(2u64, 8);
    let (profile, cols) = edge_profile(shape);
    let mut est = Vec::new();
    let mut orc = Vec::new();
    let mut panel = None;
    for r in 0..reps {
        let scene = edge_scene(shape, spp, ctx.sub_seed(r));
        let px = Pixels::new(&scene);
        let vals: Vec<(u32, u32, f64)> = (0..SIZE)
            .into_par_iter()
            .flat_map_iter(|j| {
                let px = &px;
                cols.iter().map(move |&i| (i, j, px.pixel(i, j).mean.x))
            })
            .collect();
        for &(i, _, v) in &vals {
            est.push(v);
            orc.push(profile[i as usize]);
        }
        if panel.is_none() {
            let w = cols.len() as u32;
            let mut img = vec![0.0; (w * SIZE) as usize];
            let mut oimg = vec![0.0; (w * SIZE) as usize];
            for &(i, j, v) in &vals {
                let k = (j * w + (i - cols[0])) as usize;
                img[k] = v;
                oimg[k] = profile[i as usize];
            }
            panel = Some(Panel {
                title: format!("defocused edge, {shape} lens (blurred columns)"),
                width: w,
                height: SIZE,
                render: img,
                oracle: oimg,
            });
        }
    }
    let n = est.len();
    super::antialiasing::pooled(&est, &orc, 1.0 + perturb, ctx.alpha)
        .samples(n as u64 * spp as u64)
        .note(format!(
            "{} blurred columns, {n} pixels × {spp} spp",
            cols.len()
        ))
        .panel(panel.expect("one replicate"))
}
