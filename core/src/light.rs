//! Lights: point lights (hard shadows) and parallelogram area lights (FCG 13.4.2).

use crate::geometry::Parallelogram;
use glam::{Vec3, Vec3A};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// Irradiance `E = I cosθ / r²`.
    Point { position: Vec3A, intensity: Vec3 },
    /// Emits radiance `L` from the side of `normalize(a × b)` (both sides if two-sided).
    Area(AreaLight),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaLight {
    pub(crate) shape: Parallelogram,
    pub(crate) radiance: Vec3,
    pub(crate) two_sided: bool,
    /// `None`: one random point per sample (unbiased). `Some(n)`: `n × n` point lights at the
    /// cell centres (the biased approximation, for comparison).
    pub(crate) grid: Option<u32>,
    /// `shape.normal()` in f32, converted once here rather than at every use.
    pub(crate) normal: Vec3A,
    /// `shape.area()` in f32, likewise.
    pub(crate) area: f32,
}

impl AreaLight {
    pub(crate) fn new(
        shape: Parallelogram,
        radiance: Vec3,
        two_sided: bool,
        grid: Option<u32>,
    ) -> Self {
        AreaLight {
            shape,
            radiance,
            two_sided,
            grid,
            normal: shape.normal().as_vec3a(),
            area: shape.area() as f32,
        }
    }

    /// Whether the light emits toward direction `w` leaving its surface.
    #[inline]
    pub(crate) fn emits_toward(&self, w: Vec3A) -> bool {
        use crate::mutant::{Mutant, active};
        if active(Mutant::LightAlwaysTwoSided) {
            return true;
        }
        (self.two_sided && !active(Mutant::LightNeverTwoSided)) || w.dot(self.normal) > 0.0
    }
}
