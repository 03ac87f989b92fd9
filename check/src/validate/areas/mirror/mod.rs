//! Mirror reflection (FCG 13.1, 4.8): an ideal mirror of reflectance `ρ` returns `ρ` times the
//! radiance arriving along the mirror direction, exactly. A fixed ray is traced through the
//! tracer's integrator (`Pixels::along`) into a mirror floor that reflects it into a large
//! two-sided light of radiance `L` on a black background, so the exact answer is `ρ L` per
//! channel; a second mirror in the path gives `ρ₁ ρ₂ L` when `max_depth` allows two bounces, and
//! exactly 0 when it does not. No randomness is involved: deterministic cases (no α).

use crate::validate::case::Case;
use crate::validate::scenes::{Pixels, build, light};
use crate::validate::suite::{CaseDef, Kind};
use glam::Vec3A;
use serde_json::{Value, json};
use snell_core::math::Ray;

/// Per-channel reflectances: distinct, so a channel mix-up or `ρ²` shows in every channel.
const FLOOR: [f64; 3] = [0.9, 0.6, 0.3];
const WALL: [f64; 3] = [0.8, 0.5, 0.7];
/// Radiance of the light the mirrors reflect.
const RADIANCE: f64 = 2.0;
/// Relative tolerance: `ρ` and `L` are stored in f32 (relative rounding 2⁻²⁴ each) and
/// multiplied in f32, so a correct tracer is within a few ulps (≈ 1e-7); every bug of interest
/// (reflectance applied twice, not at all, a bounce lost) is off by ≥ 10 %.
pub(crate) const MIRROR_REL_TOL: f64 = 1e-5;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("mirror.reflectance.exact", Kind::Deterministic, |_| {
            one_bounce()
        }),
        CaseDef::new("mirror.two_bounces.exact", Kind::Deterministic, |_| {
            two_bounces(2)
        }),
        CaseDef::new("mirror.depth_limit.exact", Kind::Deterministic, |_| {
            two_bounces(1)
        }),
    ]
}

fn scene(objects: Value, max_depth: u32) -> snell_core::scene::Scene {
    build(json!({
        "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular", "seed": 0,
                   "max_depth": max_depth},
        "camera": {"eye": [0, 5, 5], "look_at": [0, 0, 0]},
        "background": [0, 0, 0],
        "materials": {"floor": {"type": "mirror", "reflectance": FLOOR},
                      "wall": {"type": "mirror", "reflectance": WALL}},
        // x ∈ [−10, 0.9], z ∈ [−10, 10] at height 2: clear of the wall at x = 1.
        "lights": [light([-10.0, 2.0, -10.0], [10.9, 0.0, 0.0], [0.0, 0.0, 20.0], RADIANCE)],
        "objects": objects
    }))
}

/// The traced radiance along `ray` against `want` (per channel), worst relative error shown.
fn compare(scene: &snell_core::scene::Scene, ray: Ray, want: [f64; 3], note: &str) -> Case {
    let got = Pixels::new(scene).along(&ray, 0).to_array();
    let (k, err) = (0..3)
        .map(|k| {
            let e = (got[k] - want[k]).abs();
            (k, if want[k] > 0.0 { e / want[k] } else { e })
        })
        .fold((0, -1.0f64), |a, b| if b.1 > a.1 { b } else { a });
    Case::tolerance(want[k], got[k], err, MIRROR_REL_TOL)
        .samples(1)
        .note(note.to_string())
}

/// One bounce off the floor (`y = 0`) into the light: `ρ_floor · L`.
fn one_bounce() -> Case {
    let objects = json!([
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}
    ]);
    let ray = Ray::new(Vec3A::new(0.0, 1.0, 0.0), Vec3A::new(0.2, -1.0, 0.1));
    let want = FLOOR.map(|r| r * RADIANCE);
    compare(
        &scene(objects, 1),
        ray,
        want,
        "ρ L, one bounce, per channel",
    )
}

/// Floor, then a wall (`x = 1`, facing −x), then the light: the ray from `(0, 1, 0)` along
/// `(0.5, −1, 0)` meets the floor at `(0.5, 0, 0)`, the wall at `(1, 1, 0)` and the light at
/// `(0.5, 2, 0)`. Exact `ρ_floor ρ_wall L` with two bounces allowed, 0 with one.
fn two_bounces(max_depth: u32) -> Case {
    let objects = json!([
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
        {"type": "plane", "point": [1, 0, 0], "normal": [-1, 0, 0], "material": "wall"}
    ]);
    let ray = Ray::new(Vec3A::new(0.0, 1.0, 0.0), Vec3A::new(0.5, -1.0, 0.0));
    let want: [f64; 3] = if max_depth >= 2 {
        [0, 1, 2].map(|k| FLOOR[k] * WALL[k] * RADIANCE)
    } else {
        [0.0; 3]
    };
    let note = format!("ρ₁ ρ₂ L through two mirrors at max_depth {max_depth}");
    compare(&scene(objects, max_depth), ray, want, &note)
}
