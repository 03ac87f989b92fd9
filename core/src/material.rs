//! Materials: a closed set dispatched by `match` in the integrator.

use crate::scene::format::{FresnelKind, SplitKind};
use glam::Vec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Material {
    /// Lambertian, BRDF `albedo/π`, direct light only.
    Diffuse { albedo: Vec3 },
    /// Ideal mirror scaled by `reflectance`.
    Mirror { reflectance: Vec3 },
    /// Glass-like dielectric in air (FCG 13.1), Beer attenuation `a^s` inside.
    Dielectric {
        ior: f32,
        attenuation: Vec3,
        fresnel: FresnelKind,
        split: SplitKind,
    },
    /// Mirror direction perturbed over a square of side `blur` (FCG 13.4.4).
    Glossy { reflectance: Vec3, blur: f32 },
}
