//! Acceleration: an obvhs compressed wide BVH (CWBVH, Ylitie et al. 2017) over every bounded
//! primitive, with unbounded planes kept aside and tested linearly. Nearest-hit and any-hit
//! traversal; a small `Copy` hit record, and the full surface point only for the nearest hit.

mod prim;

pub use prim::{Prim, Shape};

use crate::geometry::{Aabb, SurfacePoint, WatertightRay};
use crate::math::{Interval, Ray};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::{CwBvh, builder::build_cwbvh};
use std::time::Duration;

/// The nearest hit found by traversal: which primitive, where along the ray, and the
/// barycentrics for triangles. Cheap to copy; [`Accel::surface`] expands it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    /// Index into the accelerator's primitive list ([`Accel::prim`]).
    pub prim: u32,
    pub b1: f32,
    pub b2: f32,
}

/// A set of primitives with a BVH over the bounded ones.
#[derive(Debug)]
pub struct Accel {
    bvh: Option<CwBvh>,
    /// Bounded primitives first, in BVH leaf order, then the unbounded ones.
    prims: Vec<Prim>,
    bounded: usize,
    bounds: Aabb,
}

impl Accel {
    /// Build over `prims` (any order; the list is reordered to the BVH's leaf order).
    pub fn build(prims: Vec<Prim>) -> Self {
        let (mut bounded, unbounded): (Vec<Prim>, Vec<Prim>) =
            prims.into_iter().partition(|p| p.shape.bounds().is_some());
        let aabbs: Vec<Aabb> = bounded
            .iter()
            .map(|p| pad(p.shape.bounds().expect("partitioned")))
            .collect();
        let mut bounds = Aabb::empty();
        for b in &aabbs {
            bounds = bounds.union(b);
        }
        let bvh = if bounded.is_empty() {
            None
        } else {
            let bvh = build_cwbvh(
                &aabbs,
                BvhBuildParams::fast_build(),
                &mut Duration::default(),
            );
            let mut ordered = Vec::with_capacity(bounded.len());
            for &i in &bvh.primitive_indices {
                ordered.push(bounded[i as usize]);
            }
            bounded = ordered;
            Some(bvh)
        };
        let n_bounded = bounded.len();
        bounded.extend(unbounded);
        Accel {
            bvh,
            prims: bounded,
            bounded: n_bounded,
            bounds,
        }
    }

    /// The primitive a hit refers to.
    pub fn prim(&self, index: u32) -> &Prim {
        &self.prims[index as usize]
    }

    pub fn prims(&self) -> &[Prim] {
        &self.prims
    }

    /// Bounds of the bounded primitives (empty if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Nearest hit with t strictly inside `range`.
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let wr = WatertightRay::new(ray);
        let mut best = Hit {
            t: range.max,
            prim: u32::MAX,
            b1: 0.0,
            b2: 0.0,
        };
        for (k, p) in self.prims[self.bounded..].iter().enumerate() {
            let r = Interval::new(range.min, best.t);
            if let Some(h) = p.shape.intersect(ray, &wr, r) {
                best = Hit {
                    prim: (self.bounded + k) as u32,
                    ..h
                };
            }
        }
        if let Some(bvh) = &self.bvh {
            let oray = obvhs::ray::Ray::new(ray.origin, ray.dir, range.min, best.t);
            let mut rh = obvhs::ray::RayHit::none();
            let mut found = best;
            bvh.ray_traverse(oray, &mut rh, |r, id| {
                match self.prims[id]
                    .shape
                    .intersect(ray, &wr, Interval::new(range.min, r.tmax))
                {
                    Some(h) => {
                        found = Hit {
                            prim: id as u32,
                            ..h
                        };
                        h.t
                    }
                    None => f32::INFINITY,
                }
            });
            best = found;
        }
        (best.prim != u32::MAX).then_some(best)
    }

    /// Whether anything blocks the ray within `range` (any-hit traversal: stops at the first).
    pub fn occluded(&self, ray: &Ray, range: Interval) -> bool {
        let wr = WatertightRay::new(ray);
        if self.prims[self.bounded..]
            .iter()
            .any(|p| p.shape.intersect(ray, &wr, range).is_some())
        {
            return true;
        }
        match &self.bvh {
            None => false,
            Some(bvh) => {
                let oray = obvhs::ray::Ray::new(ray.origin, ray.dir, range.min, range.max);
                !bvh.ray_traverse_miss(oray, |_, id| {
                    self.prims[id]
                        .shape
                        .intersect(ray, &wr, range)
                        .map_or(f32::INFINITY, |h| h.t)
                })
            }
        }
    }

    /// The surface point of a hit found by [`Accel::intersect`] for the same ray.
    pub fn surface(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        self.prim(hit.prim).shape.surface_point(ray, hit)
    }
}

/// Grow a box by a few ulps of its coordinates so that f32 slab tests, which round, never cull
/// a primitive lying exactly on the box's face (axis-aligned triangles of a mesh cube).
fn pad(b: Aabb) -> Aabb {
    let m = b.min.abs().max(b.max.abs()).max_element();
    let e = m * 4.0 * f32::EPSILON + f32::MIN_POSITIVE;
    Aabb::new(b.min - e, b.max + e)
}
