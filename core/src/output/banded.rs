//! A render written straight to its output format: each band of f64 statistics from
//! [`render_banded`] is reduced at once to what the file stores (f32 EXR channels, or 8-bit
//! sRGB for a PNG), so an 8192 × 8192 PNG needs 192 MiB, not the 3 GiB of an f64 film. The
//! values are the ones [`super::write_film`] would write: the same bits.

use super::exr_io::ExrImage;
use super::exr_io::stage_exr_owned;
use super::png::{to_u8, write_rgb8_png};
use super::{Format, Staged, WriteError, write_atomically};
use crate::render::{PixelStats, render_banded};
use crate::scene::Scene;
use std::path::Path;

/// What the output file keeps of each pixel.
#[derive(Debug)]
enum Store {
    /// `R`, `G`, `B` and, with variance, `variance.R/G/B`, each row-major.
    Exr(Vec<Vec<f32>>),
    /// sRGB bytes after exposure (`2^stops`).
    Png { rgb: Vec<u8>, scale: f64 },
}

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
/// non-finite samples. A failed allocation or write is an error; nothing is left at `path`.
pub fn render_to_file(
    scene: &Scene,
    path: &Path,
    format: Format,
    variance: bool,
    exposure: f32,
    on_row: &(dyn Fn() + Sync),
) -> Result<u64, String> {
    let s = scene.settings;
    let n = s.width as usize * s.height as usize;
    let mut store = match format {
        Format::Exr => {
            let k = if variance { 6 } else { 3 };
            let mut ch = Vec::with_capacity(k);
            for _ in 0..k {
                ch.push(zeroed::<f32>(n, "EXR channels")?);
            }
            Store::Exr(ch)
        }
        Format::Png => Store::Png {
            rgb: zeroed::<u8>(3 * n, "PNG image")?,
            scale: 2f64.powf(exposure as f64),
        },
    };
    let mut non_finite = 0u64;
    render_banded(scene, on_row, |first_row, band: &[PixelStats]| {
        let at = first_row as usize * s.width as usize;
        for (k, p) in band.iter().enumerate() {
            non_finite += p.non_finite as u64;
            match &mut store {
                Store::Exr(ch) => {
                    // Channels R, G, B, then variance.R, .G, .B when present.
                    for (c, channel) in ch.iter_mut().enumerate() {
                        channel[at + k] = if c < 3 {
                            p.mean[c] as f32
                        } else {
                            p.var_of_mean[c - 3] as f32
                        };
                    }
                }
                Store::Png { rgb, scale } => {
                    for c in 0..3 {
                        rgb[3 * (at + k) + c] = to_u8(p.mean[c] * *scale);
                    }
                }
            }
        }
    });
    let done = |r: Result<(), WriteError>| r.map(|()| non_finite).map_err(|e| e.to_string());
    match store {
        Store::Exr(ch) => {
            let names = ["R", "G", "B", "variance.R", "variance.G", "variance.B"];
            let img = ExrImage {
                width: s.width as usize,
                height: s.height as usize,
                channels: names.iter().map(|n| n.to_string()).zip(ch).collect(),
            };
            let mut staged = Staged::new();
            done(stage_exr_owned(&mut staged, path, img).and_then(|()| staged.commit()))
        }
        Store::Png { rgb, .. } => done(write_atomically(path, |w| {
            write_rgb8_png(w, s.width, s.height, &rgb)
        })),
    }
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
            let nf = render_to_file(&scene, &banded, format, variance, exposure, &|| {}).unwrap();
            assert_eq!(nf, film.non_finite);
            assert!(
                std::fs::read(&whole).unwrap() == std::fs::read(&banded).unwrap(),
                "{name} differs"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
