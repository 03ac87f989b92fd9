//! Images as `snell diff` sees them: linear RGB (plus optional alpha and per-pixel
//! variance-of-the-mean channels), whatever file they came from.
//!
//! - EXR: any layout OpenImageIO writes — half, float or uint samples, RGB or RGBA, channels in
//!   any order. Channels are matched by name (`R`, `G`, `B`, `A`, `variance.R/G/B`), never by
//!   position. A luminance-only image (`Y`) is read as grey. Other channels are ignored and
//!   listed in the report. Missing colour channels are an error, never read as black.
//! - PNG: 8- or 16-bit, grey or RGB, with or without alpha; sRGB-encoded values are decoded to
//!   linear (IEC 61966-2-1). The 8-bit sRGB bytes are kept for LDR-FLIP, which wants them as is.

use super::DiffError;
use snell_core::output::{ExrImage, MAX_IMAGE_PIXELS, read_exr};
use snell_core::render::Film;
use std::path::Path;

/// Where an image's values came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SourceKind {
    /// OpenEXR (linear, unclamped): compared with HDR-FLIP.
    Exr,
    /// 8-bit sRGB PNG: compared with LDR-FLIP on its own bytes.
    Png8,
    /// 16-bit sRGB PNG (decoded to linear; FLIP on the linear floats).
    Png16,
    /// A film rendered in memory (like EXR).
    Film,
}

/// One image ready to be diffed. Pixels are row-major, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffImage {
    pub width: usize,
    pub height: usize,
    /// Colour channel layout as found: `["R","G","B"]`, `["R","G","B","A"]`, `["Y"]`, ...
    pub layout: Vec<String>,
    /// Linear RGB (grey images replicate Y).
    pub rgb: Vec<[f32; 3]>,
    pub alpha: Option<Vec<f32>>,
    /// Per-pixel variance of the mean, per channel.
    pub variance: Option<Vec<[f32; 3]>>,
    /// Degrees of freedom of `variance` (the EXR's `snell:varianceDof`), if known; unknown is
    /// taken as many (a normal z per pixel).
    pub variance_dof: Option<u32>,
    /// The original 8-bit sRGB bytes (RGB, tightly packed), for 8-bit PNGs.
    pub(crate) srgb8: Option<Vec<u8>>,
    pub(crate) kind: SourceKind,
    /// Channels present in the file and not used.
    pub(crate) ignored_channels: Vec<String>,
}

/// The sRGB decoding (IEC 61966-2-1) of an encoded value in [0, 1].
pub(crate) fn srgb_decode(c: f64) -> f64 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl DiffImage {
    /// Load an `.exr` or `.png` file (chosen by its contents' magic number, not its name).
    pub fn load(path: &Path) -> Result<DiffImage, DiffError> {
        let name = path.display().to_string();
        let mut magic = [0u8; 4];
        {
            use std::io::Read;
            let mut f = std::fs::File::open(path)
                .map_err(|e| DiffError::new(format!("{name}: cannot open: {e}")))?;
            f.read_exact(&mut magic)
                .map_err(|_| DiffError::new(format!("{name}: not an EXR or PNG file")))?;
        }
        if magic == [0x76, 0x2f, 0x31, 0x01] {
            let exr = read_exr(path).map_err(|e| DiffError::new(format!("{name}: {e}")))?;
            Self::from_exr(&exr).map_err(|e| e.context(&name))
        } else if magic == [0x89, b'P', b'N', b'G'] {
            Self::load_png(path).map_err(|e| e.context(&name))
        } else {
            Err(DiffError::new(format!("{name}: not an EXR or PNG file")))
        }
    }

    /// Channels matched by name.
    pub(crate) fn from_exr(exr: &ExrImage) -> Result<DiffImage, DiffError> {
        let n = exr.width * exr.height;
        if n == 0 {
            return Err(DiffError::new("image has no pixels"));
        }
        let get = |c: &str| exr.channel(c);
        let (layout, rgb): (Vec<&str>, Vec<[f32; 3]>) =
            match (get("R"), get("G"), get("B"), get("Y")) {
                (Some(r), Some(g), Some(b), _) => (
                    vec!["R", "G", "B"],
                    (0..n).map(|i| [r[i], g[i], b[i]]).collect(),
                ),
                (None, None, None, Some(y)) => (vec!["Y"], y.iter().map(|&v| [v; 3]).collect()),
                _ => {
                    let names: Vec<&str> = exr.channels.iter().map(|(c, _)| c.as_str()).collect();
                    return Err(DiffError::new(format!(
                        "needs channels R, G, B (or Y); found [{}]",
                        names.join(", ")
                    )));
                }
            };
        let mut layout: Vec<String> = layout.into_iter().map(String::from).collect();
        let alpha = get("A").map(|a| a.to_vec());
        if alpha.is_some() {
            layout.push("A".into());
        }
        let var_names = ["variance.R", "variance.G", "variance.B"];
        let variance = match var_names.map(get) {
            [Some(r), Some(g), Some(b)] => Some((0..n).map(|i| [r[i], g[i], b[i]]).collect()),
            [None, None, None] => None,
            _ => {
                return Err(DiffError::new(
                    "has some but not all of variance.R, variance.G, variance.B",
                ));
            }
        };
        let used = |c: &str| {
            ["R", "G", "B", "A"].contains(&c)
                || var_names.contains(&c)
                || (c == "Y" && layout[0] == "Y")
        };
        let ignored_channels = exr
            .channels
            .iter()
            .map(|(c, _)| c.clone())
            .filter(|c| !used(c))
            .collect();
        Ok(DiffImage {
            width: exr.width,
            height: exr.height,
            layout,
            rgb,
            alpha,
            variance_dof: exr.variance_dof.filter(|_| variance.is_some()),
            variance,
            srgb8: None,
            kind: SourceKind::Exr,
            ignored_channels,
        })
    }

    fn load_png(path: &Path) -> Result<DiffImage, DiffError> {
        use ::image::ImageDecoder;
        let decode = |e: ::image::ImageError| DiffError::new(format!("cannot decode PNG: {e}"));
        let decoder = ::image::ImageReader::open(path)
            .map_err(|e| DiffError::new(format!("cannot open: {e}")))?
            .with_guessed_format()
            .map_err(|e| DiffError::new(format!("cannot read: {e}")))?
            .into_decoder()
            .map_err(decode)?;
        // The header's size is checked before any pixel is allocated.
        let (w, h) = decoder.dimensions();
        if w as u64 * h as u64 > MAX_IMAGE_PIXELS {
            return Err(DiffError::new(format!(
                "header claims {w} × {h} pixels; the limit is {MAX_IMAGE_PIXELS} (2^26)"
            )));
        }
        let (width, height) = (w as usize, h as usize);
        let n = width * height;
        if n == 0 {
            return Err(DiffError::new("image has no pixels"));
        }
        let color = decoder.color_type();
        let channels = color.channel_count() as usize;
        let depth = color.bytes_per_pixel() as usize / channels;
        if depth > 2 || (color.has_color() && channels < 3) {
            return Err(DiffError::new(format!(
                "unsupported PNG colour type {color:?}"
            )));
        }
        let (grey, has_alpha, sixteen) = (!color.has_color(), color.has_alpha(), depth == 2);
        // Everything the decode keeps, reserved up front (fallibly): the decoded samples, the
        // f32 RGB, the alpha and, for 8-bit, the bytes FLIP reads.
        let raw_len = usize::try_from(decoder.total_bytes()).unwrap_or(usize::MAX);
        let needed = raw_len as u64
            + 12 * n as u64
            + if has_alpha { 4 * n as u64 } else { 0 }
            + if sixteen { 0 } else { 3 * n as u64 };
        let reserve = |what: &str| {
            DiffError::new(format!(
                "cannot allocate the {what} of this {w} × {h} PNG: decoding it needs {} MiB",
                needed.div_ceil(1 << 20)
            ))
        };
        let mut raw = Vec::new();
        raw.try_reserve_exact(raw_len)
            .map_err(|_| reserve("samples"))?;
        let mut rgb = Vec::new();
        rgb.try_reserve_exact(n)
            .map_err(|_| reserve("RGB values"))?;
        let mut a = Vec::new();
        if has_alpha {
            a.try_reserve_exact(n).map_err(|_| reserve("alpha"))?;
        }
        let mut bytes = Vec::new();
        if !sixteen {
            bytes
                .try_reserve_exact(3 * n)
                .map_err(|_| reserve("8-bit copy"))?;
        }
        raw.resize(raw_len, 0u8);
        decoder.read_image(&mut raw).map_err(decode)?;
        // Sample `c` of pixel `i`, and the largest sample value.
        let sample = |i: usize, c: usize| -> u16 {
            let k = i * channels + c;
            if sixteen {
                u16::from_ne_bytes([raw[2 * k], raw[2 * k + 1]])
            } else {
                raw[k] as u16
            }
        };
        let max = if sixteen { 65535.0 } else { 255.0 };
        let rgb_of = |i: usize| -> [u16; 3] {
            if grey {
                [sample(i, 0); 3]
            } else {
                [sample(i, 0), sample(i, 1), sample(i, 2)]
            }
        };
        let mut layout: Vec<String> = if grey {
            vec!["Y".into()]
        } else {
            vec!["R".into(), "G".into(), "B".into()]
        };
        let alpha = if has_alpha {
            layout.push("A".into());
            a.extend((0..n).map(|i| (sample(i, channels - 1) as f32 / max as f32).clamp(0.0, 1.0)));
            Some(a)
        } else {
            None
        };
        rgb.extend((0..n).map(|i| rgb_of(i).map(|c| srgb_decode(c as f64 / max) as f32)));
        let (kind, srgb8) = if sixteen {
            (SourceKind::Png16, None)
        } else {
            bytes.extend((0..n).flat_map(|i| rgb_of(i).map(|c| c as u8)));
            (SourceKind::Png8, Some(bytes))
        };
        Ok(DiffImage {
            width,
            height,
            layout,
            rgb,
            alpha,
            variance: None,
            variance_dof: None,
            srgb8,
            kind,
            ignored_channels: Vec::new(),
        })
    }

    /// A rendered film: mean RGB and its variance of the mean (f64 rounded to f32, exactly as
    /// `write_exr` would store them).
    pub fn from_film(film: &Film) -> DiffImage {
        let f = |v: glam::DVec3| [v.x as f32, v.y as f32, v.z as f32];
        DiffImage {
            width: film.width as usize,
            height: film.height as usize,
            layout: vec!["R".into(), "G".into(), "B".into()],
            rgb: film.mean.iter().map(|&v| f(v)).collect(),
            alpha: None,
            variance: Some(film.var_of_mean.iter().map(|&v| f(v)).collect()),
            variance_dof: film.variance_dof,
            srgb8: None,
            kind: SourceKind::Film,
            ignored_channels: Vec::new(),
        }
    }

    pub fn pixels(&self) -> usize {
        self.width * self.height
    }
}

/// Sizes and colour layouts must match exactly (alpha included); variance channels may differ.
pub(crate) fn check_compatible(reference: &DiffImage, test: &DiffImage) -> Result<(), DiffError> {
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(DiffError::new(format!(
            "size mismatch: REF is {}x{}, TEST is {}x{}",
            reference.width, reference.height, test.width, test.height
        )));
    }
    if reference.layout != test.layout {
        return Err(DiffError::new(format!(
            "channel mismatch: REF has [{}], TEST has [{}]",
            reference.layout.join(", "),
            test.layout.join(", ")
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_decode_inverts_the_encoding() {
        for x in [0.0, 0.001, 0.0031, 0.18, 0.5, 1.0] {
            let e = snell_core::output::srgb_encode(x);
            assert!((srgb_decode(e) - x).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn missing_colour_channels_are_an_error_not_black() {
        let exr = ExrImage {
            width: 2,
            height: 1,
            channels: vec![("R".into(), vec![0.0; 2]), ("G".into(), vec![0.0; 2])],
            variance_dof: None,
        };
        let e = DiffImage::from_exr(&exr).unwrap_err();
        assert!(e.to_string().contains("needs channels R, G, B"), "{e}");
    }

    #[test]
    fn partial_variance_is_an_error() {
        let mut ch: Vec<(String, Vec<f32>)> = ["R", "G", "B", "variance.R"]
            .iter()
            .map(|c| (c.to_string(), vec![0.5; 4]))
            .collect();
        ch.push(("Z".into(), vec![1.0; 4]));
        let exr = ExrImage {
            width: 2,
            height: 2,
            channels: ch,
            variance_dof: None,
        };
        assert!(DiffImage::from_exr(&exr).is_err());
    }
}
