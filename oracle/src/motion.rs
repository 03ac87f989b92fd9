//! Motion blur: the fraction of the shutter `[t0, t1]` during which a fixed point (or ray) is
//! covered by a disk/sphere whose centre moves linearly (docs/conventions.md:
//! `c(t) = lerp(c0, c1, (t − t0)/(t1 − t0))`, radius `r`), and its exact average over a pixel.
//!
//! With camera-ray times uniform on the shutter (FCG 4th ed. §13.4.5; Cook, Porter & Carpenter
//! 1984, "Distributed ray tracing"), the expected value of a pixel that sees the moving object
//! with radiance `L_obj` over a background `L_bg` is `mix(f, L_obj, L_bg)` with `f` the
//! pixel-and-shutter average coverage computed here.
//!
//! Time is normalised: `s = (t − t0)/(t1 − t0) ∈ [0, 1]`, so fractions do not depend on `t0, t1`.

use crate::antialias::{Rect, rect_disk_area};
use crate::quadrature::{GaussLegendre, V3, integrate_adaptive};

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The normalised-time interval `[s_in, s_out] ⊂ [0, 1]` during which `|c(s) − p| ≤ r`, with
/// `c(s) = c0 + s (c1 − c0)`, or `None` if never covered (in any dimension `N`).
///
/// `|c0 − p + sΔ|² ≤ r²` is the quadratic `A s² + 2B s + C ≤ 0` with `A = |Δ|²`,
/// `B = (c0 − p)·Δ`, `C = |c0 − p|² − r²`; its roots `(−B ± sqrt(B² − AC))/A` (computed in the
/// cancellation-free form `q = −(B + sign(B) sqrt(B² − AC))`, roots `q/A` and `C/q`; Press et al.
/// §5.6) are clipped to `[0, 1]`. A static centre (`A = 0`) covers all or nothing.
pub fn covered_interval<const N: usize>(
    p: [f64; N],
    c0: [f64; N],
    c1: [f64; N],
    r: f64,
) -> Option<(f64, f64)> {
    let e: [f64; N] = std::array::from_fn(|i| c0[i] - p[i]);
    let d: [f64; N] = std::array::from_fn(|i| c1[i] - c0[i]);
    let (a, b, c) = (dot(&d, &d), dot(&e, &d), dot(&e, &e) - r * r);
    if a == 0.0 {
        return (c <= 0.0).then_some((0.0, 1.0));
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -(b + b.signum() * disc.sqrt());
    let (s1, s2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    let (lo, hi) = (s1.min(s2).max(0.0), s1.max(s2).min(1.0));
    (lo <= hi).then_some((lo, hi))
}

/// Fraction of the shutter during which `p` is covered: `s_out − s_in` of `covered_interval`.
pub fn coverage_fraction<const N: usize>(p: [f64; N], c0: [f64; N], c1: [f64; N], r: f64) -> f64 {
    covered_interval(p, c0, c1, r).map_or(0.0, |(a, b)| b - a)
}

/// The covered interval in absolute time: `t0 + s (t1 − t0)` of `covered_interval`.
pub fn covered_time_interval<const N: usize>(
    p: [f64; N],
    c0: [f64; N],
    c1: [f64; N],
    r: f64,
    [t0, t1]: [f64; 2],
) -> Option<(f64, f64)> {
    covered_interval(p, c0, c1, r).map(|(a, b)| (t0 + a * (t1 - t0), t0 + b * (t1 - t0)))
}

/// Variance of the number of stratified sample times inside `[a, b] ⊂ [0, 1]`, for `m · n`
/// times made of `n` equal strata `[k/n, (k+1)/n)` each holding `m` independent uniform points
/// (the projection of an `n × n` jittered pattern onto one axis has `m = n`):
///
/// `Var N = Σ_k m · p_k (1 − p_k)`,  `p_k = n · |[a, b] ∩ [k/n, (k+1)/n)|`,
///
/// since the count in stratum `k` is Binomial(m, p_k) and strata are independent (stratified
/// sampling; Mitchell 1996, "Consequences of stratified sampling in graphics", §2; FCG 4th ed.
/// §13.4.1). Only the strata holding an end of the interval contribute. This makes the shutter
/// coverage z-test exact for jittered times rather than conservative.
pub fn stratified_count_variance(a: f64, b: f64, n: u32, m: u32) -> f64 {
    assert!(
        n > 0 && a <= b,
        "stratified_count_variance: n > 0 and a ≤ b"
    );
    let w = 1.0 / n as f64;
    (0..n)
        .map(|k| {
            let (lo, hi) = (k as f64 * w, (k + 1) as f64 * w);
            let p = ((b.min(hi) - a.max(lo)).max(0.0) / w).clamp(0.0, 1.0);
            m as f64 * p * (1.0 - p)
        })
        .sum()
}

/// Fraction of the shutter during which the ray `a + t b` (`t > 0`, `b` any non-zero length)
/// hits the moving sphere. The ray hits the sphere iff the centre's distance to the ray's line
/// is `≤ r` and the sphere is in front; the perpendicular offset
/// `e(s) − (e(s)·b̂) b̂`, `e(s) = c(s) − a`, is linear in `s`, so this is `coverage_fraction` of
/// the origin by the moving perpendicular offset. Returns `None` unless the sphere is entirely
/// in front of the origin for the whole shutter (`e(s)·b̂ > r` at `s = 0` and `s = 1`, hence
/// everywhere), the only case in which "line within `r`" and "ray hits" coincide.
pub fn ray_coverage_fraction(a: V3, b: V3, c0: V3, c1: V3, r: f64) -> Option<f64> {
    ray_covered_interval(a, b, c0, c1, r).map(|i| i.map_or(0.0, |(lo, hi)| hi - lo))
}

/// The normalised-time interval `[s_in, s_out]` during which the ray `a + t b` hits the moving
/// sphere (`Some(None)`: never), by the same reduction as `ray_coverage_fraction`: the
/// perpendicular offset of the centre from the ray's line moves linearly, so this is
/// `covered_interval` of the origin by it. `None` under the same condition (the sphere not
/// entirely in front of `a` for the whole shutter). For a shadow ray towards a light at
/// `a + b`, the caller also needs the sphere entirely before the light (`e·b̂ + r < |b|`).
pub fn ray_covered_interval(a: V3, b: V3, c0: V3, c1: V3, r: f64) -> Option<Option<(f64, f64)>> {
    let bh = b.normalized()?;
    let (e0, e1) = (c0 - a, c1 - a);
    if e0.dot(bh) <= r || e1.dot(bh) <= r {
        return None;
    }
    let perp = |e: V3| e - bh * e.dot(bh);
    Some(covered_interval(
        [0.0; 3],
        perp(e0).to_array(),
        perp(e1).to_array(),
        r,
    ))
}

/// Pixel-and-shutter average coverage of the rectangle `pixel` by the moving disk, exact up to
/// quadrature error (~1e-12): by Fubini,
/// `(1/|pixel|) ∫_pixel ∫_0^1 χ(|c(s) − p| ≤ r) ds dp = (1/|pixel|) ∫_0^1 |pixel ∩ disk(c(s), r)| ds`,
/// where the inner area is `antialias::rect_disk_area` in closed form and the outer integrand is
/// continuous with kinks (tangencies and corner crossings), integrated by adaptive 16-point
/// Gauss–Legendre. `pixel`, centres and radius share one unit (e.g. raster pixels, or image-plane
/// u, v for a disk silhouette under an orthographic camera).
pub fn pixel_average_coverage(pixel: Rect, c0: [f64; 2], c1: [f64; 2], r: f64) -> f64 {
    let area = pixel.area();
    if area == 0.0 {
        return 0.0;
    }
    let rule = GaussLegendre::new(16);
    let at = |s: f64| [c0[0] + s * (c1[0] - c0[0]), c0[1] + s * (c1[1] - c0[1])];
    let tol = 1e-13 * area;
    (integrate_adaptive(&rule, 0.0, 1.0, 8, tol, 30, |s| {
        rect_disk_area(pixel, at(s), r)
    }) / area)
        .clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::{integrate_2d_breaks, splitmix};

    #[test]
    fn ray_covered_interval_of_a_sphere_crossing_a_vertical_ray_by_hand() {
        // Ray up the y axis from the origin; centre moves from x = −1.5 to 1.5 at height 2,
        // radius 0.5: covered while |x(s)| ≤ 0.5, x(s) = −1.5 + 3s, i.e. s ∈ [1/3, 2/3].
        let (a, b) = (V3::new(0.0, 0.0, 0.0), V3::new(0.0, 4.0, 0.0));
        let (c0, c1) = (V3::new(-1.5, 2.0, 0.0), V3::new(1.5, 2.0, 0.0));
        let (lo, hi) = ray_covered_interval(a, b, c0, c1, 0.5).unwrap().unwrap();
        assert!((lo - 1.0 / 3.0).abs() < 1e-15 && (hi - 2.0 / 3.0).abs() < 1e-15);
        // offset sideways by 0.3 in z: |x(s)| ≤ √(0.25 − 0.09) = 0.4
        let (c0z, c1z) = (V3::new(-1.5, 2.0, 0.3), V3::new(1.5, 2.0, 0.3));
        let (lo, hi) = ray_covered_interval(a, b, c0z, c1z, 0.5).unwrap().unwrap();
        assert!((lo - 1.1 / 3.0).abs() < 1e-15 && (hi - 1.9 / 3.0).abs() < 1e-15);
        // beyond the radius: never covered; behind the origin: refused
        assert_eq!(ray_covered_interval(a, b, c0z, c1z, 0.25), Some(None));
        assert_eq!(ray_covered_interval(a, -b, c0, c1, 0.5), None);
    }

    #[test]
    fn stratified_count_variance_hand_values_and_simulation() {
        // [0.1, 0.6] over 4 strata, 1 point each: p = 0.6, 1, 0.4, 0 → 0.24 + 0 + 0.24 + 0
        assert!((stratified_count_variance(0.1, 0.6, 4, 1) - 0.48).abs() < 1e-15);
        // whole strata contribute nothing; one stratum alone is a binomial
        assert_eq!(stratified_count_variance(0.25, 0.75, 4, 3), 0.0);
        assert!((stratified_count_variance(0.0, 0.3, 1, 10) - 10.0 * 0.3 * 0.7).abs() < 1e-12);
        // second method: simulate the stratified counts with a fixed generator
        let (a, b, n, m) = (0.137, 0.781, 5u32, 5u32);
        let want = stratified_count_variance(a, b, n, m);
        let mut state = 0x5eed_u64;
        let trials = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..trials {
            let mut count = 0.0;
            for k in 0..n {
                for _ in 0..m {
                    let u = splitmix(&mut state);
                    let t = (k as f64 + u) / n as f64;
                    count += f64::from(u8::from(t >= a && t <= b));
                }
            }
            s1 += count;
            s2 += count * count;
        }
        let mean = s1 / trials as f64;
        let var = s2 / trials as f64 - mean * mean;
        // sd of a sample variance ≈ var·√(2/trials) ≈ 0.3 % of var; 5 % is > 15 sd
        assert!(
            (var / want - 1.0).abs() < 0.05,
            "simulated {var}, formula {want}"
        );
        assert!((mean - (b - a) * (n * m) as f64).abs() < 0.01);
    }

    #[test]
    fn hand_computed_crossing_static_and_tangent_cases() {
        // centre from (−2, 0) to (2, 0), r = 1: covered while |4s − 2| ≤ 1 ⇒ s ∈ [¼, ¾]
        assert_eq!(
            covered_interval([0.0, 0.0], [-2.0, 0.0], [2.0, 0.0], 1.0),
            Some((0.25, 0.75))
        );
        assert_eq!(
            covered_time_interval([0.0, 0.0], [-2.0, 0.0], [2.0, 0.0], 1.0, [1.0, 3.0]),
            Some((1.5, 2.5))
        );
        assert_eq!(
            coverage_fraction([0.5, 0.0], [0.0, 0.0], [0.0, 0.0], 1.0),
            1.0
        );
        assert_eq!(
            coverage_fraction([1.5, 0.0], [0.0, 0.0], [0.0, 0.0], 1.0),
            0.0
        );
        // starts covered, leaves at s = ½: c from (0,0) to (4,0), p = (1,0), r = 1
        assert_eq!(
            covered_interval([1.0, 0.0], [0.0, 0.0], [4.0, 0.0], 1.0),
            Some((0.0, 0.5))
        );
        // path passes at distance exactly r: zero-length contact
        assert_eq!(
            coverage_fraction([0.0, 1.0], [-2.0, 0.0], [2.0, 0.0], 1.0),
            0.0
        );
        assert_eq!(
            coverage_fraction([0.0, 1.5], [-2.0, 0.0], [2.0, 0.0], 1.0),
            0.0
        );
        // passing at distance h: chord length 2 sqrt(r² − h²) over path length 4
        let f = coverage_fraction([0.0, 0.6], [-2.0, 0.0], [2.0, 0.0], 1.0);
        assert!((f - 2.0 * 0.8 / 4.0).abs() < 1e-15);
    }

    #[test]
    fn coverage_matches_fine_time_sampling_in_2d_and_3d() {
        let mut s = 31u64;
        let m = 20_000;
        for _ in 0..10 {
            let mut g = || 2.0 * splitmix(&mut s) - 1.0;
            let (p, c0, c1) = ([g(), g(), g()], [g(), g(), g()], [g(), g(), g()]);
            let r = 0.3 + 0.5 * g().abs();
            let count3 = (0..m)
                .filter(|&k| {
                    let t = (k as f64 + 0.5) / m as f64;
                    (0..3)
                        .map(|i| (c0[i] + t * (c1[i] - c0[i]) - p[i]).powi(2))
                        .sum::<f64>()
                        <= r * r
                })
                .count();
            assert!((coverage_fraction(p, c0, c1, r) - count3 as f64 / m as f64).abs() < 2e-4);
            let (p2, a2, b2) = ([p[0], p[1]], [c0[0], c0[1]], [c1[0], c1[1]]);
            let count2 = (0..m)
                .filter(|&k| {
                    let t = (k as f64 + 0.5) / m as f64;
                    (0..2)
                        .map(|i| (a2[i] + t * (b2[i] - a2[i]) - p2[i]).powi(2))
                        .sum::<f64>()
                        <= r * r
                })
                .count();
            assert!((coverage_fraction(p2, a2, b2, r) - count2 as f64 / m as f64).abs() < 2e-4);
        }
    }

    #[test]
    fn ray_coverage_matches_sampled_ray_sphere_intersections() {
        let mut s = 41u64;
        let m = 20_000;
        for _ in 0..8 {
            let mut g = || splitmix(&mut s) - 0.5;
            let a = V3::new(g(), g(), 5.0);
            let b = V3::new(0.2 * g(), 0.2 * g(), -3.0 - g()); // non-unit, toward −z
            let c0 = V3::new(g(), g(), g());
            let c1 = V3::new(g(), g(), g());
            let r = 0.25;
            let exact = ray_coverage_fraction(a, b, c0, c1, r).unwrap();
            let hits = (0..m)
                .filter(|&k| {
                    let t = (k as f64 + 0.5) / m as f64;
                    let c = c0 + (c1 - c0) * t;
                    // |a + t b − c|² = r²: (b·b) t² + 2 b·(a−c) t + |a−c|² − r² = 0
                    let oc = a - c;
                    let (qa, qb, qc) = (b.dot(b), b.dot(oc), oc.dot(oc) - r * r);
                    let disc = qb * qb - qa * qc;
                    disc >= 0.0 && (-qb + disc.sqrt()) / qa > 0.0
                })
                .count();
            assert!((exact - hits as f64 / m as f64).abs() < 2e-4, "{exact}");
        }
        // a sphere behind the origin is refused
        let o = V3::default();
        assert!(
            ray_coverage_fraction(o, V3::new(0.0, 0.0, 1.0), V3::new(0.0, 0.0, -3.0), o, 0.5)
                .is_none()
        );
    }

    #[test]
    fn pixel_average_matches_pixel_time_grid_and_pointwise_quadrature() {
        let rule = GaussLegendre::new(8);
        for &(c0, c1, r) in &[
            ([-0.8, 0.3], [1.9, 0.7], 0.6),
            ([0.5, 1.2], [0.4, 1.3], 0.4),
            ([0.2, -0.5], [0.9, 1.6], 0.35),
        ] {
            let px = Rect::new(0.0, 0.0, 1.0, 1.0);
            let exact = pixel_average_coverage(px, c0, c1, r);
            // second method: integrate the pointwise shutter fraction over the pixel on a
            // 96 × 96 panel grid (its sqrt-type kinks limit this to ~1e-7)
            let cuts: Vec<f64> = (1..96).map(|k| k as f64 / 96.0).collect();
            let pointwise =
                integrate_2d_breaks(&rule, [0.0, 1.0], [0.0, 1.0], &cuts, &cuts, |x, y| {
                    coverage_fraction([x, y], c0, c1, r)
                });
            assert!((exact - pointwise).abs() < 1e-6, "{exact} vs {pointwise}");
            // the Fubini form by a fine midpoint rule in time instead of Gauss–Legendre
            let n = 20_000;
            let mid = (0..n)
                .map(|k| {
                    let t = (k as f64 + 0.5) / n as f64;
                    rect_disk_area(
                        px,
                        [c0[0] + t * (c1[0] - c0[0]), c0[1] + t * (c1[1] - c0[1])],
                        r,
                    )
                })
                .sum::<f64>()
                / n as f64;
            assert!((exact - mid).abs() < 1e-9, "{exact} vs {mid}");
            // third method: midpoint grid over pixel × time
            let m = 50;
            let mut k = 0usize;
            for i in 0..m {
                for j in 0..m {
                    for l in 0..m {
                        let (x, y, t) = (
                            (i as f64 + 0.5) / m as f64,
                            (j as f64 + 0.5) / m as f64,
                            (l as f64 + 0.5) / m as f64,
                        );
                        let c = [c0[0] + t * (c1[0] - c0[0]), c0[1] + t * (c1[1] - c0[1])];
                        if (x - c[0]).powi(2) + (y - c[1]).powi(2) <= r * r {
                            k += 1;
                        }
                    }
                }
            }
            assert!((exact - k as f64 / (m * m * m) as f64).abs() < 3e-3);
        }
        // static disk: plain rect ∩ disk area
        let px = Rect::pixel(2, 3);
        let st = pixel_average_coverage(px, [2.3, 3.8], [2.3, 3.8], 0.5);
        assert!((st - rect_disk_area(px, [2.3, 3.8], 0.5)).abs() < 1e-14);
    }
}
