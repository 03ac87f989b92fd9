//! Runtime instruction-set dispatch of the traversal: on CPUs with AVX2 and FMA, nearest-hit
//! and any-hit queries run a copy of the same code compiled with those features, chosen once
//! per query by `is_x86_feature_detected!` (a cached flag), so the binary still runs on any
//! x86-64.
//!
//! The two copies give the same bits. Rust never contracts `a * b + c` into a fused
//! multiply-add, so every separate multiply and add rounds the same in both; the only fused
//! operations are the explicit `mul_add`s of the watertight triangle test, which are correctly
//! rounded either way (one `vfmadd` instruction here, the C library's exact `fmaf` in the
//! baseline copy). Vector width does not change IEEE results: the slab test (8 lanes as two
//! SSE halves, or one AVX pass here) does the same subtract, multiply, min and max per lane,
//! and `minps`/`maxps` mean the same on SSE and AVX. What the FMA copy
//! saves is the `fmaf` library calls of the triangle test and some register pressure.

use super::{Accel, Hit};
use crate::math::{Interval, Ray};

/// Whether this CPU has AVX2 and FMA (detected once, then a relaxed load).
#[inline(always)]
pub(crate) fn fma() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

impl Accel {
    /// [`Accel::intersect`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`fma`]).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn intersect_fma(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.intersect_impl::<true>(ray, range)
    }

    /// [`Accel::occluded`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`fma`]).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn occluded_fma(&self, ray: &Ray, range: Interval) -> bool {
        self.occluded_impl::<true>(ray, range)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{Prim, Shape};
    use crate::geometry::Triangle;
    use crate::sampling::SampleRng;
    use glam::Vec3A;

    /// Both variants give the same bits (t, barycentrics, path) for rays at random and through
    /// vertices, where ties and the watertight test's f64 fallback happen.
    #[test]
    fn variants_agree_bit_for_bit() {
        if !fma() {
            return;
        }
        let mut rng = SampleRng::new(3, 0, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let verts: Vec<Vec3A> = (0..300).map(|_| Vec3A::new(r(), r(), r())).collect();
        let prims: Vec<Prim> = (0..2000)
            .map(|i| {
                let v = |k: usize| verts[(i * 7 + k * 13 + i / 3) % verts.len()];
                Prim {
                    shape: Shape::Triangle(Triangle::new(v(0), v(1), v(2))),
                    material: 0,
                    object: 0,
                    index: i as u32,
                }
            })
            .collect();
        let accel = Accel::build(prims);
        for i in 0..20_000 {
            let o = Vec3A::new(r(), r(), r()) * 3.0;
            let target = if i % 2 == 0 {
                verts[i % verts.len()]
            } else {
                Vec3A::new(r(), r(), r())
            };
            let ray = Ray::new(o, target - o);
            let range = Interval::new(0.0, f32::INFINITY);
            // SAFETY: `fma()` said the CPU has AVX2 and FMA.
            let (a, b) = (accel.intersect_impl::<false>(&ray, range), unsafe {
                accel.intersect_fma(&ray, range)
            });
            let bits = |h: Option<Hit>| {
                h.map(|h| (h.t.to_bits(), h.b1.to_bits(), h.b2.to_bits(), h.prim()))
            };
            assert_eq!(bits(a), bits(b), "ray {i}");
            // SAFETY: as above.
            assert_eq!(accel.occluded_impl::<false>(&ray, range), unsafe {
                accel.occluded_fma(&ray, range)
            });
        }
    }
}
