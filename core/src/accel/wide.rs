//! The BVH that snell traverses: obvhs builds a binary BVH (PLOC, reinsertion, SAH leaf
//! collapse), and this module flattens it into 8-wide nodes (which BVH2 nodes become wide
//! nodes is chosen by dynamic programming for the least total node area, [`Collapse`]) with
//! the children's boxes as f32 structure-of-arrays (one `[f32; 8]` per axis and side), so one
//! slab test covers all eight children in a few vector instructions. The binary tree (which
//! primitives share a leaf, how subtrees nest) is obvhs's; which of its nodes become wide
//! nodes, the wide layout and the traversal are ours.
//!
//! Child boxes are obvhs's exact BVH2 boxes (unions of the padded primitive boxes). Leaves hold
//! 1–4 consecutive primitives of the accelerator's list; a leaf of triangles only is kept as a
//! SoA [`TrianglePacket`], tested four lanes at a time (the watertight test itself in the AVX2
//! copy of the queries; in the baseline copy a conservative filter that picks the lanes that
//! need the scalar test).

use super::huge::in_huge_pages;
use crate::geometry::{LANES, Triangle, TrianglePacket};
use obvhs::bvh2::Bvh2;

/// Children per node.
pub(crate) const WIDTH: usize = 8;

/// Tag of a child word that is a leaf (otherwise it is an internal node's index).
const LEAF: u32 = 1 << 31;
/// Tag (with [`LEAF`]) of a leaf stored as a triangle packet: the low bits index `packets`.
const PACKET: u32 = 1 << 30;
/// Most primitives in a leaf (obvhs's leaf collapse is asked for no more).
pub(crate) const MAX_LEAF: u32 = 4;
/// The child word of an empty slot (its box is empty, so the slab test never reports it).
pub(crate) const EMPTY: u32 = u32::MAX;

/// What a child word refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Child {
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
    /// The word of a leaf of `count` primitives from `first`.
    pub(crate) fn leaf_word(first: u32, count: u32) -> u32 {
        LEAF | (first << 3) | count
    }

    #[inline(always)]
    pub(crate) fn decode(word: u32) -> Child {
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
pub(crate) struct Node {
    pub(crate) bounds: [[f32; WIDTH]; 6],
    pub(crate) child: [u32; WIDTH],
}

/// The flattened tree; `nodes[0]` is the root.
#[derive(Debug, Clone)]
pub(crate) struct WideBvh {
    pub(crate) nodes: Vec<Node>,
    pub(crate) packets: Vec<TrianglePacket>,
    /// The only leaf, when the whole tree is one leaf under the root (in practice a scene of
    /// one bounded primitive, e.g. beside a plane): a traversal would test the root's one box
    /// and then this leaf, so queries visit it directly (`traverse::visit_leaves`).
    pub(crate) lone_leaf: Option<Child>,
    /// Whether every leaf is a [`TrianglePacket`]: with nothing nested beside the tree, a
    /// plain mesh (`Accel::mesh`), whose queries take the triangles-only visitors of `query`.
    pub(crate) packets_only: bool,
}

impl WideBvh {
    /// Flatten `bvh2` (whose leaves index the accelerator's primitives through
    /// `bvh2.primitive_indices`, so leaf `first_index..first_index + prim_count` is a range of
    /// the reordered list). Which BVH2 nodes become 8-wide nodes is chosen by [`Collapse`]
    /// (least total surface area of the wide nodes, so fuller nodes and fewer of them).
    /// `triangle(k)` is primitive `k`'s triangle, if it is one.
    pub(crate) fn new(bvh2: &Bvh2, triangle: impl Fn(usize) -> Option<Triangle>) -> Self {
        assert!(
            bvh2.primitive_indices.len() < (1 << 27),
            "too many primitives for a leaf word"
        );
        let mut nodes = vec![EMPTY_NODE];
        let mut packets = Vec::new();
        let mut packets_only = true;
        let plan = Collapse::new(bvh2);
        let mut work = vec![(0usize, 0usize)];
        let mut kids = Vec::with_capacity(WIDTH);
        while let Some((b, w)) = work.pop() {
            kids.clear();
            if bvh2.nodes[b].is_leaf() {
                kids.push(b);
            } else {
                plan.children(bvh2, b, &mut kids);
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
                            packets_only = false;
                            Child::leaf_word(first, count)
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
        let root = &nodes[0].child;
        let lone_leaf = match root.iter().filter(|&&w| w != EMPTY).count() {
            1 if nodes.len() == 1 => Some(Child::decode(root[0])),
            _ => None,
        };
        WideBvh {
            nodes: in_huge_pages(nodes),
            packets: in_huge_pages(packets),
            lone_leaf,
            packets_only,
        }
    }
}

/// The choice of which BVH2 inner nodes become wide nodes, by dynamic programming over the
/// tree (the exact version of the collapse in Ylitie, Karras and Laine 2017, "Efficient
/// Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", with fixed leaves). The
/// leaves are obvhs's whatever the choice, and a leaf is tested only when its own box is hit,
/// so only the wide nodes' share of the SAH cost depends on it: the sum over them of their
/// surface area. `cost[n][j - 1]` is the least such sum for BVH2 subtree `n` put into at most
/// `j` child slots of its parent (one slot: `n` itself, a wide node unless it is a leaf; more:
/// either that, or its two subtrees sharing the slots). The greedy collapse (keep opening the
/// largest inner child until eight slots are full) leaves many nearly empty nodes near the
/// leaves, where subtrees have fewer than eight leaves; this one opens them into their parents.
struct Collapse {
    cost: Vec<[f64; WIDTH]>,
}

impl Collapse {
    fn new(bvh2: &Bvh2) -> Self {
        let mut cost = vec![[0.0; WIDTH]; bvh2.nodes.len()];
        // Children before parents: reverse of a preorder.
        let mut order = Vec::with_capacity(bvh2.nodes.len());
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            order.push(n);
            if !bvh2.nodes[n].is_leaf() {
                let first = bvh2.nodes[n].first_index as usize;
                stack.extend([first, first + 1]);
            }
        }
        for &n in order.iter().rev() {
            let node = &bvh2.nodes[n];
            if node.is_leaf() {
                continue;
            }
            let (l, r) = (node.first_index as usize, node.first_index as usize + 1);
            let split = |j: usize| {
                (1..j)
                    .map(|k| cost[l][k - 1] + cost[r][j - k - 1])
                    .fold(f64::INFINITY, f64::min)
            };
            let wide = f64::from(node.aabb().half_area()) + split(WIDTH);
            let mut c = [wide; WIDTH];
            for (j, c) in c.iter_mut().enumerate().skip(1) {
                *c = c.min(split(j + 1));
            }
            cost[n] = c;
        }
        Collapse { cost }
    }

    /// How to share `j` (≥ 2) slots between inner node `n`'s subtrees: the left one's share.
    fn split(&self, bvh2: &Bvh2, n: usize, j: usize) -> usize {
        let l = bvh2.nodes[n].first_index as usize;
        let mut best = (f64::INFINITY, 1);
        for k in 1..j {
            let c = self.cost[l][k - 1] + self.cost[l + 1][j - k - 1];
            if c < best.0 {
                best = (c, k);
            }
        }
        best.1
    }

    /// The children (BVH2 node indices, at most [`WIDTH`]) of the wide node made of inner
    /// node `n`, appended to `out`.
    fn children(&self, bvh2: &Bvh2, n: usize, out: &mut Vec<usize>) {
        let k = self.split(bvh2, n, WIDTH);
        let l = bvh2.nodes[n].first_index as usize;
        self.emit(bvh2, l, k, out);
        self.emit(bvh2, l + 1, WIDTH - k, out);
    }

    /// Subtree `n` in at most `j` slots: `n` itself, or its subtrees' shares.
    fn emit(&self, bvh2: &Bvh2, n: usize, j: usize, out: &mut Vec<usize>) {
        let node = &bvh2.nodes[n];
        let own = self.cost[n][0];
        if node.is_leaf() || j == 1 || self.cost[n][j - 1] >= own {
            out.push(n);
            return;
        }
        let k = self.split(bvh2, n, j);
        let l = node.first_index as usize;
        self.emit(bvh2, l, k, out);
        self.emit(bvh2, l + 1, j - k, out);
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

    /// Wide nodes and their total surface area (the cost the collapse minimises) for the
    /// greedy collapse: keep opening the inner child of largest area until eight slots are full.
    fn greedy(bvh2: &Bvh2) -> (usize, f64) {
        let (mut nodes, mut area) = (0, 0.0);
        let mut work = vec![0usize];
        while let Some(b) = work.pop() {
            nodes += 1;
            area += f64::from(bvh2.nodes[b].aabb().half_area());
            let first = bvh2.nodes[b].first_index as usize;
            let mut kids = vec![first, first + 1];
            while kids.len() < WIDTH {
                let open = (0..kids.len())
                    .filter(|&i| !bvh2.nodes[kids[i]].is_leaf())
                    .max_by(|&i, &j| {
                        let a = |k: usize| bvh2.nodes[kids[k]].aabb().half_area();
                        a(i).total_cmp(&a(j))
                    });
                let Some(i) = open else { break };
                let first = bvh2.nodes[kids[i]].first_index as usize;
                kids[i] = first;
                kids.push(first + 1);
            }
            work.extend(kids.iter().filter(|&&k| !bvh2.nodes[k].is_leaf()));
        }
        (nodes, area)
    }

    /// On the benchmark's icosphere: every primitive is in exactly one leaf, and the collapse
    /// costs no more than the greedy one (it is optimal for that cost) and makes fewer nodes.
    #[test]
    fn collapse_covers_every_primitive_and_beats_greedy() {
        let mesh = crate::scene::mesh::load_obj(
            std::path::Path::new(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../fixtures/meshes/icosphere.obj"
            )),
            "mesh",
        )
        .unwrap();
        let tris: Vec<Triangle> = mesh
            .indices
            .iter()
            .map(|t| {
                Triangle::new(
                    mesh.positions[t[0] as usize],
                    mesh.positions[t[1] as usize],
                    mesh.positions[t[2] as usize],
                )
            })
            .collect();
        let aabbs: Vec<_> = tris.iter().map(|t| super::super::pad(t.bounds())).collect();
        let bvh2 = super::super::build::build_bvh2(&aabbs, MAX_LEAF);
        let wide = WideBvh::new(&bvh2, |k| Some(tris[bvh2.primitive_indices[k] as usize]));
        let mut seen = vec![0u32; tris.len()];
        let mut slots = 0;
        for n in &wide.nodes {
            for &word in &n.child {
                if word == EMPTY {
                    continue;
                }
                slots += 1;
                let range = match Child::decode(word) {
                    Child::Node(_) => continue,
                    Child::Packet(p) => {
                        let p = &wide.packets[p as usize];
                        p.first..p.first + p.lanes.count_ones()
                    }
                    Child::Leaf { first, count } => first..first + count,
                };
                for k in range {
                    seen[k as usize] += 1;
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        let plan = Collapse::new(&bvh2);
        let area = plan.cost[0][0];
        let (g_nodes, g_area) = greedy(&bvh2);
        eprintln!(
            "{} triangles, {} packets: greedy {g_nodes} nodes (fill {:.2}), area {g_area:.1}; \
             now {} nodes (fill {:.2}), area {area:.1}",
            tris.len(),
            wide.packets.len(),
            (g_nodes + wide.packets.len() - 1) as f64 / g_nodes as f64,
            wide.nodes.len(),
            slots as f64 / wide.nodes.len() as f64,
        );
        assert!(area <= g_area * (1.0 + 1e-9));
        assert!(wide.nodes.len() <= g_nodes);
    }
}
