//! Benchmarks: ray throughput of the BVH ([`rays`]), render throughput ([`render`]) and render
//! time against error ([`error`]).

pub mod error;
pub mod rays;
pub mod render;
