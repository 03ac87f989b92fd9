//! Fresnel reflectance as rendered (FCG 13.1): an orthographic camera looks at a dielectric
//! plane at a fixed angle, so every camera ray meets it at the same cosine; the reflected ray
//! sees a light of radiance 1 and the refracted ray sees black. With `max_depth` 1 the pixel is
//! exactly R (deterministic split) or a Bernoulli(R) sample (stochastic split). A second setup
//! puts the camera inside a glass box looking out, so the pixel is 1 − R of a ray *leaving*
//! the solid, which checks the air-side cosine convention of Schlick.

use crate::validate::case::Case;
use crate::validate::scenes::{Pixels, Posed, build, light};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::{Value, json};
use snell_core::scene::Scene;
use snell_oracle::fresnel;

/// f32 reflectance error allowed: the cosine carries a few ulps (~2e-7) of rounding, which
/// Schlick's `(1 − c)^5` amplifies by at most 5, plus a few ulps of the result.
pub(crate) const TOL_REFLECTANCE: f64 = 2e-6;
/// The light seen by reflected rays is this far above the surface (and 1000× wider).
const LIGHT_HEIGHT: f64 = 10.0;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("fresnel.schlick.deterministic", Kind::Deterministic, |_| {
            deterministic("schlick", &[1.5], true)
        }),
        CaseDef::new("fresnel.exact.deterministic", Kind::Deterministic, |_| {
            deterministic("exact", &fresnel::TABLE_IORS, true)
        }),
        CaseDef::new("fresnel.schlick.leaving", Kind::Deterministic, |_| {
            deterministic("schlick", &[1.5], false)
        }),
        CaseDef::new("fresnel.exact.leaving", Kind::Deterministic, |_| {
            deterministic("exact", &[1.33, 2.42], false)
        }),
        CaseDef::new("fresnel.schlick.stochastic", Kind::Null, |c| {
            stochastic(c, "schlick", 1.5, 60.0, 0.0)
        }),
        CaseDef::new("fresnel.exact.stochastic", Kind::Null, |c| {
            stochastic(c, "exact", 2.42, 75.0, 0.0)
        }),
        // Normal incidence, where R0 = ((n − 1)/(n + 1))² is most sensitive to n relative to
        // its binomial noise: a 2 % error in n moves R by 9 standard errors here (2 at 75°).
        CaseDef::new("fresnel.exact.stochastic_normal", Kind::Null, |c| {
            stochastic(c, "exact", 2.42, 0.0, 0.0)
        }),
        CaseDef::new("fresnel.schlick.stochastic_grazing", Kind::Null, |c| {
            stochastic(c, "schlick", 1.33, 85.0, 0.0)
        })
        .full_only(),
    ]
}

/// A dielectric plane `y = 0` seen from air along a direction at `theta` from the normal. The
/// view is small (0.01 wide) and 5 units away (below the light), so even at 89° no ray starts
/// below the plane.
fn scene(fresnel: &str, split: &str, ior: f64, theta_deg: f64, size: u32, seed: u64) -> Scene {
    build(scene_json(fresnel, split, ior, theta_deg, size, seed))
}

/// [`scene`] as its JSON description (what `snell conformance export` writes out).
fn scene_json(fresnel: &str, split: &str, ior: f64, theta_deg: f64, size: u32, seed: u64) -> Value {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let dir = [s, -c, 0.0];
    let w = 2000.0;
    json!({
        "render": {"width": size, "height": size, "spp": 1, "sampler": "random", "seed": seed,
                   "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": [-5.0 * dir[0], -5.0 * dir[1], 0.0],
                   "look_at": [0, 0, 0], "up": [0, 0, 1], "height": 0.01},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": ior, "fresnel": fresnel,
                                "split": split}},
        "lights": [light([-w / 2.0, LIGHT_HEIGHT, -w / 2.0], [w, 0.0, 0.0], [0.0, 0.0, w], 1.0)],
        "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                     "material": "glass"}]
    })
}

/// The camera inside a glass box (top face `y = 0`) looking up at `theta` from the normal: the
/// refracted ray leaves into air and sees the light; the reflected ray goes back into the glass
/// and, at `max_depth` 1, contributes black. So the pixel is `1 − R(leaving)`.
fn scene_leaving(fresnel: &str, ior: f64, theta_deg: f64) -> Scene {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let w = 2000.0;
    build(json!({
        "render": {"width": 2, "height": 2, "spp": 1, "sampler": "regular", "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": [-s, -c, 0.0], "look_at": [0, 0, 0],
                   "up": [0, 0, 1], "height": 0.01},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": ior, "fresnel": fresnel}},
        "lights": [light([-w / 2.0, LIGHT_HEIGHT, -w / 2.0], [w, 0.0, 0.0], [0.0, 0.0, w], 1.0)],
        "objects": [{"type": "box", "min": [-100, -100, -100], "max": [100, 0, 100],
                     "material": "glass"}]
    }))
}

/// The oracle reflectance for model `fresnel`.
pub(crate) fn oracle_r(fresnel: &str, cos: f64, ior: f64, entering: bool) -> f64 {
    match fresnel {
        "schlick" => fresnel::schlick_dielectric(cos, ior, entering),
        _ => fresnel::fresnel_dielectric(cos, ior, entering),
    }
}

/// Deterministic split over a sweep of angles: every pixel must equal the oracle's R (or
/// 1 − R leaving) within [`TOL_REFLECTANCE`]. Reports the worst angle.
fn deterministic(model: &str, iors: &[f64], entering: bool) -> Case {
    let mut worst = (f64::NEG_INFINITY, 0.0, 0.0, 0.0, 0.0);
    let mut n = 0u64;
    for &ior in iors {
        // Leaving: only angles below the critical angle transmit at all.
        let limit = if entering {
            89.0
        } else {
            fresnel::critical_angle(ior, 1.0).unwrap().to_degrees() - 0.5
        };
        let mut thetas: Vec<f64> = (0..)
            .map(|k| k as f64 * 5.0)
            .take_while(|t| *t < limit)
            .collect();
        thetas.push(limit);
        for theta in thetas {
            let cos = theta.to_radians().cos();
            let (sc, want) = if entering {
                (
                    scene(model, "deterministic", ior, theta, 2, 0),
                    oracle_r(model, cos, ior, true),
                )
            } else {
                (
                    scene_leaving(model, ior, theta),
                    1.0 - oracle_r(model, cos, ior, false),
                )
            };
            let px = Pixels::new(&sc);
            for j in 0..2 {
                for i in 0..2 {
                    let got = px.pixel(i, j).mean.x;
                    let err = (got - want).abs();
                    n += 1;
                    if err > worst.0 || err.is_nan() {
                        worst = (err, want, got, theta, ior);
                    }
                }
            }
        }
    }
    let (err, want, got, theta, ior) = worst;
    Case::tolerance(want, got, err, TOL_REFLECTANCE)
        .samples(n)
        .note(format!("worst at n={ior}, θ={theta:.1}°"))
}

/// Stochastic split: each of `size²` one-sample pixels reflects with probability R; the count
/// of reflections is Binomial(size², R). `perturb` scales the oracle (power checks only).
pub(crate) fn stochastic(ctx: &Ctx, model: &str, ior: f64, theta: f64, perturb: f64) -> Case {
    let pose = stochastic_pose(ctx, model, ior, theta);
    let film = crate::validate::scenes::render_all(&build(pose.scenes[0].clone()));
    let k = film.mean.iter().filter(|p| p.x > 0.5).count() as u64;
    let n = film.mean.len() as u64;
    let r = pose.want[0] * (1.0 + perturb);
    Case::binomial(r, k, n, ctx.alpha).note(format!("n={ior}, θ={theta}°, one sample per pixel"))
}

/// The stochastic case posed as an image (what `snell conformance export` writes): one
/// replicate of `size²` one-sample pixels, each expected to be R (every pixel is 1 with
/// probability R, else 0).
pub(crate) fn stochastic_pose(ctx: &Ctx, model: &str, ior: f64, theta: f64) -> Posed {
    let size = ctx.pick(512u32, 1024);
    let r = oracle_r(model, theta.to_radians().cos(), ior, true);
    Posed {
        spp: 1,
        size,
        want: vec![r; (size * size) as usize],
        lit: None,
        tested: None,
        scenes: vec![scene_json(model, "stochastic", ior, theta, size, ctx.seed)],
        title: format!("{model} Fresnel, n={ior}, θ={theta}°, one sample per pixel"),
    }
}
