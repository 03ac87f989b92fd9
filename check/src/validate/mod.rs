//! `snell validate`: the validation suite, snell's main job (docs/validation.md; report: docs/report-schema.md).
//!
//! Every case renders or samples through the tracer's real code paths (scenes built from the
//! scene format, `render`/`render_pixel`, the integrator with its sample sets, the camera, the
//! accelerator) and compares with an exact answer from `snell_oracle` by a proper test. The
//! suite's false-alarm probability is budgeted as a whole ([`budget::FAMILY_ALPHA`]).
//!
//! This module is the only place where `snell` and `snell_oracle` meet; code that renders
//! never calls the oracle.

pub mod areas;
pub mod budget;
pub mod calibrate;
pub(crate) mod case;
pub mod html;
pub mod mutants;
pub(crate) mod report;
pub(crate) mod scenes;
pub(crate) mod stat;
pub mod suite;

pub use report::Report;
pub use suite::{Options, Profile, run};
