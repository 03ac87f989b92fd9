//! Batch ray queries against a triangle mesh, for cross-checks against other
//! intersectors (Embree through `embreex`, see `tools/embree_crosscheck.py` and
//! `docs/intersect.md`).
//!
//! ```text
//! snell intersect --mesh M.obj --rays RAYS.npy --out HITS.npy [--occluded] [--threads N] [--timing]
//! ```
//!
//! **Input** `RAYS.npy`: float32, little-endian, shape `(N, 8)` (C or Fortran order); row `i` is
//! `ox oy oz dx dy dz tmin tmax`, the ray `o + t d` (`d` need not be unit length; t is in units
//! of `|d|`). Every value must be finite except `tmax`, which may be `+inf`; `d ≠ 0`;
//! `tmin ≥ 0`. A row with `tmax ≤ tmin` is an empty query (a miss).
//!
//! **Interval**: snell reports a hit only with `tmin < t < tmax`, both ends open, and, for
//! triangles, only when t exceeds its own rounding-error bound (pbrt-v4 §6.8.4), so a ray
//! starting on a triangle does not hit it even with `tmin = 0`. Embree's test is
//! `tnear < t ≤ tfar` with no such bound (embreex fixes `tnear = 0`): the two differ only for
//! hits exactly at `tmax` or within rounding error of the origin.
//!
//! **Output, nearest hit** (default) `HITS.npy`: float32, shape `(N, 8)`; row `i` is
//! `t prim u v ngx ngy ngz 0`:
//! - `t`: the hit's parameter, `+inf` on a miss;
//! - `prim`: the 0-based index of the triangle in the OBJ file (face order, after
//!   triangulation of polygons), as a float32 (exact: meshes are limited to 2²⁴ triangles);
//!   `-1` on a miss;
//! - `u v`: barycentrics in Embree's convention, `p = (1 − u − v)·v0 + u·v1 + v·v2` (0 on a miss);
//! - `ng`: Embree's `Ng`, the unnormalised geometric normal `(v1 − v0) × (v2 − v0)` of the
//!   triangle hit (its length is twice the triangle's area; 0 on a miss);
//! - the last column is reserved and 0.
//!
//! **Output, `--occluded`** (any-hit): uint8, shape `(N,)`: 1 if anything blocks the ray
//! within its interval, else 0.
//!
//! Queries are independent, so the output is the same for any `--threads` (default 1),
//! either `--order` and with or without `--packets`: `input` traces the rays one after another
//! as given (as a loop over Embree's `rtcIntersect1` does); `coherent` first sorts them by
//! direction octant and the Morton code of their entry point into the mesh's bounds
//! ([`coherent_order`]), traces them in that order, so consecutive rays share the nodes and
//! leaves in cache, and returns each answer in its input row (a batch whose input order is
//! coherent already, as a camera's scanlines, is left in it); the sort is timed with the
//! queries. `--packets` traces 8 rays consecutive in the order at a time, their traversals
//! interleaved ([`run_packets_ordered`]), each ray's answer its single-ray answer bit for bit.
//! `--timing` prints one line to stderr, `timing: rays=N build_s=B query_s=Q mrays_per_s=M`,
//! timing the queries alone (no file I/O, no BVH build, but allocating the output, as embreex's
//! timed `run` does; the per-triangle [`RowTable`] is built, and timed, with the BVH). Bad input (an unreadable or malformed
//! OBJ or .npy file, a NaN, a zero direction) exits 2 with a message naming the file, the row
//! and the problem, and writes nothing. The output is written atomically.

use crate::accel::Accel;
use crate::geometry::Triangle;
use crate::math::{Interval, Ray, prefetch};
use crate::output::npy;
use crate::primitive::{Prim, Shape};
use crate::scene::mesh;
use glam::Vec3A;
use rayon::prelude::*;

mod order;
mod packets;
pub use order::coherent_order;
pub use packets::{nearest_packet, nearest_rows_packet, occluded_packet, run_packets_ordered};

/// Columns of a ray row and of a hit row.
pub const RAY_COLS: usize = 8;
pub const HIT_COLS: usize = 8;

/// Largest triangle count whose indices are exact in float32.
pub const MAX_TRIANGLES: usize = 1 << 24;

/// One parsed ray row.
#[derive(Debug, Clone, Copy)]
pub struct Query {
    pub ray: Ray,
    pub range: Interval,
}

/// Check and convert the rows of a rays file; errors name the row and the problem.
pub fn parse_rays(a: &npy::Array2) -> Result<Vec<Query>, String> {
    a.data
        .chunks_exact(RAY_COLS)
        .enumerate()
        .map(|(i, r)| {
            let names = ["ox", "oy", "oz", "dx", "dy", "dz", "tmin", "tmax"];
            for (k, v) in r.iter().enumerate() {
                if v.is_nan() || (v.is_infinite() && !(k == 7 && *v > 0.0)) {
                    return Err(format!("row {i}: {} is {v}", names[k]));
                }
            }
            let d = Vec3A::new(r[3], r[4], r[5]);
            if d == Vec3A::ZERO {
                return Err(format!("row {i}: the direction is zero"));
            }
            if r[6] < 0.0 {
                return Err(format!("row {i}: tmin is {}, must be ≥ 0", r[6]));
            }
            Ok(Query {
                ray: Ray::new(Vec3A::new(r[0], r[1], r[2]), d),
                range: Interval::new(r[6], r[7]),
            })
        })
        .collect()
}

/// An accelerator over a mesh's triangles; `Prim::index` is the triangle's index in the mesh.
pub fn mesh_accel(data: &mesh::MeshData) -> Accel {
    let prims = data
        .indices
        .iter()
        .enumerate()
        .map(|(k, t)| Prim {
            shape: Shape::Triangle(Triangle::new(
                data.positions[t[0] as usize],
                data.positions[t[1] as usize],
                data.positions[t[2] as usize],
            )),
            material: 0,
            object: 0,
            index: k as u32,
        })
        .collect();
    Accel::build(prims)
}

/// What a nearest-hit row needs of each triangle, in the accelerator's primitive order: the
/// OBJ index (as the float32 written) and Embree's `Ng`, 16 bytes instead of the 144-byte
/// `Prim`, so that a hit costs one small read (for random rays the `Prim` was a cache miss).
/// Built once, with the BVH, before the queries are timed.
pub struct RowTable {
    pub(crate) rows: Vec<[f32; 4]>,
}

impl RowTable {
    pub fn new(accel: &Accel) -> Self {
        let rows = accel
            .prims()
            .iter()
            .map(|p| {
                let Shape::Triangle(tri) = p.shape else {
                    unreachable!("mesh accelerators hold triangles only")
                };
                let ng = tri.cross();
                [p.index as f32, ng.x, ng.y, ng.z]
            })
            .collect();
        RowTable { rows }
    }
}

/// The output row of a nearest-hit query.
#[inline]
pub fn nearest_row(accel: &Accel, table: &RowTable, q: &Query) -> [f32; HIT_COLS] {
    if q.range.max <= q.range.min {
        return miss_row();
    }
    hit_row(table, accel.intersect(&q.ray, q.range))
}

/// The output row of a nearest hit, or of a miss.
#[inline]
pub(crate) fn hit_row(table: &RowTable, hit: Option<crate::primitive::Hit>) -> [f32; HIT_COLS] {
    match hit {
        None => miss_row(),
        Some(h) => {
            let [index, ngx, ngy, ngz] = table.rows[h.prim() as usize];
            [h.t, index, h.b1, h.b2, ngx, ngy, ngz, 0.0]
        }
    }
}

fn miss_row() -> [f32; HIT_COLS] {
    [f32::INFINITY, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
}

/// Run `f` over `queries` into `out` (`width` values per query), on `threads` threads.
pub fn run_queries<T: Send + Copy + Default>(
    queries: &[Query],
    threads: usize,
    width: usize,
    f: impl Fn(&Query, &mut [T]) + Sync,
) -> Result<Vec<T>, String> {
    let mut out = vec![T::default(); queries.len() * width];
    run_chunked(queries, &mut out, threads, width, 1024, |qs, o| {
        for (q, o) in qs.iter().zip(o.chunks_exact_mut(width)) {
            f(q, o);
        }
    })?;
    Ok(out)
}

/// Run `f` over `queries` and their rows in `out` (`width` values a query): on one thread the
/// whole batch at once, on more in slices of `chunk` queries (the last may be shorter).
fn run_chunked<T: Send>(
    queries: &[Query],
    out: &mut [T],
    threads: usize,
    width: usize,
    chunk: usize,
    f: impl Fn(&[Query], &mut [T]) + Sync,
) -> Result<(), String> {
    if threads <= 1 {
        f(queries, out);
        return Ok(());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start threads: {e}"))?;
    pool.install(|| {
        out.par_chunks_mut(width * chunk)
            .zip(queries.par_chunks(chunk))
            .for_each(|(o, qs)| f(qs, o))
    });
    Ok(())
}

/// The order a batch is traced in (`snell intersect --order`); the answers are the same bits
/// either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// One query after another, as given.
    Input,
    /// In [`coherent_order`] against the accelerator (input order where that is coherent
    /// already), the sort part of the run.
    Coherent,
}

/// [`run_queries`] in `order`: as given, or sorted by [`coherent_order`] against `accel` and
/// run by [`run_queries_in_order`].
pub fn run_queries_ordered<T: Send + Sync + Copy + Default>(
    queries: &[Query],
    order: Order,
    accel: &Accel,
    threads: usize,
    width: usize,
    f: impl Fn(&Query, &mut [T]) + Sync,
) -> Result<Vec<T>, String> {
    match order {
        Order::Input => run_queries(queries, threads, width, f),
        Order::Coherent => match coherent_order(queries, accel) {
            Some(order) => run_queries_in_order(queries, &order, threads, width, f),
            None => run_queries(queries, threads, width, f),
        },
    }
}

/// [`run_queries`] tracing the queries in `order` (a permutation of their indices, e.g.
/// [`coherent_order`]) instead of input order, each answer written to its query's place, so
/// the output is the same as [`run_queries`]'s whenever `f` depends on its query alone. On one
/// thread the queries are read in place, the one [`AHEAD`] places on prefetched; on more, they
/// are gathered into that order, run in chunks, and the answers scattered back.
pub fn run_queries_in_order<T: Send + Sync + Copy + Default>(
    queries: &[Query],
    order: &[u32],
    threads: usize,
    width: usize,
    f: impl Fn(&Query, &mut [T]) + Sync,
) -> Result<Vec<T>, String> {
    assert_eq!(
        order.len(),
        queries.len(),
        "the order must be a permutation of the queries"
    );
    if threads <= 1 {
        let mut out = vec![T::default(); queries.len() * width];
        for (k, &i) in order.iter().enumerate() {
            if let Some(&next) = order.get(k + AHEAD) {
                prefetch(&queries[next as usize]);
            }
            f(
                &queries[i as usize],
                &mut out[i as usize * width..][..width],
            );
        }
        return Ok(out);
    }
    let done = run_queries(&gather(queries, order), threads, width, f)?;
    Ok(scatter(order, &done, width))
}

/// The queries in `order`.
fn gather(queries: &[Query], order: &[u32]) -> Vec<Query> {
    order.iter().map(|&i| queries[i as usize]).collect()
}

/// Answers `done` (`width` values a query, in `order`) put back in input order.
fn scatter<T: Copy + Default>(order: &[u32], done: &[T], width: usize) -> Vec<T> {
    let mut out = vec![T::default(); order.len() * width];
    for (&i, row) in order.iter().zip(done.chunks_exact(width)) {
        out[i as usize * width..][..width].copy_from_slice(row);
    }
    out
}

/// How many places ahead in the order [`run_queries_in_order`] prefetches a query: a few
/// queries' worth of tracing covers a memory latency.
const AHEAD: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;

    fn rays(rows: &[[f32; RAY_COLS]]) -> npy::Array2 {
        let data: Vec<f32> = rows.iter().flatten().copied().collect();
        npy::read_f32_2d(&npy::encode_f32_2d(rows.len(), RAY_COLS, &data), RAY_COLS).unwrap()
    }

    /// Only `tmax` may be infinite, and only +∞; any other infinity or NaN names its row and
    /// column.
    #[test]
    fn only_tmax_may_be_infinite() {
        let ok = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, f32::INFINITY];
        assert_eq!(parse_rays(&rays(&[ok])).unwrap().len(), 1);
        let mut bad = ok;
        bad[7] = f32::NEG_INFINITY;
        assert_eq!(
            parse_rays(&rays(&[ok, bad])).unwrap_err(),
            "row 1: tmax is -inf"
        );
        let mut bad = ok;
        bad[0] = f32::INFINITY;
        assert_eq!(parse_rays(&rays(&[bad])).unwrap_err(), "row 0: ox is inf");
        let mut bad = ok;
        bad[4] = f32::NAN;
        assert_eq!(parse_rays(&rays(&[bad])).unwrap_err(), "row 0: dy is NaN");
    }
}
