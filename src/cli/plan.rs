//! `snell plan SCENE`: what the scene contains and what the render needs.

use super::CliError;
use super::render::load;
use snell_core::light::Light;
use snell_core::primitive::Shape;
use snell_core::render::Plan;
use snell_core::scene::format::SamplerKind;
use std::collections::BTreeMap;
use std::path::Path;

pub fn run(path: &Path) -> Result<(), CliError> {
    let scene = load(path, None, None, None)?;
    let s = scene.settings;
    println!("scene {}", path.display());
    println!(
        "  render:        {}x{}, {} spp {}, seed {}, max_depth {}",
        s.width,
        s.height,
        s.spp,
        s.sampler.name(),
        s.seed,
        s.max_depth
    );
    let batch = s.batch_size().clamp(1, s.spp.max(1));
    let side = batch.isqrt();
    let strata = if s.sampler != SamplerKind::Random && batch > 1 {
        format!(" ({side}×{side} strata)")
    } else {
        String::new()
    };
    println!(
        "  batches:       {} of {batch} sample(s){strata}, variance of the mean on {} dof",
        s.batches(),
        s.variance_dof()
    );
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for p in scene.accel.prims() {
        let k = match p.shape {
            Shape::Triangle(_) => "triangles",
            Shape::Sphere(_) => "spheres",
            Shape::Box(_) => "boxes",
            Shape::Parallelogram(_) => "parallelograms",
            Shape::Plane(_) => "planes (unbounded, outside the BVH)",
            Shape::MovingSphere(_) => "moving spheres",
            Shape::Instance(_) => "instances",
            Shape::Csg(_) => "CSG solids",
        };
        *kinds.entry(k).or_default() += 1;
    }
    println!("  primitives:    {}", scene.accel.prims().len());
    for (k, n) in kinds {
        println!("    {n:>9} {k}");
    }
    println!("  materials:     {}", scene.material_names.join(", "));
    let points = scene
        .lights
        .iter()
        .filter(|l| matches!(l, Light::Point { .. }))
        .count();
    let areas = scene.lights.len() - points;
    println!("  lights:        {points} point, {areas} parallelogram");
    println!("{}", Plan::of(&scene));
    Ok(())
}
