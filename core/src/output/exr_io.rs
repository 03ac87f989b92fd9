//! OpenEXR through the `exr` crate. Channels `R`, `G`, `B` hold linear radiance (f32,
//! unclamped); with `--variance`, `variance.R`, `variance.G`, `variance.B` hold the per-pixel
//! variance of the mean (sample variance / n).

use super::write_atomically;
use crate::render::Film;
use exr::prelude::*;
use std::io;
use std::path::Path;

/// Named f32 channels of one image, row-major, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct ExrImage {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<(String, Vec<f32>)>,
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
pub fn write_exr(path: &Path, img: &ExrImage) -> io::Result<()> {
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = img
        .channels
        .iter()
        .map(|(n, v)| AnyChannel::new(n.as_str(), FlatSamples::F32(v.clone())))
        .collect();
    let layer = Layer::new(
        (img.width, img.height),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    let image = Image::from_layer(layer);
    write_atomically(path, |tmp| {
        image.write().to_file(tmp).map_err(io::Error::other)
    })
}

/// Read the first layer's channels (any sample type, converted to f32).
pub fn read_exr(path: &Path) -> io::Result<ExrImage> {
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
    })
}
