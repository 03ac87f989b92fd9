//! Reflection, refraction and Fresnel reflectance in f32 (FCG 4.8, 13.1).

use crate::mutant::{self, Mutant};
use glam::Vec3A;

/// Mirror reflection `r = d − 2(d·n)n` about unit normal `n`; keeps `|d|`.
#[inline]
pub fn reflect(d: Vec3A, n: Vec3A) -> Vec3A {
    d - 2.0 * d.dot(n) * n
}

/// Refraction of unit direction `d` through a surface with unit normal `n` facing the incident
/// side, from index `n_i` into index `n_t` (FCG eq. 13.1, Snell's law):
/// `t = (n_i/n_t)(d − n(d·n)) − n √(1 − (n_i/n_t)²(1 − (d·n)²))`.
/// `None` under total internal reflection (negative radicand).
#[inline]
pub fn refract(d: Vec3A, n: Vec3A, eta: f32) -> Option<Vec3A> {
    let c = d.dot(n);
    let radicand = 1.0 - eta * eta * (1.0 - c * c);
    if radicand < 0.0 {
        if !mutant::active(Mutant::NoTir) {
            return None;
        }
        return Some(eta * (d - n * c) - n * (-radicand).sqrt());
    }
    Some(eta * (d - n * c) - n * radicand.sqrt())
}

/// Schlick's approximation `R0 + (1 − R0)(1 − cosθ)⁵`, `R0 = ((n − 1)/(n + 1))²`, with `cosθ`
/// the cosine on the air side (FCG 13.1; Schlick 1994).
#[inline]
pub fn schlick(cos_air: f32, ior: f32) -> f32 {
    let r0 = ((ior - 1.0) / (ior + 1.0)).powi(2);
    let m = (1.0 - cos_air).clamp(0.0, 1.0);
    r0 + (1.0 - r0) * m.powi(5)
}

/// Unpolarised Fresnel reflectance `(R_s + R_p)/2` for cosines `cos_i` (incident side, index
/// `n_i`) and `cos_t` (transmitted side, index `n_t`) (Hecht, Optics §4.6).
#[inline]
pub fn fresnel_exact(cos_i: f32, cos_t: f32, n_i: f32, n_t: f32) -> f32 {
    let rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    let rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    (0.5 * (rs * rs + rp * rp)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    #[test]
    fn normal_incidence_reflectance_is_r0_for_both_models() {
        let r0 = 0.04f32;
        assert!((schlick(1.0, 1.5) - r0).abs() < 1e-7);
        assert!((fresnel_exact(1.0, 1.0, 1.0, 1.5) - r0).abs() < 1e-7);
    }

    #[test]
    fn refraction_obeys_snell_and_tir_starts_at_the_critical_angle() {
        let n = vec3a(0.0, 1.0, 0.0);
        let theta = 0.6f32;
        let d = vec3a(theta.sin(), -theta.cos(), 0.0);
        let t = refract(d, n, 1.0 / 1.5).unwrap();
        assert!((t.length() - 1.0).abs() < 1e-6);
        assert!((t.x - theta.sin() / 1.5).abs() < 1e-6);
        let crit = (1.0f32 / 1.5).asin();
        let below = vec3a((crit - 1e-3).sin(), -(crit - 1e-3).cos(), 0.0);
        let above = vec3a((crit + 1e-3).sin(), -(crit + 1e-3).cos(), 0.0);
        assert!(refract(below, n, 1.5).is_some());
        assert!(refract(above, n, 1.5).is_none());
    }

    #[test]
    fn reflection_preserves_length_and_flips_normal_component() {
        let r = reflect(vec3a(1.0, -2.0, 0.5), vec3a(0.0, 1.0, 0.0));
        assert_eq!(r, vec3a(1.0, 2.0, 0.5));
    }
}
