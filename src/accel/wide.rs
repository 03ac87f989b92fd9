//! The BVH that snell traverses: obvhs builds a binary BVH (PLOC, reinsertion, SAH leaf
//! collapse), and this module flattens it into 8-wide nodes (each takes a BVH2 node's children
//! and keeps opening the largest inner one) with the children's boxes as f32
//! structure-of-arrays (one `[f32; 8]` per axis and side), so one slab test covers all eight
//! children in a few vector instructions. The tree (which primitives share a leaf, which
//! subtrees a node holds) is obvhs's; the wide layout and the traversal are ours.
//!
//! Child boxes are obvhs's exact BVH2 boxes (unions of the padded primitive boxes). Leaves hold
//! 1–4 consecutive primitives of the accelerator's list; a leaf of triangles only is kept as a
//! SoA [`TrianglePacket`], whose conservative 4-wide test picks the lanes that need the exact
//! watertight test.

use crate::geometry::{LANES, Triangle, TrianglePacket};
use obvhs::bvh2::Bvh2;

/// Children per node.
pub const WIDTH: usize = 8;

/// Tag of a child word that is a leaf (otherwise it is an internal node's index).
const LEAF: u32 = 1 << 31;
/// Tag (with [`LEAF`]) of a leaf stored as a triangle packet: the low bits index `packets`.
const PACKET: u32 = 1 << 30;
/// Most primitives in a leaf (obvhs's leaf collapse is asked for no more).
pub const MAX_LEAF: u32 = 4;
/// The child word of an empty slot (its box is empty, so the slab test never reports it).
pub const EMPTY: u32 = u32::MAX;

/// What a child word refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Child {
    Node(u32),
    /// `count` (1 to [`MAX_LEAF`]) consecutive primitives from `first`.
    Leaf {
        first: u32,
        count: u32,
    },
    /// Index into [`WideBvh::packets`].
    Packet(u32),
}

impl Child {
    #[inline(always)]
    pub fn decode(word: u32) -> Child {
        if word & LEAF == 0 {
            Child::Node(word)
        } else if word & PACKET != 0 {
            Child::Packet(word & !(LEAF | PACKET))
        } else {
            let w = word & !LEAF;
            Child::Leaf {
                first: w >> 3,
                count: w & 7,
            }
        }
    }
}

/// Eight children: boxes as `bounds[2 * axis + side][lane]` (side 0 = min, 1 = max), and one
/// child word per lane.
#[derive(Debug, Clone)]
#[repr(C, align(64))]
pub struct Node {
    pub bounds: [[f32; WIDTH]; 6],
    pub child: [u32; WIDTH],
}

/// The flattened tree; `nodes[0]` is the root.
#[derive(Debug, Clone)]
pub struct WideBvh {
    pub nodes: Vec<Node>,
    pub packets: Vec<TrianglePacket>,
}

impl WideBvh {
    /// Flatten `bvh2` (whose leaves index the accelerator's primitives through
    /// `bvh2.primitive_indices`, so leaf `first_index..first_index + prim_count` is a range of
    /// the reordered list). Each node takes a BVH2 node's two children and keeps opening the
    /// inner child of largest surface area until it has eight (the usual BVH2-to-BVH8 collapse).
    /// `triangle(k)` is primitive `k`'s triangle, if it is one.
    pub fn new(bvh2: &Bvh2, triangle: impl Fn(usize) -> Option<Triangle>) -> Self {
        assert!(
            bvh2.primitive_indices.len() < (1 << 27),
            "too many primitives for a leaf word"
        );
        let mut nodes = vec![EMPTY_NODE];
        let mut packets = Vec::new();
        let mut work = vec![(0usize, 0usize)];
        while let Some((b, w)) = work.pop() {
            let mut kids = Vec::with_capacity(WIDTH);
            if bvh2.nodes[b].is_leaf() {
                kids.push(b);
            } else {
                let first = bvh2.nodes[b].first_index as usize;
                kids.extend([first, first + 1]);
            }
            while kids.len() < WIDTH {
                let open = (0..kids.len())
                    .filter(|&i| !bvh2.nodes[kids[i]].is_leaf())
                    .max_by(|&i, &j| {
                        let area = |k: usize| bvh2.nodes[kids[k]].aabb().half_area();
                        area(i).total_cmp(&area(j))
                    });
                let Some(i) = open else { break };
                let first = bvh2.nodes[kids[i]].first_index as usize;
                kids[i] = first;
                kids.push(first + 1);
            }
            for (slot, &c) in kids.iter().enumerate() {
                let cn = &bvh2.nodes[c];
                let word = if cn.is_leaf() {
                    let (first, count) = (cn.first_index, cn.prim_count);
                    let tris: Option<Vec<Triangle>> = (first as usize..(first + count) as usize)
                        .map(&triangle)
                        .collect();
                    match tris {
                        Some(tris) if tris.len() <= LANES && packets.len() < (1 << 30) => {
                            packets.push(TrianglePacket::new(&tris, first));
                            LEAF | PACKET | (packets.len() as u32 - 1)
                        }
                        _ => {
                            assert!(count <= MAX_LEAF, "leaf of {count} primitives");
                            LEAF | (first << 3) | count
                        }
                    }
                } else {
                    nodes.push(EMPTY_NODE);
                    work.push((c, nodes.len() - 1));
                    nodes.len() as u32 - 1
                };
                let n = &mut nodes[w];
                n.child[slot] = word;
                let bb = cn.aabb();
                for axis in 0..3 {
                    n.bounds[2 * axis][slot] = bb.min[axis];
                    n.bounds[2 * axis + 1][slot] = bb.max[axis];
                }
            }
        }
        WideBvh { nodes, packets }
    }
}

/// A node with every slot empty.
const EMPTY_NODE: Node = Node {
    bounds: [
        [f32::INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
        [f32::INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
        [f32::INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
    ],
    child: [EMPTY; WIDTH],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn child_words_round_trip() {
        assert_eq!(Child::decode(7), Child::Node(7));
        let w = LEAF | (12345 << 3) | 4;
        assert_eq!(
            Child::decode(w),
            Child::Leaf {
                first: 12345,
                count: 4
            }
        );
        assert_eq!(Child::decode(LEAF | PACKET | 99), Child::Packet(99));
    }
}
