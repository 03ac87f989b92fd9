//! Acceleration: a BVH built by obvhs (a PLOC binary BVH with SAH-collapsed leaves) over every
//! bounded primitive, flattened into 8-wide nodes that snell traverses itself (`wide`, `slab`,
//! `traverse`, `query`, `dispatch`), with unbounded ones (planes, unbounded CSG) kept aside and
//! tested linearly. So are a few bounded leaf shapes beside triangles (a mesh on a ground
//! parallelogram, [`MAX_BESIDE`]): the tree is then a plain mesh, with its faster queries.
//! Nearest-hit and any-hit traversal; a small `Copy` hit record, and the full surface point only
//! for the nearest hit. Instances hold a shared definition (its own `Accel`, behind an `Arc`),
//! so the top level is a BVH over instance bounds and memory grows with definitions, not
//! instances.

mod build;
mod crossings;
mod dispatch;
mod huge;
mod packet;
mod query;
mod slab;
mod traverse;
mod wide;

use crate::primitive::{Csg, Hit, Instance, Prim, Shape};

use crate::geometry::{Aabb, SurfacePoint, TriangleHit};
use crate::math::{Interval, Ray};
use build::build_bvh2;
pub use packet::PACKET_RAYS;
use std::ops::Range;
use wide::{Child, WideBvh};

/// The best hit so far during traversal: primitive index, and either a small leaf hit or a
/// nested hit with its path.
#[derive(Clone, Copy)]
pub(crate) struct Best {
    k: usize,
    leaf: TriangleHit,
    nested: Option<Hit>,
}

impl Best {
    /// Nothing found yet, below `t_max`.
    #[inline(always)]
    fn new(t_max: f32) -> Self {
        Best {
            k: usize::MAX,
            leaf: TriangleHit {
                t: t_max,
                b1: 0.0,
                b2: 0.0,
            },
            nested: None,
        }
    }

    /// The hit found, if any, as the queries return it.
    #[inline(always)]
    fn hit(&self) -> Option<Hit> {
        (self.k != usize::MAX).then(|| match self.nested {
            Some(h) => h.prepend(self.k as u32),
            None => Hit::top(self.leaf.t, self.leaf.b1, self.leaf.b2, self.k as u32),
        })
    }
}

/// Most bounded leaf shapes (spheres, moving spheres, boxes, parallelograms) kept out of a
/// tree of triangles, tested linearly before it as the unbounded ones are, so that the tree is
/// a plain mesh (triangle packets only) with the mesh queries. Each is then tested by every
/// ray, where in the tree its box would cull it: a handful costs less than the general leaf
/// code's per-query overhead (a mesh on a ground), a crowd would not.
pub(crate) const MAX_BESIDE: usize = 4;

/// A set of primitives with a BVH over the bounded ones.
#[derive(Debug)]
pub struct Accel {
    bvh: Option<WideBvh>,
    /// The tree's primitives first, in BVH leaf order, then those tested linearly before it:
    /// the bounded leaf shapes kept beside a tree of triangles ([`MAX_BESIDE`]), then the
    /// unbounded ones.
    prims: Vec<Prim>,
    /// How many primitives the tree holds (the first of `prims`).
    in_tree: usize,
    /// Whether every primitive is bounded (then `bounds` holds them all).
    all_bounded: bool,
    /// Whether any primitive is a triangle (else queries skip the watertight ray setup).
    triangles: bool,
    /// Whether this is a plain mesh (see `Accel::mesh`), decided once here rather than on each
    /// query.
    plain_mesh: bool,
    /// Whether the queries take the list (no triangles, and no tree or a tree of one leaf:
    /// nothing a traversal would skip), decided here as `plain_mesh` is.
    list: bool,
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
    pub(crate) fn with_parts(prims: Vec<Prim>, instances: Vec<Instance>, csgs: Vec<Csg>) -> Self {
        let bound = |p: &Prim| match p.shape {
            Shape::Instance(i) => instances[i as usize].bounds(),
            Shape::Csg(i) => csgs[i as usize].bounds(),
            s => s.leaf_bounds(),
        };
        // The tree's primitives and their boxes, and those tested linearly (`outside`).
        let mut bounded = Vec::new();
        let mut aabbs = Vec::new();
        let mut outside = Vec::new();
        for p in prims {
            match bound(&p) {
                Some(b) => {
                    bounded.push(p);
                    aabbs.push(pad(b));
                }
                None => outside.push(p),
            }
        }
        let mut bounds = Aabb::empty();
        for b in &aabbs {
            bounds = bounds.union(b);
        }
        let all_bounded = outside.is_empty();
        // A few leaf shapes beside triangles leave the tree (to go ahead of the unbounded
        // ones), so that it is a plain mesh; not if anything outside it would be nested (the
        // mesh queries keep no nested hit).
        let nested = |p: &Prim| matches!(p.shape, Shape::Instance(_) | Shape::Csg(_));
        let triangle = |p: &Prim| matches!(p.shape, Shape::Triangle(_));
        let others = bounded.iter().filter(|p| !triangle(p)).count();
        if 0 < others
            && others < bounded.len()
            && others <= MAX_BESIDE
            && !bounded.iter().chain(&outside).any(nested)
        {
            let (mut tree, mut boxes, mut beside) = (Vec::new(), Vec::new(), Vec::new());
            for (p, b) in bounded.into_iter().zip(aabbs) {
                if triangle(&p) {
                    tree.push(p);
                    boxes.push(b);
                } else {
                    beside.push(p);
                }
            }
            beside.extend(outside);
            (bounded, aabbs, outside) = (tree, boxes, beside);
        }
        let bvh = if bounded.is_empty() {
            None
        } else {
            let bvh = build_bvh2(&aabbs, wide::MAX_LEAF);
            bounded = bvh
                .primitive_indices
                .iter()
                .map(|&i| bounded[i as usize])
                .collect();
            Some(WideBvh::new(&bvh, |k| match bounded[k].shape {
                Shape::Triangle(t) => Some(t),
                _ => None,
            }))
        };
        let n_in_tree = bounded.len();
        let plain_mesh =
            bvh.as_ref().is_some_and(|b| b.packets_only) && !outside.iter().any(nested);
        bounded.extend(outside);
        let triangles = bounded.iter().any(triangle);
        let list = !triangles && bvh.as_ref().is_none_or(|b| b.lone_leaf.is_some());
        Accel {
            bvh,
            prims: bounded,
            in_tree: n_in_tree,
            all_bounded,
            triangles,
            plain_mesh,
            list,
            bounds,
            instances,
            csgs,
        }
    }

    pub fn prims(&self) -> &[Prim] {
        &self.prims
    }

    /// Bounds of the bounded primitives, in the tree or beside it (empty if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Whether primitives lie outside the tree (past `in_tree`), so a plain mesh's queries
    /// test them first.
    #[inline(always)]
    fn beside(&self) -> bool {
        self.in_tree < self.prims.len()
    }

    /// Bounds of everything, or `None` if any primitive is unbounded.
    pub(crate) fn total_bounds(&self) -> Option<Aabb> {
        (self.all_bounded && !self.prims.is_empty()).then_some(self.bounds)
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

    /// Nearest hit with t strictly inside `range`.
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        if self.list {
            return dispatch::nearest_list(self, ray, range);
        }
        match self.mesh() {
            Some(bvh) if self.beside() => dispatch::nearest_mesh_beside(self, bvh, ray, range),
            Some(bvh) => dispatch::nearest_mesh(bvh, ray, range),
            None => dispatch::nearest(self, ray, range),
        }
    }

    /// Whether anything blocks the ray within `range` (any-hit: stops at the first).
    pub fn occluded(&self, ray: &Ray, range: Interval) -> bool {
        if self.list {
            return dispatch::any_list(self, ray, range);
        }
        match self.mesh() {
            Some(bvh) if self.beside() => dispatch::any_mesh_beside(self, bvh, ray, range),
            Some(bvh) => dispatch::any_mesh(bvh, ray, range),
            None => dispatch::any(self, ray, range),
        }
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

/// Every primitive of a leaf.
#[inline(always)]
fn leaf_range(bvh: &WideBvh, leaf: Child) -> Range<usize> {
    match leaf {
        Child::Leaf { first, count } => first as usize..(first + count) as usize,
        Child::Packet(p) => {
            let p = &bvh.packets[p as usize];
            p.first as usize..(p.first + p.lanes.count_ones()) as usize
        }
        Child::Node(_) => unreachable!("not a leaf"),
    }
}

/// Grow a box by a few ulps of its coordinates so that f32 slab tests, which round, never cull
/// a primitive lying exactly on the box's face (axis-aligned triangles of a mesh cube).
fn pad(b: Aabb) -> Aabb {
    let m = b.min.abs().max(b.max.abs()).max_element();
    let e = m * 4.0 * f32::EPSILON + f32::MIN_POSITIVE;
    Aabb::new(b.min - e, b.max + e)
}

/// Scenes shared by the accelerator's tests.
#[cfg(test)]
pub(crate) mod fixtures {
    use crate::geometry::Triangle;
    use crate::math::Ray;
    use crate::primitive::{Hit, Prim, Shape};
    use crate::sampling::SampleRng;
    use glam::Vec3A;

    /// A primitive of material 0, object 0.
    pub(crate) fn prim(shape: Shape, index: u32) -> Prim {
        Prim {
            shape,
            material: 0,
            object: 0,
            index,
        }
    }

    /// A soup of 2 000 triangles over 300 shared vertices in `[-1, 1]³` (many shared edges and
    /// vertices, so rays aimed at the vertices meet exact ties and the watertight test's f64
    /// fallback), and the vertices.
    pub(crate) fn soup(seed: u64) -> (Vec<Prim>, Vec<Vec3A>) {
        let mut rng = SampleRng::new(seed, 0, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let verts: Vec<Vec3A> = (0..300).map(|_| Vec3A::new(r(), r(), r())).collect();
        let prims = (0..2000)
            .map(|i| {
                let v = |k: usize| verts[(i * 7 + k * 13 + i / 3) % verts.len()];
                prim(Shape::Triangle(Triangle::new(v(0), v(1), v(2))), i as u32)
            })
            .collect();
        (prims, verts)
    }

    /// The soup of `seed` with other shapes among its triangles: a tilted plane (unbounded), a
    /// sphere, a parallelogram and `far` spheres far away (never hit: the same t and the same
    /// shape hit, whatever their number). Up to [`super::MAX_BESIDE`] bounded shapes in all
    /// (`far ≤ MAX_BESIDE − 2`) stay beside a plain mesh's tree; more go in the tree with the
    /// triangles, and the general queries answer. [`CROWD`] is the least that does.
    pub(crate) fn soup_with_shapes(seed: u64, far: usize) -> (Vec<Prim>, Vec<Vec3A>) {
        use crate::geometry::{Parallelogram, Plane, Sphere};
        use glam::DVec3;
        let (mut prims, verts) = soup(seed);
        let plane = Plane::new(DVec3::new(0.0, -0.5, 0.0), DVec3::new(0.1, 1.0, 0.2));
        let sphere = Sphere::new(DVec3::new(0.2, 0.1, -0.3), 0.35);
        let quad = Parallelogram::new(
            DVec3::new(-0.6, -0.4, 0.5),
            DVec3::new(0.9, 0.1, 0.0),
            DVec3::new(0.2, 0.8, -0.3),
        );
        prims.push(prim(Shape::Plane(plane), 2000));
        prims.push(prim(Shape::Sphere(sphere), 2001));
        prims.push(prim(Shape::Parallelogram(quad), 2002));
        for i in 0..far {
            let s = Sphere::new(DVec3::new(40.0 + 2.0 * i as f64, 40.0, 40.0), 0.5);
            prims.push(prim(Shape::Sphere(s), 2003 + i as u32));
        }
        (prims, verts)
    }

    /// The far spheres of [`soup_with_shapes`] that put its shapes in the tree: one bounded
    /// shape more than [`super::MAX_BESIDE`].
    pub(crate) const CROWD: usize = super::MAX_BESIDE - 1;

    /// A hit's bits (t, barycentrics, primitive), for comparing answers exactly.
    pub(crate) fn hit_bits(h: Option<Hit>) -> Option<(u32, u32, u32, u32)> {
        h.map(|h| (h.t.to_bits(), h.b1.to_bits(), h.b2.to_bits(), h.prim()))
    }

    /// Ray `i` of a test over [`soup`]: from a random point of `[-3, 3]³`, aimed at a vertex
    /// (even `i`) or a random point of `[-1, 1]³`; `r` draws uniformly from `[-1, 1)`.
    pub(crate) fn soup_ray(r: &mut impl FnMut() -> f32, verts: &[Vec3A], i: usize) -> Ray {
        let o = Vec3A::new(r(), r(), r()) * 3.0;
        let target = if i.is_multiple_of(2) {
            verts[i % verts.len()]
        } else {
            Vec3A::new(r(), r(), r())
        };
        Ray::new(o, target - o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Parallelogram, Plane, Sphere};
    use crate::sampling::SampleRng;
    use glam::{DVec3, Vec3A};

    fn prim(shape: Shape) -> Prim {
        fixtures::prim(shape, 0)
    }

    /// Small scenes whose tree is one leaf (a plane beside one bounded primitive, as the race
    /// soft shadow and `tests/scenes/soft_shadow_64.json`; two planes, one of them the
    /// parallelogram's, beside it, for ties) take the list queries, and answer
    /// every query as the full traversal does: same t, barycentrics and primitive, same
    /// occlusion.
    #[test]
    fn list_queries_give_the_traversals_answers() {
        let sphere = Shape::Sphere(Sphere::new(DVec3::new(0.0, 0.6, 0.0), 0.5));
        let quad = Shape::Parallelogram(Parallelogram::new(
            DVec3::new(-0.45, 1.2, -0.55),
            DVec3::new(0.9, 0.0, 0.25),
            DVec3::new(-0.2, 0.0, 0.95),
        ));
        let floor = Shape::Plane(Plane::new(DVec3::ZERO, DVec3::Y));
        let on_quad = Shape::Plane(Plane::new(DVec3::new(0.0, 1.2, 0.0), DVec3::Y));
        // The third scene's quad is never seen: the traversal tests the unbounded planes first,
        // and a later primitive must be strictly nearer. A list that put the quad first would
        // take the ties.
        // (A tree of one leaf holding two bounded primitives was not found: obvhs splits even
        // two identical spheres into two leaves, so the list's order among bounded primitives
        // is the leaf's by construction rather than by test.)
        let scenes: [(&[Shape], bool); 3] = [
            (&[floor, sphere], true),
            (&[floor, quad], true),
            (&[on_quad, quad, floor], false),
        ];
        for (shapes, bounded_seen) in scenes {
            let scene = || Accel::build(shapes.iter().map(|&s| prim(s)).collect());
            let short = scene();
            assert!(short.bvh.as_ref().is_some_and(|b| b.lone_leaf.is_some()));
            assert!(!short.triangles && short.list);
            let mut full = scene();
            full.list = false;
            if let Some(b) = full.bvh.as_mut() {
                b.lone_leaf = None;
            }
            let mut rng = SampleRng::new(11, 0, 0);
            let mut r = || rng.next_f32() * 2.0 - 1.0;
            let (mut hits, mut bounded, mut blocked) = (0, 0, 0);
            for _ in 0..20_000 {
                let o = Vec3A::new(r(), r().abs() * 2.0, r());
                let target = Vec3A::new(r() * 0.5, 0.6 + r() * 0.7, r() * 0.5);
                let ray = Ray::new(o, target - o);
                for range in [Interval::forward(), Interval::new(1e-3, 1.0)] {
                    let bits = fixtures::hit_bits;
                    let got = short.intersect(&ray, range);
                    assert_eq!(bits(got), bits(full.intersect(&ray, range)));
                    let occ = short.occluded(&ray, range);
                    assert_eq!(occ, full.occluded(&ray, range));
                    hits += got.is_some() as u32;
                    bounded += got.is_some_and(|h| h.prim() < short.in_tree as u32) as u32;
                    blocked += occ as u32;
                }
            }
            assert!(
                hits > 2_000 && blocked > 2_000 && (bounded > 2_000) == bounded_seen,
                "{hits} hits, {bounded} of the bounded primitive, {blocked} blocked"
            );
        }
    }

    /// A mesh is more than one leaf: no shortcut; it is a plain mesh (its own queries, with the
    /// watertight setup at the first leaf), and the general path would set the setup up too.
    #[test]
    fn meshes_keep_the_traversal_and_take_the_plain_mesh_queries() {
        let mut rng = SampleRng::new(5, 0, 0);
        let mut r = || Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let prims = (0..64)
            .map(|_| {
                let v = r();
                prim(Shape::Triangle(crate::geometry::Triangle::new(
                    v,
                    v + 0.1 * r(),
                    v + 0.1 * r(),
                )))
            })
            .collect();
        let a = Accel::build(prims);
        assert!(a.triangles && a.mesh().is_some() && !a.list);
        assert!(a.bvh.as_ref().is_some_and(|b| b.lone_leaf.is_none()));
    }
}
