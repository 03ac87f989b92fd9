//! Runtime instruction-set dispatch of the traversal, by `multiversion`: nearest-hit and
//! any-hit queries are compiled twice, for the x86-64 baseline (SSE2) and for AVX2 + FMA, and
//! the first call picks the copy this CPU runs (then a function pointer in an atomic), so the
//! binary still runs on any x86-64 (and elsewhere, the portable copy alone).
//!
//! The two copies give the same bits. Rust never contracts `a * b + c` into a fused
//! multiply-add, so every separate multiply and add rounds the same in both; the only fused
//! operations are the explicit `mul_add`s of the watertight triangle test, which are correctly
//! rounded either way (one `vfmadd` instruction in the AVX2 copy, the C library's exact `fmaf`
//! in the baseline copy). Vector width does not change IEEE results: the slab test (8 lanes as
//! two SSE halves, or one AVX pass in the AVX2 copy, chosen by `match_target!`) does the same
//! subtract, multiply, min and max per lane, and `minps`/`maxps` mean the same on SSE and AVX.
//! A triangle packet's four lanes take the watertight test's own operations four at a time in
//! the AVX2 copy (`TrianglePacket::exact4`, fused multiply-adds where the scalar test has its
//! `mul_add`s), and the filter then scalar test in the baseline copy: the same bits again.
//! What the AVX2 copy saves is the `fmaf` library calls of the triangle test, the scalar test
//! of the lanes a packet's filter keeps, and some register pressure.

use super::wide::WideBvh;
use super::{Accel, Hit, query};
use crate::math::{Interval, Ray};
use multiversion::multiversion;
use multiversion::target::match_target;

/// [`Accel::intersect`] over any primitives, in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn nearest(accel: &Accel, ray: &Ray, range: Interval) -> Option<Hit> {
    match_target! {
        "x86_64+avx2+fma" => accel.nearest_general::<true>(ray, range),
        _ => accel.nearest_general::<false>(ray, range),
    }
}

/// [`Accel::intersect`] over a list (the `list` flag of `Accel`), in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn nearest_list(accel: &Accel, ray: &Ray, range: Interval) -> Option<Hit> {
    accel.nearest_list(ray, range)
}

/// [`Accel::occluded`] over a list, in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn any_list(accel: &Accel, ray: &Ray, range: Interval) -> bool {
    accel.occluded_list(ray, range)
}

/// [`Accel::intersect`] in a plain mesh ([`Accel::mesh`]'s tree), in the copy for this CPU: a
/// function of its own, so that neither query's loop holds the other's code.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn nearest_mesh(bvh: &WideBvh, ray: &Ray, range: Interval) -> Option<Hit> {
    match_target! {
        "x86_64+avx2+fma" => query::mesh_nearest::<true>(bvh, ray, range),
        _ => query::mesh_nearest::<false>(bvh, ray, range),
    }
}

/// [`Accel::intersect`] in a plain mesh with primitives beside its tree, in the copy for this
/// CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn nearest_mesh_beside(
    accel: &Accel,
    bvh: &WideBvh,
    ray: &Ray,
    range: Interval,
) -> Option<Hit> {
    match_target! {
        "x86_64+avx2+fma" => query::mesh_nearest_beside::<true>(accel, bvh, ray, range),
        _ => query::mesh_nearest_beside::<false>(accel, bvh, ray, range),
    }
}

/// [`Accel::occluded`] in a plain mesh with primitives beside its tree, in the copy for this
/// CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn any_mesh_beside(accel: &Accel, bvh: &WideBvh, ray: &Ray, range: Interval) -> bool {
    match_target! {
        "x86_64+avx2+fma" => query::mesh_any_beside::<true>(accel, bvh, ray, range),
        _ => query::mesh_any_beside::<false>(accel, bvh, ray, range),
    }
}

/// [`Accel::occluded`] over any primitives, in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn any(accel: &Accel, ray: &Ray, range: Interval) -> bool {
    match_target! {
        "x86_64+avx2+fma" => accel.occluded_general::<true>(ray, range),
        _ => accel.occluded_general::<false>(ray, range),
    }
}

/// [`Accel::occluded`] in a plain mesh, in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn any_mesh(bvh: &WideBvh, ray: &Ray, range: Interval) -> bool {
    match_target! {
        "x86_64+avx2+fma" => query::mesh_any::<true>(bvh, ray, range),
        _ => query::mesh_any::<false>(bvh, ray, range),
    }
}

/// [`Accel::intersect_packet`] in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn nearest_packet(
    accel: &Accel,
    rays: &[Ray],
    ranges: &[Interval],
    out: &mut [Option<Hit>],
) {
    match_target! {
        "x86_64+avx2+fma" => accel.intersect_packet_impl::<true>(rays, ranges, out),
        _ => accel.intersect_packet_impl::<false>(rays, ranges, out),
    }
}

/// [`Accel::occluded_packet`] in the copy for this CPU.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn any_packet(accel: &Accel, rays: &[Ray], ranges: &[Interval], out: &mut [bool]) {
    match_target! {
        "x86_64+avx2+fma" => accel.occluded_packet_impl::<true>(rays, ranges, out),
        _ => accel.occluded_packet_impl::<false>(rays, ranges, out),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{Shape, fixtures};
    use crate::geometry::{Plane, Sphere};
    use crate::sampling::SampleRng;
    use glam::DVec3;

    /// The AVX2 + FMA copy (the one dispatched on this CPU, when it has them) gives the bits of
    /// the baseline copy (t, barycentrics, path), for rays at random and through vertices,
    /// where ties and the watertight test's f64 fallback happen: in a plain mesh (its own
    /// query), in the same mesh with a plane, a sphere and a parallelogram beside its tree
    /// (the beside query), and with those in the tree (the general one).
    #[test]
    fn variants_agree_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if !(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            return;
        }
        let (prims, verts) = fixtures::soup(3);
        let mesh = Accel::build(prims);
        let beside = Accel::build(fixtures::soup_with_shapes(3, 0).0);
        let general = Accel::build(fixtures::soup_with_shapes(3, fixtures::CROWD).0);
        assert!(mesh.mesh().is_some() && !mesh.beside());
        assert!(beside.mesh().is_some() && beside.beside() && general.mesh().is_none());
        let mut rng = SampleRng::new(3, 1, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        for accel in [&mesh, &beside, &general] {
            for i in 0..20_000 {
                let ray = fixtures::soup_ray(&mut r, &verts, i);
                let range = Interval::new(0.0, f32::INFINITY);
                let (a, b) = match accel.mesh() {
                    Some(bvh) if accel.beside() => (
                        query::mesh_nearest_beside::<false>(accel, bvh, &ray, range),
                        nearest_mesh_beside(accel, bvh, &ray, range),
                    ),
                    Some(bvh) => (
                        query::mesh_nearest::<false>(bvh, &ray, range),
                        nearest_mesh(bvh, &ray, range),
                    ),
                    None => (
                        accel.nearest_general::<false>(&ray, range),
                        nearest(accel, &ray, range),
                    ),
                };
                let bits = fixtures::hit_bits;
                assert_eq!(bits(a), bits(b), "ray {i}");
                let (a, b) = match accel.mesh() {
                    Some(bvh) if accel.beside() => (
                        query::mesh_any_beside::<false>(accel, bvh, &ray, range),
                        any_mesh_beside(accel, bvh, &ray, range),
                    ),
                    Some(bvh) => (
                        query::mesh_any::<false>(bvh, &ray, range),
                        any_mesh(bvh, &ray, range),
                    ),
                    None => (
                        accel.occluded_general::<false>(&ray, range),
                        any(accel, &ray, range),
                    ),
                };
                assert_eq!(a, b, "ray {i}");
            }
        }
    }

    /// The list queries' two copies agree too: two planes and a sphere (a tree of one leaf, no
    /// triangles), rays from all around.
    #[test]
    fn list_variants_agree_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if !(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            return;
        }
        let tilted = Plane::new(DVec3::new(0.0, 0.2, 0.0), DVec3::new(0.3, 1.0, -0.2));
        let accel = Accel::build(vec![
            fixtures::prim(Shape::Plane(Plane::new(DVec3::ZERO, DVec3::Y)), 0),
            fixtures::prim(
                Shape::Sphere(Sphere::new(DVec3::new(0.2, 0.5, 0.1), 0.4)),
                1,
            ),
            fixtures::prim(Shape::Plane(tilted), 2),
        ]);
        assert!(accel.list);
        let mut rng = SampleRng::new(4, 1, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let mut hits = 0;
        for i in 0..20_000 {
            let o = glam::Vec3A::new(3.0 * r(), 3.0 * r(), 3.0 * r());
            let ray = Ray::new(
                o,
                glam::Vec3A::new(0.3 * r(), 0.5 + 0.3 * r(), 0.3 * r()) - o,
            );
            let range = Interval::new(0.0, f32::INFINITY);
            let a = accel.nearest_list(&ray, range);
            assert_eq!(
                fixtures::hit_bits(a),
                fixtures::hit_bits(nearest_list(&accel, &ray, range)),
                "ray {i}"
            );
            assert_eq!(
                accel.occluded_list(&ray, range),
                any_list(&accel, &ray, range),
                "ray {i}"
            );
            hits += a.is_some() as u32;
        }
        assert!(hits > 5_000, "{hits} hits");
    }
}
