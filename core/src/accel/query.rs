//! What a traversal does at a leaf, for the two hot queries: nearest hit and any hit. They are
//! visitor structs (not closures) with always-inlined methods, so that the whole query, leaf
//! tests included, is compiled into each instruction-set variant of `dispatch`. The leaf
//! bodies are functions of one ray, shared by the single-ray visitors here and the packet
//! visitors of `packet`, so a ray meets a leaf the same way in both. A plain mesh (every leaf
//! a triangle packet; beside the tree at most leaf shapes, tested first) has visitors of its
//! own, [`MeshNearest`] and [`MeshAny`]: the packet arm alone, so no other shape's code (and
//! none of the per-ray values it would hoist) is in the loop, and the watertight ray set up
//! only at the first leaf.

use super::traverse::{Visit, visit_leaves};
use super::wide::{Child, WideBvh};
use super::{Accel, Best, leaf_range};
use crate::geometry::{TriangleHit, TrianglePacket, WatertightRay};
use crate::math::{Interval, Ray};
use crate::primitive::{Hit, Shape};

impl Accel {
    /// [`Accel::intersect`] over any primitives (those outside the tree, then the tree), inlined
    /// into each instruction-set variant (`dispatch`); `AVX` only in the AVX2 one.
    #[inline(always)]
    pub(super) fn nearest_general<const AVX: bool>(
        &self,
        ray: &Ray,
        range: Interval,
    ) -> Option<Hit> {
        let wr = self.watertight(ray);
        let mut best = Best::new(range.max);
        let t_max = self.nearest_outside(ray, &wr, range, &mut best);
        if let Some(bvh) = &self.bvh {
            let mut v = Nearest::<AVX> {
                accel: self,
                bvh,
                ray,
                wr: &wr,
                range,
                best: &mut best,
            };
            visit_leaves::<AVX>(bvh, ray, range.min, t_max, &mut v);
        }
        best.hit()
    }

    /// [`Accel::occluded`] over any primitives (those outside the tree, then the tree), inlined as
    /// [`Accel::nearest_general`] is.
    #[inline(always)]
    pub(super) fn occluded_general<const AVX: bool>(&self, ray: &Ray, range: Interval) -> bool {
        let wr = self.watertight(ray);
        if self.outside_blocks(ray, &wr, range) {
            return true;
        }
        match &self.bvh {
            None => false,
            Some(bvh) => {
                let mut v = Any::<AVX> {
                    accel: self,
                    bvh,
                    ray,
                    wr: &wr,
                    range,
                    hit: false,
                };
                visit_leaves::<AVX>(bvh, ray, range.min, range.max, &mut v);
                v.hit
            }
        }
    }

    /// [`Accel::intersect`] over a scene with no tree to walk and no triangles
    /// (the `list` flag of `Accel`): the unbounded primitives, then the bounded ones in their (one
    /// leaf's) order, as the traversal would meet them, without its set-up.
    #[inline(always)]
    pub(super) fn nearest_list(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let wr = WatertightRay::unused(ray);
        let mut best = Best::new(range.max);
        let mut so_far = self.nearest_outside(ray, &wr, range, &mut best);
        for k in 0..self.in_tree {
            let t = self.test_prim(k, ray, &wr, Interval::new(range.min, so_far), &mut best);
            so_far = so_far.min(t);
        }
        best.hit()
    }

    /// [`Accel::occluded`] over a scene with no tree to walk and no triangles: every primitive
    /// in index order, bounded first (an any-hit answer does not depend on the order).
    #[inline(always)]
    pub(super) fn occluded_list(&self, ray: &Ray, range: Interval) -> bool {
        let wr = WatertightRay::unused(ray);
        self.any_blocks(0..self.prims.len(), ray, &wr, range)
    }

    /// Test primitive `k`; on a hit record it in `best` and return its t (else ∞). Leaf hits
    /// stay small (`TriangleHit`); only nested ones carry a path.
    #[inline(always)]
    fn test_prim(
        &self,
        k: usize,
        ray: &Ray,
        wr: &WatertightRay,
        range: Interval,
        best: &mut Best,
    ) -> f32 {
        let shape = &self.prims[k].shape;
        let found = match shape {
            Shape::Instance(_) | Shape::Csg(_) => self.hit_nested(k, ray, range).map(|h| {
                best.nested = Some(h);
                h.t
            }),
            s => s.intersect_leaf(ray, wr, range).map(|h| {
                best.nested = None;
                best.leaf = h;
                h.t
            }),
        };
        match found {
            Some(t) => {
                best.k = k;
                t
            }
            None => f32::INFINITY,
        }
    }

    /// The primitives outside the tree (the unbounded ones, and any leaf shapes kept beside a
    /// tree of triangles), tested before it: record the nearest hit in `best` and return the
    /// `tmax` the traversal starts with.
    #[inline(always)]
    pub(super) fn nearest_outside(
        &self,
        ray: &Ray,
        wr: &WatertightRay,
        range: Interval,
        best: &mut Best,
    ) -> f32 {
        let mut t_max = range.max;
        for k in self.in_tree..self.prims.len() {
            let t = self.test_prim(k, ray, wr, Interval::new(range.min, t_max), best);
            t_max = t_max.min(t);
        }
        t_max
    }

    /// Whether a primitive outside the tree blocks the ray within `range`.
    #[inline(always)]
    pub(super) fn outside_blocks(&self, ray: &Ray, wr: &WatertightRay, range: Interval) -> bool {
        self.any_blocks(self.in_tree..self.prims.len(), ray, wr, range)
    }

    /// Whether one of primitives `ks` blocks the ray within `range`. A plain loop, not
    /// `Iterator::any`, whose `try_fold` LLVM left as a call of its own.
    #[inline(always)]
    fn any_blocks(
        &self,
        ks: std::ops::Range<usize>,
        ray: &Ray,
        wr: &WatertightRay,
        range: Interval,
    ) -> bool {
        for k in ks {
            if self.any_t(k, ray, wr, range).is_finite() {
                return true;
            }
        }
        false
    }

    /// The tree, when this is a plain mesh: every leaf a triangle packet, and nothing nested
    /// (instance or CSG) beside it. Its queries take the triangles-only visitors
    /// ([`MeshNearest`], [`MeshAny`]), after testing what lies beside the tree, if anything
    /// does ([`mesh_nearest_beside`], [`mesh_any_beside`]).
    #[inline(always)]
    pub(super) fn mesh(&self) -> Option<&WideBvh> {
        if self.plain_mesh {
            self.bvh.as_ref()
        } else {
            None
        }
    }

    /// The watertight triangle test's per-ray constants, set up only if there are triangles:
    /// without any, no test reads them and [`WatertightRay::unused`] stands in.
    #[inline(always)]
    pub(super) fn watertight(&self, ray: &Ray) -> WatertightRay {
        if self.triangles {
            WatertightRay::new(ray)
        } else {
            WatertightRay::unused(ray)
        }
    }

    /// t of any hit of primitive `k` inside `range` (∞ if none), for any-hit queries.
    #[inline(always)]
    fn any_t(&self, k: usize, ray: &Ray, wr: &WatertightRay, range: Interval) -> f32 {
        match &self.prims[k].shape {
            Shape::Instance(_) | Shape::Csg(_) => self.hit_nested(k, ray, range).map(|h| h.t),
            s => s.intersect_leaf(ray, wr, range).map(|h| h.t),
        }
        .unwrap_or(f32::INFINITY)
    }
}

/// [`Accel::intersect`] in a plain mesh ([`Accel::mesh`]): [`MeshNearest`] over the tree. It
/// gives [`Accel::nearest_general`]'s bits; compiled as its own function in `dispatch`, so the
/// general query's code is as before.
#[inline(always)]
pub(super) fn mesh_nearest<const AVX: bool>(
    bvh: &WideBvh,
    ray: &Ray,
    range: Interval,
) -> Option<Hit> {
    let mut v = MeshNearest::<AVX> {
        bvh,
        ray,
        wr: None,
        t_min: range.min,
        k: usize::MAX,
        leaf: TriangleHit {
            t: range.max,
            b1: 0.0,
            b2: 0.0,
        },
    };
    visit_leaves::<AVX>(bvh, ray, range.min, range.max, &mut v);
    (v.k != usize::MAX).then(|| Hit::top(v.leaf.t, v.leaf.b1, v.leaf.b2, v.k as u32))
}

/// [`Accel::intersect`] in a plain mesh with primitives beside its tree (the unbounded ones,
/// and the leaf shapes of [`super::MAX_BESIDE`]): those first, as [`Accel::nearest_general`]
/// tests them, then [`MeshNearest`] over the tree below the nearest of them. It gives
/// `nearest_general`'s bits on the same accelerator.
#[inline(always)]
pub(super) fn mesh_nearest_beside<const AVX: bool>(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    range: Interval,
) -> Option<Hit> {
    let mut best = Best::new(range.max);
    let t_max = accel.nearest_outside(ray, &WatertightRay::unused(ray), range, &mut best);
    mesh_nearest::<AVX>(bvh, ray, Interval::new(range.min, t_max)).or_else(|| best.hit())
}

/// [`Accel::occluded`] in a plain mesh with primitives beside its tree: those, then
/// [`mesh_any`].
#[inline(always)]
pub(super) fn mesh_any_beside<const AVX: bool>(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    range: Interval,
) -> bool {
    accel.outside_blocks(ray, &WatertightRay::unused(ray), range)
        || mesh_any::<AVX>(bvh, ray, range)
}

/// [`Accel::occluded`] in a plain mesh: [`MeshAny`] over the tree.
#[inline(always)]
pub(super) fn mesh_any<const AVX: bool>(bvh: &WideBvh, ray: &Ray, range: Interval) -> bool {
    let mut v = MeshAny::<AVX> {
        bvh,
        ray,
        wr: None,
        t_min: range.min,
        hit: false,
    };
    visit_leaves::<AVX>(bvh, ray, range.min, range.max, &mut v);
    v.hit
}

/// The packet a plain mesh's leaf holds (every leaf of a `packets_only` tree is one).
#[inline(always)]
pub(super) fn mesh_packet(bvh: &WideBvh, leaf: Child) -> &TrianglePacket {
    match leaf {
        Child::Packet(p) => &bvh.packets[p as usize],
        _ => unreachable!("a packets-only tree has only packet leaves"),
    }
}

/// Nearest hit: shrink `tmax` to each hit found.
struct Nearest<'a, const AVX: bool> {
    accel: &'a Accel,
    bvh: &'a WideBvh,
    ray: &'a Ray,
    wr: &'a WatertightRay,
    range: Interval,
    best: &'a mut Best,
}

impl<const AVX: bool> Visit for Nearest<'_, AVX> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, _t_max: f32) -> f32 {
        nearest_leaf::<AVX>(
            self.accel, self.bvh, self.ray, self.wr, self.range, self.best, leaf,
        )
    }
}

/// The nearest-hit query at a leaf: test its primitives against the nearest hit so far in
/// `best`, record a nearer one, and return the nearest t now known.
#[inline(always)]
pub(super) fn nearest_leaf<const AVX: bool>(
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
        // Triangles only: the packet's own copy, no `Prim` touched; a nearer hit (t below
        // `so_far`, the only kind recorded) replaces any nested one.
        let p = &bvh.packets[p as usize];
        let t = mesh_nearest_leaf::<AVX>(p, wr, range.min, so_far, &mut best.k, &mut best.leaf);
        if t < so_far {
            best.nested = None;
        }
        return t;
    }
    for k in leaf_range(bvh, leaf) {
        let range = Interval::new(range.min, so_far);
        let t = accel.test_prim(k, ray, wr, range, best);
        so_far = so_far.min(t);
    }
    so_far
}

/// Any hit: stop (return −∞) at the first.
struct Any<'a, const AVX: bool> {
    accel: &'a Accel,
    bvh: &'a WideBvh,
    ray: &'a Ray,
    wr: &'a WatertightRay,
    range: Interval,
    hit: bool,
}

impl<const AVX: bool> Visit for Any<'_, AVX> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        self.hit = any_leaf::<AVX>(self.accel, self.bvh, self.ray, self.wr, self.range, leaf);
        if self.hit { f32::NEG_INFINITY } else { t_max }
    }
}

/// The any-hit query at a leaf: whether one of its primitives is hit within `range`.
#[inline(always)]
pub(super) fn any_leaf<const AVX: bool>(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    wr: &WatertightRay,
    range: Interval,
    leaf: Child,
) -> bool {
    match leaf {
        Child::Packet(p) => bvh.packets[p as usize].any::<AVX>(wr, range.min, range.max),
        _ => accel.any_blocks(leaf_range(bvh, leaf), ray, wr, range),
    }
}

/// [`nearest_leaf`] in a plain mesh (the packet arm alone): test the leaf's packet below
/// `t_max`, the nearest so far, record a nearer hit in `k` (its primitive) and `leaf`, and
/// return the nearest t known.
#[inline(always)]
pub(super) fn mesh_nearest_leaf<const AVX: bool>(
    p: &TrianglePacket,
    wr: &WatertightRay,
    t_min: f32,
    t_max: f32,
    k: &mut usize,
    leaf: &mut TriangleHit,
) -> f32 {
    match p.nearest::<AVX>(wr, t_min, t_max) {
        Some((lane, h)) => {
            *k = (p.first + lane) as usize;
            *leaf = h;
            h.t
        }
        None => t_max,
    }
}

/// Nearest hit in a plain mesh: [`mesh_nearest_leaf`], the watertight ray set up at the first
/// leaf reached (a ray that misses every box never needs it).
struct MeshNearest<'a, const AVX: bool> {
    bvh: &'a WideBvh,
    ray: &'a Ray,
    wr: Option<WatertightRay>,
    t_min: f32,
    /// The nearest hit's primitive (`usize::MAX`: none yet) and hit: a [`Best`] without the
    /// nested hit a plain mesh never has (its `Option<Hit>`, carried through every query, was
    /// copied in and out of the frame for nothing).
    k: usize,
    leaf: TriangleHit,
}

impl<const AVX: bool> Visit for MeshNearest<'_, AVX> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        let p = mesh_packet(self.bvh, leaf);
        let wr = self.wr.get_or_insert_with(|| WatertightRay::new(self.ray));
        mesh_nearest_leaf::<AVX>(p, wr, self.t_min, t_max, &mut self.k, &mut self.leaf)
    }
}

/// Any hit in a plain mesh: the leaf's packet test alone, with the watertight ray set up
/// lazily as in [`MeshNearest`].
struct MeshAny<'a, const AVX: bool> {
    bvh: &'a WideBvh,
    ray: &'a Ray,
    wr: Option<WatertightRay>,
    t_min: f32,
    hit: bool,
}

impl<const AVX: bool> Visit for MeshAny<'_, AVX> {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        let p = mesh_packet(self.bvh, leaf);
        let wr = self.wr.get_or_insert_with(|| WatertightRay::new(self.ray));
        self.hit = p.any::<AVX>(wr, self.t_min, t_max);
        if self.hit { f32::NEG_INFINITY } else { t_max }
    }
}

#[cfg(test)]
mod tests;
