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

/// Triangles are a plain mesh alone and beside a few leaf shapes (an unbounded plane, a
/// sphere, up to [`crate::accel::MAX_BESIDE`] bounded ones, kept out of the tree); one more
/// than that, and every bounded shape goes in the tree, which the general queries take.
#[test]
fn a_few_shapes_stay_beside_a_plain_mesh_and_a_crowd_goes_in_the_tree() {
    let (prims, _) = soup(22);
    let alone = Accel::build(prims.clone());
    assert!(alone.mesh().is_some() && !alone.beside());
    let mut with_plane = prims.clone();
    with_plane.push(prim(Shape::Plane(Plane::new(DVec3::ZERO, DVec3::Y)), 2000));
    let mut with_sphere = prims;
    with_sphere.push(prim(Shape::Sphere(Sphere::new(DVec3::ZERO, 0.01)), 2000));
    for (prims, all_bounded) in [
        (with_plane, false),
        (with_sphere, true),
        (fixtures::soup_with_shapes(22, 0).0, false),
        (fixtures::soup_with_shapes(22, fixtures::CROWD - 1).0, false),
    ] {
        let n = prims.len();
        let a = Accel::build(prims);
        assert!(a.mesh().is_some() && a.beside() && a.in_tree == 2000 && a.prims.len() == n);
        assert_eq!(a.total_bounds().is_some(), all_bounded);
    }
    let (crowd, _) = fixtures::soup_with_shapes(22, fixtures::CROWD);
    let a = Accel::build(crowd);
    assert!(a.bvh.as_ref().is_some_and(|b| !b.packets_only));
    assert!(a.mesh().is_none() && a.in_tree == a.prims.len() - 1);
}

/// Shapes kept beside a plain mesh give the answers they give in the tree (the same t, and the
/// same shape when one is hit; of triangles tied at a vertex, the two trees may report
/// different ones, and a shape exactly tied with a triangle, which these rays do not meet,
/// would now win; the crowd's far spheres, which put the shapes in the tree, are never hit),
/// and the beside queries give the general queries' bits on their own accelerator, with
/// open, bounded and empty intervals.
#[test]
fn shapes_beside_a_mesh_answer_as_in_its_tree() {
    let (beside, verts) = fixtures::soup_with_shapes(23, 0);
    let (crowd, _) = fixtures::soup_with_shapes(23, fixtures::CROWD);
    let (beside, crowd) = (Accel::build(beside), Accel::build(crowd));
    let bvh = beside.mesh().expect("a plain mesh with shapes beside it");
    assert!(beside.beside() && crowd.mesh().is_none());
    let mut rng = SampleRng::new(23, 1, 0);
    let mut r = || rng.next_f32() * 2.0 - 1.0;
    let (mut shapes, mut triangles, mut blocked) = (0, 0, 0);
    for i in 0..20_000 {
        let ray = fixtures::soup_ray(&mut r, &verts, i);
        let range = match i % 6 {
            0 | 3 => Interval::new(0.5, 2.5),
            1 => Interval::new(0.5, 0.5),
            2 => Interval::new(2.0, 1.0),
            _ => Interval::forward(),
        };
        let bits = fixtures::hit_bits;
        let got = beside.intersect(&ray, range);
        let general = beside.nearest_general::<false>(&ray, range);
        assert_eq!(bits(got), bits(general), "ray {i}");
        assert_eq!(
            bits(mesh_nearest_beside::<false>(&beside, bvh, &ray, range)),
            bits(general),
            "ray {i}"
        );
        let scene_prim = |a: &Accel, h: Option<Hit>| {
            h.map(|h| {
                let index = a.prims[h.prim() as usize].index;
                (h.t.to_bits(), (index >= 2000).then_some(index))
            })
        };
        assert_eq!(
            scene_prim(&beside, got),
            scene_prim(&crowd, crowd.intersect(&ray, range)),
            "ray {i}"
        );
        let occ = beside.occluded(&ray, range);
        assert_eq!(
            occ,
            beside.occluded_general::<false>(&ray, range),
            "ray {i}"
        );
        assert_eq!(
            occ,
            mesh_any_beside::<false>(&beside, bvh, &ray, range),
            "ray {i}"
        );
        assert_eq!(occ, crowd.occluded(&ray, range), "ray {i}");
        match got.map(|h| beside.prims[h.prim() as usize].index) {
            Some(k) if k >= 2000 => shapes += 1,
            Some(_) => triangles += 1,
            None => {}
        }
        blocked += occ as u32;
    }
    assert!(
        shapes > 2_000 && triangles > 2_000 && blocked > 5_000,
        "{shapes} shape hits, {triangles} triangle hits, {blocked} blocked"
    );
}
