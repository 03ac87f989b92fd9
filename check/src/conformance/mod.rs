//! `snell conformance`: the oracle suite judging any renderer (docs/conformance.md).
//!
//! The cases of `snell validate` that can be posed as "render this scene; these pixels must
//! have these expected values" are exported ([`export`]) as scene files (snell JSON or Mitsuba 3
//! XML, [`translate_mitsuba`]), the exact expected image with its mask, and a [`manifest`]
//! naming every case, its seeds, its α share and the conventions its scenes rely on — and
//! every case that is *not* exported, with the reason. [`check`] reads a renderer's EXRs and
//! applies the same test as `snell validate` under one family α; [`run`] renders every scene
//! (snell in process, Mitsuba through `tools/mitsuba_conformance.py`, or any command
//! template) and then checks. Both take `--shard I/N`; [`part`] joins the shards' reports.

pub(crate) mod cases;
pub mod check;
pub mod export;
pub(crate) mod manifest;
pub mod part;
pub(crate) mod profile;
pub mod run;
pub mod translate_mitsuba;

pub use manifest::{Format, Manifest};
