//! Rays `a + t b` (FCG 4.3) with a non-unit direction, and t-intervals.

use glam::Vec3A;

/// A ray `p(t) = origin + t · dir`. `dir` is never assumed to be unit length: instancing
/// transforms rays without renormalising, so t keeps its meaning across spaces (FCG 13.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3A,
    pub dir: Vec3A,
    /// Time within the shutter, for moving geometry (FCG 13.4.5).
    pub(crate) time: f32,
}

impl Ray {
    #[inline]
    pub fn new(origin: Vec3A, dir: Vec3A) -> Self {
        Ray {
            origin,
            dir,
            time: 0.0,
        }
    }

    #[inline]
    pub fn with_time(self, time: f32) -> Self {
        Ray { time, ..self }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3A {
        self.origin + t * self.dir
    }
}

/// A closed interval of ray parameters `[min, max]`; empty when `min > max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub min: f32,
    pub max: f32,
}

impl Interval {
    #[cfg(test)]
    pub(crate) const EMPTY: Interval = Interval {
        min: f32::INFINITY,
        max: f32::NEG_INFINITY,
    };

    #[inline]
    pub const fn new(min: f32, max: f32) -> Self {
        Interval { min, max }
    }

    /// `[0, ∞)`: everything in front of the origin.
    #[inline]
    pub const fn forward() -> Self {
        Interval::new(0.0, f32::INFINITY)
    }

    #[cfg(test)]
    #[inline]
    pub(crate) fn contains(&self, t: f32) -> bool {
        self.min <= t && t <= self.max
    }

    /// Open on both ends: `min < t < max`. Hits exactly at an end are excluded.
    #[inline]
    pub(crate) fn surrounds(&self, t: f32) -> bool {
        self.min < t && t < self.max
    }

    #[cfg(test)]
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.min > self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    #[test]
    fn at_uses_unnormalised_direction() {
        let r = Ray::new(vec3a(1.0, 0.0, 0.0), vec3a(0.0, 2.0, 0.0));
        assert_eq!(r.at(1.5), vec3a(1.0, 3.0, 0.0));
    }

    #[test]
    fn interval_surrounds_excludes_ends_but_contains_includes_them() {
        let i = Interval::new(1.0, 2.0);
        assert!(i.contains(1.0) && i.contains(2.0));
        assert!(!i.surrounds(1.0) && !i.surrounds(2.0) && i.surrounds(1.5));
        assert!(Interval::EMPTY.is_empty() && !i.is_empty());
    }
}
