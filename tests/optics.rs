//! Refraction, Fresnel, total internal reflection, Beer's law and CSG/instancing geometry as the
//! integrator computes them, against exact values from the oracle crate.

use glam::Vec3A;
use snell_core::integrator::{Integrator, SampleCtx};
use snell_core::math::{Interval, Ray};
use snell_core::sampling::PixelSampler;
use snell_core::scene::format::SamplerKind;
use snell_core::scene::{Scene, parse_and_validate};
use snell_oracle::{beer, fresnel};

fn scene(json: &str) -> Scene {
    let desc = parse_and_validate(json).unwrap();
    Scene::build(&desc, std::path::Path::new(".")).unwrap()
}

fn radiance(scene: &Scene, ray: Ray) -> f32 {
    let sampler = PixelSampler {
        kind: SamplerKind::Regular,
        spp: 1,
        batch: 1,
        seed: 0,
        pixel: 0,
    };
    let mut ctx = SampleCtx::new(&sampler, 0);
    Integrator::new(scene).li(&ray, 0, &mut ctx).x
}

/// A glass slab `|z| ≤ d/2`, wide in x and y, in a uniform background of radiance 1.
fn slab(d: f64, a: f64, max_depth: u32, fresnel: &str) -> Scene {
    scene(&format!(
        r#"{{"render": {{"width": 1, "height": 1, "spp": 1, "max_depth": {max_depth}}},
        "camera": {{"eye": [0, 0, 5], "look_at": [0, 0, 0]}},
        "background": [1, 1, 1],
        "materials": {{"glass": {{"type": "dielectric", "ior": 1.5, "attenuation": [{a}, {a}, {a}], "fresnel": "{fresnel}"}}}},
        "objects": [{{"type": "box", "min": [-100, -100, {lo}], "max": [100, 100, {hi}], "material": "glass"}}]}}"#,
        lo = -d / 2.0,
        hi = d / 2.0
    ))
}

#[test]
fn slab_at_normal_incidence_matches_the_exact_depth_limited_value() {
    let (d, a) = (0.5, 0.6);
    let r0 = fresnel::r0(1.5);
    for fresnel in ["schlick", "exact"] {
        for depth in 0..=9 {
            let s = slab(d, a, depth, fresnel);
            let got = radiance(
                &s,
                Ray::new(Vec3A::new(0.1, 0.2, 5.0), Vec3A::new(0.0, 0.0, -1.0)),
            );
            let want = beer::slab_radiance(r0, a, d, 1.0, 1.0, depth);
            assert!(
                (got as f64 - want).abs() < 2e-6,
                "{fresnel} depth {depth}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn each_face_at_normal_incidence_loses_exactly_r0() {
    // max_depth 2: the front-face reflection (level 1, sees background) and the straight-through
    // path (level 2) only: R0·1 + (1 − R0)²·a^d.
    let s = slab(1.0, 1.0, 2, "schlick");
    let got = radiance(
        &s,
        Ray::new(Vec3A::new(0.0, 0.0, 5.0), Vec3A::new(0.0, 0.0, -2.0)),
    );
    let r0 = 0.04f64;
    assert!((got as f64 - (r0 + (1.0 - r0) * (1.0 - r0))).abs() < 1e-6);
}

/// A ray inside the slab reaching its top face `z = d/2` at angle θ from the normal, with
/// max_depth 1: the refracted ray escapes to the background (1); the reflected one is cut off.
fn inside_ray_at(theta: f64) -> (Scene, Ray) {
    let s = slab(2.0, 1.0, 1, "exact");
    let dir = Vec3A::new(theta.sin() as f32, 0.0, theta.cos() as f32);
    (s, Ray::new(Vec3A::new(0.0, 0.0, 0.0), dir))
}

#[test]
fn total_internal_reflection_starts_exactly_at_the_critical_angle() {
    let crit = fresnel::critical_angle(1.5, 1.0).unwrap();
    for delta in [1e-3, 1e-5] {
        let (s, below) = inside_ray_at(crit - delta);
        let (_, above) = inside_ray_at(crit + delta);
        let lb = radiance(&s, below) as f64;
        let la = radiance(&s, above) as f64;
        let want = 1.0 - fresnel::fresnel_dielectric((crit - delta).cos(), 1.5, false);
        assert!(
            lb > 0.0 && (lb - want).abs() < 5e-3,
            "just below: {lb} vs {want}"
        );
        assert_eq!(la, 0.0, "just above the critical angle light escaped");
    }
}

#[test]
fn beer_attenuation_over_a_known_path_length_is_a_to_the_s() {
    let a = 0.7;
    let s = slab(3.0, a, 1, "schlick");
    for start in [-1.0f32, 0.0, 1.2] {
        let path = 1.5 - start as f64;
        let ray = Ray::new(Vec3A::new(0.0, 0.0, start), Vec3A::new(0.0, 0.0, 3.0));
        let got = radiance(&s, ray) as f64;
        let want = beer::beer_scalar(a, path) * (1.0 - 0.04);
        assert!((got - want).abs() < 1e-6, "start {start}: {got} vs {want}");
    }
}

fn csg_scene() -> Scene {
    scene(
        r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"a": {"type": "diffuse", "albedo": [1, 0, 0]}, "b": {"type": "diffuse", "albedo": [0, 1, 0]}},
        "objects": [{"type": "csg", "op": "difference",
            "left": {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "a"},
            "right": {"type": "sphere", "center": [0, 0, 1], "radius": 0.5, "material": "b"}}]}"#,
    )
}

#[test]
fn csg_difference_hits_the_carved_surface_with_its_normal_flipped() {
    let s = csg_scene();
    // Down the axis into the carved hole: hits the sphere's far side at z = 0.5.
    let ray = Ray::new(Vec3A::new(0.0, 0.0, 5.0), Vec3A::new(0.0, 0.0, -1.0));
    let h = s.accel.intersect(&ray, Interval::forward()).unwrap();
    assert!((h.t - 4.5).abs() < 1e-5);
    let (sp, m) = s.accel.surface(&ray, &h);
    assert_eq!(s.material_names[m as usize], "b");
    assert!(
        (sp.n - Vec3A::Z).length() < 1e-5,
        "normal {:?} should face out of the solid (+z)",
        sp.n
    );
    // Off the hole: the box face at z = 1, material a.
    let ray = Ray::new(Vec3A::new(0.8, 0.8, 5.0), Vec3A::new(0.0, 0.0, -1.0));
    let h = s.accel.intersect(&ray, Interval::forward()).unwrap();
    assert!((h.t - 4.0).abs() < 1e-5);
    assert_eq!(s.material_names[s.accel.surface(&ray, &h).1 as usize], "a");
}

#[test]
fn rays_starting_inside_a_csg_solid_find_its_boundary() {
    let s = csg_scene();
    // Inside the solid part (below the hole), going up: exits into the hole at z = 0.5.
    let ray = Ray::new(Vec3A::new(0.0, 0.0, -0.5), Vec3A::new(0.0, 0.0, 1.0));
    let h = s.accel.intersect(&ray, Interval::forward()).unwrap();
    assert!((h.t - 1.0).abs() < 1e-5, "t = {}", h.t);
    let (sp, _) = s.accel.surface(&ray, &h);
    assert!(sp.n.z > 0.99, "exit normal points out of the solid");
    // Inside the carved hole (outside the solid), going down: enters the solid at z = 0.5.
    let ray = Ray::new(Vec3A::new(0.0, 0.0, 0.9), Vec3A::new(0.0, 0.0, -1.0));
    let h = s.accel.intersect(&ray, Interval::forward()).unwrap();
    assert!((h.t - 0.4).abs() < 1e-5, "t = {}", h.t);
    // A shadow ray from inside the solid toward a point inside it is not blocked.
    let ray = Ray::new(Vec3A::new(-0.5, -0.5, -0.5), Vec3A::new(1.0, 0.0, 0.0));
    assert!(!s.accel.occluded(&ray, Interval::new(0.0, 1.0)));
    assert!(s.accel.occluded(&ray, Interval::new(0.0, 2.0)));
}

#[test]
fn coincident_and_abutting_csg_operands_leave_no_slivers() {
    // Box minus an identical box is empty; box union an abutting box has no internal face.
    let s = scene(
        r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"a": {"type": "diffuse", "albedo": [1, 0, 0]}},
        "objects": [
          {"type": "csg", "op": "difference",
            "left": {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "a"},
            "right": {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "a"}},
          {"type": "csg", "op": "union",
            "left": {"type": "box", "min": [3, -1, -1], "max": [4, 1, 1], "material": "a"},
            "right": {"type": "box", "min": [4, -1, -1], "max": [5, 1, 1], "material": "a"}}]}"#,
    );
    for k in 0..200 {
        let y = -0.99 + k as f32 * 0.0099;
        let through = Ray::new(Vec3A::new(-3.0, y, 0.3), Vec3A::new(1.0, 0.001, 0.0));
        let h = s.accel.intersect(&through, Interval::forward()).unwrap();
        // First hit is the union's outer face at x = 3 (the difference is empty).
        assert!(
            (through.at(h.t).x - 3.0).abs() < 1e-4,
            "hit at x = {}",
            through.at(h.t).x
        );
        let inside = Ray::new(Vec3A::new(3.5, y, 0.3), Vec3A::new(1.0, 0.0, 0.0));
        let h = s.accel.intersect(&inside, Interval::forward()).unwrap();
        assert!(
            (inside.at(h.t).x - 5.0).abs() < 1e-4,
            "internal face at x = {}",
            inside.at(h.t).x
        );
    }
}
