//! Interval sets along a ray for CSG (FCG 13.3; Roth 1982): a solid's intersection with the
//! line `o + t d` is a sorted list of disjoint inside-intervals `[t0, t1]`, each end carrying the
//! boundary that produced it. Union, intersection and difference are one sweep over the merged
//! boundaries. Ends may be infinite (half-spaces); an infinite end has no boundary.

/// An inside-interval `[t0, t1]` with the boundaries at its ends (`None` at an infinite end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Span<T> {
    pub(crate) t0: f32,
    pub(crate) t1: f32,
    pub(crate) b0: Option<T>,
    pub(crate) b1: Option<T>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SetOp {
    Union,
    Intersection,
    Difference,
}

impl SetOp {
    #[inline]
    fn inside(self, a: bool, b: bool) -> bool {
        match self {
            SetOp::Union => a || b,
            SetOp::Intersection => a && b,
            SetOp::Difference => a && !b,
        }
    }
}

/// Inside-intervals from boundary crossings `(t, entering, boundary)` of a solid along the whole
/// line. Crossings are sorted; a depth count (+1 entering, −1 leaving) marks the inside. A
/// solid whose first crossing leaves (a half-space, or a ray starting inside an unbounded
/// solid) starts inside at `t = −∞`. Overlapping parts of one solid merge.
pub(crate) fn from_crossings<T: Copy>(crossings: &mut [(f32, bool, T)]) -> Vec<Span<T>> {
    crossings.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    // Depth before the first crossing: enough that it never goes negative.
    let mut depth: i32 = 0;
    let mut lowest = 0;
    for c in crossings.iter() {
        depth += if c.1 { 1 } else { -1 };
        lowest = lowest.min(depth);
    }
    let mut depth = -lowest;
    let mut out = Vec::new();
    let mut open: Option<(f32, Option<T>)> = (depth > 0).then_some((f32::NEG_INFINITY, None));
    for &(t, entering, b) in crossings.iter() {
        let before = depth > 0;
        depth += if entering { 1 } else { -1 };
        let after = depth > 0;
        if !before && after {
            open = Some((t, Some(b)));
        } else if before && !after {
            let (t0, b0) = open.take().expect("open interval");
            out.push(Span {
                t0,
                t1: t,
                b0,
                b1: Some(b),
            });
        }
    }
    if let Some((t0, b0)) = open {
        out.push(Span {
            t0,
            t1: f32::INFINITY,
            b0,
            b1: None,
        });
    }
    out
}

/// `a op b` by a sweep over both lists' ends. At equal t, starts are processed before ends, so
/// touching intervals merge under union; the zero-length intervals that ties can leave are
/// removed by [`drop_thin`].
pub(crate) fn combine<T: Copy>(op: SetOp, a: &[Span<T>], b: &[Span<T>]) -> Vec<Span<T>> {
    // (t, is_end, from_a, boundary)
    let mut ev: Vec<(f32, bool, bool, Option<T>)> = Vec::with_capacity(2 * (a.len() + b.len()));
    for (list, from_a) in [(a, true), (b, false)] {
        for s in list {
            ev.push((s.t0, false, from_a, s.b0));
            ev.push((s.t1, true, from_a, s.b1));
        }
    }
    ev.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let (mut in_a, mut in_b) = (false, false);
    let mut out = Vec::new();
    let mut open: Option<(f32, Option<T>)> = None;
    for (t, is_end, from_a, bnd) in ev {
        let before = op.inside(in_a, in_b);
        if from_a {
            in_a = !is_end;
        } else {
            in_b = !is_end;
        }
        let after = op.inside(in_a, in_b);
        if !before && after {
            open = Some((t, bnd));
        } else if before && !after {
            let (t0, b0) = open.take().expect("open interval");
            out.push(Span {
                t0,
                t1: t,
                b0,
                b1: bnd,
            });
        }
    }
    out
}

/// Remove intervals no longer than `tol` (in t units). This is the CSG precision rule: abutting
/// or coincident operands leave slivers of rounding-error width that would otherwise show as
/// speckle; see `Csg` for how `tol` is tied to the scene's scale.
pub(crate) fn drop_thin<T>(spans: Vec<Span<T>>, tol: f32) -> Vec<Span<T>> {
    spans.into_iter().filter(|s| s.t1 - s.t0 > tol).collect()
}

/// Merge consecutive intervals separated by a gap no longer than `tol`: the other half of the
/// precision rule. Abutting operands of a union (a shared face computed by two different
/// routines) otherwise leave a crack of rounding width, and a ray starting inside the union
/// stops at the shared face.
pub(crate) fn close_gaps<T>(spans: Vec<Span<T>>, tol: f32) -> Vec<Span<T>> {
    let mut out: Vec<Span<T>> = Vec::with_capacity(spans.len());
    for s in spans {
        match out.last_mut() {
            Some(last) if s.t0 - last.t1 <= tol => {
                last.t1 = s.t1;
                last.b1 = s.b1;
            }
            _ => out.push(s),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    fn s(t0: f32, t1: f32) -> Span<u32> {
        Span {
            t0,
            t1,
            b0: t0.is_finite().then_some(1),
            b1: t1.is_finite().then_some(2),
        }
    }

    fn ends(v: &[Span<u32>]) -> Vec<(f32, f32)> {
        v.iter().map(|x| (x.t0, x.t1)).collect()
    }

    #[test]
    fn no_crossings_means_nowhere_inside() {
        assert!(from_crossings::<u32>(&mut []).is_empty());
    }

    #[test]
    fn close_gaps_merges_cracks_up_to_tol_and_keeps_wider_gaps() {
        let v = vec![s(0.0, 1.0), s(1.0 + 1e-6, 2.0), s(2.5, 3.0), s(3.0, INF)];
        let c = close_gaps(v, 1e-5);
        assert_eq!(ends(&c), vec![(0.0, 2.0), (2.5, INF)]);
        assert_eq!(c[0].b1, Some(2));
        assert_eq!(c[1].b1, None);
        assert!(close_gaps(Vec::<Span<u32>>::new(), 1.0).is_empty());
        // A gap exactly tol wide closes; one just wider does not.
        assert_eq!(close_gaps(vec![s(0.0, 1.0), s(1.5, 2.0)], 0.5).len(), 1);
        assert_eq!(close_gaps(vec![s(0.0, 1.0), s(1.5, 2.0)], 0.499).len(), 2);
    }

    fn run(op: SetOp, a: &[(f32, f32)], b: &[(f32, f32)]) -> Vec<(f32, f32)> {
        let a: Vec<_> = a.iter().map(|&(x, y)| s(x, y)).collect();
        let b: Vec<_> = b.iter().map(|&(x, y)| s(x, y)).collect();
        ends(&drop_thin(combine(op, &a, &b), 0.0))
    }

    use SetOp::*;

    #[test]
    fn empty_operands() {
        for op in [Union, Intersection, Difference] {
            assert_eq!(run(op, &[], &[]), vec![]);
        }
        assert_eq!(run(Union, &[(1.0, 2.0)], &[]), vec![(1.0, 2.0)]);
        assert_eq!(run(Union, &[], &[(1.0, 2.0)]), vec![(1.0, 2.0)]);
        assert_eq!(run(Intersection, &[(1.0, 2.0)], &[]), vec![]);
        assert_eq!(run(Difference, &[(1.0, 2.0)], &[]), vec![(1.0, 2.0)]);
        assert_eq!(run(Difference, &[], &[(1.0, 2.0)]), vec![]);
    }

    #[test]
    fn disjoint_operands() {
        let (a, b) = ([(1.0, 2.0)], [(3.0, 4.0)]);
        assert_eq!(run(Union, &a, &b), vec![(1.0, 2.0), (3.0, 4.0)]);
        assert_eq!(run(Intersection, &a, &b), vec![]);
        assert_eq!(run(Difference, &a, &b), vec![(1.0, 2.0)]);
        assert_eq!(run(Difference, &b, &a), vec![(3.0, 4.0)]);
    }

    #[test]
    fn touching_operands_merge_under_union_and_vanish_under_intersection() {
        let (a, b) = ([(1.0, 2.0)], [(2.0, 3.0)]);
        assert_eq!(run(Union, &a, &b), vec![(1.0, 3.0)]);
        assert_eq!(run(Intersection, &a, &b), vec![]);
        assert_eq!(run(Difference, &a, &b), vec![(1.0, 2.0)]);
    }

    #[test]
    fn overlapping_operands() {
        let (a, b) = ([(1.0, 3.0)], [(2.0, 4.0)]);
        assert_eq!(run(Union, &a, &b), vec![(1.0, 4.0)]);
        assert_eq!(run(Intersection, &a, &b), vec![(2.0, 3.0)]);
        assert_eq!(run(Difference, &a, &b), vec![(1.0, 2.0)]);
        assert_eq!(run(Difference, &b, &a), vec![(3.0, 4.0)]);
    }

    #[test]
    fn nested_operands() {
        let (a, b) = ([(1.0, 4.0)], [(2.0, 3.0)]);
        assert_eq!(run(Union, &a, &b), vec![(1.0, 4.0)]);
        assert_eq!(run(Intersection, &a, &b), vec![(2.0, 3.0)]);
        assert_eq!(run(Difference, &a, &b), vec![(1.0, 2.0), (3.0, 4.0)]);
        assert_eq!(run(Difference, &b, &a), vec![]);
    }

    #[test]
    fn identical_operands() {
        let a = [(1.0, 2.0)];
        assert_eq!(run(Union, &a, &a), vec![(1.0, 2.0)]);
        assert_eq!(run(Intersection, &a, &a), vec![(1.0, 2.0)]);
        assert_eq!(run(Difference, &a, &a), vec![]);
    }

    #[test]
    fn one_sided_infinite_operands() {
        let half = [(-INF, 2.0)];
        let tail = [(3.0, INF)];
        let seg = [(1.0, 4.0)];
        assert_eq!(run(Intersection, &half, &seg), vec![(1.0, 2.0)]);
        assert_eq!(run(Union, &half, &seg), vec![(-INF, 4.0)]);
        assert_eq!(run(Difference, &seg, &half), vec![(2.0, 4.0)]);
        assert_eq!(run(Difference, &half, &seg), vec![(-INF, 1.0)]);
        assert_eq!(run(Union, &half, &tail), vec![(-INF, 2.0), (3.0, INF)]);
        assert_eq!(run(Intersection, &tail, &seg), vec![(3.0, 4.0)]);
        assert_eq!(run(Difference, &tail, &seg), vec![(4.0, INF)]);
        assert_eq!(run(Union, &[(-INF, INF)], &seg), vec![(-INF, INF)]);
        assert_eq!(
            run(Difference, &[(-INF, INF)], &seg),
            vec![(-INF, 1.0), (4.0, INF)]
        );
    }

    #[test]
    fn many_intervals_against_a_pointwise_reference() {
        // Pointwise check of every op on interleaved lists at many sample t.
        let a = [(0.0, 1.0), (2.0, 5.0), (6.0, 6.5), (8.0, 9.0)];
        let b = [(0.5, 2.5), (3.0, 3.5), (4.5, 8.5)];
        let inside = |v: &[(f32, f32)], t: f32| v.iter().any(|&(x, y)| x < t && t < y);
        for op in [Union, Intersection, Difference] {
            let r = run(op, &a, &b);
            for k in 0..1000 {
                let t = -0.5 + k as f32 * 0.01 + 0.003;
                assert_eq!(
                    inside(&r, t),
                    op.inside(inside(&a, t), inside(&b, t)),
                    "{op:?} at {t}"
                );
            }
        }
    }

    #[test]
    fn boundaries_follow_the_operand_that_made_them() {
        let a = [Span {
            t0: 1.0,
            t1: 3.0,
            b0: Some(10),
            b1: Some(11),
        }];
        let b = [Span {
            t0: 2.0,
            t1: 4.0,
            b0: Some(20),
            b1: Some(21),
        }];
        let d = combine(Difference, &a, &b);
        assert_eq!((d[0].b0, d[0].b1), (Some(10), Some(20)));
        let i = combine(Intersection, &a, &b);
        assert_eq!((i[0].b0, i[0].b1), (Some(20), Some(11)));
    }

    #[test]
    fn crossings_become_intervals_with_half_spaces_starting_inside() {
        let mut c = vec![(2.0, false, 7u32), (1.0, true, 6)];
        let v = from_crossings(&mut c);
        assert_eq!(ends(&v), vec![(1.0, 2.0)]);
        let mut half = vec![(3.0, false, 1u32)];
        assert_eq!(ends(&from_crossings(&mut half)), vec![(-INF, 3.0)]);
        let mut enter_only = vec![(3.0, true, 1u32)];
        assert_eq!(ends(&from_crossings(&mut enter_only)), vec![(3.0, INF)]);
        // Two overlapping components of one mesh merge.
        let mut two = vec![
            (1.0, true, 0u32),
            (3.0, false, 0),
            (2.0, true, 0),
            (4.0, false, 0),
        ];
        assert_eq!(ends(&from_crossings(&mut two)), vec![(1.0, 4.0)]);
    }

    #[test]
    fn thin_intervals_are_dropped_by_tolerance() {
        let v = vec![s(1.0, 1.0 + 1e-6), s(2.0, 3.0)];
        assert_eq!(ends(&drop_thin(v, 1e-5)), vec![(2.0, 3.0)]);
    }
}
