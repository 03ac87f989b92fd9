//! Front-to-back traversal of a [`WideBvh`]: one 8-lane slab test per node (plain f32 loops
//! that LLVM turns into SSE), the children hit sorted by entry distance, and a short stack that
//! skips entries the ray's shrinking `tmax` has passed. The leaf callback decides what a leaf
//! means (nearest hit, any hit, every hit) by the `tmax` it returns.

use super::wide::{Child, Node, WIDTH, WideBvh};
use crate::math::Ray;
use std::mem::MaybeUninit;

/// Per-ray constants of the slab test.
#[derive(Debug, Clone, Copy)]
pub struct TraversalRay {
    org: [f32; 3],
    inv: [f32; 3],
    /// Row of `Node::bounds` holding each axis's entry (near) and exit (far) planes.
    near: [usize; 3],
    far: [usize; 3],
}

/// Relative size below which a direction component is treated as zero by the traversal.
const TINY_SLOPE: f32 = 1.0 / 1_099_511_627_776.0;

/// Exit distances (and the `tmax` a box's entry is compared with) are scaled up by this
/// (≥ 1 + 2γ(3), pbrt-v4 §6.8.2) so that the rounding of `(plane − o) · (1/d)` never culls a box
/// the ray touches.
const FAR_SCALE: f32 = 1.0 + 4.0 * f32::EPSILON;

impl TraversalRay {
    /// A direction component below `2⁻⁴⁰ max|dᵢ|` gets the inverse `±2⁴⁰ / max|dᵢ|`: a drift
    /// far below the boxes' padding, and still finite (so `0 · (1/d)` is never NaN). Its sign
    /// follows `c < 0`, so `−0` counts as positive.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let floor = (d.abs().max_element() * TINY_SLOPE).max(f32::MIN_POSITIVE);
        let inv = |c: f32| {
            let i = if c.abs() > floor {
                1.0 / c
            } else if c < 0.0 {
                -1.0 / floor
            } else {
                1.0 / floor
            };
            i.clamp(-f32::MAX, f32::MAX)
        };
        let inv = [inv(d.x), inv(d.y), inv(d.z)];
        let side = |a: usize| (inv[a] < 0.0) as usize;
        TraversalRay {
            org: [ray.origin.x, ray.origin.y, ray.origin.z],
            inv,
            near: [0, 1, 2].map(|a| 2 * a + side(a)),
            far: [0, 1, 2].map(|a| 2 * a + 1 - side(a)),
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// Mask of the children whose box the ray meets within `[tmin, tmax]`, and their entry t:
/// SSE2 (baseline on x86-64), the same operations as the portable version, so the same bits.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn slab8(node: &Node, r: &TraversalRay, tmin: f32, tmax: f32, entry: &mut [f32; WIDTH]) -> u32 {
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86-64 baseline; `Node` is 64-byte aligned and each bounds
    // row is 32 bytes, so every 4-lane load is 16-byte aligned and in bounds; `entry` has 8
    // lanes.
    unsafe {
        let b = &node.bounds;
        let o = r.org.map(|c| _mm_set1_ps(c));
        let inv = r.inv.map(|c| _mm_set1_ps(c));
        let (lo, hi, scale) = (_mm_set1_ps(tmin), _mm_set1_ps(tmax), _mm_set1_ps(FAR_SCALE));
        let mut mask = 0;
        for h in 0..2 {
            let t = |row: usize, a: usize| {
                let plane = _mm_load_ps(b[row].as_ptr().add(4 * h));
                _mm_mul_ps(_mm_sub_ps(plane, o[a]), inv[a])
            };
            let t0 = _mm_max_ps(
                _mm_max_ps(t(r.near[0], 0), t(r.near[1], 1)),
                t(r.near[2], 2),
            );
            let t1 = _mm_min_ps(_mm_min_ps(t(r.far[0], 0), t(r.far[1], 1)), t(r.far[2], 2));
            let t0 = _mm_max_ps(t0, lo);
            _mm_storeu_ps(entry.as_mut_ptr().add(4 * h), t0);
            let t1 = _mm_mul_ps(_mm_min_ps(t1, hi), scale);
            mask |= (_mm_movemask_ps(_mm_cmple_ps(t0, t1)) as u32) << (4 * h);
        }
        mask
    }
}

/// Portable version of the SSE2 slab test above.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn slab8(node: &Node, r: &TraversalRay, tmin: f32, tmax: f32, entry: &mut [f32; WIDTH]) -> u32 {
    let b = &node.bounds;
    let (nx, ny, nz) = (&b[r.near[0]], &b[r.near[1]], &b[r.near[2]]);
    let (fx, fy, fz) = (&b[r.far[0]], &b[r.far[1]], &b[r.far[2]]);
    let [ox, oy, oz] = r.org;
    let [ix, iy, iz] = r.inv;
    let mut hit = [false; WIDTH];
    for l in 0..WIDTH {
        let t0 = max(max((nx[l] - ox) * ix, (ny[l] - oy) * iy), (nz[l] - oz) * iz);
        let t1 = min(min((fx[l] - ox) * ix, (fy[l] - oy) * iy), (fz[l] - oz) * iz);
        let t0 = max(t0, tmin);
        entry[l] = t0;
        hit[l] = t0 <= min(t1, tmax) * FAR_SCALE;
    }
    hit.iter()
        .enumerate()
        .fold(0, |m, (l, &h)| m | ((h as u32) << l))
}

/// Start loading a child that will be visited soon (boxes hit by incoherent rays are rarely
/// in cache, and the wait for them dominates traversal).
#[inline(always)]
fn prefetch(bvh: &WideBvh, word: u32) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let (ptr, bytes) = match Child::decode(word) {
            Child::Node(i) => (&bvh.nodes[i as usize] as *const Node as *const i8, 256),
            Child::Packet(p) => (
                &bvh.packets[p as usize] as *const _ as *const i8,
                std::mem::size_of::<crate::geometry::TrianglePacket>(),
            ),
            Child::Leaf { .. } => return,
        };
        let mut off = 0;
        while off < bytes {
            // SAFETY: a prefetch never faults; the address is inside the element.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(ptr.wrapping_add(off)) };
            off += 64;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (bvh, word);
}

/// Entries kept inline; deeper trees spill to the heap (never for sane inputs).
const INLINE: usize = 64;

/// The traversal stack: child words with their entry t. Entries below `len` are initialised.
struct Stack {
    inline: [MaybeUninit<(u32, f32)>; INLINE],
    len: usize,
    spill: Vec<(u32, f32)>,
}

impl Stack {
    #[inline(always)]
    fn push(&mut self, e: (u32, f32)) {
        if self.len < INLINE {
            self.inline[self.len].write(e);
        } else {
            self.spill.push(e);
        }
        self.len += 1;
    }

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
pub trait Visit {
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32;
}

impl<F: FnMut(Child, f32) -> f32> Visit for F {
    #[inline(always)]
    fn leaf(&mut self, leaf: Child, t_max: f32) -> f32 {
        self(leaf, t_max)
    }
}

/// Visit the leaves the ray may meet within `[tmin, tmax]`, nearest box first.
#[inline(always)]
pub fn traverse(bvh: &WideBvh, r: &TraversalRay, tmin: f32, mut tmax: f32, visit: &mut impl Visit) {
    let mut stack = Stack {
        inline: [const { MaybeUninit::uninit() }; INLINE],
        len: 0,
        spill: Vec::new(),
    };
    let mut cur = 0u32;
    'visit: loop {
        match Child::decode(cur) {
            Child::Node(i) => {
                let node = &bvh.nodes[i as usize];
                let mut entry = [0.0; WIDTH];
                let mut mask = slab8(node, r, tmin, tmax, &mut entry);
                if mask != 0 {
                    let first = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    if mask == 0 {
                        cur = node.child[first];
                        continue 'visit;
                    }
                    // Two or more: sort by entry t (insertion sort of at most 8), push all
                    // but the nearest, farthest first.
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
                    cur = items[0].0;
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
        while let Some((c, t0)) = stack.pop() {
            if t0 <= tmax * FAR_SCALE {
                cur = c;
                continue 'visit;
            }
        }
        return;
    }
}
