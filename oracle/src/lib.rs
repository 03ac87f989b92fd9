//! snell-oracle: exact f64 formulas and the statistics library used to validate snell.
//!
//! This crate never depends on `snell` (the Cargo graph proves it), so an oracle cannot share a
//! bug with the code it checks. Every formula's doc comment states it and cites its source, and
//! every formula is tested against hand-computed values or a second, independent method.

#![forbid(unsafe_code)]

pub mod antialias;
pub mod beer;
pub mod csg;
pub mod dof;
pub mod fresnel;
pub mod furnace;
pub mod glossy;
pub mod instancing;
pub mod motion;
pub mod penumbra;
pub mod quadrature;
pub mod stats;
