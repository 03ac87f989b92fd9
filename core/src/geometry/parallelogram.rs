//! Parallelograms `c + α a + β b`, `α, β ∈ [0, 1]` (FCG 13.4.2's area light shape).

use super::{Aabb, AabbExt, SurfacePoint, shading_normal};
use crate::math::{Interval, Ray};
use glam::{DVec3, Vec3A};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parallelogram {
    pub(crate) corner: DVec3,
    pub(crate) edge_a: DVec3,
    pub(crate) edge_b: DVec3,
    /// `a × b` (not normalised): its length is the area.
    cross: DVec3,
    /// `1 / |a × b|²`, rounded once here as every test used to round it.
    inv_cross2: f64,
    /// The hit points' normal, `shading_normal(normalize(a × b))`.
    shading: Vec3A,
}

impl Parallelogram {
    pub fn new(corner: DVec3, edge_a: DVec3, edge_b: DVec3) -> Self {
        let cross = edge_a.cross(edge_b);
        assert!(cross.length_squared() > 0.0, "degenerate parallelogram");
        Parallelogram {
            corner,
            edge_a,
            edge_b,
            cross,
            inv_cross2: 1.0 / cross.length_squared(),
            shading: shading_normal(cross.normalize()),
        }
    }

    /// Unit normal `normalize(a × b)`.
    pub(crate) fn normal(&self) -> DVec3 {
        self.cross.normalize()
    }

    pub(crate) fn area(&self) -> f64 {
        self.cross.length()
    }

    pub(crate) fn bounds(&self) -> Aabb {
        let pts = [
            self.corner,
            self.corner + self.edge_a,
            self.corner + self.edge_b,
            self.corner + self.edge_a + self.edge_b,
        ];
        let lo = pts.iter().fold(DVec3::INFINITY, |m, p| m.min(*p));
        let hi = pts.iter().fold(DVec3::NEG_INFINITY, |m, p| m.max(*p));
        Aabb::from_f64(lo, hi)
    }

    /// Parameter t where the ray meets the parallelogram's plane (`None` if parallel), with
    /// the ray's origin and direction in f64.
    #[inline(always)]
    fn plane_t(&self, ray: &Ray) -> Option<(f64, DVec3, DVec3)> {
        let o = ray.origin.as_dvec3();
        let d = ray.dir.as_dvec3();
        let denom = d.dot(self.cross);
        if denom == 0.0 {
            return None;
        }
        Some(((self.corner - o).dot(self.cross) / denom, o, d))
    }

    /// Coordinates (α, β) of the point `q` of the plane, relative to the corner.
    #[inline(always)]
    fn coords(&self, q: DVec3) -> (impl Fn() -> f64, impl Fn() -> f64) {
        let inv = self.inv_cross2;
        (
            move || q.cross(self.edge_b).dot(self.cross) * inv,
            move || self.edge_a.cross(q).dot(self.cross) * inv,
        )
    }

    /// Parameter t and coordinates (α, β) where the ray meets the parallelogram's plane.
    fn solve(&self, ray: &Ray) -> Option<(f64, f64, f64)> {
        let (t, o, d) = self.plane_t(ray)?;
        let (alpha, beta) = self.coords(o + t * d - self.corner);
        Some((t, alpha(), beta()))
    }

    /// The hit's t, if the ray meets the parallelogram strictly inside `range`. The same
    /// operations as [`Parallelogram::solve`] (so the same bits), each test made as soon as its
    /// operand is known: t against the range first (most rays that miss are going away or
    /// blocked before), then α, then β.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, range: Interval) -> Option<f32> {
        let (t, o, d) = self.plane_t(ray)?;
        let t32 = t as f32;
        if !range.surrounds(t32) {
            return None;
        }
        let (alpha, beta) = self.coords(o + t * d - self.corner);
        let unit = |c: f64| (0.0..=1.0).contains(&c);
        (unit(alpha()) && unit(beta())).then_some(t32)
    }

    /// The point `c + α a + β b`, exactly on the plane up to f64 noise.
    pub(crate) fn surface_point(&self, ray: &Ray, _t: f32) -> SurfacePoint {
        let (_, a, b) = self.solve(ray).unwrap_or((0.0, 0.5, 0.5));
        let p = self.corner + a.clamp(0.0, 1.0) * self.edge_a + b.clamp(0.0, 1.0) * self.edge_b;
        SurfacePoint::from_f64_shading(p, self.shading)
    }

    /// The point at coordinates `(ξ1, ξ2)` of the unit square.
    pub(crate) fn point_at(&self, xi1: f64, xi2: f64) -> DVec3 {
        self.corner + xi1 * self.edge_a + xi2 * self.edge_b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    fn quad() -> Parallelogram {
        Parallelogram::new(DVec3::ZERO, DVec3::X, DVec3::Y)
    }

    /// The shading point is `c + αa + βb` at the hit's coordinates: the ray's own point, on a
    /// parallelogram whose edges are neither unit nor axis-aligned.
    #[test]
    fn surface_point_is_where_the_ray_meets_the_parallelogram() {
        let q = Parallelogram::new(
            DVec3::new(1.0, -2.0, 0.5),
            DVec3::new(2.0, 0.5, 0.0),
            DVec3::new(-0.3, 1.5, 0.2),
        );
        for (a, b) in [(0.25, 0.5), (0.9, 0.1), (0.5, 0.75)] {
            let target = q.point_at(a, b).as_vec3a();
            let o = vec3a(0.3, 0.2, 4.0);
            let ray = Ray::new(o, target - o);
            let t = q
                .intersect(&ray, Interval::forward())
                .expect("aimed inside");
            let sp = q.surface_point(&ray, t);
            // The stored normal: the f64 normal rounded to f32 and normalised there.
            assert_eq!(sp.n, q.normal().as_vec3a().normalize());
            assert!(
                (sp.p - target).length() < 1e-5,
                "({a}, {b}): {:?} vs {target:?}",
                sp.p
            );
        }
    }

    #[test]
    fn hits_inside_and_misses_outside_the_edges() {
        let q = quad();
        let hit = Ray::new(vec3a(0.5, 0.5, 1.0), vec3a(0.0, 0.0, -1.0));
        let miss = Ray::new(vec3a(1.5, 0.5, 1.0), vec3a(0.0, 0.0, -1.0));
        assert_eq!(q.intersect(&hit, Interval::forward()), Some(1.0));
        assert_eq!(q.intersect(&miss, Interval::forward()), None);
    }

    #[test]
    fn normal_follows_a_cross_b_and_area_is_its_length() {
        let q = Parallelogram::new(
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 3.0),
        );
        assert_eq!(q.normal(), DVec3::new(0.0, -1.0, 0.0));
        assert!((q.area() - 6.0).abs() < 1e-12);
    }

    /// The early-exit test gives the bits of the full solve followed by the range and edge
    /// tests (the form it replaced), on rays at random, through corners and edges, and with
    /// ranges that end on the hit.
    #[test]
    fn early_exits_give_the_full_solves_answers() {
        let p = Parallelogram::new(
            DVec3::new(-0.45, 1.2, -0.55),
            DVec3::new(0.9, 0.0, 0.25),
            DVec3::new(-0.2, 0.0, 0.95),
        );
        let full = |r: &Ray, range: Interval| {
            let (t, a, b) = p.solve(r)?;
            let inside = (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b);
            let t = t as f32;
            (inside && range.surrounds(t)).then_some(t)
        };
        let mut rng = crate::sampling::SampleRng::new(7, 0, 0);
        let mut r = || rng.next_f32() * 4.0 - 2.0;
        let mut hits = 0;
        for i in 0..50_000 {
            let o = vec3a(r(), r(), r());
            let target = match i % 3 {
                0 => vec3a(r(), r(), r()),
                1 => p.point_at((i % 2) as f64, (i % 5) as f64 * 0.25).as_vec3a(),
                _ => p.point_at(0.5, 0.5).as_vec3a() + 0.5 * vec3a(r(), 0.0, r()),
            };
            let ray = Ray::new(o, target - o);
            let t_end = full(&ray, Interval::forward()).unwrap_or(1.0);
            for range in [
                Interval::forward(),
                Interval::new(0.0, t_end),
                Interval::new(0.0, t_end.next_up()),
                Interval::new(t_end, f32::INFINITY),
            ] {
                let got = p.intersect(&ray, range);
                assert_eq!(got.map(f32::to_bits), full(&ray, range).map(f32::to_bits));
                hits += got.is_some() as u32;
            }
        }
        assert!(hits > 10_000, "{hits} hits: too few to test the edges");
    }

    #[test]
    fn ray_through_a_corner_exactly_hits() {
        let q = quad();
        let r = Ray::new(vec3a(1.0, 1.0, 2.0), vec3a(0.0, 0.0, -1.0));
        assert_eq!(q.intersect(&r, Interval::forward()), Some(2.0));
    }
}
