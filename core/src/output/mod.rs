//! Image output: EXR (linear f32, unclamped, optional variance-of-mean channels) and PNG
//! previews (exposure, sRGB encoding, clamp). Every file is written atomically and checked to
//! the end: to a temporary file beside the target, flushed, synced, then renamed, so a failed
//! or interrupted write (a full disk included) leaves nothing half-written; outputs are refused
//! when they name an input ([`refuse_overwrite`]).

mod atomic;
mod banded;
mod clobber;
mod exr_io;
mod exr_stream;
pub mod npy;
mod png;

pub use atomic::{Staged, WriteError, write_atomically};
pub use banded::{Rendered, render_to_file};
pub use clobber::refuse_overwrite;
pub use exr_io::{
    ExrImage, MAX_EXR_SAMPLES, MAX_IMAGE_PIXELS, VARIANCE_DOF_ATTRIBUTE, encode_exr, read_exr,
    stage_exr, write_exr,
};
pub use png::{srgb_encode, write_png, write_rgb8_png};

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
pub fn write_film(
    path: &Path,
    film: &Film,
    variance: bool,
    exposure: f32,
) -> Result<(), WriteError> {
    match Format::from_path(path) {
        Some(Format::Exr) => write_exr(path, &ExrImage::from_film(film, variance)),
        Some(Format::Png) => write_png(path, film, exposure),
        None => Err(WriteError {
            path: path.to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "output must end in .exr or .png",
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn image_size_limit_is_the_render_limit() {
        assert_eq!(super::MAX_IMAGE_PIXELS, crate::scene::build::MAX_PIXELS);
    }
}
