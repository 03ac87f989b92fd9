//! A dielectric sphere in a constant environment (a "furnace"), seen orthographically: the
//! exact radiance of every camera ray under snell's depth convention (docs/conventions.md
//! "Depth"), and its box filter over a pixel.
//!
//! Model (FCG 4th ed. §13.1; Hecht, "Optics", 5th ed., §4.4–4.6). A sphere of radius `r`,
//! index `n` inside and vacuum (`n = 1`) outside, sits in a constant environment of radiance
//! `L`. A ray at impact parameter `b < r` meets it at incidence `θi`, `sin θi = b/r`, and is
//! refracted to `θt`, `sin θt = sin θi / n`. Inside, the ray runs along a chord between two
//! points of the sphere; the triangle of the chord and the two radii is isosceles, so the ray
//! meets the far side at the same angle `θt` to the normal, after a chord of length
//! `2 r cos θt`, and stays in the plane of the ray and the centre. Every inner hit therefore
//! has the same angle `θt < asin(1/n)`, below the critical angle: there is never total internal
//! reflection, and the exact Fresnel reflectance from inside, `R(θt, leaving)`, equals the
//! reflectance from outside `R(θi, entering)` (the unpolarised Fresnel equations are symmetric
//! under exchanging the two media and angles, Hecht §4.6.1). A ray that leaves the sphere
//! (reflected at the first hit or refracted out of an inner hit) never meets the convex
//! sphere again and sees `L`.
//!
//! Levels (snell's convention): the camera ray is level 0 and its hit spawns rays of level 1;
//! a ray above `max_depth = D` is black. The reflected ray (weight `R`) is level 1. The
//! refracted ray is level 1 and makes the first inner hit; the ray making the `m`-th inner hit
//! has level `m`, after `m − 1` internal reflections (weight `(1 − R) R^{m−1}`), each chord
//! scaled by Beer's law `A = a^{2 r cos θt}` (`a` the fraction left per unit distance; pbrt-v4
//! §11.2 writes it `exp(−σt · s)` with `σt = −ln a`), and the ray it refracts out has level
//! `m + 1`. So with `q = R A`:
//!
//! `V_D(θi) = L · ( [D ≥ 1] R + (1 − R)² Σ_{m=1}^{D−1} R^{m−1} A^m )`
//! `        = L · ( [D ≥ 1] R + (1 − R)² A (1 − q^{D−1}) / (1 − q) )`.
//!
//! A stochastic split (reflect with probability `R`, unweighted) has the same expectation.
//! With `a = 1` and `D → ∞` the sum is `R + (1 − R) = 1`: the furnace is invisible, which is
//! why only the truncation and the absorption make the image depend on `n`. At the silhouette
//! (`θi → 90°`) `R → 1`, so `V_D → L` for `D ≥ 1`: the image is continuous across the rim,
//! with a square-root derivative there (`cos θi = √(1 − b²/r²)`).

use crate::antialias::Rect;
use crate::fresnel::{cos_transmitted, fresnel_dielectric};
use crate::quadrature::{GaussLegendre, integrate_breaks};

/// A dielectric sphere in a constant environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurnaceSphere {
    /// Index of refraction inside (outside is vacuum).
    pub ior: f64,
    /// Beer's law: the fraction of radiance left after one unit of distance inside (1 = clear).
    pub attenuation: f64,
    /// The sphere's radius in world units (the chords' lengths).
    pub radius: f64,
    /// snell's `max_depth` (interactions; the camera ray is level 0).
    pub max_depth: u32,
    /// The environment's radiance `L`.
    pub background: f64,
}

impl FurnaceSphere {
    /// `V_D` of a ray meeting the sphere with `cos θi = cos_i ∈ [0, 1]` (module docs).
    pub fn radiance_cos(&self, cos_i: f64) -> f64 {
        let cos_i = cos_i.clamp(0.0, 1.0);
        let r = fresnel_dielectric(cos_i, self.ior, true);
        let cos_t = cos_transmitted(cos_i, self.ior, true).expect("entering: never TIR");
        let a = self.attenuation.powf(2.0 * self.radius * cos_t);
        let d = self.max_depth;
        if d == 0 {
            return 0.0;
        }
        let q = r * a;
        let inner = if q == 1.0 {
            f64::from(d - 1)
        } else {
            (1.0 - q.powi((d - 1) as i32)) / (1.0 - q)
        };
        self.background * (r + (1.0 - r) * (1.0 - r) * a * inner)
    }

    /// Radiance of a ray at relative impact parameter `s = b/r` (the background for `|s| ≥ 1`).
    pub fn radiance(&self, s: f64) -> f64 {
        if s.abs() >= 1.0 {
            self.background
        } else {
            self.radiance_cos((1.0 - s * s).sqrt())
        }
    }

    /// The box-filtered value of `rect` (raster units) when the sphere's silhouette is the disk
    /// of radius `r_px` about `center`: `L + (1/|rect|) ∫∫_{rect ∩ disk} (V − L) dA`
    /// ([`rect_disk_integral`] with Gauss–Legendre of `order`).
    pub fn pixel(&self, rect: Rect, center: [f64; 2], r_px: f64, order: usize) -> f64 {
        let inside = rect_disk_integral(rect, center, r_px, order, |c| {
            self.radiance_cos(c) - self.background
        });
        self.background + inside / rect.area()
    }
}

/// `∫∫_{rect ∩ disk} g(cos θ) dA` for a radial integrand given as a function of
/// `cos θ = √(1 − ρ²/r²)` (`ρ` the distance from `center`), which is the form in which a
/// sphere's image is smooth: in `ρ` it has a square-root singularity at the rim.
///
/// Method: centre-relative `(u, v)`, `u = r sin ψ` (`du = r cos ψ dψ`, so the half-height
/// `h = √(r² − u²) = r cos ψ` of the disk is smooth in ψ) and, for each `u`, `v = h sin φ`
/// (`dv = h cos φ dφ`, and `cos θ = cos ψ cos φ`): `∫∫ g = ∫ dψ r cos ψ ∫ dφ g(cos ψ cos φ)
/// h cos φ`, both integrands smooth. The inner range is `[max(y0, −h), min(y1, h)]` mapped
/// by `asin(·/h)`; the outer is split where `h(u)` equals `|y0|` or `|y1|` (where a limit of
/// the inner range switches between the pixel's side and the rim), each piece integrated by
/// Gauss–Legendre of `order`. With `g = 1` this is the area `rect_disk_area` gives in
/// closed form (tested).
pub fn rect_disk_integral(
    rect: Rect,
    center: [f64; 2],
    r: f64,
    order: usize,
    g: impl Fn(f64) -> f64,
) -> f64 {
    let (x0, x1) = (rect.x0 - center[0], rect.x1 - center[0]);
    let (y0, y1) = (rect.y0 - center[1], rect.y1 - center[1]);
    let (ua, ub) = (x0.max(-r), x1.min(r));
    if ua >= ub || y0 >= r || y1 <= -r || r <= 0.0 {
        return 0.0;
    }
    let psi = |u: f64| (u / r).clamp(-1.0, 1.0).asin();
    let (pa, pb) = (psi(ua), psi(ub));
    let mut breaks = vec![pa, pb];
    for y in [y0, y1] {
        if y.abs() < r {
            let c = (y.abs() / r).acos();
            for p in [-c, c] {
                if p > pa && p < pb {
                    breaks.push(p);
                }
            }
        }
    }
    let rule = GaussLegendre::new(order);
    integrate_breaks(&rule, &breaks, |p| {
        let cp = p.cos();
        let h = r * cp;
        if h <= 0.0 {
            return 0.0;
        }
        let (va, vb) = (y0.max(-h), y1.min(h));
        if va >= vb {
            return 0.0;
        }
        let phi = |v: f64| (v / h).clamp(-1.0, 1.0).asin();
        let inner = rule.integrate(phi(va), phi(vb), |f| {
            let cf = f.cos();
            g(cp * cf) * h * cf
        });
        r * cp * inner
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::antialias::rect_disk_area;
    use crate::fresnel::refract;
    use crate::quadrature::{V3, splitmix};

    fn sphere(ior: f64, attenuation: f64, max_depth: u32) -> FurnaceSphere {
        FurnaceSphere {
            ior,
            attenuation,
            radius: 1.0,
            max_depth,
            background: 1.0,
        }
    }

    #[test]
    fn hand_values_at_normal_incidence() {
        // R0 = 0.04 for n = 1.5; the chord is the diameter 2.
        let s = sphere(1.5, 1.0, 2);
        assert!((s.radiance_cos(1.0) - (0.04 + 0.96 * 0.96)).abs() < 1e-15);
        assert!((sphere(1.5, 1.0, 1).radiance_cos(1.0) - 0.04).abs() < 1e-15);
        assert_eq!(sphere(1.5, 1.0, 0).radiance_cos(1.0), 0.0);
        let a = 0.7f64;
        let v = sphere(1.5, a, 3).radiance_cos(1.0);
        let want = 0.04 + 0.96 * 0.96 * (a * a + 0.04 * a.powi(4));
        assert!((v - want).abs() < 1e-15, "{v} {want}");
        // Outside the silhouette: the background.
        assert_eq!(s.radiance(1.0), 1.0);
        assert_eq!(s.radiance(-1.3), 1.0);
    }

    #[test]
    fn a_clear_sphere_at_unbounded_depth_is_invisible_and_the_rim_is_continuous() {
        for n in [1.33, 1.5, 2.42] {
            let s = sphere(n, 1.0, 400);
            for k in 0..=20 {
                let c = k as f64 / 20.0;
                assert!((s.radiance_cos(c) - 1.0).abs() < 1e-12, "n {n} cos {c}");
            }
            // R → 1 at grazing incidence, so V → L at the rim for any depth ≥ 1.
            let rim = sphere(n, 0.5, 2).radiance_cos(0.0);
            assert!((rim - 1.0).abs() < 1e-12, "{rim}");
        }
    }

    /// A ray–sphere intersection's own root is skipped below this (the walk starts on the
    /// sphere; the next real root is ≥ a chord of a ray at s ≤ 0.95, i.e. ≥ 0.3).
    const SELF_HIT: f64 = 1e-9;

    /// One stochastic path of the tracer's recursion, traced geometrically (ray–sphere roots,
    /// Snell's law at the actual normals, Fresnel at the actual cosines, Beer over the actual
    /// chord), reflecting with probability R as snell's stochastic split does. Independent of
    /// the closed form's symmetry argument (equal angles at every hit, no TIR).
    fn walk(s: &FurnaceSphere, o: V3, d: V3, level: u32, rng: &mut u64) -> f64 {
        if level > s.max_depth {
            return 0.0;
        }
        let (b, c) = (o.dot(d), o.dot(o) - s.radius * s.radius);
        let disc = b * b - c;
        let t = (disc > 0.0)
            .then(|| [-b - disc.sqrt(), -b + disc.sqrt()])
            .and_then(|ts| ts.into_iter().find(|&t| t > SELF_HIT));
        let Some(t) = t else {
            return s.background;
        };
        let p = o + d * t;
        let n = p * (1.0 / p.length());
        let entering = d.dot(n) < 0.0;
        let k = if entering { 1.0 } else { s.attenuation.powf(t) };
        let f = if entering { n } else { -n };
        let cos_i = -d.dot(f);
        let (ni, nt) = if entering { (1.0, s.ior) } else { (s.ior, 1.0) };
        let r = fresnel_dielectric(cos_i, s.ior, entering);
        let reflected = d - f * (2.0 * d.dot(f));
        let next = match refract(d, f, ni, nt) {
            Some(t) if splitmix(rng) >= r => t,
            _ => reflected,
        };
        k * walk(s, p, next, level + 1, rng)
    }

    /// Walks per configuration: the estimate's standard error is ≤ 0.5/√N = 2.5·10⁻³.
    const WALKS: usize = 40_000;
    /// Allowed |mean − V| in standard errors: 18 configurations × 4 impact parameters at
    /// 5σ have a false-alarm chance below 10⁻⁴ in all (and the seeds are fixed).
    const MC_Z: f64 = 5.0;

    #[test]
    fn the_closed_form_matches_a_monte_carlo_of_the_traced_random_walk() {
        let mut rng = 0x5eed_f0a1_u64;
        let mut worst = 0.0f64;
        for (n, a, d) in [
            (1.5, 0.9, 2),
            (1.5, 1.0, 3),
            (1.5, 0.7, 5),
            (1.33, 0.8, 1),
            (2.42, 1.0, 4),
            (2.42, 0.6, 6),
        ] {
            let s = sphere(n, a, d);
            for b in [0.0, 0.3, 0.7, 0.95] {
                let o = V3::new(-5.0, b, 0.0);
                let dir = V3::new(1.0, 0.0, 0.0);
                let xs: Vec<f64> = (0..WALKS).map(|_| walk(&s, o, dir, 0, &mut rng)).collect();
                let mean = xs.iter().sum::<f64>() / WALKS as f64;
                let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (WALKS - 1) as f64;
                let se = (var / WALKS as f64).sqrt();
                let want = s.radiance(b);
                let z = (mean - want) / se.max(1e-300);
                worst = worst.max(z.abs());
                assert!(
                    z.abs() < MC_Z || (se == 0.0 && (mean - want).abs() < 1e-12),
                    "n {n} a {a} D {d} b {b}: walk {mean} ± {se}, closed form {want}"
                );
            }
        }
        eprintln!("worst |z| of the walks: {worst:.2}");
    }

    #[test]
    fn the_region_quadrature_gives_the_closed_form_area_with_g_one() {
        let (c, r) = ([10.3, 9.7], 6.4);
        let mut worst = 0.0f64;
        for j in 2..18 {
            for i in 2..18 {
                let px = Rect::pixel(i, j);
                let q = rect_disk_integral(px, c, r, 16, |_| 1.0);
                worst = worst.max((q - rect_disk_area(px, c, r)).abs());
            }
        }
        // A rectangle holding the whole disk, and one cutting it through the centre.
        let big = Rect::new(0.0, 0.0, 20.0, 20.0);
        let pi_r2 = std::f64::consts::PI * r * r;
        worst = worst.max((rect_disk_integral(big, c, r, 16, |_| 1.0) - pi_r2).abs());
        let half = Rect::new(0.0, 0.0, c[0], 20.0);
        worst = worst.max((rect_disk_integral(half, c, r, 16, |_| 1.0) - pi_r2 / 2.0).abs());
        eprintln!("max |quadrature − closed-form area|: {worst:.2e}");
        assert!(worst < 1e-11, "{worst}");
    }

    /// The `sub × sub` midpoint rule of the pixel (no substitution, no breaks).
    fn midpoint(s: &FurnaceSphere, px: Rect, c: [f64; 2], r: f64, sub: usize) -> f64 {
        let mut sum = 0.0;
        for b in 0..sub {
            for a in 0..sub {
                let x = px.x0 + (a as f64 + 0.5) / sub as f64 - c[0];
                let y = px.y0 + (b as f64 + 0.5) / sub as f64 - c[1];
                sum += s.radiance((x * x + y * y).sqrt() / r);
            }
        }
        sum / (sub * sub) as f64
    }

    /// The 1024² midpoint rule's error on a pixel is dominated by the rim, where the
    /// integrand's derivative is a square root (measured: 7·10⁻⁷ from order 16 here, whose
    /// own error is below 3·10⁻⁸); this bounds it.
    const MIDPOINT_TOL: f64 = 2e-6;
    /// Where the rim crosses a pixel side the outer integrand has a `(ψ − ψc)^{3/2}` term, so
    /// Gauss–Legendre converges as `order⁻⁵` there (measured: order 16 is within 2.9·10⁻⁸
    /// of order 64, order 32 within 1·10⁻⁹); this bounds the change from 16 to 32.
    const ORDER_TOL: f64 = 1e-7;

    #[test]
    fn the_pixel_quadrature_agrees_with_a_fine_midpoint_rule_and_converges() {
        let s = sphere(1.5, 0.9, 2);
        let (c, r) = ([10.3, 9.7], 6.4);
        let (mut worst_mid, mut worst_order) = (0.0f64, 0.0f64);
        // Inside, straddling the rim (several ways), and containing the centre.
        for (i, j) in [
            (10, 9),
            (4, 9),
            (3, 9),
            (10, 3),
            (14, 14),
            (15, 5),
            (12, 11),
        ] {
            let px = Rect::pixel(i, j);
            let q = s.pixel(px, c, r, 16);
            worst_mid = worst_mid.max((q - midpoint(&s, px, c, r, 1024)).abs());
            worst_order = worst_order.max((q - s.pixel(px, c, r, 32)).abs());
        }
        eprintln!(
            "max |order 16 − midpoint 1024²| {worst_mid:.2e}; |order 16 − 32| {worst_order:.2e}"
        );
        assert!(worst_mid < MIDPOINT_TOL, "{worst_mid}");
        assert!(worst_order < ORDER_TOL, "{worst_order}");
        // A pixel the disk does not touch is the background.
        assert_eq!(s.pixel(Rect::pixel(0, 0), c, r, 16), 1.0);
    }
}
