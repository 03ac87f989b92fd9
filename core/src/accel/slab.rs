//! The ray's side of a box test: per-ray constants (inverse direction, which planes are near
//! and far), and the slab test of a node's eight child boxes at once.

use super::wide::{Node, WIDTH};
use crate::math::Ray;

/// Per-ray constants of the slab test.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TraversalRay {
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
pub(crate) const FAR_SCALE: f32 = 1.0 + 4.0 * f32::EPSILON;

impl TraversalRay {
    /// A direction component below `2⁻⁴⁰ max|dᵢ|` gets the inverse `±2⁴⁰ / max|dᵢ|`: a drift
    /// far below the boxes' padding, and still finite (so `0 · (1/d)` is never NaN). Its sign
    /// follows `c < 0`, so `−0` counts as positive.
    #[inline]
    pub(crate) fn new(ray: &Ray) -> Self {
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

#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// Mask of the children whose box the ray meets within `[tmin, tmax]`, and their entry t.
/// On x86-64, SSE2 (the baseline) or, with `AVX` (only in code compiled for AVX2), one 8-wide
/// AVX pass; both do the portable version's operations lane by lane, so give the same bits.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn slab8<const AVX: bool>(
    node: &Node,
    r: &TraversalRay,
    tmin: f32,
    tmax: f32,
    entry: &mut [f32; WIDTH],
) -> u32 {
    if AVX {
        return slab8_avx(node, r, tmin, tmax, entry);
    }
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86-64 baseline; `Node` is 64-byte aligned and each bounds
    // row is 32 bytes, so every 4-lane load is 16-byte aligned and in bounds; `entry` has 8
    // lanes.
    unsafe {
        let b = &node.bounds;
        let o = [
            _mm_set1_ps(r.org[0]),
            _mm_set1_ps(r.org[1]),
            _mm_set1_ps(r.org[2]),
        ];
        let inv = [
            _mm_set1_ps(r.inv[0]),
            _mm_set1_ps(r.inv[1]),
            _mm_set1_ps(r.inv[2]),
        ];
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

/// [`slab8`] in one 8-wide AVX pass. Not a `#[target_feature]` function (those are not
/// inlined): its intrinsics inline once it is itself inlined into the AVX2 variant.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn slab8_avx(node: &Node, r: &TraversalRay, tmin: f32, tmax: f32, entry: &mut [f32; WIDTH]) -> u32 {
    use std::arch::x86_64::*;
    let b = &node.bounds;
    let (o, inv) = (r.org, r.inv);
    // SAFETY: called only (through `slab8::<true>`) in the AVX2 + FMA variant of the queries
    // (`dispatch`), so the CPU has AVX. `Node` is 64-byte aligned and each bounds row is 32 bytes, so the loads are
    // aligned and in bounds; `entry` has 8 lanes.
    unsafe {
        let t = |row: usize, a: usize| {
            let plane = _mm256_load_ps(b[row].as_ptr());
            _mm256_mul_ps(
                _mm256_sub_ps(plane, _mm256_set1_ps(o[a])),
                _mm256_set1_ps(inv[a]),
            )
        };
        let t0 = _mm256_max_ps(
            _mm256_max_ps(t(r.near[0], 0), t(r.near[1], 1)),
            t(r.near[2], 2),
        );
        let t1 = _mm256_min_ps(
            _mm256_min_ps(t(r.far[0], 0), t(r.far[1], 1)),
            t(r.far[2], 2),
        );
        let t0 = _mm256_max_ps(t0, _mm256_set1_ps(tmin));
        _mm256_storeu_ps(entry.as_mut_ptr(), t0);
        let t1 = _mm256_mul_ps(
            _mm256_min_ps(t1, _mm256_set1_ps(tmax)),
            _mm256_set1_ps(FAR_SCALE),
        );
        _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1)) as u32
    }
}

/// Portable version of the slab test above.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn slab8<const AVX: bool>(
    node: &Node,
    r: &TraversalRay,
    tmin: f32,
    tmax: f32,
    entry: &mut [f32; WIDTH],
) -> u32 {
    slab8_portable(node, r, tmin, tmax, entry)
}

/// The slab test lane by lane, for targets without SSE2; built in tests everywhere, where it
/// must give the SSE2 and AVX paths' bits.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn slab8_portable(
    node: &Node,
    r: &TraversalRay,
    tmin: f32,
    tmax: f32,
    entry: &mut [f32; WIDTH],
) -> u32 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleRng;
    use glam::Vec3A;

    /// The portable slab test gives the SSE2 path's mask and entry distances, bit for bit, on
    /// random boxes and rays (some directions with zero components, some boxes behind the ray).
    #[test]
    fn portable_slab_test_matches_the_sse2_path() {
        let mut rng = SampleRng::new(5, 0, 0);
        let mut r = |s: f32| (rng.next_f32() * 2.0 - 1.0) * s;
        let mut hits = 0;
        for i in 0..4_000 {
            let mut node = Node {
                bounds: [[0.0; WIDTH]; 6],
                child: [0; WIDTH],
            };
            for l in 0..WIDTH {
                for a in 0..3 {
                    let (c, h) = (r(2.0), r(1.0).abs());
                    node.bounds[2 * a][l] = c - h;
                    node.bounds[2 * a + 1][l] = c + h;
                }
            }
            let mut d = Vec3A::new(r(1.0), r(1.0), r(1.0));
            if i % 5 == 0 {
                d[i % 3] = 0.0;
            }
            let ray = Ray::new(Vec3A::new(r(3.0), r(3.0), r(3.0)), d);
            let tr = TraversalRay::new(&ray);
            let (mut e_sse, mut e_port) = ([0.0; WIDTH], [0.0; WIDTH]);
            let tmax = if i % 2 == 0 {
                f32::INFINITY
            } else {
                r(4.0).abs()
            };
            let m = slab8::<false>(&node, &tr, 0.0, tmax, &mut e_sse);
            assert_eq!(
                slab8_portable(&node, &tr, 0.0, tmax, &mut e_port),
                m,
                "ray {i}"
            );
            for l in 0..WIDTH {
                if m & (1 << l) != 0 {
                    assert_eq!(e_sse[l].to_bits(), e_port[l].to_bits(), "ray {i} lane {l}");
                }
            }
            hits += m.count_ones();
        }
        assert!(hits > 300, "the rays must hit some boxes: {hits}");
    }
}
