//! The cases, one file per `area` of docs/report-schema.md.

pub mod antialiasing;
pub mod beer;
pub mod bvh;
pub mod convergence;
pub mod csg;
pub mod depth_of_field;
pub mod fresnel;
pub mod glossy;
pub mod instancing;
pub mod motion_blur;
pub mod refraction;
pub mod soft_shadows;
pub mod stability;
