//! Materials: a closed set dispatched by `match` in the integrator.

use crate::scene::desc::{FresnelKind, MaterialDesc, SplitKind};
use glam::Vec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Material {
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

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

impl Material {
    pub fn from_desc(d: &MaterialDesc) -> Self {
        match *d {
            MaterialDesc::Diffuse { albedo } => Material::Diffuse { albedo: v3(albedo) },
            MaterialDesc::Mirror { reflectance } => Material::Mirror {
                reflectance: v3(reflectance),
            },
            MaterialDesc::Dielectric {
                ior,
                attenuation,
                fresnel,
                split,
            } => Material::Dielectric {
                ior: ior as f32,
                attenuation: v3(attenuation),
                fresnel,
                split,
            },
            MaterialDesc::Glossy { reflectance, blur } => Material::Glossy {
                reflectance: v3(reflectance),
                blur: blur as f32,
            },
        }
    }

    /// Whether light can pass through (so shadow rays need more than an any-hit query).
    pub fn is_transmissive(&self) -> bool {
        matches!(self, Material::Dielectric { .. })
    }
}
