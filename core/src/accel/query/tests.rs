use super::*;
use crate::accel::fixtures::{self, prim, soup};
use crate::geometry::{Plane, Sphere};
use crate::primitive::Prim;
use crate::sampling::SampleRng;
use glam::DVec3;

/// A plain mesh's own queries (lazy watertight setup, packet leaves only) give the general
/// queries' bits: t, barycentrics, primitive and occlusion, on rays at random and through
/// vertices, with open, bounded and empty intervals; over the soup's tree, and over a mesh of
/// one triangle, whose tree is one leaf (visited without traversal).
#[test]
fn mesh_queries_give_the_general_queries_bits() {
    let (prims, verts) = soup(21);
    let small: Vec<Prim> = prims[..1].to_vec();
    let mut rng = SampleRng::new(21, 1, 0);
    let mut r = || rng.next_f32() * 2.0 - 1.0;
    for (prims, lone, min_hits) in [(prims, false, 5_000), (small, true, 50)] {
        let accel = Accel::build(prims);
        let bvh = accel.mesh().expect("triangles alone are a plain mesh");
        assert_eq!(bvh.lone_leaf.is_some(), lone);
        let (mut hits, mut blocked) = (0, 0);
        for i in 0..20_000 {
            let ray = fixtures::soup_ray(&mut r, &verts, i);
            let range = match i % 5 {
                0 => Interval::new(0.5, 2.5),
                1 => Interval::new(0.5, 0.5),
                2 => Interval::new(2.0, 1.0),
                _ => Interval::forward(),
            };
            let general = accel.nearest_general::<false>(&ray, range);
            let bits = fixtures::hit_bits;
            assert_eq!(
                bits(mesh_nearest::<false>(bvh, &ray, range)),
                bits(general),
                "ray {i}"
            );
            assert_eq!(bits(accel.intersect(&ray, range)), bits(general), "ray {i}");
            let occ = accel.occluded_general::<false>(&ray, range);
            assert_eq!(mesh_any::<false>(bvh, &ray, range), occ, "ray {i}");
            assert_eq!(accel.occluded(&ray, range), occ, "ray {i}");
            hits += general.is_some() as u32;
            blocked += occ as u32;
        }
        assert!(
            hits > min_hits && blocked > min_hits,
            "{hits} hits, {blocked} blocked"
        );
    }
}

/// Only a tree of triangle packets with nothing beside it is a plain mesh: an unbounded
/// plane, or a sphere in a leaf, sends the queries down the general path.
#[test]
fn only_packet_trees_with_nothing_unbounded_are_plain_meshes() {
    let (prims, _) = soup(22);
    assert!(Accel::build(prims.clone()).mesh().is_some());
    let mut with_plane = prims.clone();
    with_plane.push(prim(Shape::Plane(Plane::new(DVec3::ZERO, DVec3::Y)), 2000));
    assert!(Accel::build(with_plane).mesh().is_none());
    let mut with_sphere = prims;
    with_sphere.push(prim(Shape::Sphere(Sphere::new(DVec3::ZERO, 0.01)), 2000));
    let a = Accel::build(with_sphere);
    assert!(a.bvh.as_ref().is_some_and(|b| !b.packets_only));
    assert!(a.mesh().is_none());
}
