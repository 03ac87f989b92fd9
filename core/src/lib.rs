//! snell-core: the tracer of "More Ray Tracing" (FCG chapter 13).
//!
//! Scene loading ([`scene`]), shapes ([`geometry`]), primitives with instances and CSG ([`primitive`]), the BVH
//! ([`accel`]),
//! sampling patterns ([`sampling`]), the Whitted/distribution integrator ([`integrator`]), the
//! deterministic parallel renderer ([`render`]), image output ([`output`]) and batch ray queries
//! ([`batch`]). It depends on nothing of the checking tools: the oracle, the validation suite,
//! `snell diff` and the command line sit above or beside it (ARCHITECTURE.md).
//!
//! The cargo feature `mutants` compiles the hooks of the mutant catalogue ([`mutant`]) in; the
//! checking crate turns it on, the core built alone has none.

pub mod accel;
pub mod batch;
pub mod camera;
pub mod geometry;
pub mod integrator;
pub mod light;
pub mod material;
pub mod math;
pub mod mutant;
pub mod output;
pub mod primitive;
pub mod render;
pub mod sampling;
pub mod scene;
