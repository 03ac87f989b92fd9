//! An EXR written band by band as it is rendered: each band's rows are cut into the file's
//! ZIP blocks (16 scan lines), compressed (in parallel) and written at once through the `exr`
//! crate's chunk writer, so an 8192 × 8192 render holds one band, not the whole f32 image
//! (768 MiB, 1.5 GiB with variance). The header and the blocks are the ones
//! [`stage_exr_owned`](super::exr_io::stage_exr_owned) writes for the same channels: the file
//! has the same bytes.

use super::{Staged, WriteError};
use exr::block::{self, BlockIndex, UncompressedBlock, writer::ChunksWriter};
use exr::meta::Headers;
use exr::prelude::*;
use rayon::prelude::*;
use std::io;
use std::path::Path;

/// Scan lines per block of `Encoding::SMALL_LOSSLESS` (ZIP16).
const BLOCK_ROWS: usize = 16;

/// The headers `stage_exr_owned` would write for f32 channels `names` of a `width × height`
/// image (only the channel descriptions matter, so the sample lists stay empty).
fn headers(width: usize, height: usize, names: &[&str], variance_dof: Option<u32>) -> Headers {
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = names
        .iter()
        .map(|n| AnyChannel::new(*n, FlatSamples::F32(Vec::new())))
        .collect();
    let layer = Layer::new(
        (width, height),
        super::exr_io::layer_attributes(variance_dof),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    Image::from_layer(layer).write().infer_meta_data()
}

/// One band of rows handed to the sink: its first row and, per channel in the order the
/// channels were named, `rows × width` f32 values, row-major.
#[derive(Debug)]
pub(crate) struct Band<'a> {
    pub(crate) first_row: usize,
    pub(crate) rows: usize,
    pub(crate) planes: &'a [Vec<f32>],
}

/// Stage an EXR of f32 channels `names` whose rows `produce` delivers band by band, in order
/// from the top, each band a whole number of [`BLOCK_ROWS`] rows except the last. The first
/// failed write is returned; later bands are then ignored.
pub(crate) fn stage_exr_streamed(
    staged: &mut Staged,
    path: &Path,
    width: usize,
    height: usize,
    names: &[&str],
    variance_dof: Option<u32>,
    produce: impl FnOnce(&mut dyn FnMut(Band<'_>)),
) -> std::result::Result<(), WriteError> {
    let headers = headers(width, height, names, variance_dof);
    // The header stores the channels sorted by name; `order[k]` is the plane of channel k.
    let order: Vec<usize> = headers[0]
        .channels
        .list
        .iter()
        .map(|c| {
            names
                .iter()
                .position(|n| c.name == **n)
                .expect("every header channel was named")
        })
        .collect();
    staged.stage(path, |w| {
        let mut failed: Option<exr::error::Error> = None;
        let written = block::write(w, headers, true, |meta, chunks| {
            let mut next_block = 0;
            produce(&mut |band: Band<'_>| {
                if failed.is_some() {
                    return;
                }
                assert!(
                    band.first_row == next_block * BLOCK_ROWS
                        && (band.rows.is_multiple_of(BLOCK_ROWS)
                            || band.first_row + band.rows == height),
                    "bands must cover whole blocks, in order"
                );
                let first = next_block;
                let count = band.rows.div_ceil(BLOCK_ROWS);
                let compressed: Vec<_> = (first..first + count)
                    .into_par_iter()
                    .map(|b| block_of(&meta.headers, &band, &order, width, height, b))
                    .collect();
                for (k, chunk) in compressed.into_iter().enumerate() {
                    if let Err(e) = chunk.and_then(|c| chunks.write_chunk(first + k, c)) {
                        failed = Some(e);
                        return;
                    }
                }
                next_block += count;
            });
            match failed.take() {
                Some(e) => Err(e),
                None => Ok(()),
            }
        });
        written.map_err(io::Error::other)
    })
}

/// Block `b` (rows `16 b ..`) of `band`, compressed: for each scan line, each channel in the
/// header's order, the row's samples (native-endian f32, as `UncompressedBlock` holds them).
fn block_of(
    headers: &[exr::meta::header::Header],
    band: &Band<'_>,
    order: &[usize],
    width: usize,
    height: usize,
    b: usize,
) -> exr::error::Result<exr::block::chunk::Chunk> {
    let y0 = b * BLOCK_ROWS;
    let rows = BLOCK_ROWS.min(height - y0);
    let mut data = Vec::with_capacity(rows * order.len() * width * 4);
    for y in y0..y0 + rows {
        let at = (y - band.first_row) * width;
        for &plane in order {
            for v in &band.planes[plane][at..at + width] {
                data.extend_from_slice(&v.to_ne_bytes());
            }
        }
    }
    let index = BlockIndex {
        layer: 0,
        pixel_position: Vec2(0, y0),
        pixel_size: Vec2(width, rows),
        level: Vec2(0, 0),
    };
    UncompressedBlock { index, data }.compress_to_chunk(headers)
}
