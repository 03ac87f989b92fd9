//! PNG previews: exposure `2^stops`, then the sRGB transfer function (IEC 61966-2-1), then clamp
//! to [0, 1] and quantise to 8 bits.

use super::{WriteError, write_atomically};
use crate::render::Film;
use ::image::ImageEncoder;
use std::io;
use std::path::Path;

/// The sRGB encoding of a linear value in [0, 1].
pub fn srgb_encode(x: f64) -> f64 {
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

pub(super) fn to_u8(x: f64) -> u8 {
    (srgb_encode(x.clamp(0.0, 1.0)) * 255.0).round() as u8
}

/// Write the preview atomically. `exposure` is in stops.
pub fn write_png(path: &Path, film: &Film, exposure: f32) -> Result<(), WriteError> {
    let scale = 2f64.powf(exposure as f64);
    let mut buf = Vec::with_capacity(film.mean.len() * 3);
    for p in &film.mean {
        buf.extend([to_u8(p.x * scale), to_u8(p.y * scale), to_u8(p.z * scale)]);
    }
    write_atomically(path, |w| write_rgb8_png(w, film.width, film.height, &buf))
}

/// Encode 8-bit RGB rows as a PNG into `w` (the caller checks the flush).
pub fn write_rgb8_png(
    w: &mut impl io::Write,
    width: u32,
    height: u32,
    rgb: &[u8],
) -> io::Result<()> {
    ::image::codecs::png::PngEncoder::new(w)
        .write_image(rgb, width, height, ::image::ExtendedColorType::Rgb8)
        .map_err(io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_the_standard_at_known_points() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        assert!((srgb_encode(0.18) - 0.461_356).abs() < 1e-5);
        assert_eq!(to_u8(2.0), 255);
        assert_eq!(to_u8(-1.0), 0);
    }
}
