//! Benchmarks: ray throughput of the BVH ([`rays`]) and render time against error ([`error`]).

pub mod error;
pub mod rays;
