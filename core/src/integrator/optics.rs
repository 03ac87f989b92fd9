//! Reflection, refraction and Fresnel reflectance in f32 (FCG 4.8, 13.1).

use crate::mutant::{self, Mutant};
use glam::{Vec3, Vec3A};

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
    let r0 = if mutant::active(Mutant::SchlickR0Unsquared) {
        (ior - 1.0) / (ior + 1.0)
    } else {
        ((ior - 1.0) / (ior + 1.0)).powi(2)
    };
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

/// Beer's law transmittance `aˢ` per channel, for a segment of length `s` in a medium whose
/// transmittance per unit length is `a` (FCG 13.1). Clear glass (`a = (1, 1, 1)`, the
/// default) gives 1 without calling `powf`: `pow(1, y) = 1` for every `y`, NaN included (C99
/// F.9.4.4), so these are `Vec3::powf`'s bits. (One test of the whole vector: with a test per
/// channel LLVM called `powf` on two channels anyway and selected.)
#[inline]
pub(crate) fn beer(a: Vec3, s: f32) -> Vec3 {
    if a == Vec3::ONE { Vec3::ONE } else { a.powf(s) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    /// `beer` gives `Vec3::powf`'s bits for clear and tinted channels and every kind of
    /// length: zero, tiny, huge, infinite, negative and NaN.
    #[test]
    fn beer_has_the_bits_of_powf_for_clear_and_tinted_channels() {
        let lengths = [
            0.0,
            -0.0,
            1e-30,
            0.37,
            1.0,
            2.5,
            1e30,
            f32::INFINITY,
            -1.5,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        for a in [
            Vec3::ONE,
            Vec3::new(1.0, 0.5, 0.999),
            Vec3::new(0.0, 1.0, 0.25),
            Vec3::new(0.8, 0.9, 1.0),
        ] {
            for s in lengths {
                let (got, want) = (beer(a, s), a.powf(s));
                for c in 0..3 {
                    assert_eq!(
                        got[c].to_bits(),
                        want[c].to_bits(),
                        "a {a} s {s} channel {c}"
                    );
                }
            }
        }
    }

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

    use snell_oracle::fresnel as oracle;
    use snell_oracle::quadrature::V3;

    /// Unit directions and normals that are not axis-aligned (so no component is 0 or 1).
    fn skew(k: u32) -> (Vec3A, Vec3A) {
        let a = 0.37 + 0.61 * k as f32;
        let n = vec3a(a.cos() * 0.6, 0.64, a.sin() * 0.48).normalize();
        let t = n.any_orthonormal_vector();
        (n, t)
    }

    #[test]
    fn exact_fresnel_matches_the_oracle_entering_and_leaving() {
        for &ior in &oracle::TABLE_IORS {
            for entering in [true, false] {
                let (n_i, n_t) = if entering { (1.0, ior) } else { (ior, 1.0) };
                for deg in 0..90 {
                    let ci = (deg as f64 + 0.3).to_radians().cos();
                    let Some(ct) = oracle::cos_transmitted(ci, ior, entering) else {
                        continue;
                    };
                    let want = oracle::fresnel_dielectric(ci, ior, entering);
                    let got = fresnel_exact(ci as f32, ct as f32, n_i as f32, n_t as f32);
                    assert!(
                        (got as f64 - want).abs() < 2e-6,
                        "n {ior} entering {entering} θ {deg}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn schlick_matches_the_oracle_over_the_whole_cosine_range() {
        for &ior in &oracle::TABLE_IORS {
            for k in 0..=100 {
                let c = k as f64 / 100.0;
                let got = schlick(c as f32, ior as f32) as f64;
                let want = oracle::schlick(c, ior);
                assert!(
                    (got - want).abs() < 1e-6,
                    "n {ior} cos {c}: {got} vs {want}"
                );
            }
            // cosines just outside [0, 1] (rounding) are clamped, never extrapolated
            assert_eq!(schlick(-1e-6, ior as f32), schlick(0.0, ior as f32));
            assert_eq!(schlick(1.0 + 1e-6, ior as f32), schlick(1.0, ior as f32));
        }
    }

    #[test]
    fn refraction_matches_the_oracle_in_skew_frames_and_agrees_on_tir() {
        for k in 0..40 {
            let (n, t) = skew(k);
            for &(n_i, n_t) in &[(1.0f32, 1.5f32), (1.5, 1.0), (1.33, 2.42), (2.42, 1.0)] {
                for deg in (1..90).step_by(4) {
                    let th = (deg as f32 + 0.017 * k as f32).to_radians();
                    let d = (t * th.sin() - n * th.cos()).normalize();
                    let v3 = |v: Vec3A| V3::new(v.x as f64, v.y as f64, v.z as f64);
                    let want = oracle::refract(v3(d), v3(n), n_i as f64, n_t as f64);
                    // skip the few directions within rounding of the critical angle
                    let c = d.dot(n) as f64;
                    let eta = n_i as f64 / n_t as f64;
                    if (1.0 - eta * eta * (1.0 - c * c)).abs() < 1e-4 {
                        continue;
                    }
                    match (refract(d, n, n_i / n_t), want) {
                        (Some(g), Some(w)) => {
                            let e = (v3(g) - w).length();
                            assert!(e < 2e-6, "k {k} {n_i}→{n_t} θ {deg}: error {e}");
                        }
                        (None, None) => {}
                        (g, w) => panic!("k {k} {n_i}→{n_t} θ {deg}: TIR disagrees {g:?} {w:?}"),
                    }
                }
            }
        }
    }

    #[test]
    fn matched_index_passes_every_ray_unchanged_even_exactly_grazing() {
        let n = vec3a(0.0, 1.0, 0.0);
        // radicand exactly 0 at d ⟂ n: the critical case is refraction, not TIR
        for d in [
            vec3a(1.0, 0.0, 0.0),
            vec3a(0.6, -0.8, 0.0),
            vec3a(0.0, -1.0, 0.0),
        ] {
            assert_eq!(refract(d, n, 1.0), Some(d));
        }
    }

    #[test]
    fn reflection_in_skew_frames_mirrors_the_normal_component_only() {
        for k in 0..40 {
            let (n, t) = skew(k);
            let d = (t * 0.8 - n * 0.6) * (0.5 + k as f32 * 0.1);
            let r = reflect(d, n);
            assert!((r.dot(n) + d.dot(n)).abs() < 1e-6 * d.length());
            let (tr, td) = (r - n * r.dot(n), d - n * d.dot(n));
            assert!((tr - td).length() < 1e-6 * d.length());
            assert!((r.length() - d.length()).abs() < 1e-6 * d.length());
        }
    }

    #[test]
    fn reflection_preserves_length_and_flips_normal_component() {
        let r = reflect(vec3a(1.0, -2.0, 0.5), vec3a(0.0, 1.0, 0.0));
        assert_eq!(r, vec3a(1.0, 2.0, 0.5));
    }
}
