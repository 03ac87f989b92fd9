//! Materials: each kind's checks and its runtime [`Material`], in one match.

use super::checks::{err, in_range, num, positive, show};
use crate::material::Material;
use crate::scene::format::{MaterialDesc, SceneError, V3};
use glam::Vec3;

/// Checks a material (reflectances and attenuation in range, a positive index of refraction, a
/// non-negative blur) and converts it to the tracer's [`Material`].
pub(super) fn material(path: &str, m: &MaterialDesc) -> Result<Material, SceneError> {
    let unit_range = |field: &str, v: &V3, open_lo: bool| {
        in_range(&format!("{path}.{field}"), v, 0.0, 1.0, open_lo, field)
    };
    Ok(match *m {
        MaterialDesc::Diffuse { albedo } => {
            unit_range("albedo", &albedo, false)?;
            Material::Diffuse { albedo: v3(albedo) }
        }
        MaterialDesc::Mirror { reflectance } => {
            unit_range("reflectance", &reflectance, false)?;
            Material::Mirror {
                reflectance: v3(reflectance),
            }
        }
        MaterialDesc::Dielectric {
            ior,
            attenuation,
            fresnel,
            split,
        } => {
            positive(&format!("{path}.ior"), ior, "the index of refraction")?;
            unit_range("attenuation", &attenuation, true)?;
            Material::Dielectric {
                ior: ior as f32,
                attenuation: v3(attenuation),
                fresnel,
                split,
            }
        }
        MaterialDesc::Glossy { reflectance, blur } => {
            unit_range("reflectance", &reflectance, false)?;
            let p = format!("{path}.blur");
            if num(&p, blur)? < 0.0 {
                return Err(err(p, format!("must not be negative; got {}", show(blur))));
            }
            Material::Glossy {
                reflectance: v3(reflectance),
                blur: blur as f32,
            }
        }
    })
}

/// A colour as the tracer stores it.
pub(super) fn v3(a: V3) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}
