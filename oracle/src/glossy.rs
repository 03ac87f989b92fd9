//! Glossy reflection (FCG 4th ed. §13.4.4): the ideal mirror direction `r` is perturbed by a
//! uniform sample of a square of side `blur` in the plane of an orthonormal basis `(u, v, w = r)`:
//!
//! `r' = r + (−blur/2 + ξ1·blur) u + (−blur/2 + ξ2·blur) v`, `(ξ1, ξ2)` uniform on `[0, 1]²`,
//!
//! and a sample with `r'·n ≤ 0` (below the surface) is zeroed. Because `r'·n` is affine in
//! `(ξ1, ξ2)`, the surviving samples are a half-plane of the unit square, so the fraction that
//! survives — and with it the expected glossy reflection of a uniform background — is exact.
//!
//! The fraction depends on the basis `(u, v)` the tracer builds around `r` (only `r = n` makes
//! it basis-free: then `u·n = v·n = 0` and the fraction is 1). Feed it the tracer's basis, or
//! compute the tracer's basis the same way in the validation code.

use crate::antialias::{Rect, rect_halfplane_area};
use crate::quadrature::V3;

/// The perturbed direction `r' = r + (ξ1 − ½) blur u + (ξ2 − ½) blur v` of FCG §13.4.4
/// (not normalised; only its sign against `n` matters here).
pub fn perturbed_direction(r: V3, u: V3, v: V3, blur: f64, xi1: f64, xi2: f64) -> V3 {
    r + u * ((xi1 - 0.5) * blur) + v * ((xi2 - 0.5) * blur)
}

/// Exact fraction of `(ξ1, ξ2) ∈ [0, 1]²` with `r'·n > 0`, from the three dot products:
/// `r'·n = r·n + (ξ1 − ½) blur (u·n) + (ξ2 − ½) blur (v·n)`, so the set is the half-plane
/// `blur(u·n) ξ1 + blur(v·n) ξ2 ≥ (blur/2)(u·n + v·n) − r·n` intersected with the unit square,
/// measured by `antialias::rect_halfplane_area`. When `blur(u·n) = blur(v·n) = 0` the answer
/// is 1 if `r·n > 0` and 0 otherwise.
pub fn glossy_fraction(r_dot_n: f64, u_dot_n: f64, v_dot_n: f64, blur: f64) -> f64 {
    let nrm = [blur * u_dot_n, blur * v_dot_n];
    if nrm == [0.0, 0.0] {
        return if r_dot_n > 0.0 { 1.0 } else { 0.0 };
    }
    let c = 0.5 * blur * (u_dot_n + v_dot_n) - r_dot_n;
    rect_halfplane_area(Rect::new(0.0, 0.0, 1.0, 1.0), nrm, c).clamp(0.0, 1.0)
}

/// `glossy_fraction` from the vectors themselves.
pub fn glossy_fraction_vectors(r: V3, u: V3, v: V3, n: V3, blur: f64) -> f64 {
    glossy_fraction(r.dot(n), u.dot(n), v.dot(n), blur)
}

/// Expected glossy reflection of a uniform background of radiance `background` seen by every
/// surviving perturbed ray: `reflectance · background · fraction` (per channel). Valid when each
/// surviving ray sees the background (e.g. a glossy plane under an empty sky) and `max_depth ≥ 1`.
pub fn glossy_expected(reflectance: f64, background: f64, fraction: f64) -> f64 {
    reflectance * background * fraction
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    /// Orthonormal basis (u, v) around unit w built from a random helper vector.
    fn basis(w: V3, s: &mut u64) -> (V3, V3) {
        let t = V3::new(splitmix(s) - 0.5, splitmix(s) - 0.5, splitmix(s) - 0.5);
        let u = w.cross(t).normalized().unwrap();
        (u, w.cross(u))
    }

    fn grid_fraction(r: V3, u: V3, v: V3, n: V3, blur: f64, m: usize) -> f64 {
        let mut k = 0usize;
        for i in 0..m {
            for j in 0..m {
                let (x1, x2) = ((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
                if perturbed_direction(r, u, v, blur, x1, x2).dot(n) > 0.0 {
                    k += 1;
                }
            }
        }
        k as f64 / (m * m) as f64
    }

    #[test]
    fn normal_incidence_and_zero_blur_keep_every_sample() {
        let n = V3::new(0.0, 0.0, 1.0);
        assert_eq!(
            glossy_fraction_vectors(n, V3::new(1.0, 0.0, 0.0), V3::new(0.0, 1.0, 0.0), n, 0.8),
            1.0
        );
        assert_eq!(glossy_fraction(0.3, 0.9, 0.1, 0.0), 1.0);
        assert_eq!(glossy_fraction(0.0, 0.0, 0.0, 0.5), 0.0);
    }

    #[test]
    fn grazing_mirror_direction_with_u_along_normal_keeps_half() {
        // r·n = 0, u = n: r'·n = (ξ1 − ½) blur > 0 exactly for ξ1 > ½.
        assert!((glossy_fraction(0.0, 1.0, 0.0, 0.3) - 0.5).abs() < 1e-15);
        // r·n = 0.05, u·n = 1, blur 0.2: (ξ1 − ½)·0.2 > −0.05 ⇔ ξ1 > 0.25
        assert!((glossy_fraction(0.05, 1.0, 0.0, 0.2) - 0.75).abs() < 1e-15);
        // the whole square survives once r·n ≥ blur/2 (|u·n| + |v·n|)
        assert_eq!(glossy_fraction(0.3, 0.6, -0.5, 0.5), 1.0);
    }

    #[test]
    fn exact_fraction_matches_midpoint_grid_for_random_configurations() {
        let mut s = 9u64;
        let n = V3::new(0.0, 0.0, 1.0);
        for _ in 0..16 {
            // mirror direction within ~25° of the horizon, blur up to 1.5
            let elev = 0.45 * splitmix(&mut s);
            let az = std::f64::consts::TAU * splitmix(&mut s);
            let r = V3::new(elev.cos() * az.cos(), elev.cos() * az.sin(), elev.sin());
            let (u, v) = basis(r, &mut s);
            let blur = 0.1 + 1.4 * splitmix(&mut s);
            let exact = glossy_fraction_vectors(r, u, v, n, blur);
            let grid = grid_fraction(r, u, v, n, blur, 400);
            assert!((exact - grid).abs() < 5e-3, "{exact} vs {grid}");
        }
    }

    #[test]
    fn expectation_scales_reflectance_background_and_fraction() {
        assert!((glossy_expected(0.9, 2.0, 0.75) - 1.35).abs() < 1e-15);
    }
}
