//! Building the suite's small scenes through the tracer's own loader types, and sampling them
//! through its real code paths (camera → `render_pixel`, or a given ray → the integrator with
//! the pixel sampler's per-dimension sets, exactly as `render_pixel` drives them).

use crate::validate::case::Panel;
use crate::validate::suite::Ctx;
use glam::DVec3;
use serde_json::Value;
use snell_core::integrator::{Integrator, SampleCtx};
use snell_core::light::Light;
use snell_core::math::Ray;
use snell_core::render::{Film, PixelStats, Plan, render, render_pixel};
use snell_core::sampling::PixelSampler;
use snell_core::scene::{Scene, SceneDesc, parse_and_validate};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// NaN or infinite samples met by the suite's renders so far (all of `render_all`,
/// `Pixels::pixel` and `Pixels::along`); the suite fails any case during which it grows.
static NON_FINITE: AtomicU64 = AtomicU64::new(0);

/// The count of non-finite samples the suite's renders have produced in this process.
pub fn non_finite_count() -> u64 {
    NON_FINITE.load(Ordering::Relaxed)
}

/// Build a scene from its JSON description (docs/scene-format.md), through the loader's
/// own parser and validator. The suite's scenes are fixed and valid, so a failure here is a bug
/// in the suite: panic with the loader's message.
pub(crate) fn build(v: Value) -> Scene {
    let desc: SceneDesc = parse_and_validate(&v.to_string())
        .unwrap_or_else(|e| panic!("suite scene is invalid: {e}"));
    let mut scene = Scene::build(&desc, Path::new(".")).expect("suite scene builds");
    // One batch (full stratification, most power): the cases estimate their variance across
    // pixels and replicates, never from a pixel's variance channel; the batch split that
    // renders use by default is checked by tests/variance.rs.
    if desc.render.batch.is_none() {
        scene.settings.batch = Some(scene.settings.spp);
    }
    scene
}

/// The scene file of a suite scene as another renderer (or `snell render`) gets it: the JSON
/// with the one batch [`build`] gives the suite's renders written out (`render.batch` = its
/// spp, where the scene names no batch), so a render of the file is the render the suite makes.
pub(crate) fn as_file(v: &Value) -> Value {
    let desc: SceneDesc = parse_and_validate(&v.to_string())
        .unwrap_or_else(|e| panic!("suite scene is invalid: {e}"));
    let mut v = v.clone();
    if desc.render.batch.is_none() {
        v["render"]["batch"] = desc.render.spp.into();
    }
    v
}

/// A silhouette scene, the image cases' convention (docs/conformance.md): `objects` black (a
/// mirror of zero reflectance) against a white background, one level deep, so every pixel is
/// the uncovered fraction of its area; `size × size` pixels of `spp` samples by `sampler`,
/// seeded for replicate `rep` of `ctx`. `camera` is the file's camera object.
pub(crate) fn silhouette_scene(
    ctx: &Ctx,
    rep: u64,
    size: u32,
    spp: u32,
    sampler: &str,
    camera: Value,
    objects: Value,
) -> Value {
    serde_json::json!({
        "render": {"width": size, "height": size, "spp": spp, "sampler": sampler,
                   "seed": ctx.sub_seed(rep), "max_depth": 1},
        "camera": camera,
        "background": [1, 1, 1],
        "materials": {"black": {"type": "mirror", "reflectance": [0, 0, 0]}},
        "objects": objects
    })
}

/// A parallelogram light as JSON (two-sided, distribution shadows).
pub(crate) fn light(corner: [f64; 3], a: [f64; 3], b: [f64; 3], radiance: f64) -> Value {
    serde_json::json!({"type": "parallelogram", "corner": corner, "edge_a": a, "edge_b": b,
                       "radiance": [radiance, radiance, radiance], "two_sided": true})
}

/// Render the whole image.
pub(crate) fn render_all(scene: &Scene) -> Film {
    let film = render(scene, &|| {});
    NON_FINITE.fetch_add(film.non_finite, Ordering::Relaxed);
    film
}

/// A scene plus what `render_pixel` needs, to estimate chosen pixels only.
pub(crate) struct Pixels<'a> {
    pub(crate) scene: &'a Scene,
    integrator: Integrator<'a>,
    plan: Plan,
    area_lights: u32,
}

impl<'a> Pixels<'a> {
    pub(crate) fn new(scene: &'a Scene) -> Self {
        Pixels {
            scene,
            integrator: Integrator::new(scene),
            plan: Plan::of(scene),
            area_lights: area_lights(scene),
        }
    }

    /// `render_pixel` of pixel `(i, j)`.
    pub(crate) fn pixel(&self, i: u32, j: u32) -> PixelStats {
        let p = render_pixel(
            self.scene,
            &self.integrator,
            &self.plan,
            self.area_lights,
            i,
            j,
        );
        NON_FINITE.fetch_add(p.non_finite as u64, Ordering::Relaxed);
        p
    }

    /// The mean of `scene.settings.spp` samples along one fixed ray, with the sample sets of
    /// pixel number `pixel` (so different `pixel` values are independent streams). This is
    /// `render_pixel` with the camera replaced by the given ray: the integrator, sample sets
    /// and dimension bookkeeping are the tracer's.
    pub(crate) fn along(&self, ray: &Ray, pixel: u64) -> DVec3 {
        let s = self.scene.settings;
        let sampler = PixelSampler {
            kind: s.sampler,
            spp: s.spp,
            batch: s.batch_size(),
            seed: s.seed,
            pixel,
        };
        let mut ctx = SampleCtx::new(&sampler, self.area_lights);
        let mut sum = DVec3::ZERO;
        for k in 0..s.spp as usize {
            ctx.k = k;
            let l = self.integrator.li(ray, 0, &mut ctx).as_dvec3();
            if !l.is_finite() {
                NON_FINITE.fetch_add(1, Ordering::Relaxed);
            }
            sum += l;
        }
        sum / s.spp as f64
    }
}

fn area_lights(scene: &Scene) -> u32 {
    scene
        .lights
        .iter()
        .filter(|l| matches!(l, Light::Area(_)))
        .count() as u32
}

/// Mean of the three channels.
pub(crate) fn grey(v: DVec3) -> f64 {
    (v.x + v.y + v.z) / 3.0
}

/// The tested pixels of `reps` independent renders of one square image.
pub(crate) struct Replicates {
    /// Red channel of every tested pixel (e.g. oracle value strictly inside (0, 1)), all
    /// replicates.
    pub(crate) estimate: Vec<f64>,
    /// The oracle values of those pixels, in the same order.
    pub(crate) oracle: Vec<f64>,
    /// The first replicate beside the oracle image.
    pub(crate) panel: Panel,
}

/// A case posed as images (what `snell conformance export` writes out): replicate `r` renders
/// `scenes[r]`, a `size × size` image whose expected red channel is `want` (row-major); the
/// test uses the pixels [`partly_covered`] by the oracle, for a shadow case the pixels
/// [`penumbra_pixels`] of `want` and `lit`, or the pixels `tested` names.
#[derive(Debug, Clone)]
pub struct Posed {
    pub(crate) spp: u32,
    pub(crate) size: u32,
    pub(crate) want: Vec<f64>,
    /// A shadow case's expected image without its occluder (each pixel's fully lit value).
    pub(crate) lit: Option<Vec<f64>>,
    /// The tested pixels, for a case whose mask is neither of the above (e.g. every pixel a
    /// sphere's silhouette touches, `refraction.sphere.furnace`).
    pub(crate) tested: Option<Vec<bool>>,
    pub(crate) scenes: Vec<Value>,
    pub(crate) title: String,
}

/// A penumbra pixel's expected value differs from the umbra's (0) and from its own fully lit
/// value by more than this (radiance units): far above the oracle's quadrature error
/// (< 10⁻⁶ here) and the f32 rounding of the exported EXR (~3·10⁻⁸ at radiance 0.5), so the
/// mask a reader rebuilds from the EXR is the suite's.
pub(crate) const PENUMBRA_EPS: f64 = 1e-5;

/// Whether a pixel of expected value `w` and fully lit value `lit` is in the penumbra.
pub(crate) fn in_penumbra(w: f64, lit: f64) -> bool {
    w > PENUMBRA_EPS && w < lit - PENUMBRA_EPS
}

/// The pixels of `pose` in the penumbra (`pose.lit` must be set).
pub(crate) fn penumbra_pixels(pose: &Posed) -> Vec<bool> {
    let lit = pose
        .lit
        .as_ref()
        .expect("a shadow case has its fully lit image");
    pose.want
        .iter()
        .zip(lit)
        .map(|(&w, &l)| in_penumbra(w, l))
        .collect()
}

/// Whether an oracle value is strictly inside (0, 1): the pixels the coverage tests use.
pub(crate) fn partly_covered(w: f64) -> bool {
    w > 1e-9 && w < 1.0 - 1e-9
}

/// Render every replicate of `pose` (typically a sub-seed apart) and collect the pixels the
/// oracle image has partly covered.
pub(crate) fn replicates(pose: &Posed) -> Replicates {
    let keep: Vec<bool> = pose.want.iter().map(|&w| partly_covered(w)).collect();
    replicates_where(pose, &keep)
}

/// Render every replicate of `pose` and collect the pixels `k` with `keep[k]`.
pub(crate) fn replicates_where(pose: &Posed, keep: &[bool]) -> Replicates {
    let size = pose.size;
    assert!(!pose.scenes.is_empty() && pose.want.len() == (size * size) as usize);
    assert_eq!(keep.len(), pose.want.len());
    let (mut estimate, mut oracle, mut first) = (Vec::new(), Vec::new(), None);
    for v in &pose.scenes {
        let img: Vec<f64> = render_all(&build(v.clone()))
            .mean
            .iter()
            .map(|p| p.x)
            .collect();
        for (k, &w) in pose.want.iter().enumerate() {
            if keep[k] {
                estimate.push(img[k]);
                oracle.push(w);
            }
        }
        first.get_or_insert(img);
    }
    let panel = Panel {
        title: pose.title.clone(),
        width: size,
        height: size,
        render: first.expect("at least one replicate"),
        oracle: pose.want.clone(),
    };
    Replicates {
        estimate,
        oracle,
        panel,
    }
}
