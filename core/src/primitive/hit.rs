//! The hit record: small and `Copy`, found by traversal; the full surface point is computed
//! only for the nearest hit, by walking the record's path back down.

/// Deepest chain of nested primitives (instances, CSG nodes) a hit can record.
pub const MAX_LEVELS: usize = 8;

/// Where along the ray, and which primitive: `path[0]` indexes the top accelerator's
/// primitives; for an instance the next entry indexes its definition's primitives, for a CSG
/// node the next entry names the operand (leaf) that was hit, and so on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    /// Barycentrics of triangle hits (`p = (1 − b1 − b2) v0 + b1 v1 + b2 v2`).
    pub(crate) b1: f32,
    pub(crate) b2: f32,
    /// The normal is flipped: the surface belongs to the right operand of a CSG difference.
    pub(crate) flip: bool,
    len: u8,
    path: [u32; MAX_LEVELS],
}

impl Hit {
    /// A hit on a leaf shape, with an empty path.
    #[inline]
    pub(crate) fn leaf(t: f32, b1: f32, b2: f32) -> Self {
        Hit {
            t,
            b1,
            b2,
            flip: false,
            len: 0,
            path: [0; MAX_LEVELS],
        }
    }

    /// A hit on leaf primitive `index` of the top accelerator (path `[index]`).
    #[inline]
    pub(crate) fn top(t: f32, b1: f32, b2: f32, index: u32) -> Self {
        let mut path = [0; MAX_LEVELS];
        path[0] = index;
        Hit {
            t,
            b1,
            b2,
            flip: false,
            len: 1,
            path,
        }
    }

    /// The same hit seen one level up, through primitive `index`.
    #[inline]
    pub(crate) fn prepend(mut self, index: u32) -> Self {
        assert!(
            (self.len as usize) < MAX_LEVELS,
            "nesting deeper than MAX_LEVELS"
        );
        self.path.copy_within(0..self.len as usize, 1);
        self.path[0] = index;
        self.len += 1;
        self
    }

    #[inline]
    pub(crate) fn flipped(mut self) -> Self {
        self.flip = !self.flip;
        self
    }

    /// The primitive index at `level` of the path.
    #[inline]
    pub(crate) fn at(&self, level: usize) -> u32 {
        self.path[..self.len as usize][level]
    }

    /// The top-level primitive.
    #[inline]
    pub(crate) fn prim(&self) -> u32 {
        self.at(0)
    }

    pub(crate) fn path(&self) -> &[u32] {
        &self.path[..self.len as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prepend_builds_the_path_from_the_leaf_up() {
        let h = Hit::leaf(1.0, 0.2, 0.3).prepend(7).prepend(2).prepend(5);
        assert_eq!(h.path(), &[5, 2, 7]);
        assert_eq!(h.prim(), 5);
        assert!(!h.flip && h.flipped().flip && !h.flipped().flipped().flip);
    }
}
