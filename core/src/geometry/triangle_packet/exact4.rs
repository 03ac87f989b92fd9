//! The watertight test ([`Triangle::intersect`](crate::geometry::Triangle::intersect)) on the
//! four lanes of a packet at once, for the AVX2 + FMA copy of the queries (`accel::dispatch`),
//! where it takes the place of the conservative filter and of the scalar test of the lanes the
//! filter keeps.
//!
//! Every value is computed with the scalar test's own operations in the scalar test's order:
//! the translation and shear, Kahan's difference of products by fused multiply-adds (which
//! round once, as the scalar `mul_add` does in either copy), the determinant and scaled t as
//! left-to-right sums, one IEEE division, and the same rounding bound on t. So a lane's t,
//! barycentrics and verdict are the scalar test's bits. The two cases the scalar test decides
//! by a fallback go to it, lane by lane: an edge function that is exactly 0 (recomputed in
//! f64) and a t within its own rounding bound (re-checked in f64). A t that is not NaN comes
//! from inputs that are not NaN (each shared vertex coordinate enters an edge function or a
//! z, and each of those enters t), so the bound's `max` of absolute values means what the
//! scalar `f32::max` means there.

use super::{LANES, TrianglePacket};
use crate::geometry::{TriangleHit, WatertightRay};
use crate::math::gamma;
use std::arch::x86_64::*;
use std::cmp::Ordering;

/// A packet's lanes after the 4-wide test at one `t_max`.
pub(super) struct Lanes4 {
    /// Lanes hit below that `t_max`, decided here.
    pub(super) hit: u32,
    /// Lanes with an edge function exactly 0: the scalar test recomputes them in f64.
    on_edge: u32,
    /// Lanes hit with t within its rounding bound: the scalar test re-checks t > 0 in f64.
    near_zero: u32,
    t_scaled: [f32; LANES],
    det: [f32; LANES],
    t: [f32; LANES],
    b1: [f32; LANES],
    b2: [f32; LANES],
}

impl Lanes4 {
    /// Lanes the scalar test must decide.
    #[inline(always)]
    pub(super) fn scalar(&self) -> u32 {
        self.on_edge | self.near_zero
    }

    /// The hit of `lane` (one of [`Lanes4::hit`]) below a `t_max` no greater than the one
    /// tested: the scalar test's checks that depend on `t_max`, with its operations.
    #[inline(always)]
    pub(super) fn below(&self, lane: usize, t_max: f32) -> Option<TriangleHit> {
        let (t_scaled, det, t) = (self.t_scaled[lane], self.det[lane], self.t[lane]);
        if det < 0.0 && t_scaled < t_max * det {
            return None;
        }
        if det > 0.0 && t_scaled > t_max * det {
            return None;
        }
        if t.partial_cmp(&t_max) != Some(Ordering::Less) {
            return None;
        }
        Some(TriangleHit {
            t,
            b1: self.b1[lane],
            b2: self.b2[lane],
        })
    }
}

/// `-x`, as the scalar negation: the sign bit flipped.
#[inline(always)]
fn neg(x: __m128) -> __m128 {
    // SAFETY: SSE2 is part of the x86-64 baseline.
    unsafe { _mm_xor_ps(x, _mm_set1_ps(-0.0)) }
}

/// `|x|`, as `f32::abs`: the sign bit cleared.
#[inline(always)]
fn abs(x: __m128) -> __m128 {
    // SAFETY: SSE2 is part of the x86-64 baseline.
    unsafe { _mm_and_ps(x, _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff))) }
}

/// The larger of three, as `a.max(b).max(c)` on values that are not NaN.
#[inline(always)]
fn max3(a: __m128, b: __m128, c: __m128) -> __m128 {
    // SAFETY: SSE is part of the x86-64 baseline.
    unsafe { _mm_max_ps(_mm_max_ps(a, b), c) }
}

/// `a·b − c·d` as the scalar test's `diff_of_products`.
///
/// # Safety
/// Only in code compiled with FMA, as [`TrianglePacket::exact4`].
#[inline(always)]
unsafe fn diff_of_products(a: __m128, b: __m128, c: __m128, d: __m128) -> __m128 {
    // SAFETY: FMA is there by the caller's contract; SSE is baseline.
    unsafe {
        let cd = _mm_mul_ps(c, d);
        let err = _mm_fmadd_ps(neg(c), d, cd);
        let dop = _mm_fmadd_ps(a, b, neg(cd));
        _mm_add_ps(dop, err)
    }
}

/// Bit mask of a comparison's lanes.
#[inline(always)]
fn bits(m: __m128) -> u32 {
    // SAFETY: SSE is part of the x86-64 baseline.
    unsafe { _mm_movemask_ps(m) as u32 }
}

impl TrianglePacket {
    /// The watertight test of every lane against a ray, below `t_max`; `None` when no lane is
    /// hit nor left to the scalar test (most packets, decided before any t is computed).
    ///
    /// # Safety
    /// Only in code compiled with FMA: the AVX2 + FMA copy of the queries, which `dispatch`
    /// runs only on a CPU that has them.
    #[inline(always)]
    pub(super) unsafe fn exact4(&self, wr: &WatertightRay, t_max: f32) -> Option<Lanes4> {
        // SAFETY: the stores are unaligned ones into local arrays; SSE2 is baseline, and FMA
        // is there by the caller's contract.
        unsafe {
            let [px, py, pz] = self.sheared(wr);
            let e0 = diff_of_products(px[1], py[2], py[1], px[2]);
            let e1 = diff_of_products(px[2], py[0], py[2], px[0]);
            let e2 = diff_of_products(px[0], py[1], py[0], px[1]);
            let zero = _mm_setzero_ps();
            let on_edge = bits(_mm_or_ps(
                _mm_or_ps(_mm_cmpeq_ps(e0, zero), _mm_cmpeq_ps(e1, zero)),
                _mm_cmpeq_ps(e2, zero),
            )) & self.lanes;
            let neg_e = _mm_or_ps(
                _mm_or_ps(_mm_cmplt_ps(e0, zero), _mm_cmplt_ps(e1, zero)),
                _mm_cmplt_ps(e2, zero),
            );
            let pos_e = _mm_or_ps(
                _mm_or_ps(_mm_cmpgt_ps(e0, zero), _mm_cmpgt_ps(e1, zero)),
                _mm_cmpgt_ps(e2, zero),
            );
            let det = _mm_add_ps(_mm_add_ps(e0, e1), e2);
            let outside = bits(_mm_and_ps(neg_e, pos_e)) | bits(_mm_cmpeq_ps(det, zero));
            let inside = !on_edge & !outside & self.lanes;
            if inside | on_edge == 0 {
                return None;
            }

            let sz = _mm_set1_ps(wr.sz);
            let z = [
                _mm_mul_ps(pz[0], sz),
                _mm_mul_ps(pz[1], sz),
                _mm_mul_ps(pz[2], sz),
            ];
            let t_scaled = _mm_add_ps(
                _mm_add_ps(_mm_mul_ps(e0, z[0]), _mm_mul_ps(e1, z[1])),
                _mm_mul_ps(e2, z[2]),
            );
            let t_max_v = _mm_set1_ps(t_max);
            let t_max_det = _mm_mul_ps(t_max_v, det);
            let behind_neg = _mm_and_ps(
                _mm_cmplt_ps(det, zero),
                _mm_or_ps(
                    _mm_cmpge_ps(t_scaled, zero),
                    _mm_cmplt_ps(t_scaled, t_max_det),
                ),
            );
            let behind_pos = _mm_and_ps(
                _mm_cmpgt_ps(det, zero),
                _mm_or_ps(
                    _mm_cmple_ps(t_scaled, zero),
                    _mm_cmpgt_ps(t_scaled, t_max_det),
                ),
            );
            let inv_det = _mm_div_ps(_mm_set1_ps(1.0), det);
            let t = _mm_mul_ps(t_scaled, inv_det);
            let in_range =
                bits(_mm_cmplt_ps(t, t_max_v)) & !bits(_mm_or_ps(behind_neg, behind_pos)) & inside;

            // pbrt-v4 §6.8.4's bound on t, term by term as the scalar test.
            let max_zt = max3(abs(z[0]), abs(z[1]), abs(z[2]));
            let delta_z = _mm_mul_ps(_mm_set1_ps(gamma(3)), max_zt);
            let max_xt = max3(abs(px[0]), abs(px[1]), abs(px[2]));
            let max_yt = max3(abs(py[0]), abs(py[1]), abs(py[2]));
            let max_zu = max3(abs(pz[0]), abs(pz[1]), abs(pz[2]));
            let g5 = _mm_set1_ps(gamma(5));
            let delta_x = _mm_mul_ps(g5, _mm_add_ps(max_xt, max_zu));
            let delta_y = _mm_mul_ps(g5, _mm_add_ps(max_yt, max_zu));
            let delta_e = _mm_mul_ps(
                _mm_set1_ps(2.0),
                _mm_add_ps(
                    _mm_add_ps(
                        _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(gamma(2)), max_xt), max_yt),
                        _mm_mul_ps(delta_y, max_xt),
                    ),
                    _mm_mul_ps(delta_x, max_yt),
                ),
            );
            let max_e = max3(abs(e0), abs(e1), abs(e2));
            let delta_t = _mm_mul_ps(
                _mm_mul_ps(
                    _mm_set1_ps(3.0),
                    _mm_add_ps(
                        _mm_add_ps(
                            _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(gamma(3)), max_e), max_zt),
                            _mm_mul_ps(delta_e, max_zt),
                        ),
                        _mm_mul_ps(delta_z, max_e),
                    ),
                ),
                abs(inv_det),
            );
            let near_zero = bits(_mm_cmple_ps(t, delta_t)) & in_range;

            let mut lanes = Lanes4 {
                hit: in_range & !near_zero,
                on_edge,
                near_zero,
                t_scaled: [0.0; LANES],
                det: [0.0; LANES],
                t: [0.0; LANES],
                b1: [0.0; LANES],
                b2: [0.0; LANES],
            };
            _mm_storeu_ps(lanes.t_scaled.as_mut_ptr(), t_scaled);
            _mm_storeu_ps(lanes.det.as_mut_ptr(), det);
            _mm_storeu_ps(lanes.t.as_mut_ptr(), t);
            _mm_storeu_ps(lanes.b1.as_mut_ptr(), _mm_mul_ps(e1, inv_det));
            _mm_storeu_ps(lanes.b2.as_mut_ptr(), _mm_mul_ps(e2, inv_det));
            Some(lanes)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Triangle;
    use crate::math::Ray;
    use crate::sampling::SampleRng;
    use glam::Vec3A;

    /// The nearest and first hits by the 4-wide test, compiled with FMA as in the AVX2 copy.
    #[target_feature(enable = "avx2,fma")]
    fn by_exact4(
        p: &TrianglePacket,
        wr: &WatertightRay,
        t_min: f32,
        t_max: f32,
    ) -> [Option<(u32, TriangleHit)>; 2] {
        [
            p.search::<true, false>(wr, t_min, t_max),
            p.search::<true, true>(wr, t_min, t_max),
        ]
    }

    /// The lanes the 4-wide test decides, and those it leaves to the scalar test for a zero
    /// edge function and for a t near 0.
    #[target_feature(enable = "avx2,fma")]
    fn lanes(p: &TrianglePacket, wr: &WatertightRay, t_max: f32) -> [u32; 3] {
        // SAFETY: compiled with FMA (this function's target features).
        unsafe { p.exact4(wr, t_max) }.map_or([0; 3], |l| [l.hit, l.on_edge, l.near_zero])
    }

    /// The 4-wide test gives the filtered scalar test's answers bit for bit (lane, t and
    /// barycentrics of the nearest hit and of the first), on packets of 1 to 4 triangles from
    /// 1e-3 to 1e4 in size, some on an integer grid with a shared vertex (rays through grid
    /// points give edge functions exactly 0, the f64 fallback), rays from anywhere and from
    /// points on a triangle (t within its rounding bound, the other fallback), and a `t_max`
    /// that often falls among the lanes' hits. Several lanes are often hit: the nearest is then
    /// often not the first lane hit (a later lane replaces it) and a later hit is often
    /// farther (rejected below the nearest so far), and both must come out as the scalar loop
    /// has them.
    #[test]
    fn the_4_wide_test_gives_the_scalar_tests_bits() {
        if !(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            eprintln!("skipped: no AVX2 + FMA on this CPU");
            return;
        }
        let mut rng = SampleRng::new(23, 0, 0);
        let mut counts = [0u32; 6];
        for i in 0..40_000 {
            let mut pick = |n: u32| rng.below(n) as usize;
            let (scale, grid, n) = ([1e-3, 1.0, 1e4][pick(3)], pick(5) < 2, 1 + pick(4));
            let (aim, from, limits) = (pick(4), pick(7), pick(3));
            let mut r = |s: f32| (rng.next_f32() * 2.0 - 1.0) * s;
            let mut point = |s: f32| {
                let p = Vec3A::new(r(s), r(s), r(s));
                if grid { p.round() * scale } else { p * scale }
            };
            let shared = point(2.0);
            let tris: Vec<Triangle> = (0..n)
                .map(|k| {
                    let a = if k % 2 == 0 { shared } else { point(2.0) };
                    Triangle::new(a, point(2.0), point(2.0))
                })
                .collect();
            let packet = TrianglePacket::new(&tris, 0);
            let t0 = tris[i % n];
            let target = match aim {
                0 => t0.v[0],
                1 => 0.5 * (t0.v[1] + t0.v[2]),
                2 => (t0.v[0] + t0.v[1] + t0.v[2]) / 3.0,
                _ => point(2.0),
            };
            let origin = match from {
                // On the triangle, up to rounding: a t near 0 either way.
                0 => 0.25 * t0.v[0] + 0.25 * t0.v[1] + 0.5 * t0.v[2],
                _ => point(6.0),
            };
            let dir = if origin == target {
                Vec3A::new(r(1.0), r(1.0), 1.0)
            } else {
                target - origin
            };
            let wr = WatertightRay::new(&Ray::new(origin, dir));
            let t_min = [0.0, 1e-4 * r(1.0).abs(), 0.0][limits];
            let t_max = [f32::INFINITY, 0.5 + 1.5 * r(1.0).abs(), 1.0][limits];
            let scalar = [
                packet.search::<false, false>(&wr, t_min, t_max),
                packet.search::<false, true>(&wr, t_min, t_max),
            ];
            // SAFETY: AVX2 and FMA were detected above.
            let (wide, [hit, on_edge, near_zero]) = unsafe {
                (
                    by_exact4(&packet, &wr, t_min, t_max),
                    lanes(&packet, &wr, t_max),
                )
            };
            let bits = |h: [Option<(u32, TriangleHit)>; 2]| {
                h.map(|h| h.map(|(l, h)| (l, h.t.to_bits(), h.b1.to_bits(), h.b2.to_bits())))
            };
            assert_eq!(bits(wide), bits(scalar), "ray {i}");
            // Which lanes the scalar test hits alone, below the `t_max` given.
            let alone: Vec<usize> = (0..n)
                .filter(|&l| tris[l].intersect(&wr, t_max).is_some_and(|h| h.t > t_min))
                .collect();
            let nearest = scalar[0].map(|(l, _)| l as usize);
            counts[0] += nearest.is_some() as u32;
            counts[1] += (hit != 0) as u32;
            counts[2] += (on_edge != 0) as u32;
            counts[3] += (near_zero != 0) as u32;
            counts[4] += (alone.len() > 1 && nearest != alone.first().copied()) as u32;
            counts[5] += alone.iter().any(|&l| l > alone[0] && Some(l) != nearest) as u32;
        }
        let [hits, decided, on_edge, near_zero, replaced, rejected] = counts;
        assert!(
            hits > 10_000
                && decided > 6_000
                && on_edge > 6_000
                && near_zero > 600
                && replaced > 700
                && rejected > 1_200,
            "{hits} hits, {decided} decided 4-wide, {on_edge} with a zero edge function and \
             {near_zero} with t near 0 left to the scalar test, {replaced} whose nearest is not \
             the first lane hit, {rejected} with a later hit rejected below the nearest"
        );
    }
}
