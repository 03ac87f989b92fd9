//! Deterministic parallel rendering: every pixel is a pure function of (scene, settings, seed,
//! pixel), computed by rayon over rows and assembled in order, so any thread count gives the
//! same bits. Rows are rendered in bands of [`BAND_ROWS`] and handed to a consumer in order, so
//! a caller that stores less than the f64 statistics (an f32 EXR, an 8-bit PNG) needs memory
//! for its own storage and one band, not for the whole f64 film.

mod film;
mod plan;

pub use film::Film;
pub use plan::Plan;

use crate::integrator::{Integrator, SampleCtx, SetBuffers};
use crate::light::Light;
use crate::sampling::{PixelSampler, dim};
use crate::scene::Scene;
use glam::{DVec3, Vec2};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Rows per band of [`render_banded`]: enough rows to keep every core busy, few enough that a
/// band of an 8192-wide image is 32 MiB of statistics.
pub(crate) const BAND_ROWS: u32 = 64;

/// Render `scene` with its settings into an f64 film. `on_row` is called once per finished row
/// (any thread). Panics if the film cannot be allocated (use [`try_render`] for user input).
pub fn render(scene: &Scene, on_row: &(dyn Fn() + Sync)) -> Film {
    try_render(scene, on_row).unwrap_or_else(|e| panic!("{e}"))
}

/// [`render`], with a failed allocation of the film reported as an error saying how much it
/// needed.
pub(crate) fn try_render(scene: &Scene, on_row: &(dyn Fn() + Sync)) -> Result<Film, String> {
    let s = scene.settings;
    let mut film = Film::try_new(s.width, s.height)?;
    film.variance_dof = Some(s.variance_dof());
    render_banded(scene, on_row, |first_row, band| {
        let at = first_row as usize * s.width as usize;
        for (k, p) in band.iter().enumerate() {
            film.mean[at + k] = p.mean;
            film.var_of_mean[at + k] = p.var_of_mean;
            film.non_finite += p.non_finite as u64;
        }
    });
    Ok(film)
}

/// Render `scene` band by band: `consume(first_row, pixels)` receives each band of up to
/// [`BAND_ROWS`] rows (row-major), in order from the top, on the calling thread. Returns the
/// time spent rendering, which leaves out the time in `consume` (e.g. compressing and writing
/// the band).
pub(crate) fn render_banded(
    scene: &Scene,
    on_row: &(dyn Fn() + Sync),
    mut consume: impl FnMut(u32, &[PixelStats]),
) -> Duration {
    let start = Instant::now();
    let mut consuming = Duration::ZERO;
    let s = scene.settings;
    let integrator = Integrator::new(scene);
    let plan = Plan::of(scene);
    let area_lights = scene
        .lights
        .iter()
        .filter(|l| matches!(l, Light::Area(_)))
        .count() as u32;
    let width = s.width as usize;
    let mut band = Vec::new();
    for first in (0..s.height).step_by(BAND_ROWS as usize) {
        let rows = BAND_ROWS.min(s.height - first);
        band.clear();
        band.resize(rows as usize * width, PixelStats::default());
        band.par_chunks_mut(width.max(1)).enumerate().for_each_init(
            PixelScratch::default,
            |scratch, (r, row)| {
                let j = first + r as u32;
                for (i, px) in row.iter_mut().enumerate() {
                    *px = render_pixel_with(
                        scratch,
                        scene,
                        &integrator,
                        &plan,
                        area_lights,
                        i as u32,
                        j,
                    );
                }
                on_row();
            },
        );
        let t = Instant::now();
        consume(first, &band);
        consuming += t.elapsed();
    }
    start.elapsed().saturating_sub(consuming)
}

/// Mean, variance of the mean and the count of non-finite samples of one pixel.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PixelStats {
    pub mean: DVec3,
    pub(crate) var_of_mean: DVec3,
    pub non_finite: u32,
}

/// The box-filtered estimate of pixel `(i, j)`: the mean of its samples, in f64, and the
/// variance of that mean (docs/conventions.md#variance-of-the-mean):
/// - from the `B = spp / batch` batch means `m_b` when `B ≥ 2`:
///   `Σ (m_b − m̄)² / (B (B − 1))`, unbiased because batches are independent and identically
///   distributed whatever the stratification inside them;
/// - zero for a regular-sampler pixel that drew no random number (lens, time, light, glossy or
///   split): it is deterministic;
/// - with one batch, the samples' `s² / spp`, the variance of an independent-sample mean (an
///   overestimate for stratified samples; validate's cases render so and never read it).
pub fn render_pixel(
    scene: &Scene,
    integrator: &Integrator,
    plan: &Plan,
    area_lights: u32,
    i: u32,
    j: u32,
) -> PixelStats {
    let mut scratch = PixelScratch::default();
    render_pixel_with(&mut scratch, scene, integrator, plan, area_lights, i, j)
}

/// The buffers a pixel's sample sets are drawn into, kept from pixel to pixel within each of
/// a render's rayon jobs (so at least once per band and thread): the values are regenerated
/// for every pixel, only the allocations are reused.
#[derive(Debug, Default)]
struct PixelScratch {
    pixel: Vec<Vec2>,
    lens: Vec<Vec2>,
    time: Vec<Vec2>,
    sets: SetBuffers,
}

/// [`render_pixel`], drawing the pixel's sets into `scratch`.
fn render_pixel_with(
    scratch: &mut PixelScratch,
    scene: &Scene,
    integrator: &Integrator,
    plan: &Plan,
    area_lights: u32,
    i: u32,
    j: u32,
) -> PixelStats {
    let s = scene.settings;
    let sampler = PixelSampler {
        kind: s.sampler,
        spp: s.spp,
        batch: s.batch_size().clamp(1, s.spp.max(1)),
        seed: s.seed,
        pixel: j as u64 * s.width as u64 + i as u64,
    };
    let PixelScratch {
        pixel,
        lens,
        time,
        sets,
    } = scratch;
    sampler.pixel_set_into(pixel);
    let pixel_set = &*pixel;
    let lens_set = plan.lens.then(|| {
        sampler.dimension_set_into(dim::LENS, lens);
        &*lens
    });
    let time_set = plan.time.then(|| {
        sampler.dimension_set_into(dim::TIME, time);
        &*time
    });
    let mut ctx = SampleCtx::reusing(&sampler, area_lights, std::mem::take(sets));
    let m = sampler.batch as usize;
    let mut sum = DVec3::ZERO;
    let mut sum2 = DVec3::ZERO;
    let (mut batch_sum, mut means_sum, mut means_sum2) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    let mut non_finite = 0;
    for (k, p) in pixel_set.iter().enumerate() {
        ctx.k = k;
        let lens = match &lens_set {
            Some(_) if crate::mutant::active(crate::mutant::Mutant::LensCorrelated) => *p,
            Some(v) => v[k],
            None => Vec2::ZERO,
        };
        let time = time_set.as_ref().map_or(0.0, |v| v[k].x);
        let ray = scene.camera.ray(i as f32 + p.x, j as f32 + p.y, lens, time);
        let l = integrator.li(&ray, 0, &mut ctx).as_dvec3();
        // No NaN or Inf may reach a pixel: count and drop (tests assert the count is zero).
        let l = if l.is_finite() {
            l
        } else {
            non_finite += 1;
            DVec3::ZERO
        };
        sum += l;
        sum2 += l * l;
        batch_sum += l;
        if (k + 1).is_multiple_of(m) {
            let b = batch_sum / m as f64;
            means_sum += b;
            means_sum2 += b * b;
            batch_sum = DVec3::ZERO;
        }
    }
    let n = pixel_set.len() as f64;
    let drew = ctx.drew();
    *sets = ctx.into_buffers();
    let mean = sum / n;
    let batches = sampler.batches() as f64;
    let deterministic = s.sampler == crate::scene::format::SamplerKind::Regular
        && lens_set.is_none()
        && time_set.is_none()
        && !drew;
    let var_of_mean = if deterministic {
        DVec3::ZERO
    } else if batches > 1.0 {
        let mb = means_sum / batches;
        ((means_sum2 - batches * mb * mb) / (batches - 1.0)).max(DVec3::ZERO) / batches
    } else if n > 1.0 {
        ((sum2 - n * mean * mean) / (n - 1.0)).max(DVec3::ZERO) / n
    } else {
        DVec3::ZERO
    };
    PixelStats {
        mean,
        var_of_mean,
        non_finite,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A render reuses its set buffers from pixel to pixel, and still gives every pixel the
    /// bits of `render_pixel` drawing fresh sets: nothing of an earlier pixel's sets (or its
    /// `drew` flag) is read. The scenes draw different dimensions in different pixels (glossy
    /// bounces on some surfaces only, an area light's dimension, lens and shutter sets), in
    /// batches of 4 samples; the regular sampler's pixels that draw nothing must keep a zero
    /// variance beside those that draw glossy dimensions.
    #[test]
    fn reused_sample_buffers_give_every_pixel_the_bits_of_fresh_ones() {
        use crate::scene::format::SamplerKind;
        for (name, sampler) in [
            ("glossy", None),
            ("glossy", Some(SamplerKind::Regular)),
            ("soft_shadow", None),
            ("dof", None),
            ("motion", None),
        ] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("../fixtures/scenes/{name}.json"));
            let scene =
                crate::scene::load_with_overrides(&path, Some(16), sampler, Some(5)).unwrap();
            let s = scene.settings;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap();
            let film = pool.install(|| render(&scene, &|| {}));
            let (integrator, plan) = (Integrator::new(&scene), Plan::of(&scene));
            let lights = scene
                .lights
                .iter()
                .filter(|l| matches!(l, Light::Area(_)))
                .count() as u32;
            for j in (0..s.height).step_by(3) {
                for i in 0..s.width {
                    let p = render_pixel(&scene, &integrator, &plan, lights, i, j);
                    let at = (j * s.width + i) as usize;
                    assert_eq!(film.mean[at], p.mean, "{name} {sampler:?} ({i}, {j})");
                    assert_eq!(
                        film.var_of_mean[at], p.var_of_mean,
                        "{name} {sampler:?} ({i}, {j})"
                    );
                }
            }
        }
    }
}
