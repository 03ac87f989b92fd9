//! CSG (FCG 13.3): random rays (non-unit directions) through union, intersection and
//! difference of a box and a sphere must report the first boundary of the oracle's interval-set
//! classification (`snell_oracle::csg`), computed from f64 operand intervals — and whether the
//! ray enters or leaves the solid there (the normal's side).
//!
//! `lens_bite.mask_image` (module `mask`) poses the silhouettes of a sphere–sphere intersection
//! and a sphere–box difference as an image with exact per-pixel covered areas; `snell
//! conformance` exports it (snell format only: Mitsuba 3 has no CSG).

mod mask;

pub(crate) use mask::mask_pose;

use crate::validate::case::Case;
use crate::validate::scenes::build;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use glam::Vec3A;
use serde_json::json;
use snell_core::math::{Interval, Ray};
use snell_core::sampling::SampleRng;
use snell_oracle::csg::{IntervalSet, Op};

const BOX: ([f64; 3], [f64; 3]) = ([-1.0, -0.7, -0.9], [0.8, 1.0, 1.1]);
const SPHERE: ([f64; 3], f64) = ([0.5, 0.6, 0.3], 0.9);
/// Relative t error allowed (f64 sphere and box routines rounded to f32).
pub const TOL_T: f64 = 1e-5;
/// Rays whose operand boundaries lie within this relative distance of each other are
/// ambiguous at f32 precision and skipped.
const AMBIGUOUS: f64 = 1e-4;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("csg.box_sphere.random_rays", Kind::Deterministic, rays),
        CaseDef::new("csg.lens_bite.mask_image", Kind::Null, |c| {
            mask::mask_image(c, 0.0)
        }),
    ]
}

fn box_interval(o: [f64; 3], d: [f64; 3]) -> Vec<(f64, f64)> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        let (a, b) = ((BOX.0[k] - o[k]) / d[k], (BOX.1[k] - o[k]) / d[k]);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    if t0 < t1 { vec![(t0, t1)] } else { vec![] }
}

fn sphere_interval(o: [f64; 3], d: [f64; 3]) -> Vec<(f64, f64)> {
    let oc: Vec<f64> = (0..3).map(|k| o[k] - SPHERE.0[k]).collect();
    let a: f64 = d.iter().map(|x| x * x).sum();
    let b: f64 = (0..3).map(|k| oc[k] * d[k]).sum();
    let c: f64 = oc.iter().map(|x| x * x).sum::<f64>() - SPHERE.1 * SPHERE.1;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return vec![];
    }
    let q = -(b + b.signum() * disc.sqrt());
    let (r0, r1) = (q / a, c / q);
    vec![(r0.min(r1), r0.max(r1))]
}

fn rays(ctx: &Ctx) -> Case {
    let n_rays = ctx.pick(20000u64, 200000);
    let (mut worst, mut checked, mut wrong) = (0.0f64, 0u64, 0u64);
    for (op, name) in [
        (Op::Union, "union"),
        (Op::Intersection, "intersection"),
        (Op::Difference, "difference"),
    ] {
        let scene = build(json!({
            "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
            "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
            "objects": [{"type": "csg", "op": name,
                "left": {"type": "box", "min": BOX.0, "max": BOX.1, "material": "m"},
                "right": {"type": "sphere", "center": SPHERE.0, "radius": SPHERE.1,
                          "material": "m"}}]
        }));
        let mut rng = SampleRng::new(ctx.seed, 0, op as u32);
        for _ in 0..n_rays {
            let mut u = || rng.next_f32() * 2.0 - 1.0;
            let o = Vec3A::new(u(), u(), u()) * 3.0;
            let target = Vec3A::new(u(), u(), u()) * 1.2;
            let ray = Ray::new(o, (target - o) * (0.2 + (u() + 1.0)));
            let (a, d) = (o.as_dvec3().to_array(), ray.dir.as_dvec3().to_array());
            let l = IntervalSet::new(&box_interval(a, d)).expect("valid");
            let r = IntervalSet::new(&sphere_interval(a, d)).expect("valid");
            // Skip rays with nearly coincident operand boundaries (ambiguous in f32).
            let mut ends: Vec<f64> = l
                .intervals()
                .iter()
                .chain(r.intervals())
                .flat_map(|&(x, y)| [x, y])
                .collect();
            ends.sort_by(f64::total_cmp);
            let scale = ends.iter().fold(1.0f64, |m, t| m.max(t.abs()));
            if ends.windows(2).any(|w| w[1] - w[0] < AMBIGUOUS * scale)
                || ends.iter().any(|t| t.abs() < AMBIGUOUS * scale)
            {
                continue;
            }
            checked += 1;
            let want = l.apply(op, &r).first_boundary_after(0.0);
            let got = scene.accel.intersect(&ray, Interval::forward());
            match (want, got) {
                (None, None) => {}
                (Some((t, entering)), Some(h)) => {
                    worst = worst.max((h.t as f64 - t).abs() / t);
                    let (sp, _) = scene.accel.surface(&ray, &h);
                    let enters = sp.n.dot(ray.dir) < 0.0;
                    wrong += u64::from(enters != entering);
                }
                _ => wrong += 1,
            }
        }
    }
    let err = if wrong > 0 { f64::INFINITY } else { worst };
    Case::tolerance(0.0, worst, err, TOL_T)
        .samples(checked)
        .note(format!(
            "{checked} unambiguous rays × 3 ops; {wrong} misclassified"
        ))
}
