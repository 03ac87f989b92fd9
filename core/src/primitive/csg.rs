//! Constructive solid geometry (FCG 13.3): a tree of set operations over solid operands. Each
//! operand (a leaf) is an accelerator over one solid; along a ray every leaf yields its
//! inside-intervals over the whole line (so rays starting inside are classified right), the
//! tree combines them, and the nearest boundary in range is the hit. Its material and normal
//! come from the operand hit; the right operand of a difference has its normals flipped.
//!
//! Precision rule: after each operation, intervals no longer than `tol` are dropped and gaps
//! no longer than `tol` between intervals are closed, with
//! `tol = CSG_TOLERANCE · scale / |d|` in t units, where `scale` is the largest coordinate
//! magnitude or extent of the node's bounds. Abutting and coincident operands thus leave no
//! slivers or cracks of rounding-error width (no speckle), while any feature thicker than
//! `CSG_TOLERANCE · scale` survives.

use super::Hit;
use super::intervals::{SetOp, Span, close_gaps, combine, drop_thin, from_crossings};
use crate::accel::Accel;
use crate::geometry::Aabb;
use crate::math::{Interval, Ray};
use crate::mutant::{self, Mutant};

/// Relative thickness below which a CSG interval is treated as rounding noise: about 170 f32
/// ulps, far above the error of f32 hit points and far below any modelled feature.
pub(crate) const CSG_TOLERANCE: f32 = 1e-5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CsgNode {
    /// Operand `leaves[i]`.
    Leaf(u32),
    Op {
        op: SetOp,
        left: u32,
        right: u32,
    },
}

#[derive(Debug)]
pub(crate) struct Csg {
    pub(crate) nodes: Vec<CsgNode>,
    pub(crate) root: u32,
    pub(crate) leaves: Vec<Accel>,
    bounds: Option<Aabb>,
    /// `CSG_TOLERANCE · scale` in length units.
    tol_len: f32,
}

impl Csg {
    pub(crate) fn new(nodes: Vec<CsgNode>, root: u32, leaves: Vec<Accel>) -> Self {
        let mut c = Csg {
            nodes,
            root,
            leaves,
            bounds: None,
            tol_len: 0.0,
        };
        c.bounds = c.node_bounds(root);
        let scale = match c.bounds {
            Some(b) => b
                .min
                .abs()
                .max(b.max.abs())
                .max_element()
                .max((b.max - b.min).max_element()),
            None => c
                .leaves
                .iter()
                .filter_map(|l| l.total_bounds())
                .map(|b| b.min.abs().max(b.max.abs()).max_element())
                .fold(1.0f32, f32::max),
        };
        c.tol_len = if mutant::active(Mutant::NoCsgTolerance) {
            0.0
        } else {
            CSG_TOLERANCE * scale
        };
        c
    }

    /// Bounds of the result: union → union, intersection → intersection (a bounded operand
    /// bounds it), difference → the left operand's. `None` = unbounded.
    fn node_bounds(&self, node: u32) -> Option<Aabb> {
        match self.nodes[node as usize] {
            CsgNode::Leaf(l) => self.leaves[l as usize].total_bounds(),
            CsgNode::Op { op, left, right } => {
                let (a, b) = (self.node_bounds(left), self.node_bounds(right));
                match op {
                    SetOp::Union => Some(a?.union(&b?)),
                    SetOp::Intersection => match (a, b) {
                        (Some(a), Some(b)) => Some(a.intersection(&b)),
                        (Some(x), None) | (None, Some(x)) => Some(x),
                        (None, None) => None,
                    },
                    SetOp::Difference => a,
                }
            }
        }
    }

    pub(crate) fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    fn spans(&self, node: u32, ray: &Ray, tol: f32) -> Vec<Span<Hit>> {
        match self.nodes[node as usize] {
            CsgNode::Leaf(l) => {
                let mut c = Vec::new();
                self.leaves[l as usize].crossings(ray, &mut c);
                dedupe(&mut c, tol);
                let mut spans = from_crossings(&mut c);
                for s in &mut spans {
                    s.b0 = s.b0.map(|h| h.prepend(l));
                    s.b1 = s.b1.map(|h| h.prepend(l));
                }
                spans
            }
            CsgNode::Op { op, left, right } => {
                let a = self.spans(left, ray, tol);
                let mut b = self.spans(right, ray, tol);
                if op == SetOp::Difference && !mutant::active(Mutant::CsgNoFlip) {
                    for s in &mut b {
                        s.b0 = s.b0.map(Hit::flipped);
                        s.b1 = s.b1.map(Hit::flipped);
                    }
                }
                close_gaps(drop_thin(combine(op, &a, &b), tol), tol)
            }
        }
    }

    /// The tolerance in t units for this ray.
    fn tol(&self, ray: &Ray) -> f32 {
        self.tol_len / ray.dir.length()
    }

    /// Nearest boundary of the solid with t strictly inside `range`; the path starts at the
    /// leaf index.
    pub(crate) fn intersect(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let spans = self.spans(self.root, ray, self.tol(ray));
        spans
            .iter()
            .flat_map(|s| [s.b0, s.b1])
            .flatten()
            .find(|h| range.surrounds(h.t))
    }

    /// All boundary crossings of the result along the whole line (for nesting in other CSG).
    pub(crate) fn crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        for s in self.spans(self.root, ray, self.tol(ray)) {
            if let Some(h) = s.b0 {
                out.push((h.t, true, h));
            }
            if let Some(h) = s.b1 {
                out.push((h.t, false, h));
            }
        }
    }
}

/// Merge crossings of one operand that coincide within `tol` and go the same way: a ray
/// through a shared mesh edge may be reported by both triangles, which would otherwise count
/// twice in the inside depth.
fn dedupe(c: &mut Vec<(f32, bool, Hit)>, tol: f32) {
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    c.dedup_by(|b, a| a.1 == b.1 && (b.0 - a.0).abs() <= tol);
}
