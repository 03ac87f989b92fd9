//! Building the binary BVH: obvhs's `fast_build` recipe (PLOC, then reinsertion, then an SAH
//! leaf collapse), made O(n log n) on coincident primitives.
//!
//! PLOC merges mutual nearest neighbours in Morton order; among identical boxes every merge
//! costs the same and its tie-break (the last candidate of the window) makes almost no pair
//! mutual, so each pass merges O(1) nodes and the build is quadratic (65 536 copies of one
//! triangle took 59 s). Production builders split such groups by index instead. Here every
//! group of primitives with bit-identical boxes enters PLOC as one representative, and its
//! leaf is then expanded into a balanced subtree split by index. A set with no duplicate box
//! goes to PLOC unchanged, so ordinary scenes build exactly as before.

use crate::geometry::Aabb;
use obvhs::BvhBuildParams;
use obvhs::bvh2::node::Bvh2Node;
use obvhs::bvh2::{Bvh2, leaf_collapser, reinsertion::ReinsertionOptimizer};
use obvhs::ploc::PlocBuilder;
use std::collections::HashMap;

/// SAH cost of a traversal step, in units of a primitive test, for obvhs's leaf collapse: a
/// leaf of up to `max_leaf` triangles is one 4-wide packet test, nearly the price of one.
const COLLAPSE_TRAVERSAL_COST: f32 = 3.0;

/// obvhs's BVH2 over `aabbs`, with leaves collapsed to at most `max_leaf` primitives by the SAH.
pub(super) fn build_bvh2(aabbs: &[Aabb], max_leaf: u32) -> Bvh2 {
    let groups = coincident_groups(aabbs);
    let mut bvh2 = match &groups {
        None => ploc(aabbs, (0..aabbs.len() as u32).collect()),
        Some(groups) => {
            let reps: Vec<Aabb> = groups.iter().map(|g| aabbs[g[0] as usize]).collect();
            let mut bvh2 = ploc(&reps, (0..reps.len() as u32).collect());
            expand_groups(&mut bvh2, groups);
            bvh2
        }
    };
    let p = BvhBuildParams::fast_build();
    ReinsertionOptimizer::default().run(&mut bvh2, p.reinsertion_batch_ratio, None);
    leaf_collapser::collapse(&mut bvh2, max_leaf, COLLAPSE_TRAVERSAL_COST);
    bvh2
}

fn ploc(aabbs: &[Aabb], indices: Vec<u32>) -> Bvh2 {
    let p = BvhBuildParams::fast_build();
    PlocBuilder::with_capacity(aabbs.len()).build(
        p.ploc_search_distance,
        aabbs,
        indices,
        p.sort_precision,
        p.search_depth_threshold,
    )
}

/// A box's bits, the key of [`coincident_groups`].
fn box_bits(b: &Aabb) -> [u32; 6] {
    let (lo, hi) = (b.min.to_array(), b.max.to_array());
    [lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]].map(f32::to_bits)
}

/// The primitives grouped by bit-identical box (each group in index order, groups in order of
/// their first member), or `None` if every box is distinct.
fn coincident_groups(aabbs: &[Aabb]) -> Option<Vec<Vec<u32>>> {
    if !any_coincident(aabbs) {
        return None;
    }
    let mut group_of: HashMap<[u32; 6], u32> = HashMap::with_capacity(aabbs.len());
    let mut groups: Vec<Vec<u32>> = Vec::new();
    for (i, b) in aabbs.iter().enumerate() {
        let g = *group_of.entry(box_bits(b)).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() as u32 - 1
        });
        groups[g as usize].push(i as u32);
    }
    Some(groups)
}

/// Whether two of the boxes are bit-identical: the common answer (no) without the map and a
/// vector per group that [`coincident_groups`] builds. The keys are sorted behind a 64-bit
/// hash of them (which decides nearly every comparison), so equal keys end up side by side.
fn any_coincident(aabbs: &[Aabb]) -> bool {
    let mut keyed: Vec<(u64, [u32; 6])> = aabbs
        .iter()
        .map(|b| {
            let k = box_bits(b);
            let h = k.iter().fold(0u64, |h, &w| {
                (h ^ u64::from(w))
                    .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                    .rotate_left(29)
            });
            (h, k)
        })
        .collect();
    keyed.sort_unstable();
    keyed.windows(2).any(|w| w[0] == w[1])
}

/// Replace each representative leaf of a BVH over `groups` (leaf primitive = group index) by a
/// balanced subtree over the group's members, split by index; rebuild `primitive_indices`.
fn expand_groups(bvh: &mut Bvh2, groups: &[Vec<u32>]) {
    let mut indices = Vec::with_capacity(groups.iter().map(Vec::len).sum());
    let original = bvh.nodes.len();
    for n in 0..original {
        let node = bvh.nodes[n];
        if !node.is_leaf() {
            continue;
        }
        let first = node.first_index as usize;
        let members: Vec<u32> = (first..first + node.prim_count as usize)
            .flat_map(|k| groups[bvh.primitive_indices[k] as usize].iter().copied())
            .collect();
        subtree(bvh, n, &members, &mut indices);
    }
    bvh.primitive_indices = indices;
    bvh.parents.clear();
    bvh.primitives_to_nodes.clear();
    bvh.primitive_indices_freelist.clear();
}

/// Make node `n` (whose box already bounds every member) a balanced tree over `members`: leaves
/// of one primitive, children appended in pairs after their parent.
fn subtree(bvh: &mut Bvh2, n: usize, members: &[u32], indices: &mut Vec<u32>) {
    let aabb = bvh.nodes[n].aabb;
    if members.len() == 1 {
        bvh.nodes[n] = Bvh2Node::new(aabb, 1, indices.len() as u32);
        indices.push(members[0]);
        return;
    }
    let left = bvh.nodes.len();
    bvh.nodes[n] = Bvh2Node::new(aabb, 0, left as u32);
    bvh.nodes.push(Bvh2Node::new(aabb, 0, 0));
    bvh.nodes.push(Bvh2Node::new(aabb, 0, 0));
    let (a, b) = members.split_at(members.len() / 2);
    subtree(bvh, left, a, indices);
    subtree(bvh, left + 1, b, indices);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;
    use std::time::Instant;

    fn unit(at: f32) -> Aabb {
        Aabb::new(Vec3A::splat(at), Vec3A::splat(at + 1.0))
    }

    fn leaf_members(bvh: &Bvh2) -> Vec<u32> {
        let mut v: Vec<u32> = bvh
            .nodes
            .iter()
            .filter(|n| n.is_leaf())
            .flat_map(|n| {
                let f = n.first_index as usize;
                bvh.primitive_indices[f..f + n.prim_count as usize].to_vec()
            })
            .collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn distinct_boxes_form_no_groups() {
        let boxes: Vec<Aabb> = (0..100).map(|i| unit(i as f32)).collect();
        assert!(coincident_groups(&boxes).is_none());
    }

    /// The quick test finds a pair of equal boxes wherever they are, also among boxes that
    /// differ in one bit of one coordinate (±0 included).
    #[test]
    fn any_pair_of_equal_boxes_is_found() {
        let mut rng = crate::sampling::SampleRng::new(5, 0, 0);
        let mut boxes: Vec<Aabb> = (0..500)
            .map(|i| {
                let lo = Vec3A::new(rng.next_f32(), rng.next_f32(), (i % 7) as f32);
                Aabb::new(lo, lo + Vec3A::splat(0.5))
            })
            .collect();
        // Near misses: one bit apart, and 0.0 against -0.0.
        let b = boxes[3];
        boxes.push(Aabb::new(
            b.min,
            Vec3A::new(b.max.x.next_up(), b.max.y, b.max.z),
        ));
        boxes.push(Aabb::new(Vec3A::new(0.0, 1.0, 2.0), Vec3A::splat(3.0)));
        boxes.push(Aabb::new(Vec3A::new(-0.0, 1.0, 2.0), Vec3A::splat(3.0)));
        assert!(!any_coincident(&boxes) && coincident_groups(&boxes).is_none());
        for (i, j) in [(0, 1), (17, 499), (250, 502), (501, 0)] {
            let mut with = boxes.clone();
            with[i] = with[j];
            assert!(any_coincident(&with), "{i} = {j}");
            let groups = coincident_groups(&with).expect("a group of two");
            let pair: Vec<&Vec<u32>> = groups.iter().filter(|g| g.len() > 1).collect();
            assert_eq!(pair, [&vec![i.min(j) as u32, i.max(j) as u32]]);
        }
    }

    #[test]
    fn coincident_boxes_build_fast_and_keep_every_primitive_once() {
        // 2^16 copies of one box plus a few distinct ones: quadratic PLOC took ~60 s on this;
        // the bound is generous for a loaded 2-core machine, and an O(n log n) build of 65 541
        // boxes takes well under a second.
        let mut boxes = vec![unit(0.0); 1 << 16];
        boxes.extend((1..6).map(|i| unit(i as f32 * 3.0)));
        let t = Instant::now();
        let bvh = build_bvh2(&boxes, 4);
        assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
        assert_eq!(
            leaf_members(&bvh),
            (0..boxes.len() as u32).collect::<Vec<_>>()
        );
        for n in bvh.nodes.iter().filter(|n| n.is_leaf()) {
            assert!(n.prim_count <= 4, "leaf of {}", n.prim_count);
        }
    }
}
