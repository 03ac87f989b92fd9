//! Up to four triangles in structure-of-arrays form, tested against a ray in one of two ways
//! that give the same bits. In the AVX2 + FMA copy of the queries, by the watertight test
//! itself on all four lanes at once (`exact4`). In the baseline copy, by a 4-wide conservative
//! version of the watertight test's edge-function step ([`Triangle::intersect`]): it rejects a
//! lane only when the ray provably passes outside the triangle, so the exact test then runs
//! only on the lanes left (usually none or one), and the hits found are exactly the exact
//! test's.
//!
//! Why it is conservative: the translated, sheared vertex coordinates are computed with the very
//! operations of the exact test (same inputs, same roundings, so the same bits); only the edge
//! functions `e = a·b − c·d` differ. The exact test's `e` (Kahan's difference of products, or
//! f64 when that is 0) has the sign of the exact value whenever `|e| ≥ 2⁻¹²⁶`. Here `e` is
//! computed plainly in f32, with the bound `|e_f32 − e| ≤ 2ε(|a·b| + |c·d|) + 2⁻¹²⁶` (twice the
//! `γ(2)` error of two products and a difference, plus any underflow). A lane is rejected only
//! if one edge function is below `−bound` and another above `+bound`: then the exact signs are
//! mixed, so the exact test rejects the lane too. Infinities and NaNs compare false and keep
//! the lane.

use super::{Triangle, TriangleHit, WatertightRay};
use glam::Vec3A;

#[cfg(target_arch = "x86_64")]
mod exact4;

/// Lanes per packet.
pub(crate) const LANES: usize = 4;

/// Up to four triangles: `v[vertex][axis][lane]`, and the accelerator index of lane 0 (lanes
/// are consecutive primitives).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct TrianglePacket {
    v: [[[f32; LANES]; 3]; 3],
    pub(crate) first: u32,
    /// Lanes in use, as a bit mask.
    pub(crate) lanes: u32,
}

impl TrianglePacket {
    /// A packet of `tris` (1 to 4 triangles), primitives `first..first + tris.len()`.
    pub(crate) fn new(tris: &[Triangle], first: u32) -> Self {
        assert!((1..=LANES).contains(&tris.len()));
        let mut v = [[[0.0; LANES]; 3]; 3];
        for (vertex, rows) in v.iter_mut().enumerate() {
            for (axis, row) in rows.iter_mut().enumerate() {
                for (lane, x) in row.iter_mut().enumerate() {
                    // Unused lanes repeat the first triangle (finite; masked off by `lanes`).
                    *x = tris.get(lane).unwrap_or(&tris[0]).v[vertex][axis];
                }
            }
        }
        TrianglePacket {
            v,
            first,
            lanes: (1 << tris.len()) - 1,
        }
    }

    /// The triangle of `lane`, bit for bit as given to [`TrianglePacket::new`].
    #[inline(always)]
    pub(crate) fn triangle(&self, lane: usize) -> Triangle {
        let v = |i: usize| {
            let w = &self.v[i];
            Vec3A::new(w[0][lane], w[1][lane], w[2][lane])
        };
        Triangle::new(v(0), v(1), v(2))
    }

    /// The nearest exact hit with `t_min < t < t_max`: its lane and the hit. Lanes are tried
    /// in order, each against the nearest so far, as the scalar loop over the leaf does.
    /// `AVX` only in the AVX2 + FMA copy of the queries (`accel::dispatch`), where the four
    /// lanes take the 4-wide exact test (`exact4`); the answer is the same bits either way.
    #[inline(always)]
    pub(crate) fn nearest<const AVX: bool>(
        &self,
        wr: &WatertightRay,
        t_min: f32,
        t_max: f32,
    ) -> Option<(u32, TriangleHit)> {
        self.search::<AVX, false>(wr, t_min, t_max)
    }

    /// Whether some triangle is hit with `t_min < t < t_max`; `AVX` as in
    /// [`TrianglePacket::nearest`].
    #[inline(always)]
    pub(crate) fn any<const AVX: bool>(&self, wr: &WatertightRay, t_min: f32, t_max: f32) -> bool {
        self.search::<AVX, true>(wr, t_min, t_max).is_some()
    }

    /// The exact test on the candidate lanes: the first hit (`FIRST`) or the nearest. In the
    /// AVX2 copy the 4-wide test decides the lanes (each hit checked again below the nearest so
    /// far: the scalar test's checks that depend on `t_max`), but for those it leaves to the
    /// scalar test; in the baseline copy the filter keeps the lanes, and the scalar test
    /// decides each.
    #[inline(always)]
    fn search<const AVX: bool, const FIRST: bool>(
        &self,
        wr: &WatertightRay,
        t_min: f32,
        t_max: f32,
    ) -> Option<(u32, TriangleHit)> {
        // No closures for the lane tests: they are outlined, and then not compiled into the
        // AVX2 variant of the queries.
        #[cfg(target_arch = "x86_64")]
        if AVX {
            // SAFETY: `AVX` only in the AVX2 + FMA copy of the queries (`accel::dispatch`
            // selects it on `x86_64+avx2+fma`), compiled with FMA and run on a CPU with it.
            let lanes = unsafe { self.exact4(wr, t_max)? };
            let mask = lanes.hit | lanes.scalar();
            return pick::<FIRST>(mask, t_min, t_max, &Decided(Scalar(self, wr), lanes));
        }
        pick::<FIRST>(self.candidates(wr), t_min, t_max, &Scalar(self, wr))
    }

    /// The vertices translated by the ray origin and sheared, lane by lane, with the scalar
    /// test's operations (`p = v − o`, then `x + Sx·z` and `y + Sy·z`): `[x, y, z]` of the
    /// three vertices, z unscaled.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) fn sheared(&self, wr: &WatertightRay) -> [[std::arch::x86_64::__m128; 3]; 3] {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; the packet is 16-byte aligned and each
        // `[f32; 4]` row is 16 bytes, so the loads are aligned and in bounds.
        unsafe {
            let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
            let (ox, oy, oz) = (
                _mm_set1_ps(wr.origin[kx]),
                _mm_set1_ps(wr.origin[ky]),
                _mm_set1_ps(wr.origin[kz]),
            );
            let (sx, sy) = (_mm_set1_ps(wr.sx), _mm_set1_ps(wr.sy));
            // No closures or `array::map` here: they are outlined, and then not compiled into
            // the AVX2 variant of the queries.
            let mut p = [[_mm_setzero_ps(); 3]; 3];
            for (i, v) in self.v.iter().enumerate() {
                let z = _mm_sub_ps(_mm_load_ps(v[kz].as_ptr()), oz);
                let x = _mm_sub_ps(_mm_load_ps(v[kx].as_ptr()), ox);
                let y = _mm_sub_ps(_mm_load_ps(v[ky].as_ptr()), oy);
                p[0][i] = _mm_add_ps(x, _mm_mul_ps(sx, z));
                p[1][i] = _mm_add_ps(y, _mm_mul_ps(sy, z));
                p[2][i] = z;
            }
            p
        }
    }

    /// Bit mask of the lanes whose triangle the exact test may hit (a superset of them):
    /// SSE2, the same operations as the portable version below.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(crate) fn candidates(&self, wr: &WatertightRay) -> u32 {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe {
            let [px, py, _] = self.sheared(wr);
            let p = [(px[0], py[0]), (px[1], py[1]), (px[2], py[2])];
            let k = _mm_set1_ps(2.0 * f32::EPSILON);
            let tiny = _mm_set1_ps(f32::MIN_POSITIVE);
            let abs = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
            let zero = _mm_setzero_ps();
            let mut neg = zero;
            let mut pos = zero;
            for (a, b) in [(1, 2), (2, 0), (0, 1)] {
                let ab = _mm_mul_ps(p[a].0, p[b].1);
                let cd = _mm_mul_ps(p[a].1, p[b].0);
                let e = _mm_sub_ps(ab, cd);
                let sum = _mm_add_ps(_mm_and_ps(ab, abs), _mm_and_ps(cd, abs));
                let bound = _mm_add_ps(_mm_mul_ps(k, sum), tiny);
                neg = _mm_or_ps(neg, _mm_cmplt_ps(_mm_add_ps(e, bound), zero));
                pos = _mm_or_ps(pos, _mm_cmpgt_ps(_mm_sub_ps(e, bound), zero));
            }
            let out = _mm_movemask_ps(_mm_and_ps(neg, pos)) as u32;
            !out & self.lanes
        }
    }

    /// Bit mask of the lanes whose triangle the exact test may hit (a superset of them).
    #[cfg(not(target_arch = "x86_64"))]
    #[inline(always)]
    pub(crate) fn candidates(&self, wr: &WatertightRay) -> u32 {
        self.candidates_portable(wr)
    }

    /// [`candidates`](Self::candidates) lane by lane, for targets without SSE2; built in tests
    /// everywhere, where it must give the SSE2 path's bits.
    #[cfg(any(test, not(target_arch = "x86_64")))]
    #[inline(always)]
    fn candidates_portable(&self, wr: &WatertightRay) -> u32 {
        let (kx, ky, kz) = (wr.kx, wr.ky, wr.kz);
        let (ox, oy, oz) = (wr.origin[kx], wr.origin[ky], wr.origin[kz]);
        let mut px = [[0.0f32; LANES]; 3];
        let mut py = [[0.0f32; LANES]; 3];
        for i in 0..3 {
            let v = &self.v[i];
            for l in 0..LANES {
                // As in `Triangle::intersect`: p = v − o, then the shear.
                let z = v[kz][l] - oz;
                px[i][l] = (v[kx][l] - ox) + wr.sx * z;
                py[i][l] = (v[ky][l] - oy) + wr.sy * z;
            }
        }
        let k = 2.0 * f32::EPSILON;
        let mut keep = [false; LANES];
        for l in 0..LANES {
            let mut neg = false;
            let mut pos = false;
            for (a, b) in [(1, 2), (2, 0), (0, 1)] {
                let ab = px[a][l] * py[b][l];
                let cd = py[a][l] * px[b][l];
                let e = ab - cd;
                let bound = k * (ab.abs() + cd.abs()) + f32::MIN_POSITIVE;
                neg |= e + bound < 0.0;
                pos |= e - bound > 0.0;
            }
            keep[l] = !(neg & pos);
        }
        let mut mask = 0;
        for (l, &k) in keep.iter().enumerate() {
            mask |= (k as u32) << l;
        }
        mask & self.lanes
    }
}

/// A lane's exact hit below `t_max`.
trait LaneTest {
    fn hit(&self, lane: usize, t_max: f32) -> Option<TriangleHit>;
}

/// The scalar test of the lane's triangle.
struct Scalar<'a>(&'a TrianglePacket, &'a WatertightRay);

impl LaneTest for Scalar<'_> {
    #[inline(always)]
    fn hit(&self, lane: usize, t_max: f32) -> Option<TriangleHit> {
        self.0.triangle(lane).intersect(self.1, t_max)
    }
}

/// The 4-wide test's verdict, or the scalar test for the lanes it leaves to it.
#[cfg(target_arch = "x86_64")]
struct Decided<'a>(Scalar<'a>, exact4::Lanes4);

#[cfg(target_arch = "x86_64")]
impl LaneTest for Decided<'_> {
    #[inline(always)]
    fn hit(&self, lane: usize, t_max: f32) -> Option<TriangleHit> {
        if self.1.scalar() & (1 << lane) != 0 {
            self.0.hit(lane, t_max)
        } else {
            self.1.below(lane, t_max)
        }
    }
}

/// The lanes of `mask` in order, as the scalar loop over a leaf takes them: the first hit
/// above `t_min` (`FIRST`), or the nearest, each later lane tested below the nearest so far.
#[inline(always)]
fn pick<const FIRST: bool>(
    mut mask: u32,
    t_min: f32,
    mut t_max: f32,
    test: &impl LaneTest,
) -> Option<(u32, TriangleHit)> {
    let mut found = None;
    while mask != 0 {
        let lane = mask.trailing_zeros();
        mask &= mask - 1;
        if let Some(h) = test.hit(lane as usize, t_max)
            && h.t > t_min
        {
            if FIRST {
                return Some((lane, h));
            }
            t_max = h.t;
            found = Some((lane, h));
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;
    use crate::sampling::SampleRng;

    /// Every hit of the exact test is in a lane the filter keeps, and most misses are culled.
    #[test]
    fn candidates_are_a_superset_of_exact_hits() {
        let mut rng = SampleRng::new(7, 0, 0);
        let mut r = |s: f32| (rng.next_f32() * 2.0 - 1.0) * s;
        let mut culled = 0;
        let mut total = 0;
        for i in 0..20_000 {
            let scale = [1e-3, 1.0, 1e4][i % 3];
            let base = Vec3A::new(r(1.0), r(1.0), r(1.0)) * scale;
            let tris: Vec<Triangle> = (0..4)
                .map(|_| {
                    let mut p = || base + Vec3A::new(r(0.5), r(0.5), r(0.5)) * scale;
                    Triangle::new(p(), p(), p())
                })
                .collect();
            let packet = TrianglePacket::new(&tris, 0);
            let o = Vec3A::new(r(3.0), r(3.0), r(3.0)) * scale;
            // Aim at a vertex or edge now and then, where the exact test's signs are closest.
            let target = match i % 4 {
                0 => tris[0].v[1],
                1 => 0.5 * (tris[1].v[0] + tris[1].v[2]),
                _ => base,
            };
            let wr = WatertightRay::new(&Ray::new(o, target - o));
            let mask = packet.candidates(&wr);
            for (l, t) in tris.iter().enumerate() {
                total += 1;
                if t.intersect(&wr, f32::INFINITY).is_some() {
                    assert!(mask & (1 << l) != 0, "ray {i} lane {l}: a hit was culled");
                } else if mask & (1 << l) == 0 {
                    culled += 1;
                }
            }
        }
        assert!(culled > total / 2, "only {culled} of {total} culled");
    }

    /// The portable filter (other targets) gives the SSE2 filter's mask on every ray.
    #[test]
    fn portable_filter_matches_the_sse2_filter() {
        let mut rng = SampleRng::new(9, 0, 0);
        let mut r = |s: f32| (rng.next_f32() * 2.0 - 1.0) * s;
        let mut kept = 0;
        for i in 0..5_000 {
            let tris: Vec<Triangle> = (0..1 + i % 4)
                .map(|_| {
                    let mut p = || Vec3A::new(r(1.0), r(1.0), r(1.0));
                    Triangle::new(p(), p(), p())
                })
                .collect();
            let packet = TrianglePacket::new(&tris, 0);
            let o = Vec3A::new(r(3.0), r(3.0), r(3.0));
            let aim = (tris[0].v[0] + tris[0].v[1] + tris[0].v[2]) / 3.0;
            let wr = WatertightRay::new(&Ray::new(o, aim - o));
            let mask = packet.candidates(&wr);
            assert_eq!(packet.candidates_portable(&wr), mask, "ray {i}");
            kept += mask.count_ones();
        }
        assert!(
            kept >= 5_000,
            "every ray aims at lane 0's centroid, which must be kept"
        );
    }

    #[test]
    fn unused_lanes_are_masked() {
        let t = Triangle::new(Vec3A::ZERO, Vec3A::X, Vec3A::Y);
        let p = TrianglePacket::new(&[t, t], 10);
        let wr = WatertightRay::new(&Ray::new(Vec3A::new(0.2, 0.2, 1.0), -Vec3A::Z));
        assert_eq!(p.candidates(&wr), 0b11);
        assert_eq!(p.first, 10);
    }
}
