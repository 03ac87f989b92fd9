//! Instancing (FCG 13.2): a unit sphere drawn through a transformed instance is an ellipsoid.
//! Silhouette: orthographically, an axis-scaled instance is an ellipse whose pixel coverage is
//! exact (`snell_oracle::antialias` after scaling the pixel). Hits and normals: rays with
//! non-unit directions against a scaled, rotated, translated instance must give the analytic
//! ellipsoid's t and normal (`snell_oracle::instancing`).

use super::antialiasing::pooled_replicates;
use crate::validate::case::Case;
use crate::validate::scenes::{Posed, build, silhouette_scene};
use crate::validate::suite::{CaseDef, Ctx, Kind};
use glam::Vec3A;
use serde_json::json;
use snell_core::math::{Interval, Ray};
use snell_core::sampling::SampleRng;
use snell_oracle::antialias::{Rect, rect_disk_area};
use snell_oracle::instancing::Ellipsoid;

const SIZE: u32 = 96;
const VIEW: f64 = 2.0;
/// Relative error allowed in t and in `1 − n·n_oracle`: f32 transforms of the ray (M⁻¹, a few
/// ulps per entry) and of the normal ((M⁻¹)ᵀ), times the conditioning of the scale (≤ 3 here).
pub const TOL_HIT: f64 = 2e-5;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("instancing.ellipse.silhouette", Kind::Null, |c| {
            silhouette(c, 0.0)
        }),
        CaseDef::new(
            "instancing.ellipsoid.hits_normals",
            Kind::Deterministic,
            hits,
        ),
    ]
}

/// Pooled z over the silhouette's partly covered pixels. `perturb` scales the oracle.
pub fn silhouette(ctx: &Ctx, perturb: f64) -> Case {
    pooled_replicates(&silhouette_pose(ctx), perturb, ctx.alpha, "silhouette")
}

/// The silhouette case's scenes (one per replicate) and exact image.
pub(crate) fn silhouette_pose(ctx: &Ctx) -> Posed {
    let spp = ctx.pick(64, 256);
    let reps = ctx.pick(3u64, 12);
    let px = VIEW / SIZE as f64;
    let (ax, ay) = (40.3, 17.7); // semi-axes in pixels
    let (cx, cy) = (47.6, 49.1); // centre in raster coordinates
    let world = [
        (cx - SIZE as f64 / 2.0) * px,
        (SIZE as f64 / 2.0 - cy) * px,
        0.0,
    ];
    let want: Vec<f64> = (0..SIZE * SIZE)
        .map(|k| {
            let (i, j) = ((k % SIZE) as f64, (k / SIZE) as f64);
            let r = Rect::new(
                (i - cx) / ax,
                (j - cy) / ay,
                (i + 1.0 - cx) / ax,
                (j + 1.0 - cy) / ay,
            );
            1.0 - rect_disk_area(r, [0.0, 0.0], 1.0) * ax * ay
        })
        .collect();
    let scenes = (0..reps)
        .map(|rep| {
            let mut scene = silhouette_scene(
                ctx,
                rep,
                SIZE,
                spp,
                "jittered",
                json!({"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "height": VIEW}),
                json!([{"type": "instance", "of": "unit", "transform": [
                    {"scale": [ax * px, ay * px, 0.5]}, {"translate": world}]}]),
            );
            scene["shapes"] = json!({"unit": {"type": "sphere", "center": [0, 0, 0], "radius": 1,
                                              "material": "black"}});
            scene
        })
        .collect();
    Posed {
        spp,
        size: SIZE,
        want,
        lit: None,
        tested: None,
        scenes,
        title: "instanced ellipsoid silhouette".to_string(),
    }
}

/// Random rays (random direction lengths) at a scaled, rotated, translated instance: the
/// worst relative error in t and in the normal against the analytic ellipsoid.
fn hits(ctx: &Ctx) -> Case {
    let (s, axis, deg, c) = ([1.7, 0.6, 0.9], [0.3, 1.0, 0.2], 35.0, [0.2, -0.1, 0.4]);
    let scene = build(json!({
        "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "shapes": {"unit": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}},
        "objects": [{"type": "instance", "of": "unit", "transform": [
            {"scale": s}, {"rotate": {"axis": axis, "degrees": deg}}, {"translate": c}]}]
    }));
    let e = Ellipsoid::ellipsoid(s, Some((axis, deg)), c).expect("regular ellipsoid");
    let n_rays = ctx.pick(20000u64, 200000);
    let mut rng = SampleRng::new(ctx.seed, 0, 0);
    let (mut worst, mut hits, mut mismatches) = (0.0f64, 0u64, 0u64);
    for _ in 0..n_rays {
        let mut u = || rng.next_f32() * 2.0 - 1.0;
        let o = Vec3A::new(u(), u(), u()).normalize() * 6.0;
        let target = Vec3A::new(u(), u(), u()) * 1.2;
        let len = 0.05 + 4.0 * (u() * 0.5 + 0.5);
        let ray = Ray::new(o, (target - o).normalize() * len);
        let a = o.as_dvec3().to_array();
        let b = ray.dir.as_dvec3().to_array();
        let want = e.hit(a, b, 0.0, f64::INFINITY);
        let got = scene.accel.intersect(&ray, Interval::forward());
        match (want, got) {
            (Some(w), Some(g)) => {
                hits += 1;
                // Skip grazing hits, where t is ill-conditioned (|d·n| small).
                let bl = ray.dir.length() as f64;
                let cos = (w.normal[0] * b[0] + w.normal[1] * b[1] + w.normal[2] * b[2]) / bl;
                if cos.abs() < 0.05 {
                    continue;
                }
                let (sp, _) = scene.accel.surface(&ray, &g);
                let dt = (g.t as f64 - w.t).abs() / w.t;
                let n = sp.n.as_dvec3();
                let dn = 1.0 - (n.x * w.normal[0] + n.y * w.normal[1] + n.z * w.normal[2]);
                worst = worst.max(dt).max(dn.abs());
            }
            (None, None) => {}
            // A hit/miss disagreement is only allowed for grazing rays (tangent within f32).
            (Some(w), None) => {
                let bl = ray.dir.length() as f64;
                let cos = (w.normal[0] * b[0] + w.normal[1] * b[1] + w.normal[2] * b[2]) / bl;
                mismatches += u64::from(cos.abs() > 1e-3);
            }
            // A hit where the f64 ellipsoid has none: allowed only if the hit point lies on
            // the surface to f32 precision (a grazing ray the f64 test rounds the other way).
            (None, Some(g)) => {
                let t = g.t as f64;
                let p = [a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2]];
                mismatches += u64::from(e.value(p).abs() > 1e-4);
            }
        }
    }
    let err = if mismatches > 0 { f64::INFINITY } else { worst };
    Case::tolerance(0.0, worst, err, TOL_HIT)
        .samples(n_rays)
        .note(format!(
            "{hits} hits of {n_rays} rays; {mismatches} hit/miss disagreements"
        ))
}
