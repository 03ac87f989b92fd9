//! End-to-end rendering: every fixture scene renders with finite pixels, and renders are
//! bit-identical for any thread count.

use snell_core::render::{Film, render};
use snell_core::scene::format::SamplerKind;
use snell_core::scene::{Scene, load_and_validate};
use std::path::{Path, PathBuf};

fn fixture_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir("fixtures/scenes")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(v.len() >= 3, "fixture scenes missing");
    v
}

/// A fixture at reduced size, for fast tests.
fn small(path: &Path, w: u32, h: u32, spp: u32, sampler: SamplerKind) -> Scene {
    let mut desc = load_and_validate(path).unwrap();
    desc.render.width = w;
    desc.render.height = h;
    desc.render.spp = spp;
    desc.render.sampler = sampler;
    Scene::build(&desc, path.parent().unwrap()).unwrap()
}

fn render_with_threads(scene: &Scene, threads: usize) -> Film {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| render(scene, &|| {}))
}

#[test]
fn every_fixture_scene_renders_finite_nonnegative_pixels() {
    for path in fixture_scenes() {
        let scene = small(&path, 48, 36, 4, SamplerKind::Jittered);
        let film = render_with_threads(&scene, 2);
        assert_eq!(film.non_finite, 0, "{}: NaN/Inf samples", path.display());
        for (k, p) in film.mean.iter().chain(&film.var_of_mean).enumerate() {
            assert!(
                p.is_finite() && p.min_element() >= 0.0,
                "{}: pixel {k} = {p}",
                path.display()
            );
        }
        assert!(film.average() > 1e-3, "{}: image is black", path.display());
    }
}

#[test]
fn renders_are_bit_identical_for_one_and_two_threads() {
    for path in fixture_scenes() {
        for sampler in [
            SamplerKind::Regular,
            SamplerKind::Random,
            SamplerKind::Jittered,
        ] {
            let scene = small(&path, 40, 30, 4, sampler);
            let a = render_with_threads(&scene, 1);
            let b = render_with_threads(&scene, 2);
            let bits = |f: &Film| -> Vec<u64> {
                f.mean
                    .iter()
                    .chain(&f.var_of_mean)
                    .flat_map(|p| p.to_array().map(f64::to_bits))
                    .collect()
            };
            assert_eq!(bits(&a), bits(&b), "{} {sampler:?}", path.display());
        }
    }
}

#[test]
fn the_seed_changes_random_renders_and_only_them() {
    let path = Path::new("fixtures/scenes/spheres.json");
    let mut desc = load_and_validate(path).unwrap();
    desc.render.width = 24;
    desc.render.height = 18;
    desc.render.spp = 4;
    let film = |sampler, seed| {
        let mut d = desc.clone();
        d.render.sampler = sampler;
        d.render.seed = seed;
        render_with_threads(&Scene::build(&d, path.parent().unwrap()).unwrap(), 1)
    };
    assert_ne!(
        film(SamplerKind::Jittered, 1).mean,
        film(SamplerKind::Jittered, 2).mean
    );
    assert_eq!(
        film(SamplerKind::Regular, 1).mean,
        film(SamplerKind::Regular, 2).mean
    );
}
