use super::*;
use crate::accel::fixtures::prim;
use crate::accel::{Prim, Shape};
use crate::geometry::{Plane, Sphere};
use crate::sampling::SampleRng;
use glam::{DVec3, Vec3A};

/// How the soup of [`soup`] is accompanied.
#[derive(Clone, Copy, PartialEq)]
enum Layout {
    /// Alone: a plain mesh, whose packets take the triangles-only visitors.
    Mesh,
    /// With a plane, a sphere and a parallelogram beside the tree: a plain mesh too.
    Beside,
    /// With the sphere and the parallelogram in the tree (`fixtures::CROWD` far spheres added;
    /// the plane, unbounded, stays outside): the general visitors over the same triangle
    /// packets.
    General,
}

/// The shared test soup (`accel::fixtures::soup`, many exact ties) and its vertices, laid out
/// as `layout` says.
fn soup(layout: Layout) -> (Accel, Vec<Vec3A>) {
    let (prims, verts) = match layout {
        Layout::Mesh => crate::accel::fixtures::soup(3),
        Layout::Beside => crate::accel::fixtures::soup_with_shapes(3, 0),
        Layout::General => {
            crate::accel::fixtures::soup_with_shapes(3, crate::accel::fixtures::CROWD)
        }
    };
    let accel = Accel::build(prims);
    assert_eq!(accel.mesh().is_some(), layout != Layout::General);
    assert_eq!(accel.beside(), layout != Layout::Mesh);
    (accel, verts)
}

/// Rays from a shell around the soup: `coherent` ones from one point over a small cone (as a
/// camera's), the others from anywhere; every third ray aimed at a vertex.
fn rays(n: usize, coherent: bool, verts: &[Vec3A], seed: u64) -> Vec<(Ray, Interval)> {
    let mut rng = SampleRng::new(seed, 0, 0);
    let mut r = || rng.next_f32() * 2.0 - 1.0;
    let eye = Vec3A::new(0.4, 0.5, 3.0);
    (0..n)
        .map(|i| {
            let o = if coherent {
                eye
            } else {
                Vec3A::new(r(), r(), r()) * 3.0
            };
            let target = if i % 3 == 0 {
                verts[(i * 11) % verts.len()]
            } else if coherent {
                Vec3A::new(r(), r(), 0.0) * 0.8
            } else {
                Vec3A::new(r(), r(), r())
            };
            let range = match i % 5 {
                0 => Interval::new(0.2, 0.9),
                1 => Interval::new(0.5, 0.5),
                _ => Interval::forward(),
            };
            (Ray::new(o, target - o), range)
        })
        .collect()
}

/// Packets of every size from 1 to 8 give each ray the single-ray query's answer bit for bit
/// (t, barycentrics, primitive; occlusion), on coherent and random rays, through vertices
/// (exact ties between neighbours, which only the same visiting order breaks the same way) and
/// with empty and bounded intervals. `packet` runs the packets in one instruction-set copy.
fn packets_agree_with_single_rays(
    layout: Layout,
    packet: impl Fn(&Accel, &[Ray], &[Interval], &mut [Option<Hit>], &mut [bool]),
) {
    let (accel, verts) = soup(layout);
    let (mut hits, mut blocked) = (0, 0);
    for coherent in [true, false] {
        let all = rays(6_000, coherent, &verts, 7 + coherent as u64);
        let mut start = 0;
        let mut size = 1;
        while start < all.len() {
            let chunk = &all[start..(start + size).min(all.len())];
            let (rs, gs): (Vec<Ray>, Vec<Interval>) = chunk.iter().copied().unzip();
            let mut near = vec![None; rs.len()];
            let mut occ = vec![false; rs.len()];
            packet(&accel, &rs, &gs, &mut near, &mut occ);
            for i in 0..rs.len() {
                let bits = crate::accel::fixtures::hit_bits;
                let one = accel.intersect(&rs[i], gs[i]);
                assert_eq!(bits(near[i]), bits(one), "ray {} nearest", start + i);
                let occluded = accel.occluded(&rs[i], gs[i]);
                assert_eq!(occ[i], occluded, "ray {} occluded", start + i);
                hits += one.is_some() as u32;
                blocked += occluded as u32;
            }
            start += size;
            size = size % PACKET_RAYS + 1;
        }
    }
    assert!(
        hits > 3_000 && blocked > 3_000,
        "{hits} hits, {blocked} blocked"
    );
}

#[test]
fn packets_give_single_ray_answers_in_the_dispatched_copy() {
    for layout in [Layout::Mesh, Layout::Beside, Layout::General] {
        packets_agree_with_single_rays(layout, |a, rs, gs, near, occ| {
            a.intersect_packet(rs, gs, near);
            a.occluded_packet(rs, gs, occ);
        });
    }
}

#[test]
fn packets_give_single_ray_answers_in_the_baseline_copy() {
    for layout in [Layout::Mesh, Layout::Beside, Layout::General] {
        packets_agree_with_single_rays(layout, |a, rs, gs, near, occ| {
            a.intersect_packet_impl::<false>(rs, gs, near);
            a.occluded_packet_impl::<false>(rs, gs, occ);
        });
    }
}

/// Scenes with unbounded primitives and non-triangle leaves (a plane under spheres), and the
/// one-leaf tree of a plane beside one sphere: packets give the single-ray bits, for rays that
/// cross the plane (blocked before any traversal) and rays going up from it or stopping short
/// of it (which traverse the spheres' leaves).
#[test]
fn packets_handle_planes_spheres_and_a_lone_leaf() {
    let plane = || prim(Shape::Plane(Plane::new(DVec3::ZERO, DVec3::Y)), 0);
    let sphere = |x: f64, z: f64| prim(Shape::Sphere(Sphere::new(DVec3::new(x, 0.6, z), 0.4)), 1);
    let many: Vec<Prim> = std::iter::once(plane())
        .chain((0..40).map(|i| sphere((i % 7) as f64 - 3.0, (i / 7) as f64 - 3.0)))
        .collect();
    for accel in [
        Accel::build(many),
        Accel::build(vec![plane(), sphere(0.0, 0.0)]),
    ] {
        let mut rng = SampleRng::new(21, 0, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let (mut blocked, mut hits, mut n) = (0, 0, 0);
        for i in 0..600 {
            let rs: Vec<Ray> = (0..PACKET_RAYS)
                .map(|j| {
                    let o = Vec3A::new(r() * 4.0, 1.0 + r().abs() * 3.0, r() * 4.0);
                    let target = Vec3A::new(r() * 3.0, 0.6, r() * 3.0);
                    // Every third ray goes up from just above the plane, through the spheres.
                    if (i + j) % 3 == 0 {
                        let o = Vec3A::new(target.x, 0.1, target.z);
                        Ray::new(o, Vec3A::Y)
                    } else {
                        Ray::new(o, target - o)
                    }
                })
                .collect();
            // Half the packets stop where their rays reach y = 0.6, short of the plane.
            let gs = vec![
                if i % 2 == 0 {
                    Interval::forward()
                } else {
                    Interval::new(1e-3, 1.0)
                };
                PACKET_RAYS
            ];
            let (mut near, mut occ) = ([None; PACKET_RAYS], [false; PACKET_RAYS]);
            accel.intersect_packet(&rs, &gs, &mut near);
            accel.occluded_packet(&rs, &gs, &mut occ);
            for i in 0..PACKET_RAYS {
                let bits = |h: Option<Hit>| h.map(|h| (h.t.to_bits(), h.prim()));
                let one = accel.intersect(&rs[i], gs[i]);
                assert_eq!(bits(near[i]), bits(one));
                assert_eq!(occ[i], accel.occluded(&rs[i], gs[i]));
                blocked += occ[i] as u32;
                hits += one.is_some_and(|h| h.prim() < accel.in_tree as u32) as u32;
                n += 1;
            }
        }
        // (Fixed rays: 71 % and 35 % blocked, 3 001 and 131 bounded hits of 4 800.)
        assert!(
            blocked > n / 5 && blocked < n * 4 / 5 && hits > n / 50,
            "{blocked} of {n} blocked, {hits} bounded hits"
        );
    }
}

/// Empty packets are answered with nothing (and touch nothing).
#[test]
fn an_empty_packet_answers_nothing() {
    let (accel, _) = soup(Layout::Mesh);
    accel.intersect_packet(&[], &[], &mut []);
    accel.occluded_packet(&[], &[], &mut []);
}

/// The interleaved traversal is each ray's own, step for step: with a visitor that shrinks
/// `tmax` or retires the ray at some leaves, every ray meets the same leaves in the same
/// order with the same `tmax` as `traverse::traverse` gives it alone (so a wrong cull, a
/// skipped pop or a lost `tmax` would show here even where the final answer hides it).
#[test]
fn each_ray_meets_the_leaves_of_its_own_traversal_in_order() {
    use crate::accel::traverse::traverse;
    let (accel, verts) = soup(Layout::Mesh);
    let bvh = accel.bvh.as_ref().unwrap();
    // What a leaf does to `tmax`: a function of the leaf and the ray alone.
    let at_leaf = |leaf: Child, r: usize, t: f32| {
        let h = crate::sampling::splitmix64(u64::from(format!("{leaf:?}").len() as u32) ^ r as u64);
        match h % 7 {
            0 => f32::NEG_INFINITY,
            1 | 2 => t.min(1.5 + (h % 100) as f32 * 0.01),
            _ => t,
        }
    };
    struct Log<'a, F> {
        steps: [Vec<(Child, u32)>; PACKET_RAYS],
        at_leaf: &'a F,
        base: usize,
    }
    impl<F: Fn(Child, usize, f32) -> f32> PacketVisit for Log<'_, F> {
        fn leaf(&mut self, leaf: Child, lane: usize, t_max: f32) -> f32 {
            self.steps[lane].push((leaf, t_max.to_bits()));
            (self.at_leaf)(leaf, self.base + lane, t_max)
        }
    }
    let all = rays(4_000, false, &verts, 31);
    let (mut steps, mut retired) = (0, 0);
    for (k, chunk) in all.chunks(PACKET_RAYS).enumerate() {
        let base = k * PACKET_RAYS;
        let tr: [TraversalRay; PACKET_RAYS] =
            std::array::from_fn(|i| TraversalRay::new(&chunk[i % chunk.len()].0));
        let tmin = [0.0; PACKET_RAYS];
        let mut tmax = [f32::INFINITY; PACKET_RAYS];
        let mut log = Log {
            steps: Default::default(),
            at_leaf: &at_leaf,
            base,
        };
        let active = (1u32 << chunk.len()) - 1;
        traverse_stream::<false>(bvh, &tr, &tmin, &mut tmax, active, &mut log);
        for (i, lane) in log.steps.iter().enumerate().take(chunk.len()) {
            let mut alone = Vec::new();
            let mut visit = |leaf: Child, t: f32| {
                alone.push((leaf, t.to_bits()));
                at_leaf(leaf, base + i, t)
            };
            traverse::<false>(bvh, &tr[i], 0.0, f32::INFINITY, &mut visit);
            assert_eq!(*lane, alone, "ray {}", base + i);
            steps += lane.len();
            retired += (tmax[i] == f32::NEG_INFINITY) as usize;
        }
    }
    assert!(
        steps > 10_000 && retired > 300,
        "{steps} leaf steps, {retired} retired"
    );
}

/// Trace `rs` (a whole packet) over `[0, ∞)` as a packet, assert that every answer is the
/// single-ray query's, bit for bit (t, barycentrics, path, flip; occlusion), and return the
/// single-ray hits. `what` names the scene in a failure.
fn forward_packet_matches_single_rays(accel: &Accel, rs: &[Ray], what: &str) -> Vec<Option<Hit>> {
    let gs = vec![Interval::forward(); rs.len()];
    let (mut near, mut occ) = (vec![None; rs.len()], vec![false; rs.len()]);
    accel.intersect_packet(rs, &gs, &mut near);
    accel.occluded_packet(rs, &gs, &mut occ);
    let bits = |h: Option<Hit>| {
        h.map(|h| {
            let b = (h.b1.to_bits(), h.b2.to_bits());
            (h.t.to_bits(), b, h.path().to_vec(), h.flip)
        })
    };
    (0..rs.len())
        .map(|i| {
            let one = accel.intersect(&rs[i], gs[i]);
            assert_eq!(bits(near[i]), bits(one), "{what}: ray {i}");
            assert_eq!(occ[i], accel.occluded(&rs[i], gs[i]), "{what}: ray {i}");
            one
        })
        .collect()
}

/// Instances (nested accelerators behind a transform) and CSG (interval lists) answer through
/// the nested-hit path: packets give the single-ray bits on the fixture scenes that use them,
/// for rays from the camera's side at random targets in the scene's bounds.
#[test]
fn packets_give_single_ray_answers_through_instances_and_csg() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes");
    for name in ["instancing.json", "csg.json"] {
        let scene = crate::scene::load(&dir.join(name)).unwrap();
        let accel = &scene.accel;
        let b = accel.bounds();
        let mut rng = SampleRng::new(41, 0, 0);
        let mut u = || Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let (mut nested, mut n) = (0, 0);
        for _ in 0..500 {
            let rs: Vec<Ray> = (0..PACKET_RAYS)
                .map(|_| {
                    let o = b.min + (b.max - b.min) * (u() * 3.0 - 1.0);
                    Ray::new(o, b.min + (b.max - b.min) * u() - o)
                })
                .collect();
            for one in forward_packet_matches_single_rays(accel, &rs, name) {
                nested += one.is_some_and(|h| h.path().len() > 1) as u32;
                n += 1;
            }
        }
        assert!(nested > n / 20, "{name}: {nested} nested hits of {n}");
    }
}

/// A mesh beside a nested primitive keeps the general queries (the mesh visitors keep no
/// nested hit): the soup-like grid of triangles beside an unbounded CSG (a plane minus a
/// sphere), and beside an instance (bounded, so it would share the tree). Packets give the
/// single-ray bits there, nested hits and triangle hits both met.
#[test]
fn a_mesh_beside_a_nested_primitive_keeps_the_general_queries() {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for j in 0..=8 {
        for i in 0..=8 {
            let (x, z) = (i as f64 / 4.0 - 1.0, j as f64 / 4.0 - 1.0);
            positions.push(format!("[{x}, {}, {z}]", 0.3 * x * z));
        }
    }
    for j in 0..8 {
        for i in 0..8 {
            let k = j * 9 + i;
            indices.push(format!("[{k}, {}, {}]", k + 9, k + 1));
            indices.push(format!("[{}, {}, {}]", k + 1, k + 9, k + 10));
        }
    }
    let mesh = format!(
        r#"{{"type": "mesh", "material": "m", "positions": [{}], "indices": [{}]}}"#,
        positions.join(", "),
        indices.join(", ")
    );
    let csg = r#"{"type": "csg", "op": "difference",
        "left": {"type": "plane", "point": [0, -0.5, 0], "normal": [0, 1, 0], "material": "m"},
        "right": {"type": "sphere", "center": [0.3, -0.5, 0.2], "radius": 0.6, "material": "m"}}"#;
    let instance =
        r#"{"type": "instance", "of": "ball", "transform": [{"translate": [0.2, 0.5, -0.3]}]}"#;
    let scene = |objects: &str| {
        let text = format!(
            r#"{{"render": {{"width": 8, "height": 8, "spp": 1}},
            "camera": {{"projection": "perspective", "eye": [0, 3, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "vfov": 40}},
            "materials": {{"m": {{"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}}}},
            "shapes": {{"ball": {{"type": "sphere", "center": [0, 0, 0], "radius": 0.3, "material": "m"}}}},
            "lights": [], "objects": [{objects}]}}"#
        );
        crate::scene::parse_and_build(&text, std::path::Path::new(".")).unwrap()
    };
    for (what, objects) in [
        ("the mesh beside a CSG", format!("{mesh}, {csg}")),
        ("the mesh beside an instance", format!("{mesh}, {instance}")),
    ] {
        let scene = scene(&objects);
        let accel = &scene.accel;
        assert!(accel.triangles && accel.mesh().is_none());
        let mut rng = SampleRng::new(43, 0, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let (mut nested, mut triangles, mut n) = (0, 0, 0);
        for _ in 0..400 {
            let rs: Vec<Ray> = (0..PACKET_RAYS)
                .map(|_| {
                    let o = Vec3A::new(r() * 2.0, 1.5 + r().abs(), r() * 2.0);
                    Ray::new(o, Vec3A::new(r(), r() * 0.5 - 0.2, r()) - o)
                })
                .collect();
            for one in forward_packet_matches_single_rays(accel, &rs, what) {
                match one {
                    Some(h) if h.path().len() > 1 => nested += 1,
                    Some(_) => triangles += 1,
                    None => {}
                }
                n += 1;
            }
        }
        assert!(
            nested > n / 20 && triangles > n / 20,
            "{what}: {nested} nested and {triangles} triangle hits of {n}"
        );
    }
}
