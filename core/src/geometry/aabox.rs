//! Axis-aligned boxes, intersected by slabs in f64 (Kay & Kajiya 1986; FCG 12.3.1).

use super::{Aabb, AabbExt, SurfacePoint};
use crate::math::{Interval, Ray};
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AaBox {
    pub(crate) min: DVec3,
    pub(crate) max: DVec3,
}

/// Where a ray crosses a box's boundary: parameter and the face (axis, is-max-side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxCrossing {
    pub(crate) t: f64,
    pub(crate) axis: usize,
    pub(crate) max_side: bool,
}

impl AaBox {
    pub fn new(min: DVec3, max: DVec3) -> Self {
        assert!(min.cmplt(max).all(), "box min must be below max");
        AaBox { min, max }
    }

    pub(crate) fn bounds(&self) -> Aabb {
        Aabb::from_f64(self.min, self.max)
    }

    /// The slab of `axis`: `Err(())` when the ray is parallel to it and outside, `Ok(None)`
    /// when parallel and inside (no constraint), else the near and far t and whether the near
    /// one is on the max side.
    #[inline(always)]
    fn slab(&self, o: DVec3, d: DVec3, axis: usize) -> Result<Option<(f64, f64, bool)>, ()> {
        if d[axis] == 0.0 {
            return if o[axis] < self.min[axis] || o[axis] > self.max[axis] {
                Err(())
            } else {
                Ok(None)
            };
        }
        let inv = 1.0 / d[axis];
        let t_lo = (self.min[axis] - o[axis]) * inv;
        let t_hi = (self.max[axis] - o[axis]) * inv;
        Ok(Some(if t_lo <= t_hi {
            (t_lo, t_hi, false)
        } else {
            (t_hi, t_lo, true)
        }))
    }

    /// Entry and exit crossings of the line through the ray, or `None` if it misses.
    pub(crate) fn crossings(&self, ray: &Ray) -> Option<(BoxCrossing, BoxCrossing)> {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let mut enter = BoxCrossing {
            t: f64::NEG_INFINITY,
            axis: 0,
            max_side: false,
        };
        let mut exit = BoxCrossing {
            t: f64::INFINITY,
            axis: 0,
            max_side: true,
        };
        for axis in 0..3 {
            let Some((near, far, near_max)) = self.slab(o, d, axis).ok()? else {
                continue;
            };
            if near > enter.t {
                enter = BoxCrossing {
                    t: near,
                    axis,
                    max_side: near_max,
                };
            }
            if far < exit.t {
                exit = BoxCrossing {
                    t: far,
                    axis,
                    max_side: !near_max,
                };
            }
        }
        (enter.t <= exit.t).then_some((enter, exit))
    }

    /// The t of [`AaBox::crossings`] alone (the same slabs, compared in the same order, without
    /// the faces), for the hit test.
    #[inline(always)]
    fn crossing_ts(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let (mut enter, mut exit) = (f64::NEG_INFINITY, f64::INFINITY);
        for axis in 0..3 {
            let Some((near, far, _)) = self.slab(o, d, axis).ok()? else {
                continue;
            };
            if near > enter {
                enter = near;
            }
            if far < exit {
                exit = far;
            }
        }
        (enter <= exit).then_some((enter, exit))
    }

    #[inline]
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<f32> {
        let (a, b) = self.crossing_ts(ray)?;
        [a, b]
            .into_iter()
            .map(|t| t as f32)
            .find(|&t| range.surrounds(t))
    }

    /// The hit point with the face coordinate snapped exactly onto the face.
    pub(crate) fn surface_point(&self, ray: &Ray, t: f32) -> SurfacePoint {
        let o = ray.origin.as_dvec3();
        let d = ray.dir.as_dvec3();
        let mut p = o + t as f64 * d;
        // The face is the one whose plane is nearest the point (exact for slab hits).
        let mut best = (f64::INFINITY, 0usize, false);
        for axis in 0..3 {
            for (max_side, plane) in [(false, self.min[axis]), (true, self.max[axis])] {
                let dist = (p[axis] - plane).abs();
                if dist < best.0 {
                    best = (dist, axis, max_side);
                }
            }
        }
        let (_, axis, max_side) = best;
        p[axis] = if max_side {
            self.max[axis]
        } else {
            self.min[axis]
        };
        p = p.clamp(self.min, self.max);
        let mut n = DVec3::ZERO;
        n[axis] = if max_side { 1.0 } else { -1.0 };
        SurfacePoint::from_f64(p, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec3A, vec3a};

    fn cube() -> AaBox {
        AaBox::new(DVec3::splat(-1.0), DVec3::splat(1.0))
    }

    /// The box is closed: a ray parallel to a face and lying in it crosses the box (on the min
    /// face as on the max face), one just outside does not.
    #[test]
    fn rays_lying_in_a_face_cross_the_closed_box() {
        for y in [-1.0, 1.0] {
            let r = Ray::new(vec3a(-5.0, y, 0.0), vec3a(1.0, 0.0, 0.0));
            let (enter, exit) = cube().crossings(&r).expect("in the face");
            assert_eq!((enter.t, exit.t), (4.0, 6.0), "face y = {y}");
        }
        let outside = Ray::new(vec3a(-5.0, 1.0f32.next_up(), 0.0), vec3a(1.0, 0.0, 0.0));
        assert!(cube().crossings(&outside).is_none());
    }

    /// The hit test's t are the crossings' t, bit for bit: rays from all around a box, and
    /// rays with a zero direction component, inside and outside that slab; and hand values.
    #[test]
    fn crossing_ts_are_the_crossings_t() {
        let b = AaBox::new(DVec3::new(-0.7, 0.1, -2.0), DVec3::new(1.3, 0.4, 0.5));
        let mut rng = crate::sampling::SampleRng::new(2, 3, 4);
        let mut r = || rng.next_f32() * 4.0 - 2.0;
        let mut crossed = 0;
        for i in 0..20_000 {
            let mut d = vec3a(r(), r(), r());
            if i % 7 == 0 {
                d[i % 3] = 0.0;
            }
            let ray = Ray::new(vec3a(r(), r(), r()), d);
            let want = b
                .crossings(&ray)
                .map(|(a, e)| (a.t.to_bits(), e.t.to_bits()));
            let got = b.crossing_ts(&ray).map(|(a, e)| (a.to_bits(), e.to_bits()));
            assert_eq!(got, want, "ray {i}: {ray:?}");
            crossed += got.is_some() as u32;
        }
        assert!(crossed > 2_000, "{crossed} rays cross the box");
        // And against hand values (exact in f32 and f64), which do not depend on `crossings`
        // (whose loop shares `slab` with `crossing_ts`): a box entered and left on x, on z,
        // from inside, along a face, outside a slab, and missed.
        let h = AaBox::new(DVec3::new(-0.75, 0.125, -2.0), DVec3::new(1.25, 0.375, 0.5));
        let ts = |o: Vec3A, d: Vec3A| h.crossing_ts(&Ray::new(o, d));
        assert_eq!(
            ts(vec3a(-2.75, 0.25, 0.0), vec3a(1.0, 0.0, 0.0)),
            Some((2.0, 4.0))
        );
        assert_eq!(
            ts(vec3a(0.0, 0.25, 4.5), vec3a(0.0, 0.0, -2.0)),
            Some((2.0, 3.25))
        );
        assert_eq!(
            ts(vec3a(0.25, 0.25, 0.0), vec3a(-0.5, 0.0, 0.0)),
            Some((-2.0, 2.0))
        );
        assert_eq!(
            ts(vec3a(5.0, 0.375, 0.0), vec3a(-1.0, 0.0, 0.0)),
            Some((3.75, 5.75))
        );
        assert_eq!(ts(vec3a(5.0, 0.5, 0.0), vec3a(-1.0, 0.0, 0.0)), None);
        assert_eq!(ts(vec3a(5.0, 0.25, 0.0), vec3a(-1.0, 1.0, 0.0)), None);
    }

    #[test]
    fn ray_hits_front_face_with_outward_normal() {
        let r = Ray::new(vec3a(0.2, 0.3, 5.0), vec3a(0.0, 0.0, -2.0));
        let t = cube().intersect(&r, Interval::forward()).unwrap();
        assert_eq!(t, 2.0);
        let sp = cube().surface_point(&r, t);
        assert_eq!(sp.n, vec3a(0.0, 0.0, 1.0));
        assert_eq!(sp.p.z, 1.0);
    }

    #[test]
    fn ray_from_inside_exits_through_the_far_face() {
        let r = Ray::new(vec3a(0.0, 0.0, 0.0), vec3a(1.0, 0.0, 0.0));
        let t = cube().intersect(&r, Interval::forward()).unwrap();
        assert_eq!(t, 1.0);
        assert_eq!(cube().surface_point(&r, t).n, vec3a(1.0, 0.0, 0.0));
    }

    #[test]
    fn axis_parallel_ray_outside_a_slab_misses() {
        let r = Ray::new(vec3a(0.0, 2.0, 5.0), vec3a(0.0, 0.0, -1.0));
        assert_eq!(cube().intersect(&r, Interval::forward()), None);
    }

    #[test]
    fn crossings_report_entry_and_exit_faces() {
        let r = Ray::new(vec3a(-5.0, 0.0, 0.0), vec3a(1.0, 0.0, 0.0));
        let (a, b) = cube().crossings(&r).unwrap();
        assert_eq!((a.t, a.axis, a.max_side), (4.0, 0, false));
        assert_eq!((b.t, b.axis, b.max_side), (6.0, 0, true));
    }
}
