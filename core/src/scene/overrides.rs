//! Loading a scene with the command line's overrides (samples per pixel, sampler, seed)
//! applied and checked against the same bounds as the file.

use super::desc::SamplerKind;
use super::{Scene, load_and_validate, validate};
use crate::sampling::is_square;

/// Load, validate and build a scene with command-line overrides applied.
pub fn load_with_overrides(
    path: &std::path::Path,
    spp: Option<u32>,
    sampler: Option<SamplerKind>,
    seed: Option<u64>,
) -> Result<Scene, String> {
    let mut desc = load_and_validate(path).map_err(|e| e.to_string())?;
    if let Some(s) = spp {
        desc.render.spp = s;
    }
    if let Some(s) = sampler {
        desc.render.sampler = s;
    }
    if let Some(s) = seed {
        desc.render.seed = s;
    }
    let r = &desc.render;
    if r.spp == 0 {
        return Err("--spp must be at least 1".to_string());
    }
    if r.sampler.is_stratified() && !is_square(r.spp) {
        return Err(format!(
            "--spp {}: the {} sampler needs a square sample count (e.g. {} or {})",
            r.spp,
            r.sampler.name(),
            ((r.spp as f64).sqrt().floor() as u32).max(1).pow(2),
            ((r.spp as f64).sqrt().ceil() as u32).pow(2)
        ));
    }
    // Overrides meet the same named bounds as the file (samples per pixel, total samples).
    validate(&desc)
        .map_err(|e| format!("{}: with the command-line overrides: {e}", path.display()))?;
    let base = path.parent().unwrap_or(std::path::Path::new("."));
    Scene::build(&desc, base).map_err(|e| e.to_string())
}
