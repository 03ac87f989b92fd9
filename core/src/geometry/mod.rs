//! Shapes and their intersection routines. Each shape answers two questions: the nearest
//! parameter t of a hit inside an interval (cheap, for the BVH), and, for the nearest hit only,
//! the surface point with its outward normal and a floating-point error bound.

mod aabox;
mod moving_sphere;
mod parallelogram;
mod plane;
mod sphere;
mod triangle;
mod triangle_packet;

pub use aabox::{AaBox, BoxCrossing};
pub(crate) use moving_sphere::MovingSphere;
pub(crate) use obvhs::aabb::Aabb;
pub use parallelogram::Parallelogram;
pub use plane::Plane;
pub use sphere::Sphere;
pub use triangle::{Triangle, TriangleHit, WatertightRay};
pub(crate) use triangle_packet::{LANES, TrianglePacket};

use crate::math::gamma;
use glam::{DVec3, Vec3A};

/// A point on a surface: position, unit outward (geometric) normal, and a conservative per-axis
/// bound on the absolute error of `p`, used to spawn rays that cannot re-hit the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    pub p: Vec3A,
    pub n: Vec3A,
    pub err: Vec3A,
}

impl SurfacePoint {
    /// From a point computed in f64 that lies on the surface up to f64 rounding: the error is
    /// that of rounding to f32, bounded by `γ(2)·|p|` per axis (one rounding plus margin for the
    /// f64 noise), with a floor of the smallest normal f32 so no component is ever zero.
    pub(crate) fn from_f64(p: DVec3, n: DVec3) -> Self {
        Self::from_f64_shading(p, shading_normal(n))
    }

    /// [`SurfacePoint::from_f64`] with the normal already in its f32 form,
    /// [`shading_normal`]`(n)` (a flat shape's, worked out once when it is made).
    #[inline]
    pub(crate) fn from_f64_shading(p: DVec3, n: Vec3A) -> Self {
        let p32 = p.as_vec3a();
        let err = gamma(2) * p32.abs() + Vec3A::splat(f32::MIN_POSITIVE);
        SurfacePoint { p: p32, n, err }
    }
}

/// The f32 unit normal of a surface point whose f64 normal is `n`: rounded to f32, then
/// normalised in f32.
#[inline]
pub(crate) fn shading_normal(n: DVec3) -> Vec3A {
    n.as_vec3a().normalize()
}

/// An f64 box rounded outward to f32, so the f32 bound contains the f64 shape.
pub(crate) fn aabb_from_f64(min: DVec3, max: DVec3) -> Aabb {
    let lo = min.as_vec3a();
    let hi = max.as_vec3a();
    let lo = Vec3A::new(lo.x.next_down(), lo.y.next_down(), lo.z.next_down());
    let hi = Vec3A::new(hi.x.next_up(), hi.y.next_up(), hi.z.next_up());
    Aabb::new(lo, hi)
}

/// Extension to build obvhs boxes from f64 corners.
pub(crate) trait AabbExt {
    fn from_f64(min: DVec3, max: DVec3) -> Aabb;
}

impl AabbExt for Aabb {
    fn from_f64(min: DVec3, max: DVec3) -> Aabb {
        aabb_from_f64(min, max)
    }
}
