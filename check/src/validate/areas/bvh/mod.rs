//! The accelerator (obvhs CWBVH): nearest hits and any-hit answers on random rays must equal a
//! brute-force loop over every primitive with the same leaf intersection routines. This is an
//! exact comparison (same f32 routines, so the same t), hence a tolerance of zero mismatches.
//!
//! The brute force skips a primitive only when the ray's half-line passes wider than a padded
//! bounding sphere of it, a sphere computed here from the soup's own construction data (not
//! from the tracer's bounds, which the BVH uses and a bound bug would then share). That keeps
//! the loop over every primitive honest and makes it about as cheap as the BVH per candidate.

use crate::validate::case::Case;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use glam::Vec3A;
use rayon::prelude::*;
use snell_core::accel::Accel;
use snell_core::geometry::{AaBox, Parallelogram, Sphere, Triangle, WatertightRay};
use snell_core::math::{Interval, Ray};
use snell_core::primitive::{Prim, Shape};
use snell_core::sampling::SampleRng;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![CaseDef::new(
        "bvh.brute_force.random_rays",
        Kind::Deterministic,
        brute_force,
    )]
}

fn point(rng: &mut SampleRng, scale: f32) -> Vec3A {
    Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 * scale - scale
}

/// A primitive's bounding sphere `(centre, radius)`, from the points that span it.
type Bound = ([f64; 3], f64);

fn bound_of(points: &[Vec3A], centre: Vec3A) -> Bound {
    let r = points
        .iter()
        .map(|p| (*p - centre).as_dvec3().length())
        .fold(0.0f64, f64::max);
    (centre.as_dvec3().to_array(), r)
}

/// A random soup of triangles, spheres, boxes and parallelograms in `[−10, 10]³`, each with its
/// bounding sphere.
fn soup(seed: u64, n: usize) -> (Vec<Prim>, Vec<Bound>) {
    let mut rng = SampleRng::new(seed, 0, 0);
    (0..n)
        .map(|k| {
            let c = point(&mut rng, 10.0);
            let d = |rng: &mut SampleRng| point(rng, 1.0);
            let (shape, bound) = match k % 8 {
                0 => {
                    let r = 0.2 + rng.next_f32() as f64;
                    (
                        Shape::Sphere(Sphere::new(c.as_dvec3(), r)),
                        (c.as_dvec3().to_array(), r),
                    )
                }
                1 => {
                    let e = d(&mut rng).abs() + Vec3A::splat(0.05);
                    (
                        Shape::Box(AaBox::new((c - e).as_dvec3(), (c + e).as_dvec3())),
                        bound_of(&[c - e, c + e], c),
                    )
                }
                2 => {
                    let (a, b) = (d(&mut rng), d(&mut rng));
                    (
                        Shape::Parallelogram(Parallelogram::new(
                            c.as_dvec3(),
                            a.as_dvec3(),
                            b.as_dvec3(),
                        )),
                        bound_of(&[c, c + a, c + b, c + a + b], c + 0.5 * (a + b)),
                    )
                }
                _ => {
                    let (p1, p2) = (c + d(&mut rng), c + d(&mut rng));
                    (
                        Shape::Triangle(Triangle::new(c, p1, p2)),
                        bound_of(&[c, p1, p2], (c + p1 + p2) / 3.0),
                    )
                }
            };
            let prim = Prim {
                shape,
                material: 0,
                object: k as u32,
                index: 0,
            };
            (prim, bound)
        })
        .unzip()
}

/// Relative padding of the bounding spheres: f32 leaf routines may report hits a few ulps
/// outside the exact surface; this is thousands of times more.
const BOUND_PAD: f64 = 1e-3;

/// Whether the half-line `o + t d`, `t ≥ 0`, comes within the padded bounding sphere.
fn may_hit(o: [f64; 3], d: [f64; 3], dd: f64, (c, r): &Bound) -> bool {
    let oc = [c[0] - o[0], c[1] - o[1], c[2] - o[2]];
    let t = ((oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2]) / dd).max(0.0);
    let q = [oc[0] - t * d[0], oc[1] - t * d[1], oc[2] - t * d[2]];
    let rp = r * (1.0 + BOUND_PAD) + BOUND_PAD;
    q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= rp * rp
}

/// Nearest t and the index of the primitive hit, by trying every primitive whose bounding
/// sphere the ray passes through.
fn brute_nearest(prims: &[Prim], bounds: &[Bound], ray: &Ray) -> Option<(f32, usize)> {
    let wr = WatertightRay::new(ray);
    let o = ray.origin.as_dvec3().to_array();
    let d = ray.dir.as_dvec3().to_array();
    let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let mut best: Option<(f32, usize)> = None;
    for (k, (p, b)) in prims.iter().zip(bounds).enumerate() {
        if !may_hit(o, d, dd, b) {
            continue;
        }
        let range = Interval::new(0.0, best.map_or(f32::INFINITY, |b| b.0));
        if let Some(h) = p.shape.intersect_leaf(ray, &wr, range) {
            best = Some((h.t, k));
        }
    }
    best
}

fn kind(s: &Shape) -> &'static str {
    match s {
        Shape::Sphere(_) => "sphere",
        Shape::Box(_) => "box",
        Shape::Parallelogram(_) => "parallelogram",
        Shape::Triangle(_) => "triangle",
        _ => "other",
    }
}

/// Per ray: nearest mismatch, any-hit mismatch, brute-force (t, prim), BVH t.
type RayCheck = (bool, bool, Option<(f32, usize)>, Option<f32>);

/// Mismatches between the BVH and brute force, in nearest t and in any-hit within t ≤ 15.
fn brute_force(ctx: &Ctx) -> Case {
    let n_prims = ctx.pick(3000, 20000);
    let n_rays = ctx.pick(20000u64, 20000);
    let (prims, bounds) = soup(ctx.seed, n_prims);
    let accel = Accel::build(prims.clone());
    // Per ray: (nearest mismatch, any-hit mismatch, brute-force t, BVH t).
    let results: Vec<RayCheck> = (0..n_rays)
        .into_par_iter()
        .map(|k| {
            let mut rng = SampleRng::new(ctx.seed, k + 1, 1);
            let o = point(&mut rng, 14.0);
            let target = point(&mut rng, 8.0);
            let ray = Ray::new(o, (target - o) * (0.1 + 3.0 * rng.next_f32()));
            let want = brute_nearest(&prims, &bounds, &ray);
            let got = accel.intersect(&ray, Interval::forward()).map(|h| h.t);
            let limit = 15.0 / ray.dir.length();
            let any_want = want.is_some_and(|t| t.0 < limit);
            let any_got = accel.occluded(&ray, Interval::new(0.0, limit));
            (want.map(|w| w.0) != got, any_want != any_got, want, got)
        })
        .collect();
    let nearest = results.iter().filter(|r| r.0).count();
    let any = results.iter().filter(|r| r.1).count();
    let mismatches = (nearest + any) as u64;
    let example = results
        .iter()
        .find(|r| r.0 || r.1)
        .map_or(String::new(), |r| {
            let (t, k) = r.2.map_or((f32::NAN, 0), |w| w);
            let what = r.2.map_or("nothing", |_| kind(&prims[k].shape));
            format!("; first: brute t={t:e} ({what}) vs BVH {:?}", r.3)
        });
    Case::tolerance(0.0, mismatches as f64, mismatches as f64, 0.0)
        .samples(2 * n_rays)
        .note(format!(
            "{n_prims} prims, {n_rays} rays: {nearest} nearest-t and {any} any-hit mismatches{example}"
        ))
}
