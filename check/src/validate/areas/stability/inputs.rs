//! Stability under awkward inputs (area `stability`): CSG of coincident and abutting solids,
//! and degenerate geometry — zero-area triangles (collinear, repeated vertices) and degenerate
//! BVH inputs (all primitives identical, one primitive, huge next to tiny).

use super::stress::Gen;
use crate::validate::case::Case;
use crate::validate::scenes::{build, render_all};
use crate::validate::suite::{CaseDef, Kind};
use glam::Vec3A;
use serde_json::{Value, json};
use snell_core::math::{Interval, Ray};
use snell_core::scene::Scene;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("stability.csg.coincident", Kind::Deterministic, |c| {
            csg_coincident(c.seed)
        }),
        CaseDef::new("stability.degenerate", Kind::Deterministic, |c| {
            degenerate(c.seed)
        }),
    ]
}

fn csg_scene(objects: Value) -> Scene {
    build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular"},
        "camera": {"eye": [0, 5, 0.1], "look_at": [0, 0, 0]},
        "materials": {"a": {"type": "diffuse", "albedo": [0.2, 0.2, 0.2]},
                      "b": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
        "shapes": {"cube": {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "b"}},
        "objects": objects
    }))
}

/// Two CSG configurations whose operands share faces but compute them with different
/// arithmetic (a box and an instance of a box), so their t values differ by rounding:
///
/// 1. Difference `A − B`, `A = [−1, 1]³`, `B` the instance spanning `[−0.7, 0.7] × [0, 1] ×
///    [−0.7, 0.7]` (its top face coincides with A's). Rays straight down inside B's footprint
///    must hit the cut floor `y = 0`, with material b and an outward normal `+y` (the flipped
///    normal of B); a sliver of A surviving at `y = 1` would show as speckle.
/// 2. Union of abutting boxes `[−1, 0] × [−1, 1]²` and the instance `[0, 1] × [−1, 1]²`: rays
///    starting inside the left box and crossing `x = 0` must leave where they leave the whole
///    cube `[−1, 1]³` (no crack at the shared face).
///
/// Passes with zero wrong hits.
fn csg_coincident(seed: u64) -> Case {
    let diff = csg_scene(json!([{"type": "csg", "op": "difference",
        "left": {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "a"},
        "right": {"type": "instance", "of": "cube",
                  "transform": [{"scale": [0.7, 0.5, 0.7]}, {"translate": [0, 0.5, 0]}]}}]));
    let union = csg_scene(json!([{"type": "csg", "op": "union",
        "left": {"type": "box", "min": [-1, -1, -1], "max": [0, 1, 1], "material": "a"},
        "right": {"type": "instance", "of": "cube",
                  "transform": [{"scale": [0.5, 1, 1]}, {"translate": [0.5, 0, 0]}]}}]));
    let mut g = Gen::new(seed);
    let (mut bad, mut n) = (0u64, 0u64);
    let mut first_bad = String::new();
    let b_material = diff
        .material_names
        .iter()
        .position(|m| m == "b")
        .unwrap_or(usize::MAX);
    for _ in 0..4000 {
        // 1: straight down onto the cut floor (non-unit direction).
        let (x, z) = (g.range(-0.69, 0.69), g.range(-0.69, 0.69));
        let ray = Ray::new(
            Vec3A::new(x as f32, 3.0, z as f32),
            Vec3A::new(0.0, -0.5, 0.0),
        );
        n += 1;
        let ok = diff
            .accel
            .intersect(&ray, Interval::forward())
            .is_some_and(|h| {
                let (sp, m) = diff.accel.surface(&ray, &h);
                (ray.at(h.t).y.abs() < 1e-5) && m as usize == b_material && sp.n.y > 0.99
            });
        if !ok {
            bad += 1;
            if first_bad.is_empty() {
                first_bad = format!("difference at ({x:.3}, {z:.3})");
            }
        }
        // 2: from inside the left box, across the shared face, to the far face x = 1.
        let o = Vec3A::new(
            g.range(-0.9, -0.1) as f32,
            g.range(-0.5, 0.5) as f32,
            g.range(-0.5, 0.5) as f32,
        );
        let d = Vec3A::new(1.0, g.range(-0.3, 0.3) as f32, g.range(-0.3, 0.3) as f32) * 2.0;
        let ray = Ray::new(o, d);
        n += 1;
        // Exit of the whole union [−1, 1]³, in f64 from the f32 ray.
        let (od, dd) = (o.as_dvec3(), d.as_dvec3());
        let exit = (0..3)
            .map(|k| (dd[k].signum() - od[k]) / dd[k])
            .fold(f64::INFINITY, f64::min);
        let ok = union
            .accel
            .intersect(&ray, Interval::forward())
            .is_some_and(|h| (h.t as f64 - exit).abs() < 1e-5 * exit);
        if !ok {
            bad += 1;
            if first_bad.is_empty() {
                first_bad = format!("union from {o:?}");
            }
        }
    }
    Case::tolerance(0.0, bad as f64, bad as f64, 0.0)
        .samples(n)
        .note(format!("wrong hits at coincident/shared faces {first_bad}"))
}

fn mesh_scene(positions: Value, indices: Value, extra: Vec<Value>) -> Scene {
    let mut objects = vec![
        json!({"type": "mesh", "positions": positions, "indices": indices,
                                  "material": "m"}),
    ];
    objects.extend(extra);
    build(json!({
        "render": {"width": 24, "height": 24, "spp": 4, "sampler": "jittered", "max_depth": 3},
        "camera": {"eye": [0.3, 0.4, 6], "look_at": [0, 0, 0], "vfov": 50},
        "background": [0.1, 0.1, 0.1],
        "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]},
                      "g": {"type": "dielectric", "ior": 1.5}},
        "lights": [{"type": "point", "position": [1, 4, 5], "intensity": [20, 20, 20]}],
        "objects": objects
    }))
}

/// Degenerate inputs: (a) a mesh of zero-area triangles only (repeated vertices, collinear
/// vertices, all three equal) is never hit; (b) 64 identical triangles, (c) a single
/// triangle, (d) a huge sphere (radius 1e6) beside a tiny one (1e-4) with a glass sphere:
/// nearest hits through the BVH must equal the brute-force minimum over the primitives, and
/// every render of these scenes must be free of NaN/Inf samples.
fn degenerate(seed: u64) -> Case {
    let tri = json!([[-1, -1, 0], [1, -1, 0], [0, 1, 0]]);
    let scenes = [
        (
            "zero-area",
            mesh_scene(
                json!([
                    [-1, -1, 0],
                    [1, 1, 0],
                    [0, 0, 0],
                    [2, 2, 0],
                    [0.5, 0.5, 0.5]
                ]),
                json!([[0, 1, 2], [0, 0, 1], [3, 3, 3], [0, 2, 3], [4, 4, 1]]),
                vec![],
            ),
        ),
        (
            "identical",
            mesh_scene(tri.clone(), json!(vec![[0, 1, 2]; 64]), vec![]),
        ),
        (
            "single",
            mesh_scene(tri.clone(), json!([[0, 1, 2]]), vec![]),
        ),
        (
            "huge+tiny",
            mesh_scene(
                tri,
                json!([[0, 1, 2]]),
                vec![
                    json!({"type": "sphere", "center": [0, -1e6 - 2.0, 0], "radius": 1e6,
                           "material": "m"}),
                    json!({"type": "sphere", "center": [0.2, 0.1, 1], "radius": 1e-4,
                           "material": "m"}),
                    json!({"type": "sphere", "center": [-0.5, 0.0, 2], "radius": 0.4,
                           "material": "g"}),
                ],
            ),
        ),
    ];
    let mut g = Gen::new(seed);
    let (mut bad, mut n, mut non_finite) = (0u64, 0u64, 0u64);
    let mut first_bad = String::new();
    for (name, sc) in &scenes {
        non_finite += render_all(sc).non_finite;
        for _ in 0..2000 {
            let o = Vec3A::new(g.range(-3.0, 3.0) as f32, g.range(-3.0, 3.0) as f32, 5.0);
            let target = Vec3A::new(g.range(-1.5, 1.5) as f32, g.range(-1.5, 1.5) as f32, 0.0);
            let ray = Ray::new(o, target - o);
            n += 1;
            let got = sc.accel.intersect(&ray, Interval::forward()).map(|h| h.t);
            let brute = sc
                .accel
                .prims()
                .iter()
                .filter_map(|p| {
                    let wr = snell_core::geometry::WatertightRay::new(&ray);
                    p.shape
                        .intersect_leaf(&ray, &wr, Interval::forward())
                        .map(|h| h.t)
                })
                .min_by(f32::total_cmp);
            let wrong = got != brute || (*name == "zero-area" && got.is_some());
            if wrong {
                bad += 1;
                if first_bad.is_empty() {
                    first_bad = format!("{name}: BVH {got:?} vs brute force {brute:?}");
                }
            }
        }
    }
    let err = bad as f64 + if non_finite > 0 { f64::INFINITY } else { 0.0 };
    Case::tolerance(0.0, bad as f64, err, 0.0)
        .samples(n)
        .note(format!("{non_finite} non-finite samples {first_bad}"))
}
