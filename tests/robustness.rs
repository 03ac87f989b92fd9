//! Numerical robustness of intersection and ray spawning: rays spawned at a hit never re-hit the
//! surface they leave, at scene scales from 1e-3 to 1e4 and far from the origin; closed meshes
//! do not leak through edges or vertices; grazing rays and rays from inside behave.

use glam::{DVec3, Vec3A};
use snell_core::accel::Accel;
use snell_core::geometry::{AaBox, Parallelogram, Plane, Sphere, Triangle};
use snell_core::math::{Interval, Ray, offset_ray_origin};
use snell_core::primitive::{Prim, Shape};
use snell_core::sampling::SampleRng;
use snell_core::scene::mesh::icosphere;

const SCALES: [f64; 6] = [1e-3, 1e-1, 1.0, 1e2, 1e3, 1e4];
/// Rays per shape per scale: enough that a one-in-a-thousand self-hit shows up.
const RAYS: usize = 2000;

fn prim(shape: Shape) -> Prim {
    Prim {
        shape,
        material: 0,
        object: 0,
        index: 0,
    }
}

/// Shapes of size ~`s` placed ~`s·offset` from the origin.
fn shapes(s: f64, offset: f64) -> Vec<Shape> {
    let c = DVec3::new(0.3, -0.2, 0.5) * s * offset;
    vec![
        Shape::Sphere(Sphere::new(c, s)),
        Shape::Box(AaBox::new(
            c - DVec3::new(s, 0.7 * s, 1.3 * s),
            c + DVec3::splat(s),
        )),
        Shape::Parallelogram(Parallelogram::new(
            c,
            DVec3::new(2.0, 0.3, 0.1) * s,
            DVec3::new(-0.2, 0.4, 1.7) * s,
        )),
        Shape::Plane(Plane::new(c, DVec3::new(0.2, 1.0, -0.3))),
        Shape::Triangle(Triangle::new(
            (c + DVec3::new(-s, -s, 0.1 * s)).as_vec3a(),
            (c + DVec3::new(1.3 * s, -0.4 * s, -0.2 * s)).as_vec3a(),
            (c + DVec3::new(0.1 * s, 1.2 * s, 0.3 * s)).as_vec3a(),
        )),
    ]
}

fn random_unit(rng: &mut SampleRng) -> Vec3A {
    loop {
        let v = Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

#[test]
fn spawned_rays_never_rehit_the_surface_they_leave_at_any_scale() {
    for &s in &SCALES {
        for offset in [0.0, 1e3] {
            for (k, shape) in shapes(s, offset).into_iter().enumerate() {
                let accel = Accel::build(vec![prim(shape)]);
                let mut rng = SampleRng::new(k as u64, s.to_bits(), offset as u32);
                let target = match shape.leaf_bounds() {
                    Some(b) => b.center(),
                    None => (DVec3::new(0.3, -0.2, 0.5) * s * offset).as_vec3a(),
                };
                let mut hits = 0;
                for _ in 0..RAYS {
                    let o = target + random_unit(&mut rng) * (4.0 * s as f32);
                    let aim = target + random_unit(&mut rng) * (0.5 * s as f32);
                    let ray = Ray::new(o, aim - o);
                    let Some(h) = accel.intersect(&ray, Interval::forward()) else {
                        continue;
                    };
                    hits += 1;
                    let (sp, _) = accel.surface(&ray, &h);
                    // Leave on the side the ray came from (reflection-like) and, for the
                    // open shapes, the far side (transmission-like).
                    let out = if ray.dir.dot(sp.n) < 0.0 { sp.n } else { -sp.n };
                    let w = (out + 0.999 * random_unit(&mut rng)).normalize_or(out);
                    let w = if w.dot(out) <= 0.0 { out } else { w };
                    let o2 = offset_ray_origin(sp.p, sp.err, sp.n, w);
                    let again = accel.intersect(&Ray::new(o2, w), Interval::forward());
                    // Every shape here is convex: leaving it outward, nothing can be hit.
                    assert!(
                        again.is_none(),
                        "scale {s}, offset {offset}, shape {k}: spawned ray re-hit at t = {:?}",
                        again.map(|a| a.t)
                    );
                    // Through the surface: must not hit the same point again.
                    if matches!(
                        shape,
                        Shape::Plane(_) | Shape::Parallelogram(_) | Shape::Triangle(_)
                    ) {
                        let o3 = offset_ray_origin(sp.p, sp.err, sp.n, -w);
                        let through = accel.intersect(&Ray::new(o3, -w), Interval::forward());
                        assert!(
                            through.is_none(),
                            "scale {s}: transmitted ray re-hit the surface"
                        );
                    }
                }
                assert!(
                    hits > RAYS / 10,
                    "scale {s} shape {k}: too few hits ({hits})"
                );
            }
        }
    }
}

#[test]
fn rays_spawned_inward_in_a_sphere_hit_the_far_side_not_the_near_one() {
    for &s in &SCALES {
        let sphere = Sphere::new(DVec3::new(1.0, 2.0, 3.0) * s, s);
        let accel = Accel::build(vec![prim(Shape::Sphere(sphere))]);
        let mut rng = SampleRng::new(9, s.to_bits(), 0);
        for _ in 0..RAYS {
            let c = sphere.center.as_vec3a();
            let o = c + random_unit(&mut rng) * (3.0 * s as f32);
            let ray = Ray::new(o, c + random_unit(&mut rng) * (0.5 * s as f32) - o);
            let Some(h) = accel.intersect(&ray, Interval::forward()) else {
                continue;
            };
            let (sp, _) = accel.surface(&ray, &h);
            let w = ray.dir.normalize();
            let o2 = offset_ray_origin(sp.p, sp.err, sp.n, w);
            let h2 = accel
                .intersect(&Ray::new(o2, w), Interval::forward())
                .expect("inside ray escaped");
            // The chord through a sphere hit at most 0.5 s off-centre is at least √3 s long.
            assert!(
                h2.t as f64 > 1.5 * s,
                "scale {s}: inward ray re-hit near side at t = {}",
                h2.t
            );
        }
    }
}

fn closed_mesh(scale: f32) -> (Accel, Vec<Vec3A>) {
    let m = icosphere(Vec3A::new(0.1, -0.2, 0.3) * scale, scale, 3);
    let prims = m
        .indices
        .iter()
        .map(|t| {
            prim(Shape::Triangle(Triangle::new(
                m.positions[t[0] as usize],
                m.positions[t[1] as usize],
                m.positions[t[2] as usize],
            )))
        })
        .collect();
    (Accel::build(prims), m.positions)
}

#[test]
fn rays_through_vertices_and_edges_of_a_closed_mesh_never_leak() {
    for &s in &SCALES {
        let s = s as f32;
        let (accel, verts) = closed_mesh(s);
        let c = Vec3A::new(0.1, -0.2, 0.3) * s;
        let mut rng = SampleRng::new(4, s.to_bits() as u64, 0);
        let mut targets: Vec<Vec3A> = verts.clone();
        // Edge midpoints of the first few hundred vertex pairs that are neighbours.
        for i in 0..200 {
            let a = verts[i];
            if let Some(b) = verts.iter().filter(|b| **b != a).min_by(|x, y| {
                (**x - a)
                    .length_squared()
                    .total_cmp(&(**y - a).length_squared())
            }) {
                targets.push(0.5 * (a + *b));
            }
        }
        for t in targets {
            // From outside, aimed exactly at the vertex/edge point, from within 20° of the
            // radial direction so the ray enters there (not a tangent touch).
            let radial = (t - c).normalize();
            let o = c + (radial + 0.3 * random_unit(&mut rng)).normalize() * (5.0 * s);
            let from_out = Ray::new(o, t - o);
            assert!(
                accel.intersect(&from_out, Interval::forward()).is_some(),
                "scale {s}: ray toward {t} leaked in"
            );
            // From the centre, through the vertex/edge point: must hit (no escape).
            let from_in = Ray::new(c, t - c);
            assert!(
                accel.intersect(&from_in, Interval::forward()).is_some(),
                "scale {s}: ray from inside escaped through {t}"
            );
        }
    }
}

#[test]
fn grazing_and_tangent_rays_are_answered_consistently() {
    let s = Sphere::new(DVec3::ZERO, 1.0);
    let accel = Accel::build(vec![prim(Shape::Sphere(s))]);
    // Tangent rays at height 1 ± δ: hit below, miss above, for δ down to 1e-6.
    for k in 1..=6 {
        let d = 10f32.powi(-k);
        let below = Ray::new(Vec3A::new(-10.0, 1.0 - d, 0.0), Vec3A::X);
        let above = Ray::new(Vec3A::new(-10.0, 1.0 + d, 0.0), Vec3A::X);
        assert!(
            accel.intersect(&below, Interval::forward()).is_some(),
            "δ = {d}"
        );
        assert!(
            accel.intersect(&above, Interval::forward()).is_none(),
            "δ = {d}"
        );
    }
    // A ray in the plane of a triangle never reports a hit.
    let tri = Triangle::new(Vec3A::ZERO, Vec3A::X, Vec3A::Y);
    let accel = Accel::build(vec![prim(Shape::Triangle(tri))]);
    let r = Ray::new(Vec3A::new(-1.0, 0.3, 0.0), Vec3A::X);
    assert!(accel.intersect(&r, Interval::forward()).is_none());
}
