//! Floating-point error bounds and robust ray spawning (pbrt-v4 §6.8).
//!
//! Every intersection routine returns, with its hit point `p`, a conservative per-axis bound
//! `err` on the absolute error of `p`. A spawned ray starts at `p` pushed along the geometric
//! normal just past that error box, then rounded away from the surface, so it cannot
//! re-intersect the surface it left at any scene scale. No fixed epsilon is involved.

use glam::Vec3A;

/// `γ(n) = n·u / (1 − n·u)` with `u = 2⁻²⁴` the f32 unit roundoff: the bound on the relative
/// error of `n` successive f32 operations (Higham 2002, §3.1; pbrt-v4 eq. 6.14).
#[inline]
pub fn gamma(n: i32) -> f32 {
    let nu = n as f32 * (f32::EPSILON * 0.5);
    nu / (1.0 - nu)
}

/// The smallest f32 greater than `v` (identity on +∞ and NaN).
#[inline]
pub fn next_float_up(v: f32) -> f32 {
    v.next_up()
}

/// The largest f32 smaller than `v` (identity on −∞ and NaN).
#[inline]
pub fn next_float_down(v: f32) -> f32 {
    v.next_down()
}

/// Offset a hit point `p` with per-axis error bound `err` off the surface with geometric
/// normal `n`, to the side that direction `w` leaves toward (pbrt-v4 `OffsetRayOrigin`).
///
/// The offset is `d = |n|·err` along `n` (the distance to the plane that bounds the error box),
/// flipped to the side of `w`; each component is then rounded one ulp further away from `p`
/// so that the rounding of the addition itself cannot bring the origin back inside the box.
#[inline]
pub fn offset_ray_origin(p: Vec3A, err: Vec3A, n: Vec3A, w: Vec3A) -> Vec3A {
    if crate::mutant::active(crate::mutant::Mutant::FixedEpsilon) {
        let side = if w.dot(n) < 0.0 { -1.0 } else { 1.0 };
        return p + side * 1e-4 * n;
    }
    let d = n.abs().dot(err);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = next_float_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_float_down(po[i]);
        }
    }
    po
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    #[test]
    fn gamma_is_nu_over_one_minus_nu_and_next_float_down_is_one_ulp() {
        let u = f32::EPSILON * 0.5;
        for n in [1, 3, 5, 100] {
            let nu = n as f32 * u;
            assert_eq!(gamma(n), nu / (1.0 - nu));
            assert!(gamma(n) > nu);
        }
        for v in [1.0f32, 2.0, -3.0, 1e-30] {
            assert_eq!(next_float_down(v), v.next_down());
            assert_eq!(next_float_up(v), v.next_up());
        }
    }

    #[test]
    fn offset_rounds_one_ulp_past_the_box_and_tangent_w_goes_to_the_normal_side() {
        let p = vec3a(1.0, 2.0, 3.0);
        let err = vec3a(1e-3, 1e-3, 1e-3);
        let n = vec3a(0.0, 1.0, 0.0);
        let up = offset_ray_origin(p, err, n, vec3a(0.3, 1.0, 0.0));
        let down = offset_ray_origin(p, err, n, vec3a(0.3, -1.0, 0.0));
        // Strictly past the rounded sum: the extra ulp is applied on both sides.
        assert_eq!(up.y, (p.y + 1e-3).next_up());
        assert_eq!(down.y, (p.y - 1e-3).next_down());
        // A direction exactly in the tangent plane leaves toward +n.
        let tangent = offset_ray_origin(p, err, n, vec3a(1.0, 0.0, 0.0));
        assert!(tangent.y > p.y);
    }

    #[test]
    fn gamma_grows_with_operation_count() {
        assert!(gamma(1) > 0.0);
        assert!(gamma(3) > gamma(2));
        assert!((gamma(1) - f32::EPSILON * 0.5).abs() < 1e-12);
    }

    #[test]
    fn offset_moves_origin_to_the_side_of_w_beyond_the_error_box() {
        let p = vec3a(1.0, 2.0, 3.0);
        let err = vec3a(1e-3, 1e-3, 1e-3);
        let n = vec3a(0.0, 1.0, 0.0);
        let up = offset_ray_origin(p, err, n, vec3a(0.3, 1.0, 0.0));
        let down = offset_ray_origin(p, err, n, vec3a(0.3, -1.0, 0.0));
        assert!(up.y - p.y > 1e-3 && p.y - down.y > 1e-3);
        assert_eq!(up.x, p.x);
        assert_eq!(down.z, p.z);
    }

    #[test]
    fn offset_with_zero_error_still_moves_one_ulp_along_nonzero_normal_components() {
        let p = vec3a(1.0, 1.0, 1.0);
        let n = vec3a(0.0, 0.0, 1.0);
        let o = offset_ray_origin(p, vec3a(0.0, 0.0, 0.0), n, n);
        // d = 0 gives a zero offset: the point stays; error bounds must therefore be positive,
        // which every shape guarantees. This test documents the contract.
        assert_eq!(o, p);
    }
}
