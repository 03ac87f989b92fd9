//! A render written straight to its output format: each band of f64 statistics from
//! [`render_banded`] is reduced at once to what the file stores: f32 EXR channels, compressed
//! and written to the file band by band (`exr_stream.rs`), or 8-bit sRGB for a PNG, so an
//! 8192 × 8192 PNG needs 192 MiB and an EXR one band, not the 3 GiB of an f64 film. The
//! values are the ones [`super::write_film`] would write: the same bits.

use super::exr_stream::{Band, stage_exr_streamed};
use super::png::{to_u8, write_rgb8_png};
use super::{Format, Staged, write_atomically};
use crate::render::{BAND_ROWS, PixelStats, render_banded};
use crate::scene::Scene;
use std::path::Path;
use std::time::Duration;

/// What [`render_to_file`] reports of a render it wrote.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rendered {
    /// Samples that came out NaN or infinite and were dropped (0 unless snell has a bug).
    pub non_finite: u64,
    /// Time spent rendering: the whole call less the time spent reducing, encoding and
    /// writing the bands and the file (what a renderer's own render call would time).
    pub rendering: Duration,
}

/// A zeroed vector of `n` values, or an error saying how much the `what` needed.
fn zeroed<T: Clone + Default>(n: usize, what: &str) -> Result<Vec<T>, String> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        format!(
            "cannot allocate the {what}: it needs {} MiB",
            (n * std::mem::size_of::<T>()) >> 20
        )
    })?;
    v.resize(n, T::default());
    Ok(v)
}

/// Render `scene` and write it to `path` (.exr or .png). Returns the count of dropped
/// non-finite samples and the time spent rendering. A failed allocation or write is an
/// error; nothing is left at `path`.
pub fn render_to_file(
    scene: &Scene,
    path: &Path,
    format: Format,
    variance: bool,
    exposure: f32,
    on_row: &(dyn Fn() + Sync),
) -> Result<Rendered, String> {
    match format {
        Format::Exr => exr_banded(scene, path, variance, on_row),
        Format::Png => png_banded(scene, path, exposure, on_row),
    }
}

/// The EXR, streamed: each band's f32 channels are compressed and written as soon as the band
/// is rendered, so memory is one band (plus the BVH), whatever the image size.
fn exr_banded(
    scene: &Scene,
    path: &Path,
    variance: bool,
    on_row: &(dyn Fn() + Sync),
) -> Result<Rendered, String> {
    // Bands must hold whole ZIP blocks of 16 scan lines.
    const _: () = assert!(BAND_ROWS.is_multiple_of(16));
    let s = scene.settings;
    let (width, height) = (s.width as usize, s.height as usize);
    let all = ["R", "G", "B", "variance.R", "variance.G", "variance.B"];
    let names = &all[..if variance { 6 } else { 3 }];
    let band_len = BAND_ROWS as usize * width;
    let mut planes = Vec::with_capacity(names.len());
    for _ in names {
        let mut v = zeroed::<f32>(band_len, "EXR band")?;
        v.clear();
        planes.push(v);
    }
    let mut non_finite = 0u64;
    let mut staged = Staged::new();
    let dof = variance.then(|| s.variance_dof());
    let mut rendering = Duration::ZERO;
    stage_exr_streamed(&mut staged, path, width, height, names, dof, |sink| {
        rendering = render_banded(scene, on_row, |first_row, band: &[PixelStats]| {
            planes.iter_mut().for_each(Vec::clear);
            for p in band {
                non_finite += p.non_finite as u64;
                // Channels R, G, B, then variance.R, .G, .B when present.
                for (c, plane) in planes.iter_mut().enumerate() {
                    plane.push(if c < 3 {
                        p.mean[c] as f32
                    } else {
                        p.var_of_mean[c - 3] as f32
                    });
                }
            }
            sink(Band {
                first_row: first_row as usize,
                rows: band.len() / width,
                planes: &planes,
            });
        });
    })
    .and_then(|()| staged.commit())
    .map(|()| Rendered {
        non_finite,
        rendering,
    })
    .map_err(|e| e.to_string())
}

/// The PNG: 8-bit sRGB after exposure (`2^stops`), kept whole (3 bytes a pixel) until the
/// encoder writes it.
fn png_banded(
    scene: &Scene,
    path: &Path,
    exposure: f32,
    on_row: &(dyn Fn() + Sync),
) -> Result<Rendered, String> {
    let s = scene.settings;
    let n = s.width as usize * s.height as usize;
    let mut rgb = zeroed::<u8>(3 * n, "PNG image")?;
    let scale = 2f64.powf(exposure as f64);
    let mut non_finite = 0u64;
    let rendering = render_banded(scene, on_row, |first_row, band: &[PixelStats]| {
        let at = first_row as usize * s.width as usize;
        for (k, p) in band.iter().enumerate() {
            non_finite += p.non_finite as u64;
            for c in 0..3 {
                rgb[3 * (at + k) + c] = to_u8(p.mean[c] * scale);
            }
        }
    });
    write_atomically(path, |w| write_rgb8_png(w, s.width, s.height, &rgb))
        .map(|()| Rendered {
            non_finite,
            rendering,
        })
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::write_film;
    use crate::render::render;

    #[test]
    fn banded_output_has_the_bits_of_the_whole_film_written() {
        let scene_path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes/aa_9spp.json");
        let scene = crate::scene::load_with_overrides(&scene_path, Some(4), None, Some(7)).unwrap();
        let dir = std::env::temp_dir().join(format!("snell-banded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let film = render(&scene, &|| {});
        for (name, format, variance, exposure) in [
            ("a.exr", Format::Exr, true, 0.0),
            ("b.exr", Format::Exr, false, 0.0),
            ("c.png", Format::Png, false, 1.5),
        ] {
            let (whole, banded) = (dir.join(format!("w-{name}")), dir.join(name));
            write_film(&whole, &film, variance, exposure).unwrap();
            let r = render_to_file(&scene, &banded, format, variance, exposure, &|| {}).unwrap();
            assert_eq!(r.non_finite, film.non_finite);
            assert!(
                std::fs::read(&whole).unwrap() == std::fs::read(&banded).unwrap(),
                "{name} differs"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
