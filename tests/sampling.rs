//! Distribution ray tracing's sampling (FCG 13.4): decorrelated dimensions, uniform lenses,
//! glossy directions above the surface, and zero-length shutters that change nothing.

use glam::{Vec2, Vec3A};
use snell_core::camera::{Lens, lens_offset};
use snell_core::integrator::glossy_direction;
use snell_core::render::render;
use snell_core::sampling::{PixelSampler, SampleRng, dim, pattern};
use snell_core::scene::format::{LensShape, SamplerKind};
use snell_core::scene::{Scene, load_and_validate};
use snell_oracle::antialias;
use snell_oracle::stats::{FamilyBudget, chi2_gof_pooled, normal_two_sided_p};

/// Tests in this file that can raise a false alarm; the file's budget is split among them.
const STATISTICAL_TESTS: usize = 4;
/// False-alarm budget for this file (the whole `cargo test` suite budgets 0.01 across files).
const FILE_ALPHA: f64 = 1e-3;

fn alpha() -> f64 {
    FamilyBudget::new(FILE_ALPHA, STATISTICAL_TESTS)
        .unwrap()
        .sidak()
}

/// Pearson correlation of x-coordinates of sample k across two sets, pooled over many pixels:
/// Fisher's z-statistic `√N · r` is ≈ N(0, 1) when the sets are independent.
fn pooled_correlation_z(pairs: &[(Vec2, Vec2)]) -> f64 {
    let n = pairs.len() as f64;
    let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (a, b) in pairs {
        let (x, y) = (a.x as f64, b.x as f64);
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
    }
    let cov = sxy / n - sx * sy / (n * n);
    let r = cov / ((sxx / n - (sx / n).powi(2)).sqrt() * (syy / n - (sy / n).powi(2)).sqrt());
    r * n.sqrt()
}

#[test]
fn pixel_and_light_samples_are_uncorrelated_but_unshuffled_sets_are_not() {
    let mut shuffled = Vec::new();
    let mut unshuffled = Vec::new();
    for pixel in 0..2000u64 {
        let s = PixelSampler {
            kind: SamplerKind::Jittered,
            spp: 16,
            batch: 16,
            seed: 7,
            pixel,
        };
        let px = s.pixel_set();
        let light = s.dimension_set(dim::FIRST_FREE);
        let mut rng = SampleRng::new(7, pixel, dim::FIRST_FREE);
        let raw = pattern(SamplerKind::Jittered, 16, &mut rng);
        shuffled.extend(px.iter().copied().zip(light));
        unshuffled.extend(px.iter().copied().zip(raw));
    }
    let z = pooled_correlation_z(&shuffled);
    assert!(
        normal_two_sided_p(z) > alpha(),
        "shuffled sets correlated: z = {z}"
    );
    let z_bad = pooled_correlation_z(&unshuffled);
    assert!(
        normal_two_sided_p(z_bad) < 1e-12,
        "unshuffled sets should correlate: z = {z_bad}"
    );
}

/// χ² of lens offsets binned on a 10×10 grid over the aperture's bounding square, expected
/// counts from the exact cell ∩ aperture areas.
fn lens_chi2(shape: LensShape) -> f64 {
    let lens = Lens {
        shape,
        size: 2.0,
        focus_distance: 1.0,
    };
    const G: usize = 10;
    let mut counts = vec![0.0; G * G];
    let mut n = 0.0;
    for pixel in 0..4000u64 {
        let s = PixelSampler {
            kind: SamplerKind::Jittered,
            spp: 16,
            batch: 16,
            seed: 3,
            pixel,
        };
        for xi in s.dimension_set(dim::LENS) {
            let (a, b) = lens_offset(&lens, xi);
            let i = (((a + 1.0) / 2.0 * G as f32) as usize).min(G - 1);
            let j = (((b + 1.0) / 2.0 * G as f32) as usize).min(G - 1);
            counts[j * G + i] += 1.0;
            n += 1.0;
        }
    }
    let cell = 2.0 / G as f64;
    let total_area = match shape {
        LensShape::Square => 4.0,
        LensShape::Disk => std::f64::consts::PI,
    };
    let expected: Vec<f64> = (0..G * G)
        .map(|k| {
            let (x0, y0) = (-1.0 + (k % G) as f64 * cell, -1.0 + (k / G) as f64 * cell);
            let area = match shape {
                LensShape::Square => cell * cell,
                LensShape::Disk => antialias::rect_disk_area(
                    antialias::Rect::new(x0, y0, x0 + cell, y0 + cell),
                    [0.0, 0.0],
                    1.0,
                ),
            };
            n * area / total_area
        })
        .collect();
    chi2_gof_pooled(&counts, &expected, 0, 5.0).unwrap().p_value
}

#[test]
fn lens_samples_are_uniform_on_the_square_and_the_disk() {
    for shape in [LensShape::Square, LensShape::Disk] {
        let p = lens_chi2(shape);
        assert!(p > alpha(), "{shape:?} lens: chi2 p = {p}");
    }
}

#[test]
fn glossy_directions_are_never_below_the_surface() {
    let mut rng = SampleRng::new(1, 2, 3);
    let mut zeroed = 0;
    for _ in 0..20000 {
        let n = Vec3A::new(
            rng.next_f32() - 0.5,
            rng.next_f32() - 0.5,
            rng.next_f32() - 0.5,
        )
        .normalize();
        // Mirror directions from grazing to normal.
        let t = Vec3A::new(
            rng.next_f32() - 0.5,
            rng.next_f32() - 0.5,
            rng.next_f32() - 0.5,
        );
        let tangent = (t - t.dot(n) * n).normalize();
        let c = rng.next_f32();
        let r = (c * n + (1.0 - c * c).sqrt() * tangent).normalize();
        let xi = Vec2::new(rng.next_f32(), rng.next_f32());
        match glossy_direction(r, n, 0.8, xi) {
            Some(d) => assert!(d.dot(n) > 0.0),
            None => zeroed += 1,
        }
    }
    assert!(
        zeroed > 0,
        "grazing cases never zeroed: the test would not see the bug"
    );
}

#[test]
fn a_zero_length_shutter_renders_bit_identically_to_none() {
    let path = std::path::Path::new("fixtures/scenes/spheres.json");
    let mut desc = load_and_validate(path).unwrap();
    desc.render.width = 32;
    desc.render.height = 24;
    desc.render.sampler = SamplerKind::Jittered;
    let without = render(
        &Scene::build(&desc, path.parent().unwrap()).unwrap(),
        &|| {},
    );
    desc.camera.shutter = Some([0.5, 0.5]);
    let with = render(
        &Scene::build(&desc, path.parent().unwrap()).unwrap(),
        &|| {},
    );
    assert_eq!(without, with);
    assert_eq!(without.non_finite, 0);
}
