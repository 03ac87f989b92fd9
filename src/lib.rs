//! snell: a ray tracer for "More Ray Tracing" (FCG ch. 13).

pub mod accel;
pub mod camera;
pub mod cli;
pub mod diff;
pub mod geometry;
pub mod integrator;
pub mod light;
pub mod material;
pub mod math;
pub mod mutant;
pub mod output;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod validate;
