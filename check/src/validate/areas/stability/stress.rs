//! Numerical stability stress (area `stability`), through the tracer's real code paths:
//! total internal reflection at the critical angle ± a few ulps, Fresnel reflectance as
//! cos θ → 0, rays nearly tangent to spheres seen from far away, instances with extreme
//! non-uniform scale, and scale invariance of a whole render by a pooled z-test. CSG and
//! degenerate-input cases live in [`super::inputs`].
//!
//! Each deterministic case compares against f64 answers computed from the *f32 inputs the
//! tracer actually received* (so input rounding is not counted as error) with a tolerance
//! derived from the problem's conditioning.

use crate::validate::case::{Case, test};
use crate::validate::scenes::{Pixels, build, light, render_all};
use crate::validate::stat;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use glam::{DVec3, Vec3A};
use serde_json::{Value, json};
use snell_core::math::{Interval, Ray};
use snell_core::primitive::Hit;
use snell_core::scene::Scene;
use snell_oracle::{fresnel, instancing::Ellipsoid};

/// Reflectance error allowed on top of conditioning (as in the fresnel area).
const TOL_R: f64 = 2e-6;
/// f32 unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("stability.tir.critical", Kind::Deterministic, |_| tir()),
        CaseDef::new("stability.fresnel.grazing", Kind::Deterministic, |_| {
            grazing_fresnel()
        }),
        CaseDef::new(
            "stability.sphere.near_tangent",
            Kind::Deterministic,
            near_tangent,
        ),
        CaseDef::new(
            "stability.instance.extreme_scale",
            Kind::Deterministic,
            extreme_instance,
        ),
        CaseDef::new("stability.scale.pooled", Kind::Null, scale_pooled),
    ]
}

/// A glass slab: the box below `y = 0` (Schlick, deterministic split) under a huge light of
/// radiance 1 at `y = 10`, background black, `max_depth` 1. A ray leaving the glass upward
/// is `(1 − R)` if it refracts into the light and 0 under TIR (the reflection goes back into
/// the glass and is one level too deep).
fn slab(w: f64) -> Scene {
    build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular", "max_depth": 1},
        "camera": {"eye": [0, -1, 0], "look_at": [0, -1, -1]},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": 1.5}},
        "lights": [light([-w / 2.0, 10.0, -w / 2.0], [w, 0.0, 0.0], [0.0, 0.0, w], 1.0)],
        "objects": [{"type": "box", "min": [-1e3, -1e3, -1e3], "max": [1e3, 0, 1e3],
                     "material": "glass"}]
    }))
}

/// TIR: rays leaving glass (n = 1.5) at angles from just below the critical angle to 85°, and
/// at `sin θ = (1/n)(1 + k·2⁻²³)` for `k = −8…8` (a few ulps either side). Expected
/// `1 − R_schlick(cos θ_t)` below the critical angle and exactly 0 above it; within the ulps
/// band either branch is right, so the tolerance there is the size of `1 − R` at the band's
/// edge (`≈ 5 cos θ_t`, `cos θ_t ≤ √(16 u n²)`).
fn tir() -> Case {
    let ior = 1.5;
    let w = 2e6;
    let sc = slab(w);
    let px = Pixels::new(&sc);
    let s_crit = 1.0 / ior;
    let mut sines: Vec<(f64, f64)> = (-8..=8)
        .map(|k| (s_crit * (1.0 + k as f64 * f32::EPSILON as f64), 0.0))
        .collect();
    let crit_deg = s_crit.asin().to_degrees();
    for deg in [
        crit_deg - 1.0,
        crit_deg - 0.1,
        crit_deg + 0.1,
        crit_deg + 1.0,
        50.0,
        60.0,
        85.0,
    ] {
        sines.push((deg.to_radians().sin(), 0.0));
    }
    let band_tol = 5.0 * (16.0 * U * ior * ior).sqrt() + TOL_R;
    let mut worst = (0.0f64, 0.0, 0.0, 0.0);
    for (k, (s, _)) in sines.iter().enumerate() {
        let d = Vec3A::new(*s as f32, (1.0 - s * s).sqrt() as f32, 0.0);
        // Exact sine of the f32 direction, and the oracle from it.
        let dd = d.as_dvec3();
        let sin = dd.x / dd.length();
        let radicand = 1.0 - ior * ior * sin * sin;
        let want = if radicand < 0.0 {
            0.0
        } else {
            let cos_t = radicand.sqrt();
            // The refracted ray must reach the light (it does unless within 1e-5 of grazing).
            let reach = 10.0 * (1.0 - cos_t * cos_t).sqrt() / cos_t.max(1e-300) < w / 2.0;
            if reach {
                1.0 - fresnel::schlick(cos_t, ior)
            } else {
                0.0
            }
        };
        let got = px
            .along(&Ray::new(Vec3A::new(0.0, -1.0, 0.0), d), k as u64)
            .x;
        let tol = if radicand.abs() < 64.0 * U * ior * ior {
            band_tol
        } else {
            TOL_R + 5.0 * 8.0 * U / radicand.abs().sqrt()
        };
        let err = if got.is_finite() {
            (got - want).abs() / tol
        } else {
            f64::INFINITY
        };
        if err > worst.0 || err.is_nan() {
            worst = (err, want, got, sin.asin().to_degrees());
        }
    }
    let (err, want, got, deg) = worst;
    Case::tolerance(want, got, err, 1.0)
        .samples(sines.len() as u64)
        .note(format!("error/tolerance; worst at θ={deg:.7}°, n=1.5"))
}

/// Fresnel at grazing incidence: rays from air meet a dielectric plane with cos θ from 1e-1
/// down to 1e-5 (Schlick and exact, n = 1.5 and 2.42); the reflected ray sees a light of
/// radiance 1, the refracted one black, so the pixel is R (deterministic split).
fn grazing_fresnel() -> Case {
    let mut worst = (0.0f64, 0.0, 0.0, 0.0);
    let mut n = 0;
    for model in ["schlick", "exact"] {
        for ior in [1.5, 2.42] {
            let w = 1e8;
            let sc = build(json!({
                "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular", "max_depth": 1},
                "camera": {"eye": [0, 1, 0], "look_at": [0, 1, -1]},
                "background": [0, 0, 0],
                "materials": {"glass": {"type": "dielectric", "ior": ior, "fresnel": model}},
                "lights": [light([-w / 2.0, 10.0, -w / 2.0], [w, 0.0, 0.0], [0.0, 0.0, w], 1.0)],
                "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                             "material": "glass"}]
            }));
            let px = Pixels::new(&sc);
            for e in 1..=5 {
                let c = 10f64.powi(-e);
                let d = Vec3A::new((1.0 - c * c).sqrt() as f32, -c as f32, 0.0);
                let dd = d.as_dvec3();
                let cos = -dd.y / dd.length();
                let r = |c: f64| crate::validate::areas::fresnel::oracle_r(model, c, ior, true);
                let want = r(cos);
                // Conditioning: the tracer's cosine carries a few ulps of relative error.
                let tol = TOL_R + (r(cos * (1.0 - 8.0 * U)) - want).abs();
                let got = px.along(&Ray::new(Vec3A::new(0.0, 1.0, 0.0), d), n).x;
                n += 1;
                let err = if got.is_finite() {
                    (got - want).abs() / tol
                } else {
                    f64::INFINITY
                };
                if err > worst.0 || err.is_nan() {
                    worst = (err, want, got, cos);
                }
            }
        }
    }
    let (err, want, got, cos) = worst;
    Case::tolerance(want, got, err, 1.0)
        .samples(n)
        .note(format!("error/tolerance; worst at cos θ={cos:.0e}"))
}

/// The stability cases' random inputs: the SplitMix64 sequence of the case seed.
pub use snell_core::sampling::SplitMix64 as Gen;

/// The nearest hit's t through the scene's accelerator.
fn hit_t(sc: &Scene, ray: &Ray) -> Option<(f32, Hit)> {
    sc.accel
        .intersect(ray, Interval::forward())
        .map(|h| (h.t, h))
}

/// Rays nearly tangent to a unit sphere from distances 1e2…1e4, impact parameter
/// `b ∈ [0.9, 1.1]`, direction lengths 0.01…100: hit or miss must agree with the exact answer
/// for the f32 ray (except within 1e-9 of tangency) and t must be within a few ulps.
fn near_tangent(ctx: &Ctx) -> Case {
    let sc = build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular"},
        "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]
    }));
    let mut g = Gen::new(ctx.seed);
    let per = ctx.pick(2000, 20000);
    let (mut bad, mut n, mut worst) = (0u64, 0u64, 0.0f64);
    for dist in [1e2, 1e3, 1e4] {
        for _ in 0..per {
            let b = g.range(0.9, 1.1);
            let len = 10f64.powf(g.range(-2.0, 2.0));
            let phi = g.range(0.0, std::f64::consts::TAU);
            let o = Vec3A::new(-dist as f32, (b * phi.cos()) as f32, (b * phi.sin()) as f32);
            let d = Vec3A::new(len as f32, 0.0, 0.0);
            let (od, dd) = (o.as_dvec3(), d.as_dvec3());
            let b2 = od.y * od.y + od.z * od.z;
            if (1.0 - b2).abs() < 1e-9 {
                continue;
            }
            n += 1;
            let want = (b2 < 1.0).then(|| (-od.x - (1.0 - b2).sqrt()) / dd.x);
            match (want, hit_t(&sc, &Ray::new(o, d))) {
                (None, None) => {}
                (Some(w), Some((t, _))) => {
                    let e = (t as f64 - w).abs() / (w * 4.0 * U + 1e-12 * dist / dd.x);
                    worst = worst.max(e);
                    bad += (e > 1.0) as u64;
                }
                _ => bad += 1,
            }
        }
    }
    Case::tolerance(0.0, bad as f64, bad as f64, 0.0)
        .samples(n)
        .note(format!(
            "wrong hit/miss or t; worst t error {worst:.2} of tolerance"
        ))
}

/// Instance of a unit sphere scaled by (1e-3, 1e3, 1), rotated 30° about z and translated:
/// random rays (non-unit directions) aimed near it must give the analytic ellipsoid's hit,
/// t and normal, with tolerances from the conditioning of the transform.
fn extreme_instance(ctx: &Ctx) -> Case {
    let s = [1e-3, 1e3, 1.0];
    let c = [5.0, -2.0, 1.0];
    let sc = build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular"},
        "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "shapes": {"unit": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}},
        "objects": [{"type": "instance", "of": "unit", "transform": [
            {"scale": s}, {"rotate": {"axis": [0, 0, 1], "degrees": 30}}, {"translate": c}]}]
    }));
    let e = Ellipsoid::ellipsoid(s, Some(([0.0, 0.0, 1.0], 30.0)), c).expect("valid ellipsoid");
    let m = glam::DMat3::from_axis_angle(DVec3::Z, 30f64.to_radians())
        * glam::DMat3::from_diagonal(DVec3::from(s));
    let mut g = Gen::new(ctx.seed);
    let (mut bad, mut n, mut hits) = (0u64, 0u64, 0u64);
    let mut worst = 0.0f64;
    for _ in 0..ctx.pick(4000, 40000) {
        // A target inside (or just outside) the ellipsoid, an origin 2e3 away.
        let y = DVec3::new(g.range(-1.2, 1.2), g.range(-1.2, 1.2), g.range(-1.2, 1.2));
        let target = m * y + DVec3::from(c);
        let dir = DVec3::new(g.range(-1.0, 1.0), g.range(-1.0, 1.0), g.range(-1.0, 1.0));
        if dir.length() < 0.1 {
            continue;
        }
        let dir = dir.normalize() * 10f64.powf(g.range(-2.0, 2.0));
        let o = (target - dir * (10.0 / dir.length())).as_vec3a();
        let d = dir.as_vec3a();
        let (od, dd) = (o.as_dvec3(), d.as_dvec3());
        let want = e.hit(od.to_array(), dd.to_array(), 0.0, f64::INFINITY);
        // Skip rays within a relative 1e-2 of the silhouette (hit/miss, t and normal are
        // ill-conditioned there; closer in, the f32 object-space ray decides).
        let mo = m.inverse();
        let (oo, doo) = (mo * (od - DVec3::from(c)), mo * dd);
        let closest = (oo - doo * (oo.dot(doo) / doo.length_squared())).length();
        if (closest - 1.0).abs() < 1e-2 {
            continue;
        }
        n += 1;
        let got = hit_t(&sc, &Ray::new(o, d));
        match (want, got) {
            (None, None) => {}
            (Some(w), Some((t, h))) => {
                hits += 1;
                let (sp, _) = sc.accel.surface(&Ray::new(o, d), &h);
                // The object-space ray is rounded to f32 (relative u per component): the hit
                // point moves by `δp` on the unit sphere, t by `δp` over the normal speed, and
                // the world normal by `κ δp` with `κ` the condition of `n ↦ (M⁻¹)ᵀn/|…|`.
                let cos = (1.0 - closest * closest).max(0.0).sqrt();
                let l1 = |v: DVec3| v.abs().element_sum();
                // 64 u: a safety factor of 16 over the first-order bound. Over 150 seeds the
                // worst error of the unmodified tracer was 3.9 of the 4 u bound (0.24 of this
                // one); every instancing mutant exceeds it by orders of magnitude.
                let dp = 64.0 * U * (l1(oo) + w.t * l1(doo)) / cos + 256.0 * U;
                let t_tol = dp / doo.length() / cos + 4.0 * U * w.t;
                let nw = DVec3::from(w.normal);
                let kappa = 1e3 * (m.transpose() * nw).length();
                let n_tol = 4.0 * kappa * dp + 1e-6;
                let n_err = (sp.n.as_dvec3() - nw).length();
                let err = ((t as f64 - w.t).abs() / t_tol).max(n_err / n_tol);
                worst = worst.max(err);
                bad += (err > 1.0 || !err.is_finite()) as u64;
            }
            _ => bad += 1,
        }
    }
    Case::tolerance(0.0, bad as f64, bad as f64, 0.0)
        .samples(n)
        .note(format!("{hits} hits; worst error {worst:.2} of tolerance"))
}

/// Scales of the pooled scale-invariance case: `(scale, far offset)`.
fn scales(ctx: &Ctx) -> Vec<(f64, bool)> {
    ctx.pick(
        vec![(1e-3, false), (1e3, true), (1e4, true)],
        vec![
            (1e-3, false),
            (1e-3, true),
            (1e-1, false),
            (1e2, false),
            (1e3, false),
            (1e3, true),
            (1e4, false),
            (1e4, true),
        ],
    )
}

/// Diffuse, glass and mirror spheres on a floor under an area light, at scale `s`, moved
/// `offset · s` away from the origin when `far`; random sampler (see [`scale_pooled`]).
pub(crate) fn scene_at(s: f64, far: bool, size: u32, spp: u32, seed: u64) -> Value {
    let off = if far { [30.0, -20.0, 10.0] } else { [0.0; 3] };
    let p = |v: [f64; 3]| {
        [
            (v[0] + off[0]) * s,
            (v[1] + off[1]) * s,
            (v[2] + off[2]) * s,
        ]
    };
    let e = |v: [f64; 3]| [v[0] * s, v[1] * s, v[2] * s];
    json!({
        "render": {"width": size, "height": size, "spp": spp, "sampler": "random",
                   "seed": seed, "max_depth": 4},
        "camera": {"eye": p([0.0, 1.5, 5.0]), "look_at": p([0.0, 0.5, 0.0]), "vfov": 45},
        "background": [0.2, 0.3, 0.4],
        "materials": {"white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
                      "glass": {"type": "dielectric", "ior": 1.5},
                      "chrome": {"type": "mirror", "reflectance": [0.9, 0.9, 0.9]}},
        "lights": [light(p([1.0, 4.0, 1.0]), e([1.0, 0.0, 0.0]), e([0.0, 0.0, 1.0]), 10.0)],
        "objects": [
            {"type": "plane", "point": p([0.0, 0.0, 0.0]), "normal": [0, 1, 0], "material": "white"},
            {"type": "sphere", "center": p([-1.2, 0.7, 0.0]), "radius": 0.7 * s, "material": "white"},
            {"type": "sphere", "center": p([0.3, 0.6, 0.8]), "radius": 0.6 * s, "material": "glass"},
            {"type": "sphere", "center": p([1.5, 0.5, -0.5]), "radius": 0.5 * s, "material": "chrome"}
        ]
    })
}

/// Scale invariance: the scene at scales 1e-3 … 1e4 (some moved far from the origin), each
/// rendered with its own seed, against a scale-1 render with another seed of its own: pooled
/// `Z = Σ(a − b)/√Σ(v_a + v_b)` over all pixels (red channel), Šidák over the scales. Any
/// non-finite sample fails.
///
/// For `Z` to be standard normal (and the p-values uniform, which `--calibrate` checks) the
/// variance estimates must be unbiased and the tests independent: the random sampler with a
/// non-square spp makes every sample set iid (a jittered set's sample variance overstates the
/// variance of its mean), one channel avoids the covariance between channels, and a fresh
/// scale-1 render per scale keeps the Šidák tests independent (a shared one correlates them).
fn scale_pooled(ctx: &Ctx) -> Case {
    let (size, spp) = ctx.pick((48, 15), (96, 63));
    debug_assert!(
        !snell_core::sampling::is_square(spp),
        "iid sets need a non-square spp"
    );
    let mut non_finite = 0;
    let list = scales(ctx);
    let mut worst = (0.0f64, 1.0f64, 1.0, 0.0, 0.0, 0.0);
    for (k, &(s, far)) in list.iter().enumerate() {
        let k = k as u64;
        let base = render_all(&build(scene_at(1.0, false, size, spp, ctx.sub_seed(2 * k))));
        let f = render_all(&build(scene_at(s, far, size, spp, ctx.sub_seed(2 * k + 1))));
        non_finite += f.non_finite + base.non_finite;
        let (mut d, mut v) = (0.0, 0.0);
        for p in 0..f.mean.len() {
            d += f.mean[p].x - base.mean[p].x;
            v += f.var_of_mean[p].x + base.var_of_mean[p].x;
        }
        let z = d / v.sqrt();
        let p = stat::normal_two_sided_p(z);
        if p < worst.1 || p.is_nan() {
            let n = f.mean.len() as f64;
            let m = base.mean.iter().map(|c| c.x).sum::<f64>() / n;
            worst = (z, p, s, d / n, v.sqrt() / n, m);
        }
    }
    let (z, p_min, s, md, se, m) = worst;
    let mut c = Case::custom(test::POOLED_Z);
    c.oracle = m;
    c.estimate = m + md;
    c.stderr = se;
    c.statistic = z;
    c.p_value = if non_finite > 0 {
        0.0
    } else {
        1.0 - (1.0 - p_min).powi(list.len() as i32)
    };
    c.alpha = ctx.alpha;
    c.pass = c.p_value >= ctx.alpha;
    c.samples((size * size * spp) as u64 * 2 * list.len() as u64)
        .note(format!(
            "worst at scale {s:.0e}; Šidák over {} scales; {non_finite} non-finite",
            list.len()
        ))
}
