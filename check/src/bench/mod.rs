//! Benchmarks: ray throughput of the BVH ([`rays`], on the meshes of [`meshes`]), render
//! throughput ([`render`]) and render time against error ([`error`]).

pub mod error;
pub mod meshes;
pub mod rays;
pub mod render;
