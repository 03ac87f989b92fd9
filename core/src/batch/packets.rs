//! Batches traced as packets (`snell intersect --packets`): the rays are taken [`PACKET_RAYS`] at a
//! time, consecutive in the batch's order (input or [`coherent_order`](super::coherent_order)),
//! and each group is traced together by [`Accel::intersect_packet`] or
//! [`Accel::occluded_packet`], which interleave the rays' traversals to overlap their memory
//! waits. Each ray's answer is its single-ray answer, bit for bit, so the output is the same
//! as without packets, in either order and on any thread count.

use super::{
    HIT_COLS, Order, Query, RowTable, coherent_order, gather, hit_row, run_chunked, scatter,
};
use crate::accel::{Accel, PACKET_RAYS};
use crate::math::{Interval, Ray, prefetch};
use crate::primitive::Hit;

/// Queries a thread takes at a time: a whole number of packets.
const CHUNK: usize = 128 * PACKET_RAYS;

/// The nearest-hit rows of up to [`PACKET_RAYS`] queries, traced as one packet, into `out`
/// ([`HIT_COLS`] values a query).
pub fn nearest_rows_packet(accel: &Accel, table: &RowTable, qs: &[Query], out: &mut [f32]) {
    assert_eq!(out.len(), qs.len() * HIT_COLS, "a row a query");
    let mut hits = [None; PACKET_RAYS];
    nearest_packet(accel, qs, &mut hits[..qs.len()]);
    for (&h, o) in hits.iter().zip(out.chunks_exact_mut(HIT_COLS)) {
        o.copy_from_slice(&hit_row(table, h));
    }
}

/// The nearest hit of each of up to [`PACKET_RAYS`] queries, traced as one packet, into `out`.
pub fn nearest_packet(accel: &Accel, qs: &[Query], out: &mut [Option<Hit>]) {
    assert_eq!(out.len(), qs.len(), "an answer a query");
    let (rays, ranges) = packet_rays(qs);
    let n = qs.len();
    accel.intersect_packet(&rays[..n], &ranges[..n], out);
}

/// Whether each of up to [`PACKET_RAYS`] queries is blocked, traced as one packet, into `out`.
pub fn occluded_packet(accel: &Accel, qs: &[Query], out: &mut [u8]) {
    assert_eq!(out.len(), qs.len(), "a byte a query");
    let (rays, ranges) = packet_rays(qs);
    let mut blocked = [false; PACKET_RAYS];
    let n = qs.len();
    accel.occluded_packet(&rays[..n], &ranges[..n], &mut blocked[..n]);
    for (b, o) in blocked[..n].iter().zip(out) {
        *o = u8::from(*b);
    }
}

/// The rays and ranges of 1 to [`PACKET_RAYS`] queries, as the packet queries of [`Accel`] take
/// them (the first `qs.len()` of each array; the rest repeat the first).
#[inline(always)]
fn packet_rays(qs: &[Query]) -> ([Ray; PACKET_RAYS], [Interval; PACKET_RAYS]) {
    assert!(
        (1..=PACKET_RAYS).contains(&qs.len()),
        "a packet is 1 to {PACKET_RAYS} queries"
    );
    let mut rays = [qs[0].ray; PACKET_RAYS];
    let mut ranges = [qs[0].range; PACKET_RAYS];
    for (i, q) in qs.iter().enumerate() {
        (rays[i], ranges[i]) = (q.ray, q.range);
    }
    (rays, ranges)
}

/// Run `f` over the queries in packets of up to [`PACKET_RAYS`], consecutive in `order`, into the
/// output (`width` values per query, each answer in its query's input place), on `threads`
/// threads. `f` answers a packet: its queries and their `width`-value rows.
pub fn run_packets_ordered<T: Send + Sync + Copy + Default>(
    queries: &[Query],
    order: Order,
    accel: &Accel,
    threads: usize,
    width: usize,
    f: impl Fn(&[Query], &mut [T]) + Sync,
) -> Result<Vec<T>, String> {
    match order {
        Order::Input => run_packets(queries, threads, width, f),
        Order::Coherent => {
            let Some(order) = coherent_order(queries, accel) else {
                return run_packets(queries, threads, width, f);
            };
            if threads <= 1 {
                return Ok(run_packets_in_place(queries, &order, width, f));
            }
            let done = run_packets(&gather(queries, &order), threads, width, f)?;
            Ok(scatter(&order, &done, width))
        }
    }
}

/// Packets of consecutive queries, in input order.
fn run_packets<T: Send + Copy + Default>(
    queries: &[Query],
    threads: usize,
    width: usize,
    f: impl Fn(&[Query], &mut [T]) + Sync,
) -> Result<Vec<T>, String> {
    let mut out = vec![T::default(); queries.len() * width];
    // Thread slices of whole packets, so the groups are the same on any thread count.
    run_chunked(queries, &mut out, threads, width, CHUNK, |qs, o| {
        for (p, o) in qs
            .chunks(PACKET_RAYS)
            .zip(o.chunks_mut(PACKET_RAYS * width))
        {
            f(p, o);
        }
    })?;
    Ok(out)
}

/// Packets of queries consecutive in `order`, on one thread: each packet's queries gathered
/// from their places (the next packet's prefetched), its rows scattered back.
fn run_packets_in_place<T: Copy + Default>(
    queries: &[Query],
    order: &[u32],
    width: usize,
    f: impl Fn(&[Query], &mut [T]),
) -> Vec<T> {
    let mut out = vec![T::default(); queries.len() * width];
    let mut rows = vec![T::default(); PACKET_RAYS * width];
    let mut group = Vec::with_capacity(PACKET_RAYS);
    for (k, idx) in order.chunks(PACKET_RAYS).enumerate() {
        if let Some(next) = order.get((k + 1) * PACKET_RAYS..) {
            for &i in next.iter().take(PACKET_RAYS) {
                prefetch(&queries[i as usize]);
            }
        }
        group.clear();
        group.extend(idx.iter().map(|&i| queries[i as usize]));
        f(&group, &mut rows[..idx.len() * width]);
        for (&i, row) in idx.iter().zip(rows.chunks_exact(width)) {
            out[i as usize * width..][..width].copy_from_slice(row);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::{mesh_accel, nearest_row, run_queries};
    use crate::sampling::SampleRng;
    use crate::scene::mesh::MeshData;
    use glam::Vec3A;

    /// A small grid mesh (two triangles a cell, shared edges) and rays of both kinds at it.
    fn setup() -> (Accel, Vec<Query>) {
        let n = 24u32;
        let positions: Vec<Vec3A> = (0..=n)
            .flat_map(|j| {
                (0..=n).map(move |i| {
                    let (x, y) = (i as f32 / n as f32, j as f32 / n as f32);
                    Vec3A::new(x, y, 0.1 * (7.0 * x).sin() * (5.0 * y).cos())
                })
            })
            .collect();
        let at = |i: u32, j: u32| j * (n + 1) + i;
        let indices = (0..n)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .flat_map(|(i, j)| {
                [
                    [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                    [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
                ]
            })
            .collect();
        let accel = mesh_accel(&MeshData { positions, indices });
        let mut rng = SampleRng::new(17, 0, 0);
        let mut r = || rng.next_f32();
        let qs = (0..3_001)
            .map(|i| {
                let o = if i % 2 == 0 {
                    Vec3A::new(0.5, 0.5, 2.0)
                } else {
                    Vec3A::new(r() * 2.0 - 0.5, r() * 2.0 - 0.5, 1.0 + r())
                };
                let target = Vec3A::new(r(), r(), 0.0);
                let range = if i % 7 == 0 {
                    Interval::new(1.0, 0.5)
                } else {
                    Interval::forward()
                };
                Query {
                    ray: Ray::new(o, target - o),
                    range,
                }
            })
            .collect();
        (accel, qs)
    }

    /// Packets in either order, on one thread and two, give the single-ray rows bit for bit.
    #[test]
    fn packet_batches_answer_as_single_rays_on_any_thread_count() {
        let (accel, qs) = setup();
        let table = RowTable::new(&accel);
        let single = run_queries(&qs, 1, HIT_COLS, |q, o: &mut [f32]| {
            o.copy_from_slice(&nearest_row(&accel, &table, q))
        })
        .unwrap();
        let blocked = run_queries(&qs, 1, 1, |q, o: &mut [u8]| {
            o[0] = (q.range.max > q.range.min && accel.occluded(&q.ray, q.range)) as u8
        })
        .unwrap();
        assert!(blocked.iter().filter(|&&b| b == 1).count() > 1_000);
        for order in [Order::Input, Order::Coherent] {
            for threads in [1, 2] {
                let near = run_packets_ordered(&qs, order, &accel, threads, HIT_COLS, |p, o| {
                    nearest_rows_packet(&accel, &table, p, o)
                })
                .unwrap();
                let occ = run_packets_ordered(&qs, order, &accel, threads, 1, |p, o| {
                    occluded_packet(&accel, p, o)
                })
                .unwrap();
                assert_eq!(occ, blocked, "{order:?}, {threads} threads");
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&near), bits(&single), "{order:?}, {threads} threads");
            }
        }
    }
}
