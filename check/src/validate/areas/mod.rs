//! The cases, one folder per area: each area's cases, scenes and helpers live in
//! `areas/<area>/`, and a case's area is the first component of its id
//! (`soft_shadows.penumbra.pooled` is in `soft_shadows`). [`AREAS`] is the one list of areas,
//! in report order.

pub mod antialiasing;
pub mod beer;
pub(crate) mod bvh;
pub(crate) mod convergence;
pub(crate) mod csg;
pub mod depth_of_field;
pub(crate) mod fresnel;
pub mod glossy;
pub mod instancing;
pub(crate) mod mirror;
pub mod motion_blur;
pub(crate) mod refraction;
pub mod soft_shadows;
pub(crate) mod stability;

use super::suite::CaseDef;

/// An area: its name and the function listing its cases.
pub(crate) type Area = (&'static str, fn() -> Vec<CaseDef>);

/// Every area with its cases, in report order.
pub(crate) const AREAS: [Area; 14] = [
    ("fresnel", fresnel::cases),
    ("beer", beer::cases),
    ("refraction", refraction::cases),
    ("instancing", instancing::cases),
    ("csg", csg::cases),
    ("antialiasing", antialiasing::cases),
    ("soft_shadows", soft_shadows::cases),
    ("depth_of_field", depth_of_field::cases),
    ("mirror", mirror::cases),
    ("glossy", glossy::cases),
    ("motion_blur", motion_blur::cases),
    ("bvh", bvh::cases),
    ("convergence", convergence::cases),
    ("stability", stability::cases),
];
