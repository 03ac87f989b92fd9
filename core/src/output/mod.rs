//! Image output: EXR (linear f32, unclamped, optional variance-of-mean channels) and PNG
//! previews (exposure, sRGB encoding, clamp). Every file is written atomically: to a temporary
//! file beside the target, then renamed, so a failed or interrupted write leaves nothing
//! half-written.

mod atomic;
mod exr_io;
pub mod npy;
mod png;

pub use atomic::write_atomically;
pub use exr_io::{ExrImage, read_exr, write_exr};
pub use png::{srgb_encode, write_png};

use crate::render::Film;
use std::path::Path;

/// Output format chosen from a file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Exr,
    Png,
}

impl Format {
    /// `.exr` or `.png` (case-insensitive); `None` otherwise.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "exr" => Some(Format::Exr),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// Write a film in the format its path names. `variance` adds the variance channels (EXR).
pub fn write_film(path: &Path, film: &Film, variance: bool, exposure: f32) -> std::io::Result<()> {
    match Format::from_path(path) {
        Some(Format::Exr) => write_exr(path, &ExrImage::from_film(film, variance)),
        Some(Format::Png) => write_png(path, film, exposure),
        None => Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "output must end in .exr or .png",
        )),
    }
}
