//! Lights: point lights (hard shadows) and parallelogram area lights (FCG 13.4.2).

use crate::geometry::Parallelogram;
use crate::scene::desc::{LightDesc, ShadowKind};
use glam::{DVec3, Vec3, Vec3A};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// Irradiance `E = I cosθ / r²`.
    Point { position: Vec3A, intensity: Vec3 },
    /// Emits radiance `L` from the side of `normalize(a × b)` (both sides if two-sided).
    Area(AreaLight),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaLight {
    pub shape: Parallelogram,
    pub radiance: Vec3,
    pub two_sided: bool,
    /// `None`: one random point per sample (unbiased). `Some(n)`: `n × n` point lights at the
    /// cell centres (the biased approximation, for comparison).
    pub grid: Option<u32>,
}

impl AreaLight {
    /// Whether the light emits toward direction `w` leaving its surface.
    #[inline]
    pub fn emits_toward(&self, w: Vec3A) -> bool {
        use crate::mutant::{Mutant, active};
        if active(Mutant::LightAlwaysTwoSided) {
            return true;
        }
        let n = self.shape.normal().as_vec3a();
        (self.two_sided && !active(Mutant::LightNeverTwoSided)) || w.dot(n) > 0.0
    }
}

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

impl Light {
    pub fn from_desc(d: &LightDesc) -> Self {
        match *d {
            LightDesc::Point {
                position,
                intensity,
            } => Light::Point {
                position: DVec3::from(position).as_vec3a(),
                intensity: v3(intensity),
            },
            LightDesc::Parallelogram {
                corner,
                edge_a,
                edge_b,
                radiance,
                two_sided,
                shadow,
                grid_n,
            } => Light::Area(AreaLight {
                shape: Parallelogram::new(corner.into(), edge_a.into(), edge_b.into()),
                radiance: v3(radiance),
                two_sided,
                grid: match shadow {
                    ShadowKind::Distribution => None,
                    ShadowKind::Grid => Some(grid_n.unwrap_or(1).max(1)),
                },
            }),
        }
    }
}
