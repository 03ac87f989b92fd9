//! The closed set of primitive shapes, dispatched by `match` in the traversal loop.

use super::Hit;
use crate::geometry::{
    AaBox, Aabb, Parallelogram, Plane, Sphere, SurfacePoint, Triangle, WatertightRay,
};
use crate::math::{Interval, Ray};

/// A primitive's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Triangle(Triangle),
    Sphere(Sphere),
    Box(AaBox),
    Parallelogram(Parallelogram),
    Plane(Plane),
}

/// A primitive: geometry, material, and where it came from in the scene file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prim {
    pub shape: Shape,
    pub material: u32,
    /// Index of the scene object it came from.
    pub object: u32,
    /// Index within that object (the triangle index of a mesh; 0 otherwise).
    pub index: u32,
}

impl Shape {
    /// Bounds, or `None` for unbounded shapes (planes).
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Triangle(t) => Some(t.bounds()),
            Shape::Sphere(s) => Some(s.bounds()),
            Shape::Box(b) => Some(b.bounds()),
            Shape::Parallelogram(p) => Some(p.bounds()),
            Shape::Plane(_) => None,
        }
    }

    /// The nearest hit strictly inside `range`; `prim` is left for the caller to fill in.
    #[inline]
    pub fn intersect(&self, ray: &Ray, wr: &WatertightRay, range: Interval) -> Option<Hit> {
        let only_t = |t: f32| Hit {
            t,
            prim: 0,
            b1: 0.0,
            b2: 0.0,
        };
        match self {
            Shape::Triangle(tri) => {
                let h = tri.intersect(wr, range.max)?;
                (h.t > range.min).then_some(Hit {
                    t: h.t,
                    prim: 0,
                    b1: h.b1,
                    b2: h.b2,
                })
            }
            Shape::Sphere(s) => s.intersect(ray, range).map(only_t),
            Shape::Box(b) => b.intersect(ray, range).map(only_t),
            Shape::Parallelogram(p) => p.intersect(ray, range).map(only_t),
            Shape::Plane(p) => p.intersect(ray, range).map(only_t),
        }
    }

    pub fn surface_point(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        match self {
            Shape::Triangle(t) => t.surface_point(hit.b1, hit.b2),
            Shape::Sphere(s) => s.surface_point(ray, hit.t),
            Shape::Box(b) => b.surface_point(ray, hit.t),
            Shape::Parallelogram(p) => p.surface_point(ray, hit.t),
            Shape::Plane(p) => p.surface_point(ray, hit.t),
        }
    }
}
