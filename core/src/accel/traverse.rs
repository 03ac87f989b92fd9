//! Front-to-back traversal of a [`WideBvh`]: one 8-lane slab test per node (`slab`), the
//! children hit sorted by entry distance, and a short stack that skips entries the ray's
//! shrinking `tmax` has passed. The leaf callback decides what a leaf
//! means (nearest hit, any hit, every hit) by the `tmax` it returns.

pub(crate) use super::slab::TraversalRay;
use super::slab::{FAR_SCALE, slab8};
use super::wide::{Child, Node, WIDTH, WideBvh};
use crate::math::Ray;
use std::mem::MaybeUninit;

/// Start loading a child that will be visited soon (boxes hit by incoherent rays are rarely
/// in cache, and the wait for them dominates traversal).
#[inline(always)]
pub(crate) fn prefetch(bvh: &WideBvh, word: u32) {
    match Child::decode(word) {
        Child::Node(i) => crate::math::prefetch(&bvh.nodes[i as usize]),
        Child::Packet(p) => crate::math::prefetch(&bvh.packets[p as usize]),
        Child::Leaf { .. } => {}
    }
}

/// Entries kept inline; deeper trees spill to the heap (never for sane inputs).
const INLINE: usize = 64;

/// The traversal stack: child words with their entry t. Entries below `len` are initialised.
pub(crate) struct Stack {
    inline: [MaybeUninit<(u32, f32)>; INLINE],
    len: usize,
    spill: Vec<(u32, f32)>,
}

impl Stack {
    /// An empty stack (nothing on the heap until it spills).
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Stack {
            inline: [const { MaybeUninit::uninit() }; INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    /// Push an entry (onto the heap past [`INLINE`] entries).
    #[inline(always)]
    pub(crate) fn push(&mut self, e: (u32, f32)) {
        if self.len < INLINE {
            self.inline[self.len].write(e);
        } else {
            self.spill.push(e);
        }
        self.len += 1;
    }

    /// The child of the last entry pushed whose box the ray still reaches, its entry t within
    /// `tmax` (scaled up by [`FAR_SCALE`], as the slab test's exit is), the entries above it
    /// discarded; `None` when none is left.
    #[inline(always)]
    pub(crate) fn pop_within(&mut self, tmax: f32) -> Option<u32> {
        while let Some((c, t0)) = self.pop() {
            if t0 <= tmax * FAR_SCALE {
                return Some(c);
            }
        }
        None
    }

    /// The last entry pushed, taken off; `None` when empty.
    #[inline(always)]
    fn pop(&mut self) -> Option<(u32, f32)> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        if self.len < INLINE {
            // SAFETY: entry `len` (below the old `len`) was written by `push`.
            Some(unsafe { self.inline[self.len].assume_init() })
        } else {
            self.spill.pop()
        }
    }
}

/// What to do at a leaf: given the leaf and the current `tmax`, return the new `tmax` (smaller
/// after a hit; below `tmin`, e.g. −∞, to stop).
pub(crate) trait Visit {
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32;
}

impl<F: FnMut(Child, f32) -> f32> Visit for F {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        self(leaf, t_max)
    }
}

/// Visit the leaves the ray may meet within `[tmin, tmax]`: the lone leaf of a one-leaf tree
/// directly (its box, which holds every primitive, would be the only test the traversal
/// skips; the leaf's own tests decide), the leaves of a one-node tree by [`visit_root`], else
/// by [`traverse`].
#[inline(always)]
pub(crate) fn visit_leaves<const AVX: bool>(
    bvh: &WideBvh,
    ray: &Ray,
    tmin: f32,
    tmax: f32,
    visit: &mut impl Visit,
) {
    match bvh.lone_leaf {
        Some(leaf) => {
            visit.leaf(leaf, tmax);
        }
        None if bvh.nodes.len() == 1 => {
            visit_root::<AVX>(bvh, &TraversalRay::new(ray), tmin, tmax, visit)
        }
        None => traverse::<AVX>(bvh, &TraversalRay::new(ray), tmin, tmax, visit),
    }
}

/// [`traverse`] of a tree that is one node over leaves: the root's slab test, then its
/// leaves hit, in the order `traverse` visits them (nearest entry first, equal entries by
/// lane, as [`descend`] sorts them; each only while its entry is within `tmax`, as
/// [`Stack::pop_within`] checks, which the first, hit within `tmax`, always is), without the
/// stack. The entries of the lanes hit are never NaN (the slab test's `max` with `tmin`
/// replaces one, and its ordered compare rejects one), so they sort as the traversal's do,
/// and once one is past `tmax` so are all later ones.
#[inline(always)]
fn visit_root<const AVX: bool>(
    bvh: &WideBvh,
    r: &TraversalRay,
    tmin: f32,
    mut tmax: f32,
    visit: &mut impl Visit,
) {
    let node = &bvh.nodes[0];
    let mut entry = [0.0; WIDTH];
    let mut mask = slab8::<AVX>(node, r, tmin, tmax, &mut entry);
    while mask != 0 {
        let mut near = mask.trailing_zeros() as usize;
        let mut rest = mask & (mask - 1);
        while rest != 0 {
            let l = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            if entry[l] < entry[near] {
                near = l;
            }
        }
        mask &= !(1 << near);
        // As `pop_within` keeps an entry.
        let within = entry[near] <= tmax * FAR_SCALE;
        if !within {
            return;
        }
        tmax = visit.leaf(Child::decode(node.child[near]), tmax);
        if tmax < tmin {
            return;
        }
    }
}

/// Visit the leaves the ray may meet within `[tmin, tmax]`, nearest box first. `AVX` selects
/// the 8-wide AVX slab test; it must be `true` only in code compiled for AVX2 (`dispatch`).
#[inline(always)]
pub(crate) fn traverse<const AVX: bool>(
    bvh: &WideBvh,
    r: &TraversalRay,
    tmin: f32,
    mut tmax: f32,
    visit: &mut impl Visit,
) {
    let mut stack = Stack::new();
    let mut cur = 0u32;
    'visit: loop {
        match Child::decode(cur) {
            Child::Node(i) => {
                let node = &bvh.nodes[i as usize];
                let mut entry = [0.0; WIDTH];
                let mask = slab8::<AVX>(node, r, tmin, tmax, &mut entry);
                if let Some(c) = descend(bvh, node, mask, &entry, &mut stack) {
                    cur = c;
                    continue 'visit;
                }
            }
            l => {
                tmax = visit.leaf(l, tmax);
                if tmax < tmin {
                    return;
                }
            }
        }
        match stack.pop_within(tmax) {
            Some(c) => cur = c,
            None => return,
        }
    }
}

/// After a node's slab test: the child to visit next, the nearest (least entry t) of those in
/// `mask`, with the others pushed onto `stack`, farthest first, each prefetched; `None` if the
/// ray hits no child.
#[inline(always)]
pub(crate) fn descend(
    bvh: &WideBvh,
    node: &Node,
    mut mask: u32,
    entry: &[f32; WIDTH],
    stack: &mut Stack,
) -> Option<u32> {
    if mask == 0 {
        return None;
    }
    let first = mask.trailing_zeros() as usize;
    mask &= mask - 1;
    if mask == 0 {
        return Some(node.child[first]);
    }
    if mask & (mask - 1) == 0 {
        // Two (the common case), ordered as the sort below orders them: the later lane
        // first only if strictly nearer.
        let second = mask.trailing_zeros() as usize;
        let (near, far) = if entry[second] < entry[first] {
            (second, first)
        } else {
            (first, second)
        };
        prefetch(bvh, node.child[far]);
        stack.push((node.child[far], entry[far]));
        return Some(node.child[near]);
    }
    // Three or more: sort by entry t (insertion sort of at most 8), push all but the nearest,
    // farthest first.
    let mut items = [(0u32, 0.0f32); WIDTH];
    items[0] = (node.child[first], entry[first]);
    let mut n = 1;
    while mask != 0 {
        let l = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let item = (node.child[l], entry[l]);
        let mut j = n;
        while j > 0 && items[j - 1].1 > item.1 {
            items[j] = items[j - 1];
            j -= 1;
        }
        items[j] = item;
        n += 1;
    }
    for &item in items[1..n].iter().rev() {
        prefetch(bvh, item.0);
        stack.push(item);
    }
    Some(items[0].0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;
    use glam::Vec3A;

    /// A tree that is one node over leaves is visited without the stack (`visit_root`) exactly
    /// as `traverse` visits it: the same leaves in the same order, each handed the same tmax,
    /// on rays from all around and from inside boxes, with a visitor that shrinks tmax at some
    /// leaves (so later leaves are culled) and stops at others by returning the float just
    /// below tmin (so a leaf entered at tmin, from inside its box, would still pass the cull).
    /// The node's eight boxes come in pairs with the same lower corner (four pairs along x), so
    /// rays along x enter both of a pair at the same t (ties, which the lane order breaks).
    #[test]
    fn a_one_node_tree_is_visited_in_the_traversals_order() {
        let mut node = Node {
            bounds: [[0.0; WIDTH]; 6],
            child: [0; WIDTH],
        };
        let pair_x = |l: usize| (l / 2) as f32 * 2.0 - 3.0;
        for l in 0..WIDTH {
            let (x, odd) = (pair_x(l), (l % 2) as f32);
            let lo = [x - 0.5, -0.5, -1.0];
            let hi = [x + 0.5 + 0.2 * odd, 0.5, 1.0 + 0.3 * odd];
            for a in 0..3 {
                node.bounds[2 * a][l] = lo[a];
                node.bounds[2 * a + 1][l] = hi[a];
            }
            node.child[l] = Child::leaf_word(l as u32, 1);
        }
        let bvh = WideBvh {
            nodes: vec![node],
            packets: Vec::new(),
            lone_leaf: None,
            packets_only: false,
        };
        const T_MIN: f32 = 0.25;
        /// The leaves visited with the tmax each was handed, the ray's seed, the last tmax
        /// returned.
        struct Log(Vec<(Child, u32)>, u64, f32);
        impl Visit for Log {
            fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
                self.0.push((leaf, t_max.to_bits()));
                let h = crate::sampling::splitmix64(self.1 ^ self.0.len() as u64);
                self.2 = match h % 5 {
                    0 => f32::from_bits(T_MIN.to_bits() - 1),
                    1 | 2 => t_max.min(4.0 + (h % 800) as f32 * 0.01),
                    _ => t_max,
                };
                self.2
            }
        }
        let mut rng = SampleRng::new(51, 0, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let (mut visits, mut culled, mut stopped, mut ties) = (0, 0, 0, 0);
        for i in 0..20_000u64 {
            // Along x from either side (through the shared planes), from inside a pair of
            // boxes (both entered at tmin), or from anywhere.
            let (o, d) = match i % 4 {
                0 => (
                    Vec3A::new(-9.0, 0.2 * r(), 2.0 * r()),
                    Vec3A::new(1.0, 0.0, 0.02 * r()),
                ),
                1 => (
                    Vec3A::new(9.0, 0.2 * r(), 2.0 * r()),
                    Vec3A::new(-1.0, 0.0, 0.02 * r()),
                ),
                2 => (
                    Vec3A::new(pair_x(i as usize % WIDTH) + 0.2 * r(), 0.2 * r(), 0.5 * r()),
                    Vec3A::new(r(), 0.3 * r(), r()),
                ),
                _ => {
                    let o = Vec3A::new(9.0 * r(), 3.0 * r(), 9.0 * r());
                    (o, Vec3A::new(3.0 * r(), 0.3 * r(), 2.0 * r()) - o)
                }
            };
            let tr = TraversalRay::new(&Ray::new(o, d));
            let log = || Log(Vec::new(), i, f32::INFINITY);
            let (mut root, mut full) = (log(), log());
            visit_root::<false>(&bvh, &tr, T_MIN, f32::INFINITY, &mut root);
            traverse::<false>(&bvh, &tr, T_MIN, f32::INFINITY, &mut full);
            assert_eq!(root.0, full.0, "ray {i}");
            let mut entry = [0.0; WIDTH];
            let hit = slab8::<false>(&bvh.nodes[0], &tr, T_MIN, f32::INFINITY, &mut entry);
            visits += root.0.len();
            if root.0.len() < hit.count_ones() as usize {
                if root.2 < T_MIN {
                    stopped += 1;
                } else {
                    culled += 1;
                }
            }
            let lanes: Vec<usize> = (0..WIDTH).filter(|&l| hit & (1 << l) != 0).collect();
            let tie = |&a: &usize| lanes.iter().any(|&b| b != a && entry[b] == entry[a]);
            ties += lanes.iter().any(tie) as u32;
        }
        assert!(
            visits > 10_000 && culled > 1_000 && stopped > 1_000 && ties > 1_000,
            "{visits} leaf visits, {culled} rays culled, {stopped} stopped early, {ties} with tied entries"
        );
    }

    /// Deeper than the inline part, the stack spills to the heap and still pops last-in,
    /// first-out across the boundary.
    #[test]
    fn stack_pops_in_reverse_across_the_inline_boundary() {
        let mut stack = Stack::new();
        let n = INLINE as u32 + 5;
        for i in 0..n {
            stack.push((i, i as f32));
        }
        for i in (0..n).rev() {
            assert_eq!(stack.pop(), Some((i, i as f32)));
        }
        assert_eq!(stack.pop(), None);
    }
}
