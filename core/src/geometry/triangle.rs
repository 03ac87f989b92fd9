//! Watertight ray/triangle intersection (Woop, Benthin & Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013), with pbrt-v4's conservative t bound (§6.8.4) so that a hit
//! at t ≈ 0 is reported only when t is provably positive.
//!
//! Rays through a shared edge or vertex hit exactly one of the triangles around it (or both,
//! never neither): a closed mesh does not leak.

use super::SurfacePoint;
use crate::math::{Ray, gamma};
use glam::{DVec3, Vec3A};

/// Per-ray constants of the watertight test: the permutation that makes `|d.z|` largest and the
/// shear that maps the ray direction onto +z.
#[derive(Debug, Clone, Copy)]
pub struct WatertightRay {
    pub(crate) origin: Vec3A,
    /// The direction, for the f64 re-check of a t that f32 cannot prove positive.
    dir: Vec3A,
    pub(super) kx: usize,
    pub(super) ky: usize,
    pub(super) kz: usize,
    pub(super) sx: f32,
    pub(super) sy: f32,
    pub(super) sz: f32,
}

impl WatertightRay {
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let kx = if kz == 2 { 0 } else { kz + 1 };
        let ky = if kx == 2 { 0 } else { kx + 1 };
        let dz = d[kz];
        WatertightRay {
            origin: ray.origin,
            dir: d,
            kx,
            ky,
            kz,
            sx: -d[kx] / dz,
            sy: -d[ky] / dz,
            sz: 1.0 / dz,
        }
    }

    /// A stand-in for the queries of an accelerator that holds no triangle, so never reads it:
    /// no shear set up (NaN, so a misuse could never report a hit).
    #[inline(always)]
    pub(crate) fn unused(ray: &Ray) -> Self {
        WatertightRay {
            origin: ray.origin,
            dir: ray.dir,
            kx: 0,
            ky: 1,
            kz: 2,
            sx: f32::NAN,
            sy: f32::NAN,
            sz: f32::NAN,
        }
    }
}

/// A triangle with its vertices; `Copy` so leaves can hold it inline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub(crate) v: [Vec3A; 3],
}

/// Parameter and barycentrics `(b1, b2)` of a hit: `p = (1 − b1 − b2) v0 + b1 v1 + b2 v2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub(crate) b1: f32,
    pub(crate) b2: f32,
}

#[inline(always)]
fn diff_of_products(a: f32, b: f32, c: f32, d: f32) -> f32 {
    // a·b − c·d with one rounding of the products' error (Kahan's algorithm).
    let cd = c * d;
    let err = (-c).mul_add(d, cd);
    let dop = a.mul_add(b, -cd);
    dop + err
}

impl Triangle {
    pub fn new(v0: Vec3A, v1: Vec3A, v2: Vec3A) -> Self {
        Triangle { v: [v0, v1, v2] }
    }

    /// Unnormalised geometric normal `(v1 − v0) × (v2 − v0)`.
    pub(crate) fn cross(&self) -> Vec3A {
        (self.v[1] - self.v[0]).cross(self.v[2] - self.v[0])
    }

    /// Hit with `0 < t < t_max`, or `None`. Always inlined, so that in the accelerator's
    /// FMA variant (`accel::dispatch`) `mul_add` is one instruction instead of a `fmaf` call.
    #[inline(always)]
    pub fn intersect(&self, wr: &WatertightRay, t_max: f32) -> Option<TriangleHit> {
        let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
        let p0 = self.v[0] - wr.origin;
        let p1 = self.v[1] - wr.origin;
        let p2 = self.v[2] - wr.origin;
        let (p0z, p1z, p2z) = (p0[kz], p1[kz], p2[kz]);
        let p0x = p0[kx] + wr.sx * p0z;
        let p0y = p0[ky] + wr.sy * p0z;
        let p1x = p1[kx] + wr.sx * p1z;
        let p1y = p1[ky] + wr.sy * p1z;
        let p2x = p2[kx] + wr.sx * p2z;
        let p2y = p2[ky] + wr.sy * p2z;

        let mut e0 = diff_of_products(p1x, p2y, p1y, p2x);
        let mut e1 = diff_of_products(p2x, p0y, p2y, p0x);
        let mut e2 = diff_of_products(p0x, p1y, p0y, p1x);
        if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
            // Exactly on an edge in f32: decide in f64, as the paper prescribes.
            e0 = (p1x as f64 * p2y as f64 - p1y as f64 * p2x as f64) as f32;
            e1 = (p2x as f64 * p0y as f64 - p2y as f64 * p0x as f64) as f32;
            e2 = (p0x as f64 * p1y as f64 - p0y as f64 * p1x as f64) as f32;
        }
        if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
            return None;
        }
        let det = e0 + e1 + e2;
        if det == 0.0 {
            return None;
        }
        let z0 = p0z * wr.sz;
        let z1 = p1z * wr.sz;
        let z2 = p2z * wr.sz;
        let t_scaled = e0 * z0 + e1 * z1 + e2 * z2;
        if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
            return None;
        }
        if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
            return None;
        }
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // NaN-safe: a NaN t (from a NaN input) is rejected too.
        if t.partial_cmp(&t_max) != Some(std::cmp::Ordering::Less) {
            return None;
        }

        // pbrt-v4 §6.8.4: reject t unless it exceeds its own rounding error bound.
        let max_zt = z0.abs().max(z1.abs()).max(z2.abs());
        let delta_z = gamma(3) * max_zt;
        let max_xt = p0x.abs().max(p1x.abs()).max(p2x.abs());
        let max_yt = p0y.abs().max(p1y.abs()).max(p2y.abs());
        // The shear x' = x + Sx·z errs by γ(5)(|x'| + |z|) with |Sx| ≤ 1 and z the translated,
        // *unscaled* coordinate. pbrt's code uses the scaled z (= z / d_z) here, which is the
        // same only for unit-length directions: with a short direction vector it inflated the
        // bound until real hits were rejected (a 1e-3-sized mesh seen along d = p − o).
        let max_zu = p0z.abs().max(p1z.abs()).max(p2z.abs());
        let delta_x = gamma(5) * (max_xt + max_zu);
        let delta_y = gamma(5) * (max_yt + max_zu);
        let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let max_e = e0.abs().max(e1.abs()).max(e2.abs());
        let delta_t =
            3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
        if t <= delta_t && !self.t_positive_f64(wr) {
            return None;
        }
        Some(TriangleHit {
            t,
            b1: e1 * inv_det,
            b2: e2 * inv_det,
        })
    }

    /// Whether the hit's t is provably positive when recomputed in f64 with the same bound
    /// (in f64 rounding). The f32 bound treats the shear's rounding errors as independent for
    /// the three vertices, so it cannot prove t > 0 for a triangle much smaller than its
    /// distance times 2⁻²⁴ (a far-away ray origin), though t is accurate there; the f64 bound
    /// is 2²⁹ times tighter. Called only when the f32 bound fails.
    #[cold]
    fn t_positive_f64(&self, wr: &WatertightRay) -> bool {
        let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
        let d = wr.dir.as_dvec3();
        let (sx, sy, sz) = (-d[kx] / d[kz], -d[ky] / d[kz], 1.0 / d[kz]);
        let o = wr.origin.as_dvec3();
        let p: [DVec3; 3] = [0, 1, 2].map(|i| self.v[i].as_dvec3() - o);
        let px = p.map(|q| q[kx] + sx * q[kz]);
        let py = p.map(|q| q[ky] + sy * q[kz]);
        let e = [(1, 2), (2, 0), (0, 1)].map(|(a, b)| px[a] * py[b] - py[a] * px[b]);
        let det = e[0] + e[1] + e[2];
        let z = p.map(|q| q[kz] * sz);
        let t_scaled = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
        if det == 0.0 || !(t_scaled / det).is_finite() {
            return false;
        }
        let t = t_scaled / det;
        let g = |n: f64| n * f64::EPSILON * 0.5 / (1.0 - n * f64::EPSILON * 0.5);
        let max = |a: [f64; 3]| a[0].abs().max(a[1].abs()).max(a[2].abs());
        let (max_zt, max_xt, max_yt) = (max(z), max(px), max(py));
        let max_zu = max(p.map(|q| q[kz]));
        let delta_z = g(3.0) * max_zt;
        let delta_x = g(5.0) * (max_xt + max_zu);
        let delta_y = g(5.0) * (max_yt + max_zu);
        let delta_e = 2.0 * (g(2.0) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let delta_t =
            3.0 * (g(3.0) * max(e) * max_zt + delta_e * max_zt + delta_z * max(e)) / det.abs();
        t > delta_t
    }

    /// Surface point by barycentric interpolation (not `o + t d`), with pbrt-v4's bound
    /// `γ(7)·Σ|bᵢ vᵢ|` on its error (eq. 6.25), and the unit geometric normal.
    pub(crate) fn surface_point(&self, b1: f32, b2: f32) -> SurfacePoint {
        let b0 = 1.0 - b1 - b2;
        let [v0, v1, v2] = self.v;
        let p = b0 * v0 + b1 * v1 + b2 * v2;
        let abs_sum = (b0 * v0).abs() + (b1 * v1).abs() + (b2 * v2).abs();
        let err = gamma(7) * abs_sum + Vec3A::splat(f32::MIN_POSITIVE);
        let mut n = self.cross();
        if n.length_squared() == 0.0 || !n.is_finite() {
            // Sliver too thin for f32 cross products: recompute in f64.
            let n64 = (v1.as_dvec3() - v0.as_dvec3()).cross(v2.as_dvec3() - v0.as_dvec3());
            n = if n64 == DVec3::ZERO {
                Vec3A::Z
            } else {
                n64.normalize().as_vec3a()
            };
        }
        SurfacePoint {
            p,
            n: n.normalize(),
            err,
        }
    }

    pub(crate) fn bounds(&self) -> super::Aabb {
        let [a, b, c] = self.v;
        super::Aabb::new(a.min(b).min(c), a.max(b).max(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    fn tri() -> Triangle {
        Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 0.0, 0.0),
            vec3a(0.0, 1.0, 0.0),
        )
    }

    fn hit(t: &Triangle, o: Vec3A, d: Vec3A) -> Option<TriangleHit> {
        t.intersect(&WatertightRay::new(&Ray::new(o, d)), f32::INFINITY)
    }

    /// Edges are part of the triangle: a ray through the midpoint of any one edge (one edge
    /// function exactly 0, the other two positive) hits it, from either side.
    #[test]
    fn rays_through_each_edge_hit_the_triangle() {
        let t = tri();
        for (a, b) in [(0, 1), (1, 2), (2, 0)] {
            let m = 0.5 * (t.v[a] + t.v[b]);
            for z in [1.0, -1.0] {
                let o = m + vec3a(0.0, 0.0, z);
                assert!(
                    hit(&t, o, vec3a(0.0, 0.0, -z)).is_some(),
                    "edge {a}{b}, side {z}"
                );
            }
        }
    }

    /// The f64 fallback of the t-bound test, called directly: far from a small triangle (where
    /// the f32 bound cannot decide) it proves t > 0 for a triangle ahead and not for one behind.
    #[test]
    fn f64_fallback_proves_t_positive_ahead_and_not_behind() {
        let small = Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1e-3, 0.0, 1e-4),
            vec3a(0.0, 1e-3, 2e-4),
        );
        let aim = (small.v[0] + small.v[1] + small.v[2]) / 3.0;
        for dist in [1e3f32, 1e5, 3e6] {
            let o = aim + vec3a(0.3, -0.2, 1.0).normalize() * dist;
            let ahead = WatertightRay::new(&Ray::new(o, aim - o));
            assert!(small.t_positive_f64(&ahead), "ahead at {dist}");
            let behind = WatertightRay::new(&Ray::new(o, o - aim));
            assert!(!small.t_positive_f64(&behind), "behind at {dist}");
        }
    }

    /// pbrt-v4 §6.8.4: a ray leaving a point exactly on the triangle does not hit the triangle
    /// itself, in either direction, whatever rounding does to its t of zero (the t-bound test
    /// and its f64 fallback reject it). The triangle is tilted (plane z = x + y) and the origins
    /// are dyadic points of that plane, exact in f32; the directions are random.
    #[test]
    fn rays_leaving_the_triangle_do_not_hit_it() {
        let t = Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 0.0, 1.0),
            vec3a(0.0, 1.0, 1.0),
        );
        let mut rng = crate::sampling::SampleRng::new(11, 0, 0);
        let mut hits = 0;
        for _ in 0..20_000 {
            let u = rng.below(32) as f32 / 64.0 + 1.0 / 128.0;
            let v = rng.below(32) as f32 / 64.0 + 1.0 / 128.0;
            let o = vec3a(u, v, u + v);
            let d = vec3a(
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
            );
            hits += hit(&t, o, d).is_some() as u32 + hit(&t, o, -d).is_some() as u32;
        }
        assert_eq!(hits, 0);
    }

    #[test]
    fn hit_reports_t_and_barycentrics() {
        let h = hit(&tri(), vec3a(0.25, 0.5, 2.0), vec3a(0.0, 0.0, -1.0)).unwrap();
        assert_eq!(h.t, 2.0);
        assert!((h.b1 - 0.25).abs() < 1e-6 && (h.b2 - 0.5).abs() < 1e-6);
        let sp = tri().surface_point(h.b1, h.b2);
        assert!((sp.p - vec3a(0.25, 0.5, 0.0)).length() < 1e-6);
        assert_eq!(sp.n, vec3a(0.0, 0.0, 1.0));
    }

    #[test]
    fn back_facing_rays_hit_too() {
        assert!(hit(&tri(), vec3a(0.2, 0.2, -1.0), vec3a(0.0, 0.0, 1.0)).is_some());
    }

    #[test]
    fn ray_outside_misses_and_behind_origin_misses() {
        assert!(hit(&tri(), vec3a(0.8, 0.8, 1.0), vec3a(0.0, 0.0, -1.0)).is_none());
        assert!(hit(&tri(), vec3a(0.2, 0.2, 1.0), vec3a(0.0, 0.0, 1.0)).is_none());
    }

    #[test]
    fn t_max_is_exclusive() {
        let wr = WatertightRay::new(&Ray::new(vec3a(0.2, 0.2, 1.0), vec3a(0.0, 0.0, -1.0)));
        assert!(tri().intersect(&wr, 1.0).is_none());
        assert!(tri().intersect(&wr, 1.0001).is_some());
    }

    #[test]
    fn shared_edge_is_hit_by_at_least_one_of_two_triangles() {
        // Two triangles sharing the diagonal of the unit square, rays exactly on it.
        let a = Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 0.0, 0.0),
            vec3a(1.0, 1.0, 0.0),
        );
        let b = Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 1.0, 0.0),
            vec3a(0.0, 1.0, 0.0),
        );
        for i in 1..1000 {
            let s = i as f32 / 1000.0;
            let d = vec3a(0.013 * (i % 7) as f32 - 0.04, -0.011 * (i % 5) as f32, -1.0);
            let o = vec3a(s, s, 0.0) - 3.0 * d; // through (s, s, 0) up to rounding
            assert!(
                hit(&a, o, d).is_some() || hit(&b, o, d).is_some(),
                "leak at {i}"
            );
        }
    }

    #[test]
    fn the_t_bound_does_not_depend_on_the_direction_length() {
        // A 2e-5-sized triangle seen from 5e-3 away along d = target − origin (|d| ≈ 5e-3):
        // pbrt's bound, which mixes scaled and unscaled z, rejected this hit at t ≈ 0.975.
        let t = Triangle::new(
            vec3a(-9.240319e-5, 9.321909e-4, -3.4997397e-4),
            vec3a(-7.200_755e-5, 9.338185e-4, -3.504256e-4),
            vec3a(-8.227_354e-5, 9.266511e-4, -3.6680905e-4),
        );
        let o = vec3a(4.4444315e-3, 8.5777335e-4, -2.5517163e-3);
        let d = vec3a(-4.643_923e-3, 7.6739176e-5, 2.2569462e-3);
        for k in -12..=12 {
            let s = 2f32.powi(k);
            let h = hit(&t, o, d * s).unwrap_or_else(|| panic!("missed with |d| scaled by {s}"));
            assert!(
                (h.t * s - 0.975197).abs() < 1e-5,
                "t = {} at scale {s}",
                h.t
            );
        }
    }

    #[test]
    fn small_triangles_far_from_the_origin_are_hit() {
        // A 0.02-sized triangle 5600 units away: the f32 bound cannot prove t > 0 there.
        let t = Triangle::new(
            vec3a(0.85, 0.0, 0.5),
            vec3a(0.87, 0.0, 0.5),
            vec3a(0.86, 0.02, 0.5),
        );
        let target = vec3a(0.86, 0.005, 0.5);
        for dir in [vec3a(0.3, -0.9, 0.2), vec3a(-0.5, 0.1, -0.8)] {
            let o = target - 5600.0 * dir.normalize();
            for len in [1.0, 5600.0] {
                let d = (target - o).normalize() * len;
                let h = hit(&t, o, d).expect("far hit missed");
                assert!((h.t * len - 5600.0).abs() < 0.01, "t = {}", h.t);
            }
        }
    }

    #[test]
    fn degenerate_triangles_never_hit() {
        let zero = Triangle::new(
            vec3a(1.0, 1.0, 0.0),
            vec3a(1.0, 1.0, 0.0),
            vec3a(1.0, 1.0, 0.0),
        );
        let line = Triangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 1.0, 0.0),
            vec3a(2.0, 2.0, 0.0),
        );
        for t in [zero, line] {
            assert!(hit(&t, vec3a(1.0, 1.0, 1.0), vec3a(0.0, 0.0, -1.0)).is_none());
            let sp = t.surface_point(0.3, 0.3);
            assert!(sp.n.is_finite() && sp.p.is_finite());
        }
    }

    #[test]
    fn ray_starting_on_the_surface_does_not_hit_it() {
        let t = tri();
        let o = vec3a(0.3, 0.3, 0.0);
        for d in [
            vec3a(0.0, 0.1, 1.0),
            vec3a(0.5, -0.2, -1.0),
            vec3a(1.0, 1.0, 1e-3),
        ] {
            assert!(hit(&t, o, d).is_none(), "self hit along {d}");
        }
    }
}
