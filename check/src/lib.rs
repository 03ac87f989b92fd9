//! snell-check: the checking tools above the tracer.
//!
//! The validation suite behind `snell validate` ([`validate`], the only place where the tracer
//! and `snell_oracle` meet), the mutant catalogue's runner, regression diffs ([`diff`]), the
//! reference fixtures ([`fixtures`]) and the benchmarks ([`bench`]). It builds `snell-core`
//! with its `mutants` feature. The command line (`snell`) sits on top (ARCHITECTURE.md).

pub mod bench;
pub mod conformance;
pub mod diff;
mod error;
pub mod fixtures;
pub mod json;
pub mod junit;
pub mod merge;
pub mod plot;
pub mod progress;
pub mod provenance;
pub mod shard;
pub mod validate;

pub use error::Error;
