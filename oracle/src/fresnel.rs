//! Fresnel reflectance of a dielectric embedded in air (docs/conventions.md: air has n = 1, normals point
//! out of solids): the exact unpolarised Fresnel equations, Schlick's approximation with the
//! cosine taken on the air side (FCG 4th ed. §13.1), total internal reflection, the critical
//! angle, Snell refraction of a direction, and tables of R(θ).
//!
//! Argument convention shared by every function here: `cos_incident ∈ [0, 1]` is the cosine of
//! the angle between the incident ray (reversed) and the normal on the incident side; `n` is
//! the solid's index of refraction; `entering` is true for a ray going from air into the solid
//! (`n1 = 1, n2 = n`) and false for a ray leaving it (`n1 = n, n2 = 1`).

use crate::quadrature::V3;

/// `(n1, n2)` for a ray entering (air → solid) or leaving (solid → air).
fn media(n: f64, entering: bool) -> (f64, f64) {
    if entering { (1.0, n) } else { (n, 1.0) }
}

/// Cosine of the transmitted angle by Snell's law `n1 sinθi = n2 sinθt`:
/// `cosθt = sqrt(1 − (n1/n2)² (1 − cos²θi))`, or `None` under total internal reflection
/// (Hecht, "Optics", 5th ed., §4.4 eq. 4.4; §4.7).
pub fn cos_transmitted(cos_incident: f64, n: f64, entering: bool) -> Option<f64> {
    let (n1, n2) = media(n, entering);
    let ci = cos_incident.clamp(0.0, 1.0);
    let sin2t = (n1 / n2).powi(2) * (1.0 - ci * ci);
    (sin2t <= 1.0).then(|| (1.0 - sin2t).sqrt())
}

/// True when the ray undergoes total internal reflection: `(n1/n2)² sin²θi > 1`.
pub fn is_tir(cos_incident: f64, n: f64, entering: bool) -> bool {
    cos_transmitted(cos_incident, n, entering).is_none()
}

/// Critical angle (radians) for light going from index `n1` into index `n2`:
/// `θc = asin(n2/n1)`, existing only when `n1 > n2` (Hecht §4.7). For a solid of index `n > 1`
/// in air, the critical angle of a ray leaving it is `critical_angle(n, 1.0)`.
pub fn critical_angle(n1: f64, n2: f64) -> Option<f64> {
    (n1 > n2 && n2 > 0.0).then(|| (n2 / n1).asin())
}

/// Amplitude reflection coefficients `(r_s, r_p)` (Hecht eqs. 4.42, 4.43):
/// `r_s = (n1 cosθi − n2 cosθt)/(n1 cosθi + n2 cosθt)`,
/// `r_p = (n2 cosθi − n1 cosθt)/(n2 cosθi + n1 cosθt)`; `None` under TIR.
pub fn amplitude_reflection(cos_incident: f64, n: f64, entering: bool) -> Option<(f64, f64)> {
    let (n1, n2) = media(n, entering);
    let ci = cos_incident.clamp(0.0, 1.0);
    let ct = cos_transmitted(ci, n, entering)?;
    let rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    let rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    Some((rs, rp))
}

/// Exact unpolarised Fresnel reflectance `R = (r_s² + r_p²)/2` (Hecht §4.6.1; pbrt-v4 §9.5.1
/// `FrDielectric`), and `R = 1` under total internal reflection. At grazing incidence
/// (`cosθi = 0`) `R = 1`.
pub fn fresnel_dielectric(cos_incident: f64, n: f64, entering: bool) -> f64 {
    match amplitude_reflection(cos_incident, n, entering) {
        Some((rs, rp)) if cos_incident > 0.0 => 0.5 * (rs * rs + rp * rp),
        _ => 1.0,
    }
}

/// Normal-incidence reflectance `R0 = ((n − 1)/(n + 1))²` (Hecht eq. 4.47).
pub fn r0(n: f64) -> f64 {
    ((n - 1.0) / (n + 1.0)).powi(2)
}

/// Schlick's approximation `R(c) = R0 + (1 − R0)(1 − c)^5` for a given cosine `c`
/// (Schlick 1994, "An inexpensive BRDF model for physically-based rendering", eq. 24).
pub fn schlick(cos: f64, n: f64) -> f64 {
    let r = r0(n);
    r + (1.0 - r) * (1.0 - cos.clamp(0.0, 1.0)).powi(5)
}

/// Schlick reflectance with docs/conventions.md's / FCG §13.1's convention that the cosine is always the
/// one on the air side: entering, `c = cosθi`; leaving, `c = cosθt` (the transmitted angle in
/// air), and `R = 1` under total internal reflection. With this convention Schlick is
/// reciprocal: `schlick_dielectric(cosθi, n, true) = schlick_dielectric(cosθt, n, false)`.
pub fn schlick_dielectric(cos_incident: f64, n: f64, entering: bool) -> f64 {
    if entering {
        return schlick(cos_incident, n);
    }
    match cos_transmitted(cos_incident, n, false) {
        Some(ct) => schlick(ct, n),
        None => 1.0,
    }
}

/// Refracted direction by FCG 4th ed. §13.1 (eq. for **t**):
/// `t = n_i (d − N (d·N)) / n_t − N sqrt(1 − n_i² (1 − (d·N)²) / n_t²)`,
/// with `d` the unit incident direction and `N` the unit normal on the incident side
/// (`d·N < 0`). Returns a unit vector, or `None` under total internal reflection or when `d`
/// does not point against `N`.
pub fn refract(d: V3, normal: V3, n_i: f64, n_t: f64) -> Option<V3> {
    let dn = d.dot(normal);
    if dn >= 0.0 {
        return None;
    }
    let k = 1.0 - n_i * n_i * (1.0 - dn * dn) / (n_t * n_t);
    if k < 0.0 {
        return None;
    }
    Some((d - normal * dn) * (n_i / n_t) - normal * k.sqrt())
}

/// One row of a reflectance table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FresnelRow {
    /// Angle of incidence in degrees, on the incident side.
    pub theta_deg: f64,
    pub exact: f64,
    pub schlick: f64,
    /// `schlick − exact`.
    pub error: f64,
}

/// The indices tabulated by the validation report: water, crown glass, a dense flint, diamond.
pub const TABLE_IORS: [f64; 4] = [1.33, 1.5, 1.92, 2.42];

/// Rows of `R(θ)` for θ = 0, step, 2·step, … up to 90° inclusive (θ on the incident side), the
/// exact Fresnel value, docs/conventions.md's Schlick value and their difference.
pub fn fresnel_table(n: f64, step_deg: f64, entering: bool) -> Vec<FresnelRow> {
    assert!(step_deg > 0.0, "table step must be positive");
    let count = (90.0 / step_deg + 1e-9).floor() as usize;
    (0..=count)
        .map(|k| {
            let theta_deg = (k as f64 * step_deg).min(90.0);
            let c = theta_deg.to_radians().cos().max(0.0);
            let (exact, sch) = (
                fresnel_dielectric(c, n, entering),
                schlick_dielectric(c, n, entering),
            );
            FresnelRow {
                theta_deg,
                exact,
                schlick: sch,
                error: sch - exact,
            }
        })
        .collect()
}

/// `(max |schlick − exact|, θ in degrees where it occurs)` over θ ∈ [0°, 90°] on the incident
/// side: a scan at 0.01° followed by golden-section refinement of the best bracket.
pub fn schlick_max_error(n: f64, entering: bool) -> (f64, f64) {
    let err = |deg: f64| {
        let c = deg.to_radians().cos().max(0.0);
        (schlick_dielectric(c, n, entering) - fresnel_dielectric(c, n, entering)).abs()
    };
    let steps = 9000;
    let h = 90.0 / steps as f64;
    let best = (0..=steps).max_by(|&a, &b| err(a as f64 * h).total_cmp(&err(b as f64 * h)));
    let k = best.unwrap_or(0) as f64;
    let (mut lo, mut hi) = (((k - 1.0) * h).max(0.0), ((k + 1.0) * h).min(90.0));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if err(m1) < err(m2) { lo = m1 } else { hi = m2 }
    }
    let mid = 0.5 * (lo + hi);
    let (e, at) = [(err(mid), mid), (err(k * h), k * h)]
        .into_iter()
        .fold((0.0, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc });
    (e, at)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_equals_r0_both_ways_for_exact_and_schlick() {
        for n in TABLE_IORS {
            let r = ((n - 1.0) / (n + 1.0)).powi(2);
            for entering in [true, false] {
                assert!((fresnel_dielectric(1.0, n, entering) - r).abs() < 1e-15);
                assert!((schlick_dielectric(1.0, n, entering) - r).abs() < 1e-15);
            }
        }
        assert!((r0(1.5) - 0.04).abs() < 1e-15);
    }

    #[test]
    fn reflectance_tends_to_one_at_grazing_incidence() {
        for n in TABLE_IORS {
            assert_eq!(fresnel_dielectric(0.0, n, true), 1.0);
            assert!(fresnel_dielectric(1e-6, n, true) > 0.9999);
            assert!((schlick_dielectric(0.0, n, true) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn exact_fresnel_is_reciprocal_entering_at_theta_i_and_leaving_at_theta_t() {
        for n in TABLE_IORS {
            for k in 0..=89 {
                let ci = (k as f64).to_radians().cos();
                let ct = cos_transmitted(ci, n, true).unwrap();
                let (a, b) = (
                    fresnel_dielectric(ci, n, true),
                    fresnel_dielectric(ct, n, false),
                );
                assert!((a - b).abs() < 1e-13, "n={n} θ={k}: {a} vs {b}");
                let (sa, sb) = (
                    schlick_dielectric(ci, n, true),
                    schlick_dielectric(ct, n, false),
                );
                assert!((sa - sb).abs() < 1e-13, "schlick n={n} θ={k}");
            }
        }
    }

    #[test]
    fn reflected_plus_transmitted_power_is_one_from_independent_amplitudes() {
        // t_s = 2 n1 ci/(n1 ci + n2 ct), t_p = 2 n1 ci/(n2 ci + n1 ct) (Hecht 4.44, 4.45);
        // T = (n2 ct)/(n1 ci) t²  (Hecht 4.62).
        for n in [1.33, 1.5, 2.42, 0.8] {
            for entering in [true, false] {
                let (n1, n2) = if entering { (1.0, n) } else { (n, 1.0) };
                for k in 0..90 {
                    let ci = (k as f64).to_radians().cos();
                    let Some(ct) = cos_transmitted(ci, n, entering) else {
                        continue;
                    };
                    let ts = 2.0 * n1 * ci / (n1 * ci + n2 * ct);
                    let tp = 2.0 * n1 * ci / (n2 * ci + n1 * ct);
                    let t = 0.5 * (n2 * ct) / (n1 * ci) * (ts * ts + tp * tp);
                    let r = fresnel_dielectric(ci, n, entering);
                    assert!((r + t - 1.0).abs() < 1e-13, "n={n} {entering} θ={k}");
                }
            }
        }
    }

    #[test]
    fn tir_starts_exactly_at_the_critical_angle() {
        for n in TABLE_IORS {
            let tc = critical_angle(n, 1.0).unwrap();
            assert!((tc.sin() * n - 1.0).abs() < 1e-15);
            let below = (tc - 1e-9).cos();
            let above = (tc + 1e-9).cos();
            assert!(!is_tir(below, n, false) && is_tir(above, n, false));
            assert!(fresnel_dielectric(below, n, false) < 1.0);
            assert_eq!(fresnel_dielectric(above, n, false), 1.0);
            assert_eq!(schlick_dielectric(above, n, false), 1.0);
            // just below the critical angle the transmitted ray is grazing: Schlick → 1 too
            assert!(schlick_dielectric(below, n, false) > 0.999);
            assert!(!is_tir(0.0, n, true));
        }
        assert!(critical_angle(1.0, 1.5).is_none());
    }

    #[test]
    fn brewster_angle_has_zero_p_reflection() {
        let n = 1.5f64;
        let tb = n.atan();
        let (_, rp) = amplitude_reflection(tb.cos(), n, true).unwrap();
        assert!(rp.abs() < 1e-15);
    }

    #[test]
    fn refraction_obeys_snell_is_unit_and_coplanar() {
        let normal = V3::new(0.0, 0.0, 1.0);
        for k in 0..89 {
            let th = (k as f64).to_radians();
            let d = V3::new(th.sin() * 0.6, th.sin() * 0.8, -th.cos());
            let t = refract(d, normal, 1.0, 1.5).unwrap();
            assert!((t.length() - 1.0).abs() < 1e-14);
            let sin_t = t.cross(normal).length();
            assert!((1.5 * sin_t - th.sin()).abs() < 1e-14);
            assert!(t.dot(d.cross(normal)).abs() < 1e-14);
            assert!(t.z < 0.0);
            // the cosine agrees with cos_transmitted
            assert!((-t.z - cos_transmitted(th.cos(), 1.5, true).unwrap()).abs() < 1e-14);
        }
        let steep = V3::new(0.8, 0.0, -0.6);
        assert!(refract(steep, normal, 1.5, 1.0).is_none());
        assert!(refract(V3::new(0.0, 0.0, 1.0), normal, 1.0, 1.5).is_none());
    }

    #[test]
    fn tables_span_0_to_90_and_error_column_is_schlick_minus_exact() {
        for n in TABLE_IORS {
            let rows = fresnel_table(n, 5.0, true);
            assert_eq!(rows.len(), 19);
            assert_eq!(rows[0].theta_deg, 0.0);
            assert_eq!(rows[18].theta_deg, 90.0);
            assert!(
                rows.iter()
                    .all(|r| (r.error - (r.schlick - r.exact)).abs() < 1e-16)
            );
            assert!(rows[0].error.abs() < 1e-15 && rows[18].error.abs() < 1e-12);
            // R increases monotonically with θ for both models when entering
            assert!(
                rows.windows(2)
                    .all(|w| w[1].exact >= w[0].exact && w[1].schlick >= w[0].schlick)
            );
        }
    }

    #[test]
    fn schlick_max_error_agrees_with_a_brute_scan() {
        for n in TABLE_IORS {
            for entering in [true, false] {
                let (e, at) = schlick_max_error(n, entering);
                let brute = (0..=90_000)
                    .map(|k| {
                        let c = (k as f64 * 1e-3).to_radians().cos().max(0.0);
                        (schlick_dielectric(c, n, entering) - fresnel_dielectric(c, n, entering))
                            .abs()
                    })
                    .fold(0.0, f64::max);
                assert!(
                    e >= brute - 1e-12 && e - brute < 1e-6,
                    "n={n} {entering}: {e} vs {brute}"
                );
                assert!((0.0..=90.0).contains(&at));
            }
        }
    }
}
