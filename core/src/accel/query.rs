//! What a traversal does at a leaf, for the two hot queries: nearest hit and any hit. They are
//! visitor structs (not closures) with always-inlined methods, so that the whole query, leaf
//! tests included, is compiled into each instruction-set variant of `dispatch`.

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
        let best = &mut *self.best;
        let mut so_far = best.nested.map_or(best.leaf.t, |h| h.t);
        if let Child::Packet(p) = leaf {
            // Triangles only: the packet's own copy, no `Prim` touched.
            let p = &self.bvh.packets[p as usize];
            if let Some((lane, h)) = p.nearest(self.wr, self.range.min, so_far) {
                best.k = (p.first + lane) as usize;
                best.leaf = h;
                best.nested = None;
                so_far = h.t;
            }
            return so_far;
        }
        for k in leaf_range(self.bvh, leaf) {
            let range = Interval::new(self.range.min, so_far);
            let t = self.accel.test_prim(k, self.ray, self.wr, range, best);
            so_far = so_far.min(t);
        }
        so_far
    }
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
        let (r, wr) = (self.range, self.wr);
        self.hit = match leaf {
            Child::Packet(p) => self.bvh.packets[p as usize].any(wr, r.min, r.max),
            _ => {
                leaf_range(self.bvh, leaf).any(|k| self.accel.any_t(k, self.ray, wr, r).is_finite())
            }
        };
        if self.hit { f32::NEG_INFINITY } else { t_max }
    }
}
