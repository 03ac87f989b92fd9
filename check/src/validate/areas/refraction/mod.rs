//! Refraction through a glass sphere (FCG 13.1): every pixel of an orthographic view of a
//! glass sphere (Schlick, Beer, deterministic split, depth 4) in front of a diffuse wall lit by
//! a point light must match an independent f64 ray trace of the same path tree, written here
//! from the oracle's refraction and Fresnel formulas. Pixels whose tree contains a grazing or
//! near-critical interaction (ill-conditioned in f32) are skipped.
//!
//! The same glass inside an instance and inside CSG (FCG 13.2–13.3): an ellipsoid (the unit
//! sphere scaled, rotated and moved by an instance; the trace here intersects the quadric in its
//! own frame and takes the gradient as the normal, with no matrix of the tracer's), and a sphere
//! cut flat by a CSG difference with a plane's half-space (the flat face's normal is the flipped
//! normal of the right operand). Pixels whose tree meets the cut's rim are skipped too.
//!
//! `sphere.furnace` (module `furnace`): the glass sphere alone in a constant environment, its
//! box-filtered image exact from `snell_oracle::furnace` (a geometric series in the Fresnel
//! reflectance, truncated by `max_depth`, with Beer's law per chord); `snell conformance`
//! exports it to other renderers.

mod furnace;

pub(crate) use furnace::furnace_pose;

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
    vec![
        CaseDef::new("refraction.sphere.f64_trace", Kind::Deterministic, |c| {
            trace(c, Glass::Sphere)
        }),
        CaseDef::new("refraction.instance.f64_trace", Kind::Deterministic, |c| {
            trace(c, Glass::Ellipsoid)
        }),
        CaseDef::new("refraction.csg.f64_trace", Kind::Deterministic, |c| {
            trace(c, Glass::Cut)
        }),
        CaseDef::new("refraction.sphere.furnace", Kind::Null, |c| {
            furnace::furnace(c, 0.0)
        }),
    ]
}

/// The glass object as scene JSON: `(shapes, object)`.
fn glass_json(glass: Glass) -> (serde_json::Value, serde_json::Value) {
    let unit = json!({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"});
    match glass {
        Glass::Sphere => (json!({}), unit),
        Glass::Ellipsoid => (
            json!({"ball": unit}),
            json!({"type": "instance", "of": "ball", "transform": [
                {"scale": ELLIPSOID_AXES},
                {"rotate": {"axis": [0, 0, 1], "degrees": ELLIPSOID_DEGREES}},
                {"translate": ELLIPSOID_CENTRE}]}),
        ),
        Glass::Cut => (
            json!({}),
            json!({"type": "csg", "op": "difference", "left": unit,
                   "right": {"type": "plane", "point": [0, 0, CUT_Z], "normal": [0, 0, -1],
                             "material": "glass"}}),
        ),
    }
}

/// The glass object of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Glass {
    /// The unit sphere at the origin.
    Sphere,
    /// The unit sphere scaled by [`ELLIPSOID_AXES`], rotated by [`ELLIPSOID_DEGREES`] about z,
    /// moved to [`ELLIPSOID_CENTRE`] (an instance).
    Ellipsoid,
    /// The unit sphere minus the half-space `z ≥ CUT_Z` (CSG difference with a plane).
    Cut,
}

const ELLIPSOID_AXES: [f64; 3] = [1.1, 0.75, 0.9];
const ELLIPSOID_DEGREES: f64 = 30.0;
const ELLIPSOID_CENTRE: [f64; 3] = [0.1, -0.05, 0.0];
const CUT_Z: f64 = 0.4;
/// Hits whose two CSG boundaries (sphere and cut plane) lie within this of each other along the
/// ray are at the rim: ill-conditioned in f32.
const RIM: f64 = 1e-3;
/// Smallest t of a new intersection (the f64 trace starts on the surface it left).
const T_MIN: f64 = 1e-7;

/// Both roots of `|o + t d|² = 1`, if the ray meets the unit sphere.
fn unit_sphere_roots(o: V3, d: V3) -> Option<(f64, f64)> {
    let a = d.dot(d);
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some(((-b - s) / a, (-b + s) / a))
}

/// `v` turned by `deg` degrees about +z (right-hand rule: x toward y).
fn rot_z(v: V3, deg: f64) -> V3 {
    let (s, c) = deg.to_radians().sin_cos();
    V3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// Nearest intersection `t > T_MIN` with the glass, its outward unit normal, and whether it is
/// ill-conditioned (at the CSG rim).
fn glass_hit(glass: Glass, o: V3, d: V3) -> Option<(f64, V3, bool)> {
    match glass {
        Glass::Sphere => {
            let (t0, t1) = unit_sphere_roots(o, d)?;
            let t = [t0, t1].into_iter().find(|&t| t > T_MIN)?;
            let p = o + d * t;
            Some((t, p * (1.0 / p.length()), false))
        }
        Glass::Ellipsoid => {
            // Into the ellipsoid's frame (undo the move, then the turn), then onto the unit
            // sphere by dividing by the axes; t is unchanged by these maps.
            let [a, b, c] = ELLIPSOID_AXES;
            let ql = rot_z(o - V3::from_array(ELLIPSOID_CENTRE), -ELLIPSOID_DEGREES);
            let el = rot_z(d, -ELLIPSOID_DEGREES);
            let unit = |v: V3| V3::new(v.x / a, v.y / b, v.z / c);
            let (t0, t1) = unit_sphere_roots(unit(ql), unit(el))?;
            let t = [t0, t1].into_iter().find(|&t| t > T_MIN)?;
            let x = ql + el * t;
            let g = rot_z(
                V3::new(x.x / (a * a), x.y / (b * b), x.z / (c * c)),
                ELLIPSOID_DEGREES,
            );
            Some((t, g * (1.0 / g.length()), false))
        }
        Glass::Cut => {
            let (t0, t1) = unit_sphere_roots(o, d)?;
            let up = V3::new(0.0, 0.0, 1.0);
            let sphere_n = |t: f64| {
                let p = o + d * t;
                p * (1.0 / p.length())
            };
            // The sphere's interval [t0, t1] minus the half-space's interval along the ray.
            let (lo, hi, lo_n, hi_n, tc) = if d.z == 0.0 {
                if o.z >= CUT_Z {
                    return None;
                }
                (t0, t1, sphere_n(t0), sphere_n(t1), f64::INFINITY)
            } else {
                let tc = (CUT_Z - o.z) / d.z;
                if d.z > 0.0 {
                    // Half-space is [tc, ∞): keep [t0, min(t1, tc)].
                    if tc <= t0 {
                        return None;
                    }
                    let (hi, hi_n) = if tc < t1 {
                        (tc, up)
                    } else {
                        (t1, sphere_n(t1))
                    };
                    (t0, hi, sphere_n(t0), hi_n, tc)
                } else {
                    // Half-space is (−∞, tc]: keep [max(t0, tc), t1].
                    if tc >= t1 {
                        return None;
                    }
                    let (lo, lo_n) = if tc > t0 {
                        (tc, up)
                    } else {
                        (t0, sphere_n(t0))
                    };
                    (lo, t1, lo_n, sphere_n(t1), tc)
                }
            };
            let (t, n) = [(lo, lo_n), (hi, hi_n)]
                .into_iter()
                .find(|&(t, _)| t > T_MIN)?;
            let rim = [t0, t1].iter().any(|ts| (ts - tc).abs() < RIM);
            Some((t, n, rim))
        }
    }
}

/// Radiance along `o + t d` (unit `d`) at `level`; `ok` is cleared on an ill-conditioned event.
fn li(glass: Glass, o: V3, d: V3, level: u32, ok: &mut bool) -> f64 {
    if level > MAX_DEPTH {
        return 0.0;
    }
    let gh = glass_hit(glass, o, d);
    let ts = gh.map(|h| h.0);
    let tw = (d.z < 0.0)
        .then(|| (WALL_Z - o.z) / d.z)
        .filter(|t| *t > 1e-7);
    match (ts, tw) {
        (Some(t), _) if tw.is_none_or(|w| t < w) => {
            let p = o + d * t;
            let (_, n, rim) = gh.expect("the glass was hit");
            if rim {
                *ok = false;
            }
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
                    li(glass, p, dir, level + 1, ok)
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

fn trace(ctx: &Ctx, glass: Glass) -> Case {
    let size = ctx.pick(64u32, 160);
    let view = 2.4;
    let (shapes, object) = glass_json(glass);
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
        "shapes": shapes,
        "objects": [
            object,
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
            want.push(li(
                glass,
                V3::new(u, v, 5.0),
                V3::new(0.0, 0.0, -1.0),
                0,
                &mut ok,
            ));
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
            title: format!("glass {glass:?}: render vs f64 trace"),
            width: size,
            height: size,
            render: got,
            oracle: want,
        })
}
