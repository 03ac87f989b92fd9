//! Beer's law and the exact radiance seen through a dielectric slab at normal incidence under
//! snell's depth convention (docs/conventions.md "Depth", FCG 4th ed. §13.1).
//!
//! Model. A slab of thickness `d`, index `n` and per-unit-distance attenuation `a` (Beer's law:
//! radiance is scaled by `a^s` after a distance `s` inside) is hit at normal incidence by a
//! level-0 ray (e.g. an orthographic camera ray looking straight at it). Every dielectric
//! interaction of a level-ℓ ray spawns a reflected and a refracted ray of level ℓ + 1 and
//! returns `k (R·L_reflected + (1 − R)·L_refracted)`, with `k = a^d` when the interacting ray
//! has just crossed the slab (inside) and `k = 1` when it arrived from air (FCG §13.1's `k`).
//! At normal incidence both faces have the same reflectance `R` (exact Fresnel and air-side
//! Schlick both give `R0 = ((n−1)/(n+1))²` there: `fresnel::r0`). A ray whose level exceeds
//! `max_depth` is not traced and contributes black.
//!
//! * `l_behind`: radiance returned by a ray that leaves the back face (going away from the
//!   camera), i.e. whatever is behind the slab.
//! * `l_front`: radiance returned by a ray that leaves the front face going back toward the
//!   camera side — both the ray mirror-reflected at the front face and every ray that exits
//!   the front face after internal reflections travel along the reversed camera direction and
//!   see the same thing.
//!
//! Both must be radiances of things that spawn no further levels (background, lights, diffuse
//! surfaces), so that the depth accounting above is the whole story. Apply per channel.

/// Beer's law per channel: `a^s` with `a` the fraction left after one unit of distance and `s`
/// the distance travelled (docs/conventions.md; FCG 4th ed. §13.1 writes `exp(−a′ s)` with `a = e^{−a′}`;
/// Beer–Lambert law).
pub fn beer(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| beer_scalar(c, s))
}

/// One channel of `beer`: `a^s`.
pub fn beer_scalar(a: f64, s: f64) -> f64 {
    a.powf(s)
}

/// `Σ_{k=0}^{m−1} q^k = (1 − q^m)/(1 − q)` (or `m` for `q = 1`).
fn geometric_partial(q: f64, m: u32) -> f64 {
    if q == 1.0 {
        f64::from(m)
    } else {
        (1.0 - q.powi(m as i32)) / (1.0 - q)
    }
}

/// Exact expected radiance of a level-0 ray hitting the slab's front face, counting every
/// reflect/refract path that stays within `max_depth` (`D`). With `T = 1 − R`, `A = a^d`,
/// `q = R²A²` and `S(m) = Σ_{k<m} q^k`:
///
/// `V_D = [D ≥ 1] R L_front + T² A L_behind S(⌊D/2⌋) + T² R A² L_front S(⌊(D−1)/2⌋)`.
///
/// The transmitted path with `k` round trips inside leaves the back face at level `2 + 2k`;
/// the one leaving the front face after `k` round trips plus one back-face reflection leaves
/// at level `3 + 2k`; the front-face reflection is level 1.
pub fn slab_radiance(r: f64, a: f64, d: f64, l_behind: f64, l_front: f64, max_depth: u32) -> f64 {
    let t = 1.0 - r;
    let att = beer_scalar(a, d);
    let q = r * r * att * att;
    let front_reflect = if max_depth >= 1 { r * l_front } else { 0.0 };
    let through = t * t * att * l_behind * geometric_partial(q, max_depth / 2);
    let back_out =
        t * t * r * att * att * l_front * geometric_partial(q, max_depth.saturating_sub(1) / 2);
    front_reflect + through + back_out
}

/// The same value by the recursion a tracer performs (one call per traced ray), kept as a
/// second method. `level` counts from 0 at the camera ray.
pub fn slab_radiance_recursive(
    r: f64,
    a: f64,
    d: f64,
    l_behind: f64,
    l_front: f64,
    max_depth: u32,
) -> f64 {
    let att = beer_scalar(a, d);
    // A ray of `level` exiting into air sees `l` if it is traced.
    let exit = |level: u32, l: f64| if level <= max_depth { l } else { 0.0 };
    // Ray of `level` inside the slab travelling toward the back face (`to_back`) or the front.
    fn inside(level: u32, to_back: bool, c: &Ctx) -> f64 {
        if level > c.max_depth {
            return 0.0;
        }
        let l_out = if to_back { c.l_behind } else { c.l_front };
        let refracted = if level < c.max_depth { l_out } else { 0.0 };
        c.att * (c.r * inside(level + 1, !to_back, c) + (1.0 - c.r) * refracted)
    }
    struct Ctx {
        r: f64,
        att: f64,
        l_behind: f64,
        l_front: f64,
        max_depth: u32,
    }
    let c = Ctx {
        r,
        att,
        l_behind,
        l_front,
        max_depth,
    };
    // The level-0 camera ray arrives from air (k = 1).
    r * exit(1, l_front) + (1.0 - r) * inside(1, true, &c)
}

/// The limit `max_depth → ∞` in closed form (sum of the geometric series):
/// `V_∞ = R L_front + T² A (L_behind + R A L_front) / (1 − R² A²)`, `T = 1 − R`, `A = a^d`.
/// For `L_front = 0` and `a = 1` this is the classic slab transmittance `(1 − R)/(1 + R)`.
/// Requires `0 ≤ R ≤ 1`, `0 ≤ a ≤ 1`; a perfect mirror (`R = 1`) returns `L_front`.
pub fn slab_radiance_limit(r: f64, a: f64, d: f64, l_behind: f64, l_front: f64) -> f64 {
    let t = 1.0 - r;
    if t == 0.0 {
        return r * l_front;
    }
    let att = beer_scalar(a, d);
    r * l_front + t * t * att * (l_behind + r * att * l_front) / (1.0 - r * r * att * att)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Forward propagation of path weights, breadth first: each entry is
    /// (weight, level, where) with where = 0 camera ray at front face from air, 1 inside toward
    /// back, 2 inside toward front. Independent of both the closed form and the recursion.
    fn brute(r: f64, a: f64, d: f64, lb: f64, lf: f64, max_depth: u32) -> f64 {
        let att = a.powf(d);
        let mut total = 0.0;
        let mut work = vec![(1.0, 0u32, 0u8)];
        while let Some((w, level, at)) = work.pop() {
            if level > max_depth {
                continue;
            }
            let k = if at == 0 { 1.0 } else { att };
            let child = level + 1;
            let exit_l = if at == 1 { lb } else { lf };
            // at = 0: reflected ray exits (sees lf), refracted goes inside toward the back.
            // at = 1/2: refracted ray exits (sees lb / lf), reflected stays inside.
            let (exit_w, inner_w, inner_at) = match at {
                0 => (w * k * r, w * k * (1.0 - r), 1),
                1 => (w * k * (1.0 - r), w * k * r, 2),
                _ => (w * k * (1.0 - r), w * k * r, 1),
            };
            if child <= max_depth {
                total += exit_w * exit_l;
            }
            work.push((inner_w, child, inner_at));
        }
        total
    }

    #[test]
    fn beer_is_a_power_per_channel() {
        let b = beer([0.5, 1.0, 0.8], 2.0);
        assert!((b[0] - 0.25).abs() < 1e-15 && b[1] == 1.0 && (b[2] - 0.64).abs() < 1e-15);
        assert_eq!(beer_scalar(0.3, 0.0), 1.0);
        // multiplicative over successive distances
        assert!(
            (beer_scalar(0.7, 1.3) * beer_scalar(0.7, 0.4) - beer_scalar(0.7, 1.7)).abs() < 1e-15
        );
    }

    #[test]
    fn hand_computed_low_depths() {
        let (r, a, d, lb, lf) = (0.04, 0.8, 2.0, 10.0, 3.0);
        let t = 1.0 - r;
        let att = 0.64;
        assert_eq!(slab_radiance(r, a, d, lb, lf, 0), 0.0);
        assert!((slab_radiance(r, a, d, lb, lf, 1) - r * lf).abs() < 1e-15);
        assert!((slab_radiance(r, a, d, lb, lf, 2) - (r * lf + t * t * att * lb)).abs() < 1e-14);
        let v3 = r * lf + t * t * att * lb + t * t * r * att * att * lf;
        assert!((slab_radiance(r, a, d, lb, lf, 3) - v3).abs() < 1e-14);
    }

    #[test]
    fn closed_form_recursion_and_path_enumeration_agree_at_every_depth() {
        for &(r, a, d, lb, lf) in &[
            (0.04, 0.8, 2.0, 10.0, 3.0),
            (0.5, 1.0, 1.0, 1.0, 0.0),
            (0.9, 0.95, 0.3, 2.0, 5.0),
            (0.0, 0.5, 1.0, 4.0, 7.0),
            (1.0, 1.0, 1.0, 4.0, 7.0),
        ] {
            for depth in 0..=14 {
                let c = slab_radiance(r, a, d, lb, lf, depth);
                let rec = slab_radiance_recursive(r, a, d, lb, lf, depth);
                let b = brute(r, a, d, lb, lf, depth);
                assert!(
                    (c - rec).abs() < 1e-13 && (c - b).abs() < 1e-13,
                    "depth {depth}: {c} {rec} {b}"
                );
            }
        }
    }

    #[test]
    fn depth_limited_values_increase_to_the_closed_form_limit() {
        for &(r, a, d, lb, lf) in &[
            (0.04, 0.8, 2.0, 10.0, 3.0),
            (0.7, 1.0, 1.0, 1.0, 2.0),
            (1.0, 0.5, 1.0, 3.0, 2.0),
        ] {
            let lim = slab_radiance_limit(r, a, d, lb, lf);
            let mut prev = -1.0;
            for depth in 0..200 {
                let v = slab_radiance(r, a, d, lb, lf, depth);
                assert!(v >= prev - 1e-15 && v <= lim + 1e-12);
                prev = v;
            }
            assert!((prev - lim).abs() < 1e-12, "{prev} vs {lim}");
        }
    }

    #[test]
    fn clear_slab_transmits_one_minus_r_over_one_plus_r() {
        let r = 0.04;
        let v = slab_radiance_limit(r, 1.0, 5.0, 1.0, 0.0);
        assert!((v - (1.0 - r) / (1.0 + r)).abs() < 1e-15);
        // energy: with L everywhere equal the clear slab returns it unchanged
        assert!((slab_radiance_limit(r, 1.0, 5.0, 2.0, 2.0) - 2.0).abs() < 1e-14);
        // no reflection: pure Beer
        assert!((slab_radiance_limit(0.0, 0.5, 3.0, 8.0, 1.0) - 1.0).abs() < 1e-15);
    }
}
