//! Up to four triangles in structure-of-arrays form, with a 4-wide conservative version of the
//! watertight test's edge-function step ([`Triangle::intersect`]): it rejects a lane only when
//! the ray provably passes outside the triangle, so the exact test then runs only on the lanes
//! left (usually none or one), and the hits found are exactly the exact test's.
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
    #[inline(always)]
    pub(crate) fn nearest(
        &self,
        wr: &WatertightRay,
        t_min: f32,
        t_max: f32,
    ) -> Option<(u32, TriangleHit)> {
        self.search::<false>(wr, t_min, t_max)
    }

    /// Whether some triangle is hit with `t_min < t < t_max`.
    #[inline(always)]
    pub(crate) fn any(&self, wr: &WatertightRay, t_min: f32, t_max: f32) -> bool {
        self.search::<true>(wr, t_min, t_max).is_some()
    }

    /// The exact test on the candidate lanes: the first hit (`FIRST`) or the nearest.
    #[inline(always)]
    fn search<const FIRST: bool>(
        &self,
        wr: &WatertightRay,
        t_min: f32,
        mut t_max: f32,
    ) -> Option<(u32, TriangleHit)> {
        let mut found = None;
        let mut mask = self.candidates(wr);
        while mask != 0 {
            let lane = mask.trailing_zeros();
            mask &= mask - 1;
            if let Some(h) = self.triangle(lane as usize).intersect(wr, t_max)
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

    /// Bit mask of the lanes whose triangle the exact test may hit (a superset of them):
    /// SSE2, the same operations as the portable version below.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(crate) fn candidates(&self, wr: &WatertightRay) -> u32 {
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
            #[inline(always)]
            fn shear(
                v: &[[f32; LANES]; 3],
                (kx, ky, kz): (usize, usize, usize),
                (ox, oy, oz): (__m128, __m128, __m128),
                (sx, sy): (__m128, __m128),
            ) -> (__m128, __m128) {
                // SAFETY: as above (aligned 16-byte rows); SSE2 is baseline.
                unsafe {
                    let z = _mm_sub_ps(_mm_load_ps(v[kz].as_ptr()), oz);
                    let x = _mm_add_ps(
                        _mm_sub_ps(_mm_load_ps(v[kx].as_ptr()), ox),
                        _mm_mul_ps(sx, z),
                    );
                    let y = _mm_add_ps(
                        _mm_sub_ps(_mm_load_ps(v[ky].as_ptr()), oy),
                        _mm_mul_ps(sy, z),
                    );
                    (x, y)
                }
            }
            let (k3, o3, s2) = ((kx, ky, kz), (ox, oy, oz), (sx, sy));
            let p = [
                shear(&self.v[0], k3, o3, s2),
                shear(&self.v[1], k3, o3, s2),
                shear(&self.v[2], k3, o3, s2),
            ];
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
