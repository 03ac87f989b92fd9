//! Instanced spheres hit where the analytic ellipsoid of FCG 13.2 is hit: the same t (rays are
//! transformed without renormalising) and the same normal (by the inverse transpose), for
//! non-uniform scale, rotation, shear and nested instances.

use glam::Vec3A;
use snell_core::math::{Interval, Ray};
use snell_core::sampling::SampleRng;
use snell_core::scene::{Scene, parse_and_validate};
use snell_oracle::instancing::{Ellipsoid, Quadric};

/// Agreement expected at normal incidence, in relative t and in radians: f32 rays and points
/// (ε ≈ 6e-8) carried through an instance transform, with two decades of margin.
const CONDITIONED_TOLERANCE: f64 = 1e-5;

fn scene_with(instance: &str) -> Scene {
    let json = format!(
        r#"{{"camera": {{"eye": [0, 0, 10], "look_at": [0, 0, 0]}},
        "materials": {{"m": {{"type": "diffuse", "albedo": [1, 1, 1]}}}},
        "shapes": {{"unit": {{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}},
                    "inner": {{"type": "instance", "of": "unit", "transform": [{{"scale": [1, 3, 1]}}]}}}},
        "objects": [{instance}]}}"#
    );
    Scene::build(
        &parse_and_validate(&json).unwrap(),
        std::path::Path::new("."),
    )
    .unwrap()
}

/// Compare hit/miss, t and normal over random rays aimed near the ellipsoid.
fn check(scene: &Scene, oracle: &Ellipsoid, what: &str) {
    let c = Vec3A::from(oracle.center.map(|x| x as f32));
    let mut rng = SampleRng::new(11, 0, 0);
    let (mut hits, mut compared) = (0, 0);
    let mut worst = 0.0f64;
    for _ in 0..4000 {
        let u = |r: &mut SampleRng| r.next_f32() * 2.0 - 1.0;
        let o = c + Vec3A::new(u(&mut rng), u(&mut rng), u(&mut rng)).normalize() * 8.0;
        let target = c + Vec3A::new(u(&mut rng), u(&mut rng), u(&mut rng)) * 1.5;
        // Non-unit directions of assorted lengths: t must not depend on normalisation.
        let dir = (target - o) * (0.1 + 3.0 * rng.next_f32());
        let ray = Ray::new(o, dir);
        let a = o.as_dvec3().to_array();
        let b = dir.as_dvec3().to_array();
        let want = oracle.hit(a, b, 0.0, f64::INFINITY);
        let got = scene.accel.intersect(&ray, Interval::forward());
        match (got, want) {
            (Some(h), Some(w)) => {
                compared += 1;
                let n = glam::DVec3::from(w.normal);
                // Near-tangent hits are ill-conditioned: rounding the ray to f32 (relative
                // 6e-8 of |o| ≈ 8) moves the hit point by about that error over cosθ.
                let cos = dir.as_dvec3().normalize().dot(n).abs().max(1e-3);
                let tol = CONDITIONED_TOLERANCE / cos;
                let rel = (h.t as f64 - w.t).abs() / w.t;
                assert!(rel < tol, "{what}: t = {} vs {} (cos {cos})", h.t, w.t);
                let (sp, _) = scene.accel.surface(&ray, &h);
                // |n − n'| ≈ the angle for small angles (acos near 1 would lose it all).
                let angle = (sp.n.as_dvec3().normalize() - n).length();
                worst = worst.max(angle * cos);
                assert!(angle < tol, "{what}: normal off by {angle} rad (cos {cos})");
                hits += 1;
            }
            (None, None) => {}
            (g, w) => {
                // Only tangent rays may disagree: the oracle's discriminant must then be tiny.
                let w_t = w.map(|w| w.t);
                panic!(
                    "{what}: hit/miss disagree (snell {:?}, oracle {w_t:?})",
                    g.map(|h| h.t)
                );
            }
        }
    }
    assert!(
        hits > 1000 && compared > 1000,
        "{what}: too few hits ({hits})"
    );
    eprintln!("{what}: worst normal error × cosθ = {worst:e}");
}

#[test]
fn scaled_rotated_translated_sphere_is_the_analytic_ellipsoid() {
    let s = scene_with(
        r#"{"type": "instance", "of": "unit", "transform": [{"scale": [2, 1, 1]},
            {"rotate": {"axis": [0, 0, 1], "degrees": 45}}, {"translate": [1, 0, 0]}]}"#,
    );
    let e = Quadric::ellipsoid(
        [2.0, 1.0, 1.0],
        Some(([0.0, 0.0, 1.0], 45.0)),
        [1.0, 0.0, 0.0],
    )
    .unwrap();
    check(&s, &e, "scale-rotate-translate");
}

#[test]
fn sheared_sphere_is_the_analytic_ellipsoid() {
    let s = scene_with(
        r#"{"type": "instance", "of": "unit", "transform": [{"matrix":
            [[1.5, 0.8, 0.0, 0.5], [0.0, 0.7, 0.3, -0.2], [0.2, 0.0, 1.1, 0.1], [0, 0, 0, 1]]}]}"#,
    );
    let m = [[1.5, 0.8, 0.0], [0.0, 0.7, 0.3], [0.2, 0.0, 1.1]];
    let e = Quadric::ellipsoid_from_linear(m, [0.5, -0.2, 0.1]).unwrap();
    check(&s, &e, "shear");
}

#[test]
fn instance_of_an_instance_composes_both_transforms() {
    let s = scene_with(
        r#"{"type": "instance", "of": "inner", "transform": [{"rotate": {"axis": [1, 0, 0], "degrees": 90}},
            {"translate": [0, 1, -1]}]}"#,
    );
    // inner: diag(1, 3, 1); then rotation about x by 90°: y → z. Semi-axes (1, 1, 3) along x, y, z.
    let e = Quadric::ellipsoid([1.0, 1.0, 3.0], None, [0.0, 1.0, -1.0]).unwrap();
    check(&s, &e, "nested");
}
