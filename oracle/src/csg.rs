//! An interval-set algebra along a ray, independent of the tracer's CSG, and a table of named
//! cases with hand-written expected results.
//!
//! A ray `a + t b` meets a solid in a set of parameter intervals `[t_in, t_out]`; CSG
//! (FCG 4th ed. §13.3; Roth 1982, "Ray casting for modeling solids") combines those sets by
//! union, intersection and difference. Solids are regular closed sets, so the operations here are
//! the *regularised* ones (Requicha 1980, "Representations for rigid solids"): the closure of
//! the interior of the ordinary result. Concretely a set is a sorted list of disjoint closed
//! intervals with `t_in < t_out` (ends may be ±∞); zero-length intervals are dropped and
//! intervals that overlap or touch are merged. Touching solids thus unite into one interval and
//! intersect in nothing, and `[0, 2] ∖ [1, 2] = [0, 1]`.

pub mod silhouette;

/// A regularised set of closed intervals: sorted, disjoint, not touching, each `t_in < t_out`.
#[derive(Clone, Debug, PartialEq)]
pub struct IntervalSet {
    intervals: Vec<(f64, f64)>,
}

/// The three CSG operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Union,
    Intersection,
    Difference,
}

impl IntervalSet {
    /// The empty set.
    pub fn empty() -> Self {
        IntervalSet {
            intervals: Vec::new(),
        }
    }

    /// The whole line `[−∞, ∞]`.
    pub fn all() -> Self {
        IntervalSet {
            intervals: vec![(f64::NEG_INFINITY, f64::INFINITY)],
        }
    }

    /// Normalises arbitrary intervals: sorts them, drops zero-length ones and merges those that
    /// overlap or touch. `None` if an end is NaN or some `t_in > t_out`.
    pub fn new(intervals: &[(f64, f64)]) -> Option<Self> {
        if intervals
            .iter()
            .any(|&(a, b)| a.is_nan() || b.is_nan() || a > b)
        {
            return None;
        }
        let mut v: Vec<(f64, f64)> = intervals.iter().copied().filter(|&(a, b)| a < b).collect();
        v.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(v.len());
        for (a, b) in v {
            match out.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => out.push((a, b)),
            }
        }
        Some(IntervalSet { intervals: out })
    }

    /// The normalised intervals, ascending.
    pub fn intervals(&self) -> &[(f64, f64)] {
        &self.intervals
    }

    pub fn is_empty(&self) -> bool {
        self.intervals.is_empty()
    }

    /// Whether `t` lies in the set (closed intervals).
    pub fn contains(&self, t: f64) -> bool {
        self.intervals.iter().any(|&(a, b)| a <= t && t <= b)
    }

    /// Total length `Σ (t_out − t_in)` (∞ for an unbounded set).
    pub fn measure(&self) -> f64 {
        self.intervals.iter().map(|&(a, b)| b - a).sum()
    }

    /// Whether the open segment `(p, q)` between consecutive break points lies in the set.
    /// Every end of the set is a break point, so the segment is wholly in or wholly out.
    fn covers(&self, p: f64, q: f64) -> bool {
        self.intervals.iter().any(|&(a, b)| a <= p && q <= b)
    }

    /// Regularised Boolean combination by a sweep over the union of both sets' ends: each open
    /// segment between consecutive break points is kept when `keep(in_a, in_b)`, and kept
    /// segments that touch are merged.
    fn combine(&self, other: &IntervalSet, keep: impl Fn(bool, bool) -> bool) -> IntervalSet {
        let mut breaks = vec![f64::NEG_INFINITY, f64::INFINITY];
        for &(a, b) in self.intervals.iter().chain(&other.intervals) {
            breaks.push(a);
            breaks.push(b);
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let mut out: Vec<(f64, f64)> = Vec::new();
        for w in breaks.windows(2) {
            let (p, q) = (w[0], w[1]);
            if !keep(self.covers(p, q), other.covers(p, q)) {
                continue;
            }
            match out.last_mut() {
                Some(last) if last.1 == p => last.1 = q,
                _ => out.push((p, q)),
            }
        }
        IntervalSet { intervals: out }
    }

    /// `self ∪ other`.
    pub fn union(&self, other: &IntervalSet) -> IntervalSet {
        self.combine(other, |a, b| a || b)
    }

    /// `self ∩ other` (regularised: touching intervals meet in nothing).
    pub fn intersection(&self, other: &IntervalSet) -> IntervalSet {
        self.combine(other, |a, b| a && b)
    }

    /// `self ∖ other` (regularised: the closure of the ordinary difference).
    pub fn difference(&self, other: &IntervalSet) -> IntervalSet {
        self.combine(other, |a, b| a && !b)
    }

    /// The regularised complement `closure(ℝ ∖ self)`.
    pub fn complement(&self) -> IntervalSet {
        IntervalSet::all().difference(self)
    }

    /// Apply `op` to `(self, other)`.
    pub fn apply(&self, op: Op, other: &IntervalSet) -> IntervalSet {
        match op {
            Op::Union => self.union(other),
            Op::Intersection => self.intersection(other),
            Op::Difference => self.difference(other),
        }
    }

    /// The first finite boundary strictly after `tmin` and whether the ray enters the set there
    /// (`true` at a `t_in`, `false` at a `t_out`): the hit a CSG tracer must report for a ray
    /// whose valid range starts at `tmin`.
    pub fn first_boundary_after(&self, tmin: f64) -> Option<(f64, bool)> {
        self.intervals
            .iter()
            .flat_map(|&(a, b)| [(a, true), (b, false)])
            .find(|&(t, _)| t > tmin && t.is_finite())
    }
}

/// One named case: operands and the expected result of each operation, written by hand.
#[derive(Clone, Debug)]
pub struct CsgCase {
    pub name: &'static str,
    pub a: Vec<(f64, f64)>,
    pub b: Vec<(f64, f64)>,
    pub union: Vec<(f64, f64)>,
    pub intersection: Vec<(f64, f64)>,
    /// `a ∖ b`.
    pub difference: Vec<(f64, f64)>,
}

impl CsgCase {
    /// The expected intervals for `op`.
    pub fn expected(&self, op: Op) -> &[(f64, f64)] {
        match op {
            Op::Union => &self.union,
            Op::Intersection => &self.intersection,
            Op::Difference => &self.difference,
        }
    }
}

/// The case table: edge cases a ray/CSG implementation must get right, with results written by
/// hand (not computed by this module). Intervals are ray parameters `t`.
pub fn case_table() -> Vec<CsgCase> {
    const INF: f64 = f64::INFINITY;
    let c = |name,
             a: &[(f64, f64)],
             b: &[(f64, f64)],
             u: &[(f64, f64)],
             i: &[(f64, f64)],
             d: &[(f64, f64)]| CsgCase {
        name,
        a: a.to_vec(),
        b: b.to_vec(),
        union: u.to_vec(),
        intersection: i.to_vec(),
        difference: d.to_vec(),
    };
    vec![
        c("both_empty", &[], &[], &[], &[], &[]),
        c("a_empty", &[], &[(1.0, 2.0)], &[(1.0, 2.0)], &[], &[]),
        c(
            "b_empty",
            &[(1.0, 2.0)],
            &[],
            &[(1.0, 2.0)],
            &[],
            &[(1.0, 2.0)],
        ),
        c(
            "disjoint",
            &[(0.0, 1.0)],
            &[(2.0, 3.0)],
            &[(0.0, 1.0), (2.0, 3.0)],
            &[],
            &[(0.0, 1.0)],
        ),
        c(
            "touching",
            &[(0.0, 1.0)],
            &[(1.0, 2.0)],
            &[(0.0, 2.0)],
            &[],
            &[(0.0, 1.0)],
        ),
        c(
            "overlapping",
            &[(0.0, 2.0)],
            &[(1.0, 3.0)],
            &[(0.0, 3.0)],
            &[(1.0, 2.0)],
            &[(0.0, 1.0)],
        ),
        c(
            "b_nested_in_a",
            &[(0.0, 4.0)],
            &[(1.0, 2.0)],
            &[(0.0, 4.0)],
            &[(1.0, 2.0)],
            &[(0.0, 1.0), (2.0, 4.0)],
        ),
        c(
            "a_nested_in_b",
            &[(1.0, 2.0)],
            &[(0.0, 4.0)],
            &[(0.0, 4.0)],
            &[(1.0, 2.0)],
            &[],
        ),
        c(
            "identical",
            &[(1.0, 2.0)],
            &[(1.0, 2.0)],
            &[(1.0, 2.0)],
            &[(1.0, 2.0)],
            &[],
        ),
        c(
            "shared_entry",
            &[(0.0, 2.0)],
            &[(0.0, 1.0)],
            &[(0.0, 2.0)],
            &[(0.0, 1.0)],
            &[(1.0, 2.0)],
        ),
        c(
            "shared_exit",
            &[(0.0, 2.0)],
            &[(1.0, 2.0)],
            &[(0.0, 2.0)],
            &[(1.0, 2.0)],
            &[(0.0, 1.0)],
        ),
        c(
            "degenerate_point_dropped",
            &[(0.0, 2.0)],
            &[(1.0, 1.0)],
            &[(0.0, 2.0)],
            &[],
            &[(0.0, 2.0)],
        ),
        c(
            "half_space_left_infinite",
            &[(-INF, 2.0)],
            &[(1.0, 3.0)],
            &[(-INF, 3.0)],
            &[(1.0, 2.0)],
            &[(-INF, 1.0)],
        ),
        c(
            "half_space_right_infinite",
            &[(0.0, 3.0)],
            &[(2.0, INF)],
            &[(0.0, INF)],
            &[(2.0, 3.0)],
            &[(0.0, 2.0)],
        ),
        c(
            "both_infinite",
            &[(-INF, 1.0)],
            &[(0.0, INF)],
            &[(-INF, INF)],
            &[(0.0, 1.0)],
            &[(-INF, 0.0)],
        ),
        c(
            "whole_line_minus_interval",
            &[(-INF, INF)],
            &[(1.0, 2.0)],
            &[(-INF, INF)],
            &[(1.0, 2.0)],
            &[(-INF, 1.0), (2.0, INF)],
        ),
        c(
            "two_intervals_bridged",
            &[(0.0, 1.0), (2.0, 3.0)],
            &[(0.5, 2.5)],
            &[(0.0, 3.0)],
            &[(0.5, 1.0), (2.0, 2.5)],
            &[(0.0, 0.5), (2.5, 3.0)],
        ),
        c(
            "interleaved_touching",
            &[(0.0, 1.0), (2.0, 3.0), (4.0, 5.0)],
            &[(1.0, 2.0), (3.5, 4.5)],
            &[(0.0, 3.0), (3.5, 5.0)],
            &[(4.0, 4.5)],
            &[(0.0, 1.0), (2.0, 3.0), (4.5, 5.0)],
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    fn set(v: &[(f64, f64)]) -> IntervalSet {
        IntervalSet::new(v).unwrap()
    }

    /// Random set with ends on a coarse grid (so coincident ends are common), sometimes infinite.
    fn random_set(s: &mut u64, bounded: bool) -> IntervalSet {
        let k = (splitmix(s) * 4.0) as usize;
        let mut v = Vec::new();
        for _ in 0..k {
            let mut a = (splitmix(s) * 12.0).floor() * 0.5;
            let mut b = a + (splitmix(s) * 6.0).floor() * 0.5;
            if !bounded && splitmix(s) < 0.15 {
                a = f64::NEG_INFINITY;
            }
            if !bounded && splitmix(s) < 0.15 {
                b = f64::INFINITY;
            }
            v.push((a, b));
        }
        set(&v)
    }

    #[test]
    fn normalisation_sorts_merges_touching_and_rejects_bad_input() {
        let s = set(&[(3.0, 4.0), (0.0, 1.0), (1.0, 2.0), (0.5, 1.5), (5.0, 5.0)]);
        assert_eq!(s.intervals(), &[(0.0, 2.0), (3.0, 4.0)]);
        assert!(IntervalSet::new(&[(2.0, 1.0)]).is_none());
        assert!(IntervalSet::new(&[(f64::NAN, 1.0)]).is_none());
        assert!((s.measure() - 3.0).abs() < 1e-15);
        assert!(s.contains(2.0) && !s.contains(2.5));
    }

    #[test]
    fn every_case_of_the_table_matches_its_hand_written_results() {
        let table = case_table();
        assert!(table.len() >= 15);
        for case in &table {
            let (a, b) = (set(&case.a), set(&case.b));
            for op in [Op::Union, Op::Intersection, Op::Difference] {
                assert_eq!(
                    a.apply(op, &b).intervals(),
                    case.expected(op),
                    "{} {op:?}",
                    case.name
                );
            }
        }
    }

    #[test]
    fn pointwise_membership_of_results_matches_boolean_ops_on_random_sets() {
        let mut s = 1u64;
        for _ in 0..300 {
            let (a, b) = (random_set(&mut s, false), random_set(&mut s, false));
            let (u, i, d) = (a.union(&b), a.intersection(&b), a.difference(&b));
            for k in 0..60 {
                // probe between grid points (ends are multiples of 0.5)
                let t = -1.0 + k as f64 * 0.25 + 0.125;
                let (ia, ib) = (a.contains(t), b.contains(t));
                assert_eq!(u.contains(t), ia || ib);
                assert_eq!(i.contains(t), ia && ib);
                assert_eq!(d.contains(t), ia && !ib);
            }
        }
    }

    #[test]
    fn difference_equals_intersection_with_complement_and_de_morgan_holds() {
        let mut s = 2u64;
        for _ in 0..300 {
            let (a, b) = (random_set(&mut s, false), random_set(&mut s, false));
            assert_eq!(a.difference(&b), a.intersection(&b.complement()));
            assert_eq!(
                a.union(&b).complement(),
                a.complement().intersection(&b.complement())
            );
            assert_eq!(
                a.intersection(&b).complement(),
                a.complement().union(&b.complement())
            );
            assert_eq!(a.complement().complement(), a);
        }
    }

    #[test]
    fn idempotence_commutativity_associativity_distributivity() {
        let mut s = 3u64;
        for _ in 0..200 {
            let (a, b, c) = (
                random_set(&mut s, false),
                random_set(&mut s, false),
                random_set(&mut s, false),
            );
            assert_eq!(a.union(&a), a);
            assert_eq!(a.intersection(&a), a);
            assert!(a.difference(&a).is_empty());
            assert_eq!(a.union(&b), b.union(&a));
            assert_eq!(a.intersection(&b), b.intersection(&a));
            assert_eq!(a.union(&b).union(&c), a.union(&b.union(&c)));
            assert_eq!(
                a.intersection(&b).intersection(&c),
                a.intersection(&b.intersection(&c))
            );
            assert_eq!(
                a.intersection(&b.union(&c)),
                a.intersection(&b).union(&a.intersection(&c))
            );
            assert_eq!(a.union(&IntervalSet::empty()), a);
            assert_eq!(a.intersection(&IntervalSet::all()), a);
        }
    }

    #[test]
    fn measure_obeys_inclusion_exclusion_for_bounded_sets() {
        let mut s = 4u64;
        for _ in 0..300 {
            let (a, b) = (random_set(&mut s, true), random_set(&mut s, true));
            let lhs = a.union(&b).measure();
            let rhs = a.measure() + b.measure() - a.intersection(&b).measure();
            assert!((lhs - rhs).abs() < 1e-12);
            assert!(
                (a.difference(&b).measure() - (a.measure() - a.intersection(&b).measure())).abs()
                    < 1e-12
            );
        }
    }

    #[test]
    fn first_boundary_after_reports_entry_and_exit() {
        let s = set(&[(1.0, 2.0), (3.0, f64::INFINITY)]);
        assert_eq!(s.first_boundary_after(0.0), Some((1.0, true)));
        assert_eq!(s.first_boundary_after(1.0), Some((2.0, false)));
        assert_eq!(s.first_boundary_after(2.5), Some((3.0, true)));
        assert_eq!(s.first_boundary_after(3.0), None);
        let inside_out = set(&[(f64::NEG_INFINITY, 5.0)]);
        assert_eq!(inside_out.first_boundary_after(0.0), Some((5.0, false)));
    }
}
