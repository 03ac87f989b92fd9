//! What a traversal does at a leaf, for the two hot queries: nearest hit and any hit. They are
//! visitor structs (not closures) with always-inlined methods, so that the whole query, leaf
//! tests included, is compiled into each instruction-set variant of `dispatch`. The leaf
//! bodies are functions of one ray, shared by the single-ray visitors here and the packet
//! visitors of `packet`, so a ray meets a leaf the same way in both.

use super::traverse::Visit;
use super::wide::{Child, WideBvh};
use super::{Accel, Best, leaf_range};
use crate::geometry::WatertightRay;
use crate::math::{Interval, Ray};

/// Nearest hit: shrink `tmax` to each hit found.
pub(crate) struct Nearest<'a> {
    pub(crate) accel: &'a Accel,
    pub(crate) bvh: &'a WideBvh,
    pub(crate) ray: &'a Ray,
    pub(crate) wr: &'a WatertightRay,
    pub(crate) range: Interval,
    pub(crate) best: &'a mut Best,
}

impl Visit for Nearest<'_> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, _t_max: f32) -> f32 {
        nearest_leaf(
            self.accel, self.bvh, self.ray, self.wr, self.range, self.best, leaf,
        )
    }
}

/// The nearest-hit query at a leaf: test its primitives against the nearest hit so far in
/// `best`, record a nearer one, and return the nearest t now known.
#[inline(always)]
pub(crate) fn nearest_leaf(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    wr: &WatertightRay,
    range: Interval,
    best: &mut Best,
    leaf: Child,
) -> f32 {
    let mut so_far = best.nested.map_or(best.leaf.t, |h| h.t);
    if let Child::Packet(p) = leaf {
        // Triangles only: the packet's own copy, no `Prim` touched.
        let p = &bvh.packets[p as usize];
        if let Some((lane, h)) = p.nearest(wr, range.min, so_far) {
            best.k = (p.first + lane) as usize;
            best.leaf = h;
            best.nested = None;
            so_far = h.t;
        }
        return so_far;
    }
    for k in leaf_range(bvh, leaf) {
        let range = Interval::new(range.min, so_far);
        let t = accel.test_prim(k, ray, wr, range, best);
        so_far = so_far.min(t);
    }
    so_far
}

/// Any hit: stop (return −∞) at the first.
pub(crate) struct Any<'a> {
    pub(crate) accel: &'a Accel,
    pub(crate) bvh: &'a WideBvh,
    pub(crate) ray: &'a Ray,
    pub(crate) wr: &'a WatertightRay,
    pub(crate) range: Interval,
    pub(crate) hit: bool,
}

impl Visit for Any<'_> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        self.hit = any_leaf(self.accel, self.bvh, self.ray, self.wr, self.range, leaf);
        if self.hit { f32::NEG_INFINITY } else { t_max }
    }
}

/// The any-hit query at a leaf: whether one of its primitives is hit within `range`.
#[inline(always)]
pub(crate) fn any_leaf(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    wr: &WatertightRay,
    range: Interval,
    leaf: Child,
) -> bool {
    match leaf {
        Child::Packet(p) => bvh.packets[p as usize].any(wr, range.min, range.max),
        _ => leaf_range(bvh, leaf).any(|k| accel.any_t(k, ray, wr, range).is_finite()),
    }
}
