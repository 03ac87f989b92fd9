//! Acceleration: an obvhs compressed wide BVH (CWBVH, Ylitie et al. 2017) over every bounded
//! primitive, with unbounded ones (planes, unbounded CSG) kept aside and tested linearly.
//! Nearest-hit and any-hit traversal; a small `Copy` hit record, and the full surface point only
//! for the nearest hit. Instances hold a shared definition (its own `Accel`, behind an `Arc`),
//! so the top level is a BVH over instance bounds and memory grows with definitions, not
//! instances.

mod csg;
mod hit;
mod instance;
pub mod intervals;
mod prim;

pub use csg::{CSG_TOLERANCE, Csg, CsgNode};
pub use hit::{Hit, MAX_LEVELS};
pub use instance::Instance;
pub use prim::{Prim, Shape};

use crate::geometry::{Aabb, SurfacePoint, TriangleHit, WatertightRay};
use crate::math::{Interval, Ray};
use glam::Vec3A;
use obvhs::BvhBuildParams;
use obvhs::cwbvh::{CwBvh, builder::build_cwbvh};
use std::time::Duration;

/// The best hit so far during traversal: primitive index, and either a small leaf hit or a
/// nested hit with its path.
struct Best {
    k: usize,
    leaf: TriangleHit,
    nested: Option<Hit>,
}

/// A set of primitives with a BVH over the bounded ones.
#[derive(Debug)]
pub struct Accel {
    bvh: Option<CwBvh>,
    /// Bounded primitives first, in BVH leaf order, then the unbounded ones.
    prims: Vec<Prim>,
    bounded: usize,
    bounds: Aabb,
    instances: Vec<Instance>,
    csgs: Vec<Csg>,
}

impl Accel {
    /// Build over leaf primitives only.
    pub fn build(prims: Vec<Prim>) -> Self {
        Self::with_parts(prims, Vec::new(), Vec::new())
    }

    /// Build over `prims`, whose `Shape::Instance(i)` and `Shape::Csg(i)` index `instances`
    /// and `csgs`. The list is reordered to the BVH's leaf order.
    pub fn with_parts(prims: Vec<Prim>, instances: Vec<Instance>, csgs: Vec<Csg>) -> Self {
        let bound = |p: &Prim| match p.shape {
            Shape::Instance(i) => instances[i as usize].bounds(),
            Shape::Csg(i) => csgs[i as usize].bounds(),
            s => s.leaf_bounds(),
        };
        let mut bounded = Vec::new();
        let mut aabbs = Vec::new();
        let mut unbounded = Vec::new();
        for p in prims {
            match bound(&p) {
                Some(b) => {
                    bounded.push(p);
                    aabbs.push(pad(b));
                }
                None => unbounded.push(p),
            }
        }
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
            bounded = bvh
                .primitive_indices
                .iter()
                .map(|&i| bounded[i as usize])
                .collect();
            Some(bvh)
        };
        let n_bounded = bounded.len();
        bounded.extend(unbounded);
        Accel {
            bvh,
            prims: bounded,
            bounded: n_bounded,
            bounds,
            instances,
            csgs,
        }
    }

    /// The primitive at `index` of this accelerator.
    pub fn prim(&self, index: u32) -> &Prim {
        &self.prims[index as usize]
    }

    pub fn prims(&self) -> &[Prim] {
        &self.prims
    }

    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    pub fn csgs(&self) -> &[Csg] {
        &self.csgs
    }

    /// Bounds of the bounded primitives (empty if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bounds of everything, or `None` if any primitive is unbounded.
    pub fn total_bounds(&self) -> Option<Aabb> {
        (self.bounded == self.prims.len() && self.bounded > 0).then_some(self.bounds)
    }

    /// Nearest hit of instance or CSG primitive `k` strictly inside `range`, with the path
    /// below `k`.
    #[cold]
    fn hit_nested(&self, k: usize, ray: &Ray, range: Interval) -> Option<Hit> {
        match self.prims[k].shape {
            Shape::Instance(i) => {
                let inst = &self.instances[i as usize];
                inst.def.intersect(&inst.ray_to_object(ray), range)
            }
            Shape::Csg(i) => self.csgs[i as usize].intersect(ray, range),
            _ => unreachable!("leaf shapes are handled inline"),
        }
    }

    /// Test primitive `k`; on a hit record it in `best` and return its t (else ∞). Leaf hits
    /// stay small (`TriangleHit`); only nested ones carry a path.
    #[inline]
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

    /// Nearest hit with t strictly inside `range`.
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let wr = WatertightRay::new(ray);
        let mut best = Best {
            k: usize::MAX,
            leaf: TriangleHit {
                t: range.max,
                b1: 0.0,
                b2: 0.0,
            },
            nested: None,
        };
        let mut t_max = range.max;
        for k in self.bounded..self.prims.len() {
            let t = self.test_prim(k, ray, &wr, Interval::new(range.min, t_max), &mut best);
            t_max = t_max.min(t);
        }
        if let Some(bvh) = &self.bvh {
            let oray = bvh_ray(ray, range.min, t_max);
            let mut rh = obvhs::ray::RayHit::none();
            bvh.ray_traverse(oray, &mut rh, |r, id| {
                // The nearest hit so far, unscaled (r.tmax / T_SCALE is exact; the min guards
                // against a t so large that its scaled value overflowed).
                let so_far = best.nested.map_or(best.leaf.t, |h| h.t);
                let t_max = (r.tmax / T_SCALE).min(so_far);
                self.test_prim(id, ray, &wr, Interval::new(range.min, t_max), &mut best) * T_SCALE
            });
        }
        if best.k == usize::MAX {
            return None;
        }
        Some(match best.nested {
            Some(h) => h.prepend(best.k as u32),
            None => Hit::top(best.leaf.t, best.leaf.b1, best.leaf.b2, best.k as u32),
        })
    }

    /// t of any hit of primitive `k` inside `range` (∞ if none), for any-hit queries.
    #[inline]
    fn any_t(&self, k: usize, ray: &Ray, wr: &WatertightRay, range: Interval) -> f32 {
        match &self.prims[k].shape {
            Shape::Instance(_) | Shape::Csg(_) => self.hit_nested(k, ray, range).map(|h| h.t),
            s => s.intersect_leaf(ray, wr, range).map(|h| h.t),
        }
        .unwrap_or(f32::INFINITY)
    }

    /// Whether anything blocks the ray within `range` (any-hit: stops at the first).
    pub fn occluded(&self, ray: &Ray, range: Interval) -> bool {
        let wr = WatertightRay::new(ray);
        if (self.bounded..self.prims.len()).any(|k| self.any_t(k, ray, &wr, range).is_finite()) {
            return true;
        }
        match &self.bvh {
            None => false,
            Some(bvh) => {
                let oray = bvh_ray(ray, range.min, range.max);
                // Any hit ends the traversal: report it as −∞, below every (scaled) tmax.
                !bvh.ray_traverse_miss(oray, |_, id| {
                    if self.any_t(id, ray, &wr, range).is_finite() {
                        f32::NEG_INFINITY
                    } else {
                        f32::INFINITY
                    }
                })
            }
        }
    }

    /// Every boundary crossing `(t, entering, hit)` of this accelerator's solids along the whole
    /// line through the ray (negative t included), for CSG. Triangles count as entering when
    /// the ray meets their front (outward, counter-clockwise) side.
    pub fn crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        for k in 0..self.prims.len() {
            let mut local = Vec::new();
            match self.prims[k].shape {
                Shape::Instance(i) => {
                    let inst = &self.instances[i as usize];
                    inst.def.crossings(&inst.ray_to_object(ray), &mut local);
                }
                Shape::Csg(i) => self.csgs[i as usize].crossings(ray, &mut local),
                Shape::Triangle(_) => continue,
                s => s.leaf_crossings(ray, &mut local),
            }
            out.extend(
                local
                    .into_iter()
                    .map(|(t, e, h)| (t, e, h.prepend(k as u32))),
            );
        }
        self.triangle_crossings(ray, out);
    }

    /// Triangle crossings along the whole line: the origin is moved back before the bounds
    /// (the watertight test only reports t > 0), and t is shifted back afterwards.
    fn triangle_crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        let Some(bvh) = &self.bvh else { return };
        if !self.prims[..self.bounded]
            .iter()
            .any(|p| matches!(p.shape, Shape::Triangle(_)))
        {
            return;
        }
        let b = self.bounds;
        let d = ray.dir.as_dvec3();
        let o = ray.origin.as_dvec3();
        let mut t_lo = f64::INFINITY;
        for c in [b.min.as_dvec3(), b.max.as_dvec3()] {
            for axis in 0..3 {
                if d[axis] != 0.0 {
                    t_lo = t_lo.min((c[axis] - o[axis]) / d[axis]);
                }
            }
        }
        let extent = (b.max - b.min).length() as f64 / d.length().max(f64::MIN_POSITIVE);
        let shift = if t_lo.is_finite() {
            t_lo.min(0.0) - extent - 1.0
        } else {
            0.0
        };
        let shifted = Ray::new((o + shift * d).as_vec3a(), ray.dir).with_time(ray.time);
        let wr = WatertightRay::new(&shifted);
        let oray = bvh_ray(&shifted, 0.0, f32::INFINITY);
        bvh.ray_traverse_anyhit(oray, |_, id| {
            if let Shape::Triangle(tri) = self.prims[id].shape
                && let Some(h) = tri.intersect(&wr, f32::INFINITY)
            {
                let t = (h.t as f64 + shift) as f32;
                let entering = tri.cross().dot(ray.dir) < 0.0;
                out.push((t, entering, Hit::leaf(t, h.b1, h.b2).prepend(id as u32)));
            }
        });
    }

    /// The surface point and material of a hit found by [`Accel::intersect`] for this ray.
    #[inline]
    pub fn surface(&self, ray: &Ray, hit: &Hit) -> (SurfacePoint, u32) {
        let prim = &self.prims[hit.prim() as usize];
        if hit.path().len() == 1 && !matches!(prim.shape, Shape::Instance(_) | Shape::Csg(_)) {
            return (prim.shape.surface_point(ray, hit), prim.material);
        }
        let (mut sp, m) = self.surface_at(ray, hit, 0);
        if hit.flip {
            sp.n = -sp.n;
        }
        (sp, m)
    }

    fn surface_at(&self, ray: &Ray, hit: &Hit, level: usize) -> (SurfacePoint, u32) {
        let prim = &self.prims[hit.at(level) as usize];
        match prim.shape {
            Shape::Instance(i) => {
                let inst = &self.instances[i as usize];
                let (sp, m) = inst
                    .def
                    .surface_at(&inst.ray_to_object(ray), hit, level + 1);
                (inst.surface_to_world(sp), m)
            }
            Shape::Csg(i) => {
                let csg = &self.csgs[i as usize];
                csg.leaves[hit.at(level + 1) as usize].surface_at(ray, hit, level + 2)
            }
            s => (s.surface_point(ray, hit), prim.material),
        }
    }
}

/// Scale of the t that obvhs's traversal sees. Its CWBVH node test clamps every box's entry to
/// `t ≥ 1e-4` (`obvhs::cwbvh::node::EPSILON`, in units of the direction's length) whatever the
/// ray's `tmin`, so boxes a ray leaves before `t = 1e-4` were culled with the hits in them: rays
/// escaped from inside small meshes, or long direction vectors missed nearby surfaces. The
/// traversal ray's inverse direction and `tmax` are scaled by this power of two (exactly), so
/// the clamp falls to `1e-4 / 2³² ≈ 2.3e-14`; hits are unscaled before they are compared.
const T_SCALE: f32 = 4_294_967_296.0;

/// The ray obvhs traverses, with its t scaled by [`T_SCALE`].
///
/// obvhs's own `Ray::new` replaces direction components with `|c| ≤ f32::EPSILON` by
/// `±f32::EPSILON` (absolute, not relative to `|d|`): for a short direction vector that is a real
/// slope, and rays far from a primitive drifted out of boxes they never leave (a unit sphere 1e4
/// away along a direction of length 0.01 was missed). Here a component below `2⁻⁴⁰ max|dᵢ|` gets
/// the inverse `±2⁴⁰ / max|dᵢ|`: a drift far below the boxes' padding, and still finite. Its sign
/// follows obvhs's slab choice (`c < 0`), so `−0` counts as positive.
#[inline]
fn bvh_ray(ray: &Ray, tmin: f32, tmax: f32) -> obvhs::ray::Ray {
    let floor = (ray.dir.abs().max_element() * TINY_SLOPE).max(f32::MIN_POSITIVE);
    let inv = |c: f32| {
        let i = if c.abs() > floor {
            1.0 / c
        } else if c < 0.0 {
            -1.0 / floor
        } else {
            1.0 / floor
        };
        (i * T_SCALE).clamp(-f32::MAX, f32::MAX)
    };
    obvhs::ray::Ray {
        origin: ray.origin,
        direction: ray.dir,
        inv_direction: Vec3A::new(inv(ray.dir.x), inv(ray.dir.y), inv(ray.dir.z)),
        tmin: tmin * T_SCALE,
        tmax: tmax * T_SCALE,
    }
}

/// Relative size below which a direction component is treated as zero by the traversal.
const TINY_SLOPE: f32 = 1.0 / 1_099_511_627_776.0;

/// Grow a box by a few ulps of its coordinates so that f32 slab tests, which round, never cull
/// a primitive lying exactly on the box's face (axis-aligned triangles of a mesh cube).
fn pad(b: Aabb) -> Aabb {
    let m = b.min.abs().max(b.max.abs()).max_element();
    let e = m * 4.0 * f32::EPSILON + f32::MIN_POSITIVE;
    Aabb::new(b.min - e, b.max + e)
}
