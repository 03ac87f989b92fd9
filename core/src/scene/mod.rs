//! Scene files, as a one-way pipeline:
//!
//! - [`format`]: the file as written — the serde description ([`SceneDesc`]), reading and
//!   parsing it, errors that name the place ([`SceneError`]) and OBJ meshes. It knows no
//!   runtime type.
//! - [`build`]: description → runtime [`Scene`] ([`Scene::build`]), checking every value as it
//!   converts it, so building returns the error with the JSON path.
//! - [`Scene`] (`world.rs`): what the tracer reads. The runtime modules (camera, light,
//!   material, sampling, integrator, render) use `format`'s small enums and `Scene`, never
//!   `build`.
//!
//! [`load`] is the usual entry point: read the file, parse it, build it; every error is a
//! [`SceneError`] naming the file, line:column and JSON path, and maps to exit status 2.

pub mod build;
pub mod format;
mod world;

#[cfg(test)]
mod tests;

pub use format::mesh;
pub use format::{SceneDesc, SceneError, Settings, locate, parse_scene, read_scene_text};
pub use world::Scene;

use format::SamplerKind;
use std::path::Path;

/// The directory a scene file's mesh paths are relative to.
fn base_of(path: &Path) -> &Path {
    path.parent().unwrap_or(Path::new("."))
}

/// Reads, parses and builds the scene file at `path`. Errors name the file as given and the
/// line:column of the offending value.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let text = read_scene_text(path)?;
    let desc = parse_scene(&text).map_err(|e| e.in_file(&file))?;
    Scene::build(&desc, base_of(path)).map_err(|e| locate(e, &text).in_file(&file))
}

/// Parses and builds scene text (mesh paths relative to `base`); errors are located in `text`.
pub fn parse_and_build(text: &str, base: &Path) -> Result<Scene, SceneError> {
    let desc = parse_scene(text)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    Scene::build(&desc, base).map_err(|e| locate(e, text))
}

/// Reads and parses the scene file at `path` and checks that it builds, returning the
/// description (for callers that edit it before building it themselves). Errors as [`load`].
pub fn load_and_validate(path: &Path) -> Result<SceneDesc, SceneError> {
    let file = path.display().to_string();
    let text = read_scene_text(path)?;
    let desc = parse_scene(&text).map_err(|e| e.in_file(&file))?;
    Scene::build(&desc, base_of(path)).map_err(|e| locate(e, &text).in_file(&file))?;
    Ok(desc)
}

/// Parses scene text and checks that it builds (mesh paths relative to the working
/// directory), returning the description; errors are located in `text`.
pub fn parse_and_validate(text: &str) -> Result<SceneDesc, SceneError> {
    let desc = parse_scene(text)?;
    let located = text.strip_prefix('\u{feff}').unwrap_or(text);
    Scene::build(&desc, Path::new(".")).map_err(|e| locate(e, located))?;
    Ok(desc)
}

/// Loads and builds a scene with command-line overrides (samples per pixel, sampler, seed)
/// applied and checked against the same bounds as the file.
pub fn load_with_overrides(
    path: &Path,
    spp: Option<u32>,
    sampler: Option<SamplerKind>,
    seed: Option<u64>,
) -> Result<Scene, String> {
    let file = path.display().to_string();
    let text = read_scene_text(path).map_err(|e| e.to_string())?;
    let mut desc = parse_scene(&text).map_err(|e| e.in_file(&file).to_string())?;
    let in_file = |e: SceneError| locate(e, &text).in_file(&file).to_string();
    // The file's own settings first, so their errors point into the file.
    build::check_settings(&desc.render).map_err(in_file)?;
    let r = &mut desc.render;
    r.spp = spp.unwrap_or(r.spp);
    r.sampler = sampler.unwrap_or(r.sampler);
    r.seed = seed.unwrap_or(r.seed);
    if r.spp == 0 {
        return Err("--spp must be at least 1".to_string());
    }
    if r.sampler.is_stratified() && !crate::sampling::is_square(r.spp) {
        return Err(format!(
            "--spp {}: the {} sampler needs a square sample count (e.g. {} or {})",
            r.spp,
            r.sampler.name(),
            ((r.spp as f64).sqrt().floor() as u32).max(1).pow(2),
            ((r.spp as f64).sqrt().ceil() as u32).pow(2)
        ));
    }
    // Overrides meet the same named bounds as the file (samples per pixel, total samples).
    build::check_settings(r)
        .map_err(|e| format!("{}: with the command-line overrides: {e}", path.display()))?;
    Scene::build(&desc, base_of(path)).map_err(in_file)
}
