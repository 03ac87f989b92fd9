//! Infinite planes (FCG 4.4.2): unbounded, so kept outside the BVH.

use super::{SurfacePoint, shading_normal};
use crate::math::{Interval, Ray};
use glam::{DVec3, Vec3A};

/// The plane through `point` with unit normal `normal`. As a CSG solid it is the half-space
/// behind the normal, `(p − point)·normal ≤ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub(crate) point: DVec3,
    pub(crate) normal: DVec3,
    /// The hit points' normal, `shading_normal(normal)`.
    shading: Vec3A,
}

impl Plane {
    pub fn new(point: DVec3, normal: DVec3) -> Self {
        let normal = normal.normalize();
        Plane {
            point,
            normal,
            shading: shading_normal(normal),
        }
    }

    /// `t = (point − o)·n / (d·n)`, in f64; `None` when parallel.
    pub(crate) fn t_of(&self, ray: &Ray) -> Option<f64> {
        let denom = ray.dir.as_dvec3().dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        Some((self.point - ray.origin.as_dvec3()).dot(self.normal) / denom)
    }

    #[inline]
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<f32> {
        let t = self.t_of(ray)? as f32;
        range.surrounds(t).then_some(t)
    }

    /// Hit point projected back onto the plane in f64.
    pub(crate) fn surface_point(&self, ray: &Ray, t: f32) -> SurfacePoint {
        let p = ray.origin.as_dvec3() + t as f64 * ray.dir.as_dvec3();
        let on = p - (p - self.point).dot(self.normal) * self.normal;
        SurfacePoint::from_f64_shading(on, self.shading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;
    use glam::vec3a;

    #[test]
    fn ray_hits_plane_at_expected_t_and_parallel_ray_misses() {
        let pl = Plane::new(DVec3::ZERO, DVec3::Y);
        let r = Ray::new(vec3a(0.0, 2.0, 0.0), vec3a(1.0, -4.0, 0.0));
        assert_eq!(pl.intersect(&r, Interval::forward()), Some(0.5));
        let par = Ray::new(vec3a(0.0, 2.0, 0.0), vec3a(1.0, 0.0, 0.0));
        assert_eq!(pl.intersect(&par, Interval::forward()), None);
    }

    /// The normal stored at construction is the one a hit point used to work out each time:
    /// the f64 normal rounded to f32 and normalised there.
    #[test]
    fn stored_shading_normal_is_the_rounded_renormalised_normal() {
        for n in [
            DVec3::Y,
            DVec3::new(0.3, 1.0, -0.7),
            DVec3::new(-1e-3, 2.0, 1e4),
        ] {
            let pl = Plane::new(DVec3::new(1.0, 2.0, 3.0), n);
            let r = Ray::new(vec3a(0.5, 40.0, -2.0), vec3a(0.01, -1.0, 0.02));
            let want = pl.normal.as_vec3a().normalize();
            assert_eq!(pl.surface_point(&r, 1.0).n, want);
        }
    }

    #[test]
    fn hit_point_is_on_the_plane_far_from_the_origin() {
        let pl = Plane::new(DVec3::new(0.0, 1e4, 0.0), DVec3::new(0.0, 1.0, 1.0));
        let r = Ray::new(vec3a(1e4, 2e4, 3e4), vec3a(-0.3, -1.0, -0.7));
        let t = pl.intersect(&r, Interval::forward()).unwrap();
        let sp = pl.surface_point(&r, t);
        let off = (sp.p.as_dvec3() - pl.point).dot(pl.normal);
        assert!(off.abs() <= sp.err.as_dvec3().length());
    }
}
