//! The closed set of primitive shapes, dispatched by `match` in the traversal loop.

use super::Hit;
use crate::geometry::{
    AaBox, Aabb, MovingSphere, Parallelogram, Plane, Sphere, SurfacePoint, Triangle, TriangleHit,
    WatertightRay,
};
use crate::math::{Interval, Ray};

/// A primitive's geometry. `Instance` and `Csg` index the owning accelerator's tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Triangle(Triangle),
    Sphere(Sphere),
    MovingSphere(MovingSphere),
    Box(AaBox),
    Parallelogram(Parallelogram),
    Plane(Plane),
    Instance(u32),
    Csg(u32),
}

/// A primitive: geometry, material, and where it came from in the scene file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prim {
    pub shape: Shape,
    /// Material index (unused for instances and CSG nodes: theirs come from their leaves).
    pub material: u32,
    /// Index of the scene object it came from.
    pub object: u32,
    /// Index within that object (the triangle index of a mesh; 0 otherwise).
    pub index: u32,
}

impl Shape {
    /// Bounds of a leaf shape, or `None` for planes. Instances and CSG nodes are bounded by
    /// their accelerator (see `Accel::prim_bounds`).
    pub fn leaf_bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Triangle(t) => Some(t.bounds()),
            Shape::Sphere(s) => Some(s.bounds()),
            Shape::MovingSphere(s) => Some(s.bounds()),
            Shape::Box(b) => Some(b.bounds()),
            Shape::Parallelogram(p) => Some(p.bounds()),
            Shape::Plane(_) | Shape::Instance(_) | Shape::Csg(_) => None,
        }
    }

    /// The nearest hit of a leaf shape strictly inside `range`: t and triangle barycentrics.
    /// Always inlined: small scenes make a call per primitive per ray, whose overhead was about
    /// 21 instructions against 66 for the parallelogram test itself (callgrind).
    #[inline(always)]
    pub fn intersect_leaf(
        &self,
        ray: &Ray,
        wr: &WatertightRay,
        range: Interval,
    ) -> Option<TriangleHit> {
        let only_t = |t: f32| TriangleHit {
            t,
            b1: 0.0,
            b2: 0.0,
        };
        match self {
            Shape::Triangle(tri) => tri.intersect(wr, range.max).filter(|h| h.t > range.min),
            Shape::Sphere(s) => s.intersect(ray, range).map(only_t),
            Shape::MovingSphere(s) => s.intersect(ray, range).map(only_t),
            Shape::Box(b) => b.intersect(ray, range).map(only_t),
            Shape::Parallelogram(p) => p.intersect(ray, range).map(only_t),
            Shape::Plane(p) => p.intersect(ray, range).map(only_t),
            Shape::Instance(_) | Shape::Csg(_) => unreachable!("not a leaf"),
        }
    }

    /// Every crossing of a leaf solid's boundary along the whole line `o + t d`, as
    /// `(t, entering)`. Triangles are handled by the accelerator (they need a shifted origin).
    pub(crate) fn leaf_crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        let mut pair = |t0: f64, t1: f64| {
            if t1 > t0 {
                out.push((t0 as f32, true, Hit::leaf(t0 as f32, 0.0, 0.0)));
                out.push((t1 as f32, false, Hit::leaf(t1 as f32, 0.0, 0.0)));
            }
        };
        match self {
            Shape::Sphere(s) => {
                if let Some((a, b)) = s.roots(ray) {
                    pair(a, b);
                }
            }
            Shape::MovingSphere(s) => {
                if let Some((a, b)) = s.at(ray.time).roots(ray) {
                    pair(a, b);
                }
            }
            Shape::Box(b) => {
                if let Some((a, c)) = b.crossings(ray) {
                    pair(a.t, c.t);
                }
            }
            Shape::Plane(p) => {
                let denom = ray.dir.as_dvec3().dot(p.normal);
                match p.t_of(ray) {
                    Some(t) if t.is_finite() => {
                        let t = t as f32;
                        out.push((t, denom < 0.0, Hit::leaf(t, 0.0, 0.0)));
                    }
                    _ => {
                        // Parallel: inside everywhere or nowhere along the line.
                        let behind = (ray.origin.as_dvec3() - p.point).dot(p.normal) <= 0.0;
                        if behind {
                            let (lo, hi) = (f32::NEG_INFINITY, f32::INFINITY);
                            out.push((lo, true, Hit::leaf(lo, 0.0, 0.0)));
                            out.push((hi, false, Hit::leaf(hi, 0.0, 0.0)));
                        }
                    }
                }
            }
            // Not solids (rejected as CSG operands by validation) or handled elsewhere.
            Shape::Parallelogram(_) | Shape::Triangle(_) | Shape::Instance(_) | Shape::Csg(_) => {}
        }
    }

    pub(crate) fn surface_point(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        match self {
            Shape::Triangle(t) => t.surface_point(hit.b1, hit.b2),
            Shape::Sphere(s) => s.surface_point(ray, hit.t),
            Shape::MovingSphere(s) => s.surface_point(ray, hit.t),
            Shape::Box(b) => b.surface_point(ray, hit.t),
            Shape::Parallelogram(p) => p.surface_point(ray, hit.t),
            Shape::Plane(p) => p.surface_point(ray, hit.t),
            Shape::Instance(_) | Shape::Csg(_) => unreachable!("not a leaf"),
        }
    }
}
