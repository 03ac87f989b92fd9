//! Packets: up to [`PACKET_RAYS`] rays traced at once, interleaved. Each ray traverses the
//! [`WideBvh`] alone, exactly as `traverse::traverse` does (its own slab tests, child order,
//! stack and leaf tests, through the single-ray leaf bodies of `query`), so each answer is the
//! single-ray query's, bit for bit; but the rays take turns one step (a node or a leaf) at a
//! time, and each prefetches the node it will visit next before handing over. For random rays
//! each step starts with a cache miss, and one ray's traversal is a chain of them (the next
//! node is known only once this one is tested); with eight chains in turn, the misses overlap
//! instead of adding up (memory-level parallelism). Eight rays beat four and match sixteen on
//! random rays (benchmarks/RESULTS.md §3, where a shared-traversal packet is measured too).

use super::query::{any_leaf, mesh_nearest_leaf, mesh_packet, nearest_leaf};
use super::slab::{TraversalRay, slab8};
use super::traverse::{Stack, descend, prefetch};
use super::wide::{Child, WIDTH, WideBvh};
use super::{Accel, Best};
use crate::geometry::WatertightRay;
use crate::math::{Interval, Ray};
use crate::primitive::Hit;

/// Rays a packet holds.
pub const PACKET_RAYS: usize = 8;

/// What to do at a leaf for ray `lane` of the packet: given its current `tmax`, return the new
/// one (smaller after a hit; below the ray's `tmin`, e.g. −∞, to retire the ray).
pub(crate) trait PacketVisit {
    fn leaf(&mut self, leaf: Child, lane: usize, t_max: f32) -> f32;
}

/// The set bits of a mask, lowest first.
#[inline(always)]
fn bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            l
        })
    })
}

/// One ray's traversal in [`traverse_stream`]: its stack and the child it visits next.
struct Lane {
    stack: Stack,
    cur: u32,
}

/// Visit, for each ray of `active` (bit `i` is ray `i`), the leaves it may meet within
/// `[tmin[i], tmax[i]]` (`tmax` updated as the visitor returns), each ray traversing alone, exactly as
/// `traverse::traverse` does (the same nodes and leaves, in the same order, so the same
/// answers, bit for bit), the rays interleaved one step (a node or a leaf) at a time, so that
/// while one ray waits for its next node to arrive from memory the others work.
#[inline(always)]
pub(crate) fn traverse_stream<const AVX: bool>(
    bvh: &WideBvh,
    rays: &[TraversalRay; PACKET_RAYS],
    tmin: &[f32; PACKET_RAYS],
    tmax: &mut [f32; PACKET_RAYS],
    active: u32,
    visit: &mut impl PacketVisit,
) {
    if let Some(leaf) = bvh.lone_leaf {
        for r in bits(active) {
            tmax[r] = visit.leaf(leaf, r, tmax[r]);
        }
        return;
    }
    let mut st: [Lane; PACKET_RAYS] = std::array::from_fn(|_| Lane {
        stack: Stack::new(),
        cur: 0,
    });
    let mut live = active;
    while live != 0 {
        for r in bits(live) {
            let lane = &mut st[r];
            match Child::decode(lane.cur) {
                Child::Node(i) => {
                    let node = &bvh.nodes[i as usize];
                    let mut entry = [0.0; WIDTH];
                    let mask = slab8::<AVX>(node, &rays[r], tmin[r], tmax[r], &mut entry);
                    if let Some(c) = descend(bvh, node, mask, &entry, &mut lane.stack) {
                        lane.cur = c;
                        prefetch(bvh, c);
                        continue;
                    }
                }
                leaf => {
                    tmax[r] = visit.leaf(leaf, r, tmax[r]);
                    if tmax[r] < tmin[r] {
                        live &= !(1 << r);
                        continue;
                    }
                }
            }
            match lane.stack.pop_within(tmax[r]) {
                Some(c) => lane.cur = c,
                None => live &= !(1 << r),
            }
        }
    }
}

/// The per-ray state of a packet query: rays, their watertight and traversal constants, and
/// the lanes in use (rays with an empty interval are left out: they hit nothing).
struct Lanes<'a> {
    rays: &'a [Ray],
    ranges: &'a [Interval],
    wr: [WatertightRay; PACKET_RAYS],
    tr: [TraversalRay; PACKET_RAYS],
    tmin: [f32; PACKET_RAYS],
    tmax: [f32; PACKET_RAYS],
    active: u32,
}

impl<'a> Lanes<'a> {
    #[inline(always)]
    fn new(accel: &Accel, rays: &'a [Ray], ranges: &'a [Interval]) -> Self {
        assert!(
            rays.len() <= PACKET_RAYS && ranges.len() == rays.len() && !rays.is_empty(),
            "a packet is 1 to {PACKET_RAYS} rays, each with its interval"
        );
        let mut l = Lanes {
            rays,
            ranges,
            wr: [WatertightRay::unused(&rays[0]); PACKET_RAYS],
            tr: [TraversalRay::new(&rays[0]); PACKET_RAYS],
            tmin: [0.0; PACKET_RAYS],
            tmax: [f32::NEG_INFINITY; PACKET_RAYS],
            active: 0,
        };
        for (i, (ray, range)) in rays.iter().zip(ranges).enumerate() {
            if range.max > range.min {
                l.wr[i] = accel.watertight(ray);
                l.tr[i] = TraversalRay::new(ray);
                (l.tmin[i], l.tmax[i]) = (range.min, range.max);
                l.active |= 1 << i;
            }
        }
        l
    }
}

/// Nearest hit for each ray of a packet; `MESH` when the accelerator is a plain mesh (every
/// leaf a triangle packet, nothing nested beside the tree), whose leaves take the
/// triangles-only body.
struct NearestPacket<'a, 'b, const AVX: bool, const MESH: bool> {
    accel: &'a Accel,
    bvh: &'a WideBvh,
    lanes: &'b Lanes<'a>,
    best: &'b mut [Best; PACKET_RAYS],
}

impl<const AVX: bool, const MESH: bool> PacketVisit for NearestPacket<'_, '_, AVX, MESH> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, r: usize, t_max: f32) -> f32 {
        let l = self.lanes;
        if MESH {
            let (t_min, best) = (l.ranges[r].min, &mut self.best[r]);
            let p = mesh_packet(self.bvh, leaf);
            return mesh_nearest_leaf::<AVX>(
                p,
                &l.wr[r],
                t_min,
                t_max,
                &mut best.k,
                &mut best.leaf,
            );
        }
        nearest_leaf::<AVX>(
            self.accel,
            self.bvh,
            &l.rays[r],
            &l.wr[r],
            l.ranges[r],
            &mut self.best[r],
            leaf,
        )
    }
}

/// Any hit for each ray of a packet: a ray retires (−∞) at its first. `MESH` as in
/// [`NearestPacket`].
struct AnyPacket<'a, 'b, const AVX: bool, const MESH: bool> {
    accel: &'a Accel,
    bvh: &'a WideBvh,
    lanes: &'b Lanes<'a>,
    hit: u32,
}

impl<const AVX: bool, const MESH: bool> PacketVisit for AnyPacket<'_, '_, AVX, MESH> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, r: usize, t_max: f32) -> f32 {
        let l = self.lanes;
        let hit = if MESH {
            mesh_packet(self.bvh, leaf).any::<AVX>(&l.wr[r], l.ranges[r].min, t_max)
        } else {
            any_leaf::<AVX>(
                self.accel,
                self.bvh,
                &l.rays[r],
                &l.wr[r],
                l.ranges[r],
                leaf,
            )
        };
        if hit {
            self.hit |= 1 << r;
            f32::NEG_INFINITY
        } else {
            t_max
        }
    }
}

impl Accel {
    /// [`Accel::intersect`] of each ray in `rays` (at most [`PACKET_RAYS`]) within its range,
    /// into `out`, traced as one packet: each answer is `intersect`'s, bit for bit.
    ///
    /// # Panics
    ///
    /// If there are more than [`PACKET_RAYS`] rays, or `ranges` or `out` is not as long as
    /// `rays`.
    pub fn intersect_packet(&self, rays: &[Ray], ranges: &[Interval], out: &mut [Option<Hit>]) {
        super::dispatch::nearest_packet(self, rays, ranges, out)
    }

    /// [`Accel::occluded`] of each ray in `rays` (at most [`PACKET_RAYS`]) within its range,
    /// into `out`, traced as one packet: each answer is `occluded`'s.
    ///
    /// # Panics
    ///
    /// As [`Accel::intersect_packet`].
    pub fn occluded_packet(&self, rays: &[Ray], ranges: &[Interval], out: &mut [bool]) {
        super::dispatch::any_packet(self, rays, ranges, out)
    }

    /// [`Accel::intersect_packet`], inlined into each instruction-set variant (`dispatch`).
    #[inline(always)]
    pub(super) fn intersect_packet_impl<const AVX: bool>(
        &self,
        rays: &[Ray],
        ranges: &[Interval],
        out: &mut [Option<Hit>],
    ) {
        assert_eq!(out.len(), rays.len(), "one answer a ray");
        if rays.is_empty() {
            return;
        }
        let mut lanes = Lanes::new(self, rays, ranges);
        let mut best = [Best::new(f32::NEG_INFINITY); PACKET_RAYS];
        for r in bits(lanes.active) {
            best[r] = Best::new(ranges[r].max);
            lanes.tmax[r] = self.nearest_outside(&rays[r], &lanes.wr[r], ranges[r], &mut best[r]);
        }
        if let Some(bvh) = &self.bvh {
            if self.mesh().is_some() {
                self.nearest_stream::<AVX, true>(bvh, &lanes, &mut best);
            } else {
                self.nearest_stream::<AVX, false>(bvh, &lanes, &mut best);
            }
        }
        for (o, b) in out.iter_mut().zip(&best) {
            *o = b.hit();
        }
    }

    /// [`Accel::occluded_packet`], inlined into each instruction-set variant (`dispatch`).
    #[inline(always)]
    pub(super) fn occluded_packet_impl<const AVX: bool>(
        &self,
        rays: &[Ray],
        ranges: &[Interval],
        out: &mut [bool],
    ) {
        assert_eq!(out.len(), rays.len(), "one answer a ray");
        if rays.is_empty() {
            return;
        }
        let lanes = Lanes::new(self, rays, ranges);
        let mut hit = 0u32;
        for r in bits(lanes.active) {
            let blocked = self.outside_blocks(&rays[r], &lanes.wr[r], ranges[r]);
            hit |= u32::from(blocked) << r;
        }
        if let Some(bvh) = &self.bvh {
            hit = if self.mesh().is_some() {
                self.any_stream::<AVX, true>(bvh, &lanes, hit)
            } else {
                self.any_stream::<AVX, false>(bvh, &lanes, hit)
            };
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = hit & (1 << i) != 0;
        }
    }

    /// The packet's nearest-hit traversal of `bvh`, into `best`, with the [`NearestPacket`]
    /// visitor for a plain mesh (`MESH`) or for any primitives.
    #[inline(always)]
    fn nearest_stream<const AVX: bool, const MESH: bool>(
        &self,
        bvh: &WideBvh,
        lanes: &Lanes,
        best: &mut [Best; PACKET_RAYS],
    ) {
        let (tmin, mut tmax) = (lanes.tmin, lanes.tmax);
        let mut v = NearestPacket::<AVX, MESH> {
            accel: self,
            bvh,
            lanes,
            best,
        };
        traverse_stream::<AVX>(bvh, &lanes.tr, &tmin, &mut tmax, lanes.active, &mut v);
    }

    /// The packet's any-hit traversal of `bvh` for the rays not already in `hit` (blocked by
    /// a primitive outside the tree), with the [`AnyPacket`] visitor as in [`Self::nearest_stream`];
    /// the rays blocked.
    #[inline(always)]
    fn any_stream<const AVX: bool, const MESH: bool>(
        &self,
        bvh: &WideBvh,
        lanes: &Lanes,
        hit: u32,
    ) -> u32 {
        let (tmin, mut tmax, active) = (lanes.tmin, lanes.tmax, lanes.active & !hit);
        let mut v = AnyPacket::<AVX, MESH> {
            accel: self,
            bvh,
            lanes,
            hit,
        };
        traverse_stream::<AVX>(bvh, &lanes.tr, &tmin, &mut tmax, active, &mut v);
        v.hit
    }
}

#[cfg(test)]
mod tests;
