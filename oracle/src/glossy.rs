//! Glossy reflection (FCG 4th ed. §13.4.4): the ideal mirror direction `r` is perturbed by a
//! uniform sample of a square of side `blur` in the plane of an orthonormal basis `(u, v, w = r)`:
//!
//! `r' = r + (−blur/2 + ξ1·blur) u + (−blur/2 + ξ2·blur) v`, `(ξ1, ξ2)` uniform on `[0, 1]²`,
//!
//! and a sample with `r'·n ≤ 0` (below the surface) is zeroed. Because `r'·n` is affine in
//! `(ξ1, ξ2)`, the surviving samples are a half-plane of the unit square, so the fraction that
//! survives — and with it the expected glossy reflection of a uniform background — is exact.
//!
//! The fraction depends on the basis `(u, v)` around `r` (only `r = n` makes it basis-free:
//! then `u·n = v·n = 0` and the fraction is 1). docs/conventions.md fixes that basis as Duff et
//! al.'s branchless orthonormal basis; [`frame`] computes it here in f64, from the formula, so
//! a check never borrows the tracer's frame.
//!
//! Under an area light the perturbation square is partly filled by the light: a ray from `p`
//! along `r + s u + t v` meets the plane `(x − p)·r = D` at `p + D(r + s u + t v)`, so a light
//! placed in that plane as the parallelogram `p + D(r + (s0 u + t0 v) + α(a_s u + a_t v) +
//! β(b_s u + b_t v))`, `α, β ∈ [0, 1]`, is hit exactly by the `(s, t)` of the parallelogram
//! `(s0, t0) + α a + β b` of the perturbation plane ([`square_parallelogram_fraction`]).

use crate::antialias::{P2, Rect, clip_convex, rect_halfplane_area, signed_area};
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

/// The orthonormal basis `(u, v)` around unit `w` of docs/conventions.md (Duff, Burgess,
/// Christensen, Hery, Kensler, Liani, Villemin, "Building an Orthonormal Basis, Revisited",
/// JCGT 6(1), 2017, Listing 3): with `σ = sign(w_z)` (`+1` for `w_z = +0`), `a = −1/(σ + w_z)`,
/// `b = w_x w_y a`,
///
/// `u = (1 + σ w_x² a, σ b, −σ w_x)`, `v = (b, σ + w_y² a, −w_y)`,
///
/// right-handed (`u × v = w`). `w` is normalised first.
pub fn frame(w: V3) -> (V3, V3) {
    let w = w * (1.0 / w.length());
    let sign = 1.0f64.copysign(w.z);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    (
        V3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x),
        V3::new(b, sign + w.y * w.y * a, -w.y),
    )
}

/// Exact fraction of the perturbation square `[−blur/2, blur/2]²` (in the `(s, t)` coordinates
/// of `r' = r + s u + t v`) inside the parallelogram `p0 + α a + β b`, `α, β ∈ [0, 1]`: the
/// square clipped by the parallelogram's four edges (Sutherland–Hodgman) and measured by the
/// shoelace formula, over `blur²`. With the light placed as the module comment says, this is
/// the probability that a glossy ray hits the light.
pub fn square_parallelogram_fraction(blur: f64, p0: P2, a: P2, b: P2) -> f64 {
    let h = 0.5 * blur;
    let square = Rect::new(-h, -h, h, h).polygon();
    let add = |p: P2, q: P2| [p[0] + q[0], p[1] + q[1]];
    let quad = [p0, add(p0, a), add(add(p0, a), b), add(p0, b)];
    signed_area(&clip_convex(&square, &quad)).abs() / (blur * blur)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    #[test]
    fn frame_has_the_hand_values_on_the_axes_and_is_orthonormal_and_right_handed() {
        let close = |a: V3, b: V3| (a - b).length() < 1e-15;
        let (u, v) = frame(V3::new(0.0, 0.0, 1.0));
        assert!(close(u, V3::new(1.0, 0.0, 0.0)) && close(v, V3::new(0.0, 1.0, 0.0)));
        // w = −z: σ = −1, a = 1/2, b = 0: u = (1, 0, 0), v = (0, −1, 0), and u × v = −z.
        let (u, v) = frame(V3::new(0.0, 0.0, -1.0));
        assert!(close(u, V3::new(1.0, 0.0, 0.0)) && close(v, V3::new(0.0, -1.0, 0.0)));
        // w = x: σ = +1 (w_z = +0), a = −1, b = 0: u = (0, 0, −1), v = (0, 1, 0).
        let (u, v) = frame(V3::new(1.0, 0.0, 0.0));
        assert!(close(u, V3::new(0.0, 0.0, -1.0)) && close(v, V3::new(0.0, 1.0, 0.0)));
        let mut s = 3u64;
        for _ in 0..200 {
            let w = V3::new(
                splitmix(&mut s) - 0.5,
                splitmix(&mut s) - 0.5,
                splitmix(&mut s) - 0.5,
            );
            let w = w * (1.0 / w.length());
            let (u, v) = frame(w);
            for (x, y) in [(u, v), (u, w), (v, w)] {
                assert!(x.dot(y).abs() < 1e-12);
            }
            assert!((u.length() - 1.0).abs() < 1e-12 && (v.length() - 1.0).abs() < 1e-12);
            assert!(close_enough(u.cross(v), w));
        }
    }

    fn close_enough(a: V3, b: V3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn parallelogram_fraction_has_hand_values_and_matches_a_midpoint_grid() {
        // Covering everything, a quarter, nothing, and a triangle half of the square.
        let f = square_parallelogram_fraction;
        assert!((f(0.4, [-1.0, -1.0], [2.0, 0.0], [0.0, 2.0]) - 1.0).abs() < 1e-15);
        assert!((f(0.4, [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]) - 0.25).abs() < 1e-15);
        assert_eq!(f(0.4, [0.3, 0.3], [1.0, 0.0], [0.0, 1.0]), 0.0);
        // The half-plane s + t ≥ 0 as a huge sheared parallelogram: exactly half.
        assert!((f(0.4, [-10.0, 10.0], [20.0, -20.0], [10.0, 10.0]) - 0.5).abs() < 1e-12);
        // A sheared, rotated parallelogram against a midpoint count over the square.
        let (p0, a, b, blur) = ([-0.05, -0.3], [0.35, 0.1], [-0.1, 0.4], 0.6);
        let m = 800;
        let mut k = 0usize;
        for i in 0..m {
            for j in 0..m {
                let s = (i as f64 + 0.5) / m as f64 * blur - 0.5 * blur;
                let t = (j as f64 + 0.5) / m as f64 * blur - 0.5 * blur;
                // Solve (s, t) − p0 = α a + β b.
                let (x, y) = (s - p0[0], t - p0[1]);
                let det = a[0] * b[1] - a[1] * b[0];
                let al = (x * b[1] - y * b[0]) / det;
                let be = (a[0] * y - a[1] * x) / det;
                if (0.0..=1.0).contains(&al) && (0.0..=1.0).contains(&be) {
                    k += 1;
                }
            }
        }
        let grid = k as f64 / (m * m) as f64;
        let exact = f(blur, p0, a, b);
        assert!(exact > 0.1 && exact < 0.9);
        assert!((exact - grid).abs() < 2e-3, "{exact} vs {grid}");
    }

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
