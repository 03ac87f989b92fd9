//! Spheres, intersected in f64 with the numerically stable quadratic (FCG 4.4.1; Haines et al.,
//! "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7, 2019).

use super::{Aabb, AabbExt, SurfacePoint};
use crate::math::{Interval, Ray};
use glam::DVec3;

/// A sphere with centre and radius kept in f64.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: DVec3,
    pub(crate) radius: f64,
}

impl Sphere {
    pub fn new(center: DVec3, radius: f64) -> Self {
        assert!(radius > 0.0, "sphere radius must be positive");
        Sphere { center, radius }
    }

    pub(crate) fn bounds(&self) -> Aabb {
        let r = DVec3::splat(self.radius);
        Aabb::from_f64(self.center - r, self.center + r)
    }

    /// Both roots `t0 ≤ t1` of `|o + t d − c|² = r²`, or `None` if the ray misses.
    ///
    /// With `f = o − c`, `a = d·d`, `b = f·d`, the discriminant is computed as
    /// `a (r² − |f − (b/a) d|²)`, which avoids the cancellation of `b² − a c` for distant
    /// origins, and the roots as `c/q` and `q/a` with `q = −(b + sign(b)√Δ)`, which avoids the
    /// cancellation of `−b ± √Δ` (Press et al., Numerical Recipes §5.6).
    pub(crate) fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        #[cfg(feature = "mutants")]
        if crate::mutant::active(crate::mutant::Mutant::SphereNaive) {
            return crate::mutant::bodies::sphere_roots_naive(self.center, self.radius, ray);
        }
        let o = ray.origin.as_dvec3();
        let d = ray.dir.as_dvec3();
        let f = o - self.center;
        let a = d.length_squared();
        if a == 0.0 {
            return None;
        }
        let b = f.dot(d);
        let l = f - (b / a) * d;
        let r2 = self.radius * self.radius;
        let disc = a * (r2 - l.length_squared());
        if disc < 0.0 {
            return None;
        }
        let c = f.length_squared() - r2;
        let q = -(b + disc.sqrt().copysign(b));
        let (mut t0, mut t1) = if q == 0.0 { (0.0, 0.0) } else { (c / q, q / a) };
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        Some((t0, t1))
    }

    /// Nearest t strictly inside `range`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<f32> {
        let (t0, t1) = self.roots(ray)?;
        [t0, t1]
            .into_iter()
            .map(|t| t as f32)
            .find(|&t| range.surrounds(t))
    }

    /// The hit point, outward normal and error bound at parameter `t`.
    ///
    /// The point is re-projected onto the sphere in f64, so its only error is the final
    /// rounding to f32 (half an ulp per component) plus f64 noise; we bound it by `γ(2)·|p|`.
    pub(crate) fn surface_point(&self, ray: &Ray, t: f32) -> SurfacePoint {
        let p = ray.origin.as_dvec3() + t as f64 * ray.dir.as_dvec3();
        let mut radial = p - self.center;
        if radial == DVec3::ZERO {
            radial = DVec3::Z;
        }
        let n = radial.normalize();
        let on = self.center + self.radius * n;
        SurfacePoint::from_f64(on, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    fn unit() -> Sphere {
        Sphere::new(DVec3::ZERO, 1.0)
    }

    #[test]
    fn ray_through_centre_hits_at_distance_minus_radius() {
        let r = Ray::new(vec3a(0.0, 0.0, 5.0), vec3a(0.0, 0.0, -1.0));
        assert_eq!(unit().intersect(&r, Interval::forward()), Some(4.0));
    }

    #[test]
    fn t_scales_inversely_with_direction_length() {
        let r = Ray::new(vec3a(0.0, 0.0, 5.0), vec3a(0.0, 0.0, -4.0));
        assert_eq!(unit().intersect(&r, Interval::forward()), Some(1.0));
    }

    #[test]
    fn ray_from_inside_hits_the_far_side() {
        let r = Ray::new(vec3a(0.0, 0.0, 0.0), vec3a(0.0, 2.0, 0.0));
        let t = unit().intersect(&r, Interval::forward()).unwrap();
        assert!((t - 0.5).abs() < 1e-7);
        let sp = unit().surface_point(&r, t);
        assert!((sp.n - vec3a(0.0, 1.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn grazing_ray_just_outside_misses_and_just_inside_hits() {
        let s = unit();
        let out = Ray::new(vec3a(-5.0, 1.0 + 1e-6, 0.0), vec3a(1.0, 0.0, 0.0));
        let inn = Ray::new(vec3a(-5.0, 1.0 - 1e-6, 0.0), vec3a(1.0, 0.0, 0.0));
        assert_eq!(s.intersect(&out, Interval::forward()), None);
        let t = s.intersect(&inn, Interval::forward()).unwrap();
        assert!((t - 5.0).abs() < 0.01);
    }

    #[test]
    fn distant_origin_keeps_precision_of_the_near_root() {
        // From 1e6 away a naive f32 quadratic loses all digits of the hit distance.
        let s = Sphere::new(DVec3::ZERO, 1e-2);
        let r = Ray::new(vec3a(0.0, 0.0, 1e6), vec3a(0.0, 0.0, -1.0));
        let t = s.intersect(&r, Interval::forward()).unwrap() as f64;
        assert!((t - (1e6 - 1e-2)).abs() <= 1e6 * f32::EPSILON as f64);
    }

    #[test]
    fn bounds_are_the_tight_box_rounded_outward() {
        let s = Sphere::new(DVec3::new(1.0, -2.0, 3.25), 0.3);
        let b = s.bounds();
        let (lo, hi) = (DVec3::new(0.7, -2.3, 2.95), DVec3::new(1.3, -1.7, 3.55));
        for k in 0..3 {
            let (l, h) = (b.min[k] as f64, b.max[k] as f64);
            assert!(l <= lo[k] && lo[k] - l < 1e-6, "axis {k}: {l} vs {}", lo[k]);
            assert!(h >= hi[k] && h - hi[k] < 1e-6, "axis {k}: {h} vs {}", hi[k]);
        }
    }

    #[test]
    fn roots_are_ordered_and_on_the_sphere_from_anywhere_with_any_direction_length() {
        let s = Sphere::new(DVec3::new(0.5, -0.25, 1.0), 2.0);
        // origins ahead of, inside and behind the sphere; directions towards and away from
        // it, of lengths 0.25 … 3 (t scales as 1/|d|)
        for (o, d) in [
            (vec3a(0.5, -0.25, 9.0), vec3a(0.0, 0.1, -3.0)),
            (vec3a(0.5, -0.25, 9.0), vec3a(0.0, -0.1, 3.0)),
            (vec3a(1.0, 0.0, 1.5), vec3a(0.25, 0.0, 0.0)),
            (vec3a(1.0, 0.0, 1.5), vec3a(-0.25, 0.1, 0.0)),
            (vec3a(-6.0, 1.0, 0.0), vec3a(-0.5, 0.0, -0.1)),
        ] {
            let r = Ray::new(o, d);
            let (t0, t1) = s.roots(&r).expect("every line here crosses the sphere");
            assert!(t0 <= t1, "{o:?} {d:?}: {t0} > {t1}");
            for t in [t0, t1] {
                let p = o.as_dvec3() + t * d.as_dvec3();
                let miss = ((p - s.center).length() - s.radius).abs();
                assert!(miss < 1e-12, "{o:?} {d:?} t {t}: off by {miss}");
            }
        }
    }

    #[test]
    fn exactly_tangent_line_has_a_double_root_and_a_miss_has_none() {
        let tangent = Ray::new(vec3a(1.0, 0.0, -5.0), vec3a(0.0, 0.0, 2.0));
        assert_eq!(unit().roots(&tangent), Some((2.5, 2.5)));
        let miss = Ray::new(vec3a(1.5, 0.0, -5.0), vec3a(0.0, 0.0, 2.0));
        assert_eq!(unit().roots(&miss), None);
        let still = Ray::new(vec3a(0.0, 0.0, 0.0), vec3a(0.0, 0.0, 0.0));
        assert_eq!(unit().roots(&still), None);
    }

    #[test]
    fn surface_point_lies_on_the_sphere_within_its_error_bound() {
        let s = Sphere::new(DVec3::new(100.0, -3.0, 7.0), 2.5);
        let r = Ray::new(vec3a(90.0, -2.0, 6.0), vec3a(1.0, -0.05, 0.08));
        let t = s.intersect(&r, Interval::forward()).unwrap();
        let sp = s.surface_point(&r, t);
        let dist = (sp.p.as_dvec3() - s.center).length() - s.radius;
        assert!(dist.abs() <= sp.err.as_dvec3().length());
        assert!(sp.err.min_element() > 0.0);
        // the hit itself (not another point of the sphere), with the outward normal there
        let on_ray = r.origin.as_dvec3() + t as f64 * r.dir.as_dvec3();
        assert!(
            (sp.p.as_dvec3() - on_ray).length() < 1e-4,
            "{:?} vs {on_ray:?}",
            sp.p
        );
        let outward = (on_ray - s.center) / s.radius;
        assert!(
            (sp.n.as_dvec3() - outward).length() < 1e-4,
            "{:?} vs {outward:?}",
            sp.n
        );
    }
}
