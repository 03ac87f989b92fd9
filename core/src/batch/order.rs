//! Coherent order for a batch of rays: sort them so that rays which will traverse the same
//! part of the BVH are traced one after another, and the nodes and leaves one ray loads are
//! still in cache for the next (Pharr et al. 1997, "Rendering complex scenes with memory-coherent
//! ray tracing"; Moon et al. 2010, "Cache-oblivious ray reordering"). Each ray is traced alone
//! and exactly as in input order, so the answers are the same bits; only the order of the work
//! changes, and the caller writes each answer back to its input position.
//!
//! The key of a ray is its direction octant (3 bits, which decides the traversal's child order
//! and which box planes are near) above the Morton code (Morton 1966; Karras 2012's 10 bits a
//! coordinate) of the point where it enters the batch's bounding box, quantised to a 1024³ grid
//! of that box: rays entering near each other in the same octant meet the same top nodes, and
//! the first leaves on their paths are near each other. A ray that misses the box sorts last
//! (its traversal ends at the root).
//!
//! The key (33 bits) and the ray's index (31 bits) share one `u64`, so the sort (a radix sort of the
//! key bits) is of plain integers and ties fall to input order.
//!
//! A batch whose input order is coherent already (most neighbours share the octant and an entry
//! cell of a 32³ grid, as a camera's rays in scanline order do) is not sorted: its scanlines are
//! more coherent than the Morton order would be, and the sort would only cost.

use super::Query;
use crate::accel::Accel;
use crate::geometry::Aabb;

/// Bits of each coordinate in the Morton code.
const BITS: u32 = 10;

/// The key of a ray that misses the box: the largest of the 33 bits a key has (octant 7's last
/// Morton cell, whose rays it ties with; the index breaks ties).
const MISS: u64 = (1 << (3 * BITS + 3)) - 1;

/// Spread the low 10 bits of `x` three apart (bit `i` to bit `3i`).
fn spread(x: u32) -> u64 {
    let mut x = u64::from(x & 0x3ff);
    x = (x | (x << 16)) & 0x0300_00ff;
    x = (x | (x << 8)) & 0x0300_f00f;
    x = (x | (x << 4)) & 0x030c_30c3;
    x = (x | (x << 2)) & 0x0924_9249;
    x
}

/// The sort key of query `q` against `bounds` (see the module docs).
pub(crate) fn key(q: &Query, bounds: &Aabb) -> u64 {
    let (o, d) = (q.ray.origin, q.ray.dir);
    let inv = d.recip();
    let t0 = (bounds.min - o) * inv;
    let t1 = (bounds.max - o) * inv;
    let near = t0.min(t1).max_element().max(q.range.min);
    let far = t0.max(t1).min_element().min(q.range.max);
    // NaN (a zero component with the origin on a plane) fails the test: such rays sort last.
    if near.partial_cmp(&far).is_none_or(|o| o.is_gt()) {
        return MISS;
    }
    let p = o + d * near;
    let cell = (p - bounds.min) / (bounds.max - bounds.min) * (1 << BITS) as f32;
    let c = |x: f32| (x.max(0.0) as u32).min((1 << BITS) - 1);
    let morton = spread(c(cell.x)) | (spread(c(cell.y)) << 1) | (spread(c(cell.z)) << 2);
    let octant = u64::from(d.x < 0.0) | (u64::from(d.y < 0.0) << 1) | (u64::from(d.z < 0.0) << 2);
    (octant << (3 * BITS)) | morton
}

/// The queries' indices in coherent order against `accel`'s bounds (ties in input order, so
/// the order is a function of the batch and the mesh alone), or `None` where input order is
/// as coherent already ([`already_coherent`]; also when there is no bounded geometry, which
/// every ray misses).
pub fn coherent_order(queries: &[Query], accel: &Accel) -> Option<Vec<u32>> {
    let bounds = &accel.bounds();
    if !bounds.min.cmple(bounds.max).all() {
        return None;
    }
    if already_coherent(queries, bounds) {
        return None;
    }
    // The key's 33 bits above the index's 31: one u64 a ray, sorted without a comparator.
    assert!(queries.len() < 1 << 31, "too many queries to order");
    let keyed: Vec<u64> = queries
        .iter()
        .enumerate()
        .map(|(i, q)| (key(q, bounds) << 31) | i as u64)
        .collect();
    Some(
        radix_sort_keys(keyed)
            .into_iter()
            .map(|k| (k & ((1 << 31) - 1)) as u32)
            .collect(),
    )
}

/// Morton bits below the cell that [`already_coherent`] compares (5 an axis: cells of a 32³
/// grid of the bounds).
const NEAR_BITS: u32 = 15;

/// Fraction of sampled neighbours in one cell above which input order counts as coherent. A
/// camera grid's neighbours enter the bounds a pixel apart (well above 0.9 of its pairs share
/// a cell, misses pairing with misses); two random rays share one of the 8 · 32³ cells with
/// odds below 10⁻⁵, so a random batch scores about the square of its miss fraction.
const COHERENT_PAIRS: f64 = 0.75;

/// Neighbouring pairs [`already_coherent`] samples, evenly spaced through the batch: enough to
/// put the fraction within ±0.05 of the batch's (a binomial standard deviation below 0.016),
/// few enough that a coherent batch costs no key array and no sort.
const SAMPLE_PAIRS: usize = 1024;

/// Whether the queries, in input order, already go where their neighbours go: at least
/// [`COHERENT_PAIRS`] of [`SAMPLE_PAIRS`] neighbouring pairs `(i, i + 1)`, evenly spaced, share
/// the octant and the entry cell of a 32³ grid of `bounds` (or both miss). Sorting such a batch
/// (a camera's rays in scanline order) only costs: the Morton order of entry points is less
/// coherent than the scanlines (benchmarks/RESULTS.md §3).
fn already_coherent(queries: &[Query], bounds: &Aabb) -> bool {
    let n = queries.len();
    if n < 2 {
        return false;
    }
    let pairs = (n - 1).min(SAMPLE_PAIRS);
    let step = (n - 1) / pairs;
    let near = (0..pairs)
        .filter(|&k| {
            let i = k * step;
            (key(&queries[i], bounds) ^ key(&queries[i + 1], bounds)) >> NEAR_BITS == 0
        })
        .count();
    near as f64 >= COHERENT_PAIRS * pairs as f64
}

/// Bits a pass of [`radix_sort_keys`] sorts by: three passes cover the key's 33 bits.
const RADIX: u32 = 11;

/// `packed` (key in bits 31–63 above an index in bits 0–30, indices ascending) sorted by key
/// with ties in index order, which is the order of the packed integers: a least-significant-
/// digit radix sort of the key bits, three stable passes of [`RADIX`] bits (a pass whose digit
/// is the same for every ray is skipped).
fn radix_sort_keys(packed: Vec<u64>) -> Vec<u64> {
    let mask = (1u64 << RADIX) - 1;
    let (mut src, mut dst) = (packed, Vec::new());
    let mut shift = 31;
    while shift < 64 {
        let mut start = vec![0usize; 1 << RADIX];
        for &x in &src {
            start[((x >> shift) & mask) as usize] += 1;
        }
        if !start.contains(&src.len()) {
            let mut sum = 0;
            for c in start.iter_mut() {
                (*c, sum) = (sum, sum + *c);
            }
            dst.resize(src.len(), 0);
            for &x in &src {
                let b = ((x >> shift) & mask) as usize;
                dst[start[b]] = x;
                start[b] += 1;
            }
            std::mem::swap(&mut src, &mut dst);
        }
        shift += RADIX;
    }
    src
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Interval, Ray};
    use glam::Vec3A;

    fn query(o: [f32; 3], d: [f32; 3]) -> Query {
        Query {
            ray: Ray::new(Vec3A::from(o), Vec3A::from(d)),
            range: Interval::forward(),
        }
    }

    fn unit_box() -> Aabb {
        Aabb::new(Vec3A::ZERO, Vec3A::ONE)
    }

    /// The radix sort gives the comparison sort's order on packed keys with many ties, on
    /// keys that share a digit (a skipped pass), and on an empty list.
    #[test]
    fn radix_sort_matches_a_comparison_sort() {
        let mut rng = crate::sampling::SplitMix64::new(3);
        for (n, key_bits) in [(0usize, 33u32), (1, 33), (5000, 33), (5000, 4), (5000, 15)] {
            let packed: Vec<u64> = (0..n as u64)
                .map(|i| ((rng.next_u64() & ((1 << key_bits) - 1)) << 31) | i)
                .collect();
            let mut want = packed.clone();
            want.sort_unstable();
            assert_eq!(
                radix_sort_keys(packed),
                want,
                "{n} rays, {key_bits} key bits"
            );
        }
    }

    /// `spread` puts bit `i` at bit `3i`, as a bit-by-bit loop does.
    #[test]
    fn spread_moves_bit_i_to_bit_3i() {
        for x in [0u32, 1, 2, 3, 0x155, 0x2aa, 0x3ff, 777, 1023] {
            let slow = (0..BITS).fold(0u64, |m, i| m | (u64::from((x >> i) & 1) << (3 * i)));
            assert_eq!(spread(x), slow, "{x:#x}");
        }
    }

    /// The octant is the top of the key, the entry point's Morton code below it: along +x,
    /// rays entering at the box's low corner sort before those entering at its high corner,
    /// every ray along −x after every ray along +x, and rays that miss the box (or whose
    /// interval ends before it) last.
    #[test]
    fn keys_order_octant_then_entry_point_then_misses() {
        let b = unit_box();
        let low = key(&query([-1.0, 0.01, 0.01], [1.0, 0.0, 0.0]), &b);
        let high = key(&query([-1.0, 0.99, 0.99], [1.0, 0.0, 0.0]), &b);
        let back = key(&query([2.0, 0.01, 0.01], [-1.0, 0.0, 0.0]), &b);
        let miss = key(&query([-1.0, 5.0, 0.5], [1.0, 0.0, 0.0]), &b);
        let mut short = query([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
        short.range = Interval::new(0.0, 0.5);
        assert!(
            low < high && high < back && back < miss,
            "{low} {high} {back} {miss}"
        );
        assert_eq!(miss, MISS);
        assert_eq!(key(&short, &b), MISS);
        assert_eq!(low >> (3 * BITS), 0);
        assert_eq!(back >> (3 * BITS), 1);
        // A ray starting inside the box enters where it starts.
        let inside = key(&query([0.001, 0.001, 0.001], [1.0, 1.0, 1.0]), &b);
        assert!(inside < low, "{inside} {low}");
    }

    /// The order is a permutation of the queries, the same on every call, and sorted by key;
    /// on an empty accelerator (no bounds) every ray sorts last, in input order.
    #[test]
    fn coherent_order_is_a_sorted_permutation() {
        let prims = vec![crate::primitive::Prim {
            shape: crate::primitive::Shape::Triangle(crate::geometry::Triangle::new(
                Vec3A::ZERO,
                Vec3A::X,
                Vec3A::Y,
            )),
            material: 0,
            object: 0,
            index: 0,
        }];
        let accel = Accel::build(prims);
        let qs: Vec<Query> = (0..500)
            .map(|k| {
                let a = k as f32 * 0.37;
                query(
                    [a.sin() * 2.0, a.cos() * 2.0, 1.0],
                    [-a.sin(), -a.cos(), -0.5],
                )
            })
            .collect();
        let order = coherent_order(&qs, &accel).expect("a batch that is not coherent");
        let mut seen = order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..500).collect::<Vec<u32>>());
        assert_eq!(Some(&order), coherent_order(&qs, &accel).as_ref());
        let keys: Vec<u64> = order
            .iter()
            .map(|&i| key(&qs[i as usize], &accel.bounds()))
            .collect();
        assert!(keys.windows(2).all(|w| w[0] <= w[1]));
        assert!(keys.iter().any(|&k| k != MISS));
        let empty = Accel::build(Vec::new());
        assert_eq!(coherent_order(&qs, &empty), None);
    }

    /// A camera's rays in scanline order are kept in input order (no sort); the same rays
    /// shuffled, or rays from random points, are sorted.
    #[test]
    fn a_camera_grid_keeps_input_order_and_shuffled_rays_are_sorted() {
        let tri = |a: Vec3A, b: Vec3A, c: Vec3A| crate::primitive::Prim {
            shape: crate::primitive::Shape::Triangle(crate::geometry::Triangle::new(a, b, c)),
            material: 0,
            object: 0,
            index: 0,
        };
        let accel = Accel::build(vec![
            tri(Vec3A::ZERO, Vec3A::X, Vec3A::Y),
            tri(Vec3A::X, Vec3A::ONE, Vec3A::Y),
        ]);
        let side = 256;
        let grid: Vec<Query> = (0..side * side)
            .map(|k| {
                let (i, j) = ((k % side) as f32, (k / side) as f32);
                let target = [
                    1.4 * i / side as f32 - 0.2,
                    1.4 * j / side as f32 - 0.2,
                    0.0,
                ];
                query([0.5, 0.5, 3.0], [target[0] - 0.5, target[1] - 0.5, -3.0])
            })
            .collect();
        assert_eq!(coherent_order(&grid, &accel), None);
        let mut rng = crate::sampling::SplitMix64::new(9);
        let mut shuffled = grid.clone();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        assert!(coherent_order(&shuffled, &accel).is_some());
        let random: Vec<Query> = (0..4096)
            .map(|_| {
                let mut u = || (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
                let o = [u() * 4.0 - 1.5, u() * 4.0 - 1.5, u() * 4.0 - 1.5];
                let t = [u(), u(), 0.0];
                query(o, [t[0] - o[0], t[1] - o[1], t[2] - o[2]])
            })
            .collect();
        assert!(coherent_order(&random, &accel).is_some());
        // One ray, or none, has no neighbours to judge by.
        let b = accel.bounds();
        assert!(!already_coherent(&[], &b) && !already_coherent(&grid[..1], &b));
        assert!(already_coherent(&grid[..2], &b));
    }
}
