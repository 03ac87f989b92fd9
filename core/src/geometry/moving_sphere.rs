//! A sphere whose centre moves linearly over the shutter (FCG 13.4.5):
//! `c(t) = lerp(c0, c1, (t − t0)/(t1 − t0))`.

use super::{Aabb, Sphere, SurfacePoint};
use crate::math::{Interval, Ray};
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingSphere {
    pub(crate) center0: DVec3,
    pub(crate) center1: DVec3,
    pub(crate) radius: f64,
    /// The shutter `[t0, t1]`; with `t1 = t0` the sphere sits at `center0`.
    pub(crate) shutter: [f32; 2],
}

impl MovingSphere {
    /// The sphere at time `t` (clamped to the shutter).
    #[inline]
    pub(crate) fn at(&self, t: f32) -> Sphere {
        let [t0, t1] = self.shutter;
        let s = if t1 > t0 {
            ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) as f64
        } else {
            0.0
        };
        Sphere::new(self.center0.lerp(self.center1, s), self.radius)
    }

    /// Bounds over the whole path: the union of the end spheres' boxes, which contains every
    /// intermediate sphere because the path is a segment and boxes are convex.
    pub(crate) fn bounds(&self) -> Aabb {
        let a = Sphere::new(self.center0, self.radius).bounds();
        if crate::mutant::active(crate::mutant::Mutant::MotionBoundsT0) {
            return a;
        }
        let b = Sphere::new(self.center1, self.radius).bounds();
        a.union(&b)
    }

    #[inline]
    pub(crate) fn intersect(&self, ray: &Ray, range: Interval) -> Option<f32> {
        self.at(ray.time).intersect(ray, range)
    }

    pub(crate) fn surface_point(&self, ray: &Ray, t: f32) -> SurfacePoint {
        self.at(ray.time).surface_point(ray, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    #[test]
    fn centre_moves_linearly_over_the_shutter() {
        let m = MovingSphere {
            center0: DVec3::ZERO,
            center1: DVec3::new(2.0, 0.0, 0.0),
            radius: 0.5,
            shutter: [1.0, 3.0],
        };
        assert_eq!(m.at(1.0).center, DVec3::ZERO);
        assert_eq!(m.at(2.0).center, DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(m.at(3.0).center, DVec3::new(2.0, 0.0, 0.0));
        let r = Ray::new(vec3a(2.0, 0.0, 5.0), vec3a(0.0, 0.0, -1.0));
        assert!(
            m.intersect(&r.with_time(1.0), Interval::forward())
                .is_none()
        );
        assert_eq!(
            m.intersect(&r.with_time(3.0), Interval::forward()),
            Some(4.5)
        );
    }

    #[test]
    fn bounds_cover_every_intermediate_sphere() {
        let m = MovingSphere {
            center0: DVec3::new(-1.0, 0.0, 2.0),
            center1: DVec3::new(3.0, 1.0, -2.0),
            radius: 0.7,
            shutter: [0.0, 1.0],
        };
        let b = m.bounds();
        for k in 0..=20 {
            let s = m.at(k as f32 / 20.0).bounds();
            assert!(b.min.cmple(s.min).all() && b.max.cmpge(s.max).all());
        }
    }
}
