//! Refraction through a glass sphere (FCG 13.1): every pixel of an orthographic view of a
//! glass sphere (Schlick, Beer, deterministic split, depth 4) in front of a diffuse wall lit by
//! a point light must match an independent f64 ray trace of the same path tree, written here
//! from the oracle's refraction and Fresnel formulas. Pixels whose tree contains a grazing or
//! near-critical interaction (ill-conditioned in f32) are skipped.

use crate::validate::case::{Case, Panel};
use crate::validate::scenes::{build, render_all};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::json;
use snell_oracle::beer::beer_scalar;
use snell_oracle::fresnel::{refract, schlick_dielectric};
use snell_oracle::quadrature::V3;

const IOR: f64 = 1.5;
const ATT: f64 = 0.7;
const MAX_DEPTH: u32 = 4;
const WALL_Z: f64 = -3.0;
const LIGHT: [f64; 3] = [0.5, 0.3, -2.0];
const INTENSITY: f64 = 3.0;
const ALBEDO: f64 = 0.8;
/// Radiance error allowed, relative to the brightest pixel: f32 directions (~1e-7 rad) moved
/// ~4 units to the wall and through up to four interactions.
pub(crate) const TOL_REL: f64 = 2e-5;
/// Interactions with `|cos| <` this, or within this of the critical angle's `sin² = 1`, make a
/// pixel ill-conditioned.
const GRAZING: f64 = 0.08;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![CaseDef::new(
        "refraction.sphere.f64_trace",
        Kind::Deterministic,
        sphere,
    )]
}

fn sphere_hit(o: V3, d: V3) -> Option<f64> {
    let a = d.dot(d);
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    [(-b - s) / a, (-b + s) / a].into_iter().find(|&t| t > 1e-7)
}

/// Radiance along `o + t d` (unit `d`) at `level`; `ok` is cleared on an ill-conditioned event.
fn li(o: V3, d: V3, level: u32, ok: &mut bool) -> f64 {
    if level > MAX_DEPTH {
        return 0.0;
    }
    let ts = sphere_hit(o, d);
    let tw = (d.z < 0.0)
        .then(|| (WALL_Z - o.z) / d.z)
        .filter(|t| *t > 1e-7);
    match (ts, tw) {
        (Some(t), _) if tw.is_none_or(|w| t < w) => {
            let p = o + d * t;
            let n = p * (1.0 / p.length());
            let entering = d.dot(n) < 0.0;
            let f = if entering { n } else { n * -1.0 };
            let cos_i = -d.dot(f);
            if cos_i < GRAZING {
                *ok = false;
            }
            let k = if entering { 1.0 } else { beer_scalar(ATT, t) };
            let (ni, nt) = if entering { (1.0, IOR) } else { (IOR, 1.0) };
            let sin2_t = (ni / nt).powi(2) * (1.0 - cos_i * cos_i);
            if (sin2_t - 1.0).abs() < GRAZING {
                *ok = false;
            }
            let r_dir = d - f * (2.0 * d.dot(f));
            let spawn = |dir: V3, ok: &mut bool| {
                if level + 1 > MAX_DEPTH {
                    0.0
                } else {
                    li(p, dir, level + 1, ok)
                }
            };
            match refract(d, f, ni, nt) {
                None => k * spawn(r_dir, ok),
                Some(tdir) => {
                    let r = schlick_dielectric(cos_i, IOR, entering);
                    k * (r * spawn(r_dir, ok) + (1.0 - r) * spawn(tdir, ok))
                }
            }
        }
        (_, Some(t)) => {
            let p = o + d * t;
            let l = V3::from_array(LIGHT) - p;
            let r2 = l.dot(l);
            let cos = l.z / r2.sqrt();
            if cos <= 0.0 {
                return 0.0;
            }
            ALBEDO / std::f64::consts::PI * INTENSITY * cos / r2
        }
        _ => 0.0,
    }
}

fn sphere(ctx: &Ctx) -> Case {
    let size = ctx.pick(64u32, 160);
    let view = 2.4;
    let scene = build(json!({
        "render": {"width": size, "height": size, "spp": 1, "sampler": "regular",
                   "max_depth": MAX_DEPTH},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": view},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": IOR, "attenuation": [ATT, ATT, ATT]},
                      "wall": {"type": "diffuse", "albedo": [ALBEDO, ALBEDO, ALBEDO]}},
        "lights": [{"type": "point", "position": LIGHT,
                    "intensity": [INTENSITY, INTENSITY, INTENSITY]}],
        "objects": [
            {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"},
            {"type": "plane", "point": [0, 0, WALL_Z], "normal": [0, 0, 1], "material": "wall"}
        ]
    }));
    let film = render_all(&scene);
    let s = view / 2.0;
    let mut want = Vec::with_capacity(film.mean.len());
    let mut okv = Vec::with_capacity(film.mean.len());
    for j in 0..size {
        for i in 0..size {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            let u = (2.0 * x / size as f64 - 1.0) * s;
            let v = (1.0 - 2.0 * y / size as f64) * s;
            let mut ok = true;
            want.push(li(V3::new(u, v, 5.0), V3::new(0.0, 0.0, -1.0), 0, &mut ok));
            okv.push(ok);
        }
    }
    let got: Vec<f64> = film.mean.iter().map(|p| p.x).collect();
    let peak = want.iter().fold(0.0f64, |m, v| m.max(*v));
    let (mut worst, mut at, mut used) = (0.0f64, 0usize, 0u64);
    for k in 0..got.len() {
        if okv[k] {
            used += 1;
            let e = (got[k] - want[k]).abs() / peak;
            if e > worst || e.is_nan() {
                worst = e;
                at = k;
            }
        }
    }
    Case::tolerance(want[at], got[at], worst, TOL_REL)
        .samples(used)
        .note(format!("{used} of {} pixels well-conditioned", got.len()))
        .panel(Panel {
            title: "glass sphere: render vs f64 trace".into(),
            width: size,
            height: size,
            render: got,
            oracle: want,
        })
}
