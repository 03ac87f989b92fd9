//! OpenEXR through the `exr` crate. Channels `R`, `G`, `B` hold linear radiance (f32,
//! unclamped); with `--variance`, `variance.R`, `variance.G`, `variance.B` hold the per-pixel
//! variance of the mean (from the pixel's batch means: docs/conventions.md#variance-of-the-mean),
//! and the layer attribute [`VARIANCE_DOF_ATTRIBUTE`] (an `int`) their degrees of freedom.

use super::{Staged, WriteError};
use crate::render::Film;
use exr::prelude::*;
use std::io;
use std::path::Path;

/// Largest image read or written, in pixels: 2^26 (8192 × 8192), the render limit
/// (`scene::build::MAX_PIXELS`).
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// Largest EXR read, in samples (pixels × channels): an 8192 × 8192 render with its variance
/// channels (6 channels).
pub const MAX_EXR_SAMPLES: u64 = 6 * MAX_IMAGE_PIXELS;

/// The layer attribute that carries the variance channels' degrees of freedom
/// ([`crate::scene::Settings::variance_dof`]). A namespaced name, as OpenImageIO's `oiio:*`.
pub const VARIANCE_DOF_ATTRIBUTE: &str = "snell:varianceDof";

/// Named f32 channels of one image, row-major, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct ExrImage {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<(String, Vec<f32>)>,
    /// Degrees of freedom of the `variance.*` channels, if the file says
    /// ([`VARIANCE_DOF_ATTRIBUTE`]).
    pub variance_dof: Option<u32>,
}

impl ExrImage {
    pub fn from_film(film: &Film, variance: bool) -> Self {
        let mut channels = Vec::new();
        let names = ["R", "G", "B"];
        for (c, name) in names.iter().enumerate() {
            channels.push((
                name.to_string(),
                film.mean.iter().map(|p| p[c] as f32).collect(),
            ));
        }
        if variance {
            for (c, name) in names.iter().enumerate() {
                channels.push((
                    format!("variance.{name}"),
                    film.var_of_mean.iter().map(|p| p[c] as f32).collect(),
                ));
            }
        }
        ExrImage {
            width: film.width as usize,
            height: film.height as usize,
            channels,
            variance_dof: film.variance_dof.filter(|_| variance),
        }
    }

    /// The channel called `name`, if present.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// Write atomically, ZIP-compressed (lossless).
pub fn write_exr(path: &Path, img: &ExrImage) -> std::result::Result<(), WriteError> {
    let mut staged = Staged::new();
    stage_exr(&mut staged, path, img)?;
    staged.commit()
}

/// Stage an EXR, ZIP-compressed (lossless), to land with `staged`'s other outputs.
pub fn stage_exr(
    staged: &mut Staged,
    path: &Path,
    img: &ExrImage,
) -> std::result::Result<(), WriteError> {
    stage_exr_owned(staged, path, img.clone())
}

/// [`stage_exr`] of an image it may consume (no copy of the channels).
pub(crate) fn stage_exr_owned(
    staged: &mut Staged,
    path: &Path,
    img: ExrImage,
) -> std::result::Result<(), WriteError> {
    let image = exr_image(img);
    staged.stage(path, |w| {
        image.write().to_buffered(w).map_err(io::Error::other)
    })
}

/// The bytes of the EXR file [`stage_exr`] writes (for a hash recorded beside it).
pub fn encode_exr(img: ExrImage) -> io::Result<Vec<u8>> {
    let mut out = io::Cursor::new(Vec::new());
    exr_image(img)
        .write()
        .to_buffered(&mut out)
        .map_err(io::Error::other)?;
    Ok(out.into_inner())
}

fn exr_image(img: ExrImage) -> Image<Layer<AnyChannels<FlatSamples>>> {
    let (width, height) = (img.width, img.height);
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = img
        .channels
        .into_iter()
        .map(|(n, v)| AnyChannel::new(n.as_str(), FlatSamples::F32(v)))
        .collect();
    let layer = Layer::new(
        (width, height),
        layer_attributes(img.variance_dof),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    Image::from_layer(layer)
}

/// Layer attributes: the defaults, plus [`VARIANCE_DOF_ATTRIBUTE`] when known.
pub(crate) fn layer_attributes(variance_dof: Option<u32>) -> LayerAttributes {
    let mut attributes = LayerAttributes::default();
    if let Some(dof) = variance_dof {
        attributes.other.insert(
            Text::from(VARIANCE_DOF_ATTRIBUTE),
            AttributeValue::I32(i32::try_from(dof).unwrap_or(i32::MAX)),
        );
    }
    attributes
}

/// Refuse, from its header alone, an EXR too large to read: every layer's data window at most
/// [`MAX_IMAGE_PIXELS`] pixels and [`MAX_EXR_SAMPLES`] samples (pixels × channels), so a
/// hostile header (a 200000 × 200000 window in an 8 KB file) is an error, not an abort.
fn check_exr_header(path: &Path) -> io::Result<()> {
    let bad = |m: String| io::Error::new(io::ErrorKind::InvalidData, m);
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| bad(e.to_string()))?;
    for h in meta.headers.iter() {
        let (w, hgt) = (h.layer_size.width() as u64, h.layer_size.height() as u64);
        let pixels = w * hgt;
        let samples = pixels.saturating_mul(h.channels.list.len() as u64);
        if pixels > MAX_IMAGE_PIXELS || samples > MAX_EXR_SAMPLES {
            return Err(bad(format!(
                "header claims a {w} × {hgt} data window with {} channels ({samples} samples); \
                 the limit is {MAX_IMAGE_PIXELS} pixels (2^26) and {MAX_EXR_SAMPLES} samples",
                h.channels.list.len()
            )));
        }
    }
    Ok(())
}

/// Read the first layer's channels (any sample type, converted to f32). The header is checked
/// against the size limits before any pixel is allocated.
pub fn read_exr(path: &Path) -> io::Result<ExrImage> {
    check_exr_header(path)?;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e.to_string()))?;
    let layer = image.layer_data;
    let size = layer.size;
    // A negative or non-integer value is no statement about the degrees of freedom.
    let variance_dof = match layer
        .attributes
        .other
        .get(&Text::from(VARIANCE_DOF_ATTRIBUTE))
    {
        Some(AttributeValue::I32(d)) => u32::try_from(*d).ok(),
        _ => None,
    };
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect();
    Ok(ExrImage {
        width: size.width(),
        height: size.height(),
        channels,
        variance_dof,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_finds_the_named_channel_or_none() {
        let img = ExrImage {
            width: 1,
            height: 1,
            channels: vec![("R".into(), vec![1.0]), ("G".into(), vec![2.0])],
            variance_dof: None,
        };
        assert_eq!(img.channel("G"), Some(&[2.0f32][..]));
        assert_eq!(img.channel("R"), Some(&[1.0f32][..]));
        assert_eq!(img.channel("B"), None);
    }

    /// The variance channels' degrees of freedom travel in the header: written with the
    /// variance, read back; without variance channels (or the attribute) there is none.
    #[test]
    fn variance_dof_round_trips_through_the_header() {
        let dir = std::env::temp_dir().join(format!("snell-exr-dof-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut film = Film::try_new(2, 1).unwrap();
        film.variance_dof = Some(15);
        for (name, variance, want) in [("v.exr", true, Some(15)), ("n.exr", false, None)] {
            let path = dir.join(name);
            write_exr(&path, &ExrImage::from_film(&film, variance)).unwrap();
            let back = read_exr(&path).unwrap();
            assert_eq!(back.variance_dof, want, "{name}");
            assert_eq!(back.channel("variance.R").is_some(), variance);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A `snell:varianceDof` that is negative or not an `int` states nothing: read as `None`.
    #[test]
    fn a_negative_or_mistyped_variance_dof_is_no_statement() {
        let dir = std::env::temp_dir().join(format!("snell-exr-baddof-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = [AttributeValue::I32(-5), AttributeValue::F32(15.0)];
        for (k, value) in bad.into_iter().enumerate() {
            let mut attributes = LayerAttributes::default();
            attributes
                .other
                .insert(Text::from(VARIANCE_DOF_ATTRIBUTE), value);
            let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = ["R", "G", "B"]
                .iter()
                .map(|n| AnyChannel::new(*n, FlatSamples::F32(vec![0.5; 2])))
                .collect();
            let layer = Layer::new(
                (2, 1),
                attributes,
                Encoding::UNCOMPRESSED,
                AnyChannels::sort(channels),
            );
            let path = dir.join(format!("{k}.exr"));
            Image::from_layer(layer).write().to_file(&path).unwrap();
            let back = read_exr(&path).unwrap();
            assert_eq!(back.variance_dof, None, "attribute {k}");
            assert_eq!(back.channel("R"), Some(&[0.5f32; 2][..]));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
