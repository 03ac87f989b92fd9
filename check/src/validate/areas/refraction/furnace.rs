//! A glass sphere in a furnace (`refraction.sphere.furnace`): an orthographic view of a
//! dielectric sphere (exact Fresnel, stochastic split, Beer absorption inside) in a constant
//! environment of radiance 1, at `max_depth` 2. A clear sphere at unbounded depth would be
//! invisible (every path escapes and sees 1); the depth limit and the absorption make each
//! pixel's value depend on the index, the Fresnel reflectance at every angle, the chord
//! lengths and the depth count (`snell_oracle::furnace`: `R + (1 − R)² a^{2r cos θt}` here).
//!
//! Each pixel's expected value is the oracle's radiance box-filtered over the pixel by
//! Gauss–Legendre in coordinates where it is smooth up to the rim
//! (`snell_oracle::furnace::rect_disk_integral`). The test reads every pixel the sphere's
//! silhouette touches, rim pixels included (the image is continuous across the rim, where
//! `R → 1`), pooled over independent replicates.

use crate::validate::areas::antialiasing::pooled_where;
use crate::validate::case::Case;
use crate::validate::scenes::Posed;
use crate::validate::suite::Ctx;
use rayon::prelude::*;
use serde_json::json;
use snell_oracle::antialias::{Rect, rect_disk_area};
use snell_oracle::furnace::FurnaceSphere;

/// Image side (pixels).
pub(crate) const SIZE: u32 = 72;
/// The silhouette's radius in pixels and its centre in raster coordinates: off the image's
/// centre in both axes (so a mirrored or shifted camera moves the disk off its mask).
const RADIUS_PX: f64 = 29.3;
const CENTRE_PX: [f64; 2] = [35.6, 36.9];
/// The sphere's radius in world units (the chords' lengths scale with it).
const RADIUS: f64 = 1.0;
/// Index: crown glass. At `max_depth` 2 the pooled mean moves by −3.6·10⁻³·(Δn/2 %), which
/// the quick profile resolves at z ≈ 7 against a renderer's one-lobe sampling noise.
const IOR: f64 = 1.5;
/// Beer: the fraction left per unit distance (chords up to the diameter, 2: at least 81 %
/// left), mild enough to keep the image sensitive to the index (absorption lowers the
/// reflected-versus-transmitted contrast the index controls).
const ATTENUATION: f64 = 0.9;
/// The reflected ray (level 1) and the first refraction out (level 2) are traced; the ray an
/// inner reflection spawns (level 3) is not.
const MAX_DEPTH: u32 = 2;
/// Gauss–Legendre order of the pixel quadrature: within 3·10⁻⁸ of order 64 on rim pixels
/// (the oracle's tests), far below a pixel's standard error.
pub(crate) const ORDER: usize = 16;

fn world_per_pixel() -> f64 {
    RADIUS / RADIUS_PX
}

/// The oracle's sphere.
pub(crate) fn oracle() -> FurnaceSphere {
    FurnaceSphere {
        ior: IOR,
        attenuation: ATTENUATION,
        radius: RADIUS,
        max_depth: MAX_DEPTH,
        background: 1.0,
    }
}

/// Pixels the silhouette touches (any covered area).
pub(crate) fn touched() -> Vec<bool> {
    (0..SIZE * SIZE)
        .map(|k| rect_disk_area(Rect::pixel(k % SIZE, k / SIZE), CENTRE_PX, RADIUS_PX) > 1e-9)
        .collect()
}

/// The box-filtered image at Gauss–Legendre `order`.
pub(crate) fn expected(order: usize) -> Vec<f64> {
    let s = oracle();
    (0..SIZE * SIZE)
        .into_par_iter()
        .map(|k| s.pixel(Rect::pixel(k % SIZE, k / SIZE), CENTRE_PX, RADIUS_PX, order))
        .collect()
}

/// The furnace's scenes (one per replicate), exact image and mask.
pub(crate) fn furnace_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(6u64, 8);
    let px = world_per_pixel();
    let half = SIZE as f64 / 2.0;
    // docs/conventions.md's raster: world x = (x − W/2)·px, y = (H/2 − y)·px.
    let centre = [(CENTRE_PX[0] - half) * px, (half - CENTRE_PX[1]) * px, 0.0];
    let a = [ATTENUATION; 3];
    let scenes = (0..reps)
        .map(|r| {
            json!({
            "render": {"width": SIZE, "height": SIZE, "spp": spp, "sampler": "jittered",
                       "seed": ctx.sub_seed(r), "max_depth": MAX_DEPTH},
            "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": SIZE as f64 * px},
            "background": [1, 1, 1],
            "materials": {"glass": {"type": "dielectric", "ior": IOR, "attenuation": a,
                                    "fresnel": "exact", "split": "stochastic"}},
            "objects": [{"type": "sphere", "center": centre, "radius": RADIUS,
                         "material": "glass"}]
            })
        })
        .collect();
    Posed {
        spp,
        size: SIZE,
        want: expected(ORDER),
        lit: None,
        tested: Some(touched()),
        scenes,
        title: format!("glass sphere in a furnace, jittered {spp} spp"),
    }
}

/// Pooled z over the touched pixels of every replicate. `perturb` scales the oracle.
pub fn furnace(ctx: &Ctx, perturb: f64) -> Case {
    let pose = furnace_pose(ctx);
    let keep = pose
        .tested
        .as_deref()
        .expect("the furnace names its pixels");
    pooled_where(&pose, keep, perturb, ctx.alpha, "sphere")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::scenes::{build, render_all};

    /// The quadrature's error (bounded by the change from half the order) must stay below this
    /// share of a tested pixel's standard error at the quick profile.
    const QUADRATURE_SHARE: f64 = 1e-3;

    #[test]
    fn the_mask_is_the_disk_and_its_rim_and_the_quadrature_is_far_below_the_noise() {
        let pose = furnace_pose(&Ctx::quick(7));
        let keep = pose.tested.as_ref().unwrap();
        let n = keep.iter().filter(|&&b| b).count();
        // πr² ≈ 2697 plus the rim's partly covered pixels (≈ 2πr ≈ 184).
        assert!((2700..3000).contains(&n), "{n}");
        for (k, &w) in pose.want.iter().enumerate() {
            if !keep[k] {
                assert_eq!(w, 1.0, "untouched pixel {k} is the background");
            }
        }
        let coarse = expected(ORDER / 2);
        let change = (0..keep.len())
            .filter(|&k| keep[k])
            .map(|k| (pose.want[k] - coarse[k]).abs())
            .fold(0.0, f64::max);
        let img = render_all(&build(pose.scenes[0].clone())).mean;
        let d: Vec<f64> = (0..keep.len())
            .filter(|&k| keep[k])
            .map(|k| img[k].x - pose.want[k])
            .collect();
        let sigma = (d.iter().map(|e| e * e).sum::<f64>() / d.len() as f64).sqrt();
        eprintln!(
            "{n} pixels; max change order {ORDER} vs {}: {change:.3e}; pixel stderr {sigma:.3e}",
            ORDER / 2
        );
        assert!(change < QUADRATURE_SHARE * sigma, "{change} vs {sigma}");
    }

    #[test]
    fn mitsuba_gets_an_absorbing_interior_the_exterior_index_1_and_one_more_depth() {
        use crate::conformance::translate_mitsuba::{Mistranslation, Options, to_mitsuba};
        let pose = furnace_pose(&Ctx::quick(7));
        let x = to_mitsuba(&pose.scenes[0], &Options::default()).unwrap();
        assert!(x.contains(r#"<integrator type="volpath"><integer name="max_depth" value="3"/>"#));
        assert!(
            x.contains(r#"<float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>"#)
        );
        let sigma = -ATTENUATION.ln();
        assert!(x.contains(&format!(
            r#"name="sigma_t" value="{sigma}, {sigma}, {sigma}""#
        )));
        assert!(x.contains(r#"<ref name="interior" id="medium_0"/>"#));
        assert!(x.contains(r#"<emitter type="constant"><rgb name="radiance" value="1, 1, 1"/>"#));
        let wrong = Options {
            wrong: Some(Mistranslation::Ior),
            ..Options::default()
        };
        assert!(
            to_mitsuba(&pose.scenes[0], &wrong)
                .unwrap()
                .contains(r#"name="int_ior" value="1.53""#)
        );
    }
}
