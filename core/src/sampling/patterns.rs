//! Sample patterns on `[0, 1)²` (FCG 13.4.1) and the shuffle of FCG 13.4.2.

use super::{SampleRng, is_square};
use crate::scene::format::SamplerKind;
use glam::Vec2;

/// `n` points in `[0, 1)²`:
/// - `regular`: centres of an `√n × √n` grid, `((p + ½)/√n, (q + ½)/√n)`;
/// - `random`: independent uniform points;
/// - `jittered`: one uniform point in each cell, `((p + ξ)/√n, (q + ξ')/√n)`.
///
/// Points are in row-major cell order (`q` outer). Stratified kinds need a square `n`
/// (checked when the scene is loaded); this function asserts it.
#[inline]
pub fn pattern(kind: SamplerKind, n: u32, rng: &mut SampleRng) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(n as usize);
    pattern_into(kind, n, rng, &mut out);
    out
}

/// [`pattern`], appended to `out` (the same points from the same draws, without allocating a
/// set per batch).
pub(crate) fn pattern_into(kind: SamplerKind, n: u32, rng: &mut SampleRng, out: &mut Vec<Vec2>) {
    Pattern::new(kind, n).draw_into(rng, out);
}

/// What [`pattern`] works out before drawing: the grid's side and the mutant hooks, read once
/// for all the batches of a set (each hook is an atomic load, and a set of 64 samples in
/// batches of 4 is 16 patterns).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pattern {
    kind: SamplerKind,
    n: u32,
    /// `√n` for the stratified kinds.
    side: u32,
    /// `1 / side`.
    inv: f32,
    /// Where a regular sample sits in its cell (½, or 0 for the `RegularCorner` mutant).
    centre: f32,
    /// The `JitteredUnstratified` mutant: jittered points not put in their cells.
    unstratified: bool,
    /// The `RandomDiagonal` mutant: random points with `x = y`.
    diagonal: bool,
}

impl Pattern {
    /// The pattern of `n` points of `kind`. Stratified kinds need a square `n` (checked when
    /// the scene is loaded); this asserts it.
    pub(crate) fn new(kind: SamplerKind, n: u32) -> Self {
        use crate::mutant::{Mutant, active};
        assert!(
            kind == SamplerKind::Random || is_square(n),
            "stratified sampler needs a square count"
        );
        let side = n.isqrt();
        Pattern {
            kind,
            n,
            side,
            inv: 1.0 / side as f32,
            centre: if active(Mutant::RegularCorner) {
                0.0
            } else {
                0.5
            },
            unstratified: kind == SamplerKind::Jittered && active(Mutant::JitteredUnstratified),
            diagonal: kind == SamplerKind::Random && active(Mutant::RandomDiagonal),
        }
    }

    /// Draw the pattern's points from `rng`, appended to `out`.
    pub(crate) fn draw_into(&self, rng: &mut SampleRng, out: &mut Vec<Vec2>) {
        out.reserve(self.n as usize);
        match self.kind {
            SamplerKind::Random => out.extend((0..self.n).map(|_| {
                if self.diagonal {
                    Vec2::splat(rng.next_f32())
                } else {
                    Vec2::new(rng.next_f32(), rng.next_f32())
                }
            })),
            SamplerKind::Regular | SamplerKind::Jittered => {
                let (side, inv) = (self.side, self.inv);
                for q in 0..side {
                    for p in 0..side {
                        let (jx, jy) = if self.kind == SamplerKind::Regular {
                            (self.centre, self.centre)
                        } else {
                            (rng.next_f32(), rng.next_f32())
                        };
                        if self.unstratified {
                            out.push(Vec2::new(jx, jy));
                            continue;
                        }
                        // Clamp below 1: (side − 1 + ξ)/side can round up to 1.0 in f32.
                        let x = below_one((p as f32 + jx) * inv);
                        let y = below_one((q as f32 + jy) * inv);
                        out.push(Vec2::new(x, y));
                    }
                }
            }
        }
    }
}

const ONE_MINUS_ULP: f32 = 1.0 - f32::EPSILON / 2.0;

/// `x.min(ONE_MINUS_ULP)`, as one compare and select (`f32::min` adds a test for a NaN
/// operand; for a NaN `x` both give `ONE_MINUS_ULP`).
#[inline(always)]
fn below_one(x: f32) -> f32 {
    if x < ONE_MINUS_ULP { x } else { ONE_MINUS_ULP }
}

/// Fisher–Yates shuffle (FCG 13.4.2; Knuth vol. 2 Algorithm P): every permutation is equally
/// likely.
pub fn shuffle<T>(v: &mut [T], rng: &mut SampleRng) {
    for i in (1..v.len()).rev() {
        let j = rng.below(i as u32 + 1) as usize;
        v.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stratified_points_lie_in_their_cells_and_cover_the_square() {
        for kind in [SamplerKind::Regular, SamplerKind::Jittered] {
            for side in [1u32, 2, 3, 7, 16] {
                let mut rng = SampleRng::new(3, 9, 0);
                let pts = pattern(kind, side * side, &mut rng);
                assert_eq!(pts.len(), (side * side) as usize);
                for (k, pt) in pts.iter().enumerate() {
                    let (p, q) = (k as u32 % side, k as u32 / side);
                    assert!(pt.x >= p as f32 / side as f32 && pt.x < (p + 1) as f32 / side as f32);
                    assert!(pt.y >= q as f32 / side as f32 && pt.y < (q + 1) as f32 / side as f32);
                }
            }
        }
    }

    #[test]
    fn regular_points_are_cell_centres() {
        let mut rng = SampleRng::new(0, 0, 0);
        let pts = pattern(SamplerKind::Regular, 4, &mut rng);
        assert_eq!(
            pts,
            vec![
                Vec2::new(0.25, 0.25),
                Vec2::new(0.75, 0.25),
                Vec2::new(0.25, 0.75),
                Vec2::new(0.75, 0.75)
            ]
        );
    }

    #[test]
    fn random_points_are_in_the_unit_square() {
        let mut rng = SampleRng::new(5, 1, 0);
        for pt in pattern(SamplerKind::Random, 1000, &mut rng) {
            assert!((0.0..1.0).contains(&pt.x) && (0.0..1.0).contains(&pt.y));
        }
    }

    #[test]
    fn the_clamp_is_the_largest_float_below_one() {
        assert_eq!(ONE_MINUS_ULP, 1.0f32.next_down());
    }

    /// `below_one` is `f32::min` with the clamp for every number (the points are never NaN).
    #[test]
    fn below_one_is_min_with_the_clamp() {
        let mut x = 0.0f32;
        for _ in 0..2000 {
            assert_eq!(
                below_one(x).to_bits(),
                x.min(ONE_MINUS_ULP).to_bits(),
                "{x}"
            );
            x = (x + 0.001).next_up();
        }
        for x in [
            -0.0,
            1.0,
            ONE_MINUS_ULP,
            1.0f32.next_up(),
            f32::INFINITY,
            7.5,
        ] {
            assert_eq!(
                below_one(x).to_bits(),
                x.min(ONE_MINUS_ULP).to_bits(),
                "{x}"
            );
        }
    }

    #[test]
    fn shuffle_makes_every_permutation_equally_likely() {
        // 6000 shuffles of three items: each of the 6 orders about 1000 times (a biased
        // shuffle, e.g. Sattolo's, never produces some orders).
        let mut counts = std::collections::HashMap::new();
        let mut rng = SampleRng::new(7, 7, 7);
        for _ in 0..6000 {
            let mut v = [0u8, 1, 2];
            shuffle(&mut v, &mut rng);
            *counts.entry(v).or_insert(0u32) += 1;
        }
        assert_eq!(counts.len(), 6);
        assert!(
            counts.values().all(|&c| (850..1150).contains(&c)),
            "{counts:?}"
        );
    }

    #[test]
    fn shuffle_is_a_permutation() {
        let mut rng = SampleRng::new(1, 1, 1);
        let mut v: Vec<u32> = (0..100).collect();
        shuffle(&mut v, &mut rng);
        assert_ne!(v, (0..100).collect::<Vec<_>>());
        v.sort();
        assert_eq!(v, (0..100).collect::<Vec<_>>());
    }
}
