//! The scene file's data model: plain serde structs that mirror docs/scene-format.md one to one.
//!
//! Field names are the JSON keys. Unknown fields are rejected everywhere. Vectors are `[f64; 3]`
//! here; `scene::build` checks values (ranges, references) as it converts them to the tracer's
//! types, and names the JSON path of anything wrong. The small enums (sampler, projection, lens
//! shape, Fresnel and split modes) are shared with the tracer as they are.

use serde::Deserialize;
use std::collections::BTreeMap;

/// A 3-vector as written in the file.
pub type V3 = [f64; 3];

/// The whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    /// The JSON Schema the file is written against (for editors; the loader ignores it).
    #[serde(default, rename = "$schema")]
    pub schema: Option<String>,
    #[serde(default)]
    pub render: Settings,
    pub camera: CameraDesc,
    /// Radiance of rays that escape the scene.
    #[serde(default)]
    #[cfg_attr(
        feature = "schema",
        schemars(schema_with = "super::schema::nonnegative_v3")
    )]
    pub(crate) background: V3,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    #[serde(default)]
    pub lights: Vec<LightDesc>,
    /// Named definitions drawn only through instances.
    #[serde(default)]
    pub(crate) shapes: BTreeMap<String, ObjectDesc>,
    #[serde(default)]
    pub(crate) objects: Vec<ObjectDesc>,
}

/// Render settings (the file's `render` object, after command-line overrides the settings a
/// [`Scene`](crate::scene::Scene) renders with); every field has a default.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SIDE)))]
    pub width: u32,
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SIDE)))]
    pub height: u32,
    /// Samples per pixel; a square for `regular` and `jittered`.
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SPP)))]
    pub spp: u32,
    pub sampler: SamplerKind,
    pub seed: u64,
    #[cfg_attr(feature = "schema", schemars(range(max = super::limits::MAX_DEPTH)))]
    pub max_depth: u32,
    /// Samples per independent batch: divides `spp`, a square for `regular` and `jittered`
    /// (absent: for the stratified samplers, the largest square that leaves at least 16
    /// batches, and at least 2×2 strata from 16 spp up when `spp` is a multiple of 4; else 1).
    /// A pixel's `spp` samples are `spp / batch` independent batches, each a complete
    /// stratified set in every sample dimension; the variance of the pixel mean is estimated
    /// from the batch means, which is honest for stratified sampling
    /// (docs/conventions.md#variance-of-the-mean).
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SPP)))]
    pub batch: Option<u32>,
}

impl Settings {
    /// Samples per batch: the file's `batch`, or [`Settings::auto_batch`].
    pub fn batch_size(&self) -> u32 {
        self.batch
            .unwrap_or_else(|| Self::auto_batch(self.sampler, self.spp))
    }

    /// The default batch of the stratified samplers: the largest square `b` dividing `spp`
    /// with `spp / b ≥ DEFAULT_MIN_BATCHES` (1024 spp: 16 batches of 8×8), and at least 2×2
    /// strata when `spp ≥ 16` is a multiple of 4 (16 spp: 4 batches of 2×2); 1 sample (every
    /// sample independent) for the random sampler and where neither applies.
    pub(crate) fn auto_batch(sampler: SamplerKind, spp: u32) -> u32 {
        if sampler == SamplerKind::Random {
            return 1;
        }
        let floor = if spp >= 16 && spp.is_multiple_of(4) {
            4
        } else {
            1
        };
        let largest = (1..)
            .map(|side: u32| side * side)
            .take_while(|&b| b.saturating_mul(DEFAULT_MIN_BATCHES) <= spp)
            .filter(|&b| spp.is_multiple_of(b))
            .last()
            .unwrap_or(1);
        largest.max(floor)
    }

    /// Degrees of freedom of a pixel's variance-of-the-mean estimate: `batches − 1` from two
    /// batches up, else `spp − 1` (the samples' own variance; an overestimate for a stratified
    /// set, so a test that takes it at face value is conservative). Written into the EXR
    /// header as `snell:varianceDof`, so `snell diff` can use Student's t for each pixel.
    pub fn variance_dof(&self) -> u32 {
        let spp = self.spp.max(1);
        let batches = spp / self.batch_size().clamp(1, spp);
        if batches >= 2 { batches - 1 } else { spp - 1 }
    }
}

/// Fewest batches the default batch leaves a pixel with (from 256 spp up): 16 batches give the
/// variance 15 degrees of freedom, so `snell diff`'s per-pixel Student-t critical value stays
/// within a factor of about 1.5 of the normal one at its Šidák levels, while each batch keeps
/// `spp / 16` samples of stratification (issue 12: 1024 spp in 256 batches of 2×2 had 3.5×
/// the RMSE of one 32×32 set).
pub(crate) const DEFAULT_MIN_BATCHES: u32 = 16;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            width: 256,
            height: 256,
            spp: 16,
            sampler: SamplerKind::Jittered,
            seed: 0,
            max_depth: 8,
            batch: None,
        }
    }
}

/// Pixel sampling pattern (FCG 13.4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum SamplerKind {
    Regular,
    Random,
    Jittered,
}

impl SamplerKind {
    /// Whether the sampler needs a square sample count.
    pub(crate) fn is_stratified(self) -> bool {
        matches!(self, SamplerKind::Regular | SamplerKind::Jittered)
    }

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Regular => "regular",
            SamplerKind::Random => "random",
            SamplerKind::Jittered => "jittered",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    #[default]
    Perspective,
    Orthographic,
}

#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    #[serde(default)]
    pub(crate) projection: Projection,
    pub(crate) eye: V3,
    pub(crate) look_at: V3,
    #[serde(default = "default_up")]
    pub(crate) up: V3,
    /// Vertical field of view in degrees (perspective).
    #[serde(default = "default_vfov")]
    pub(crate) vfov: f64,
    /// Height of the view in world units (orthographic).
    #[serde(default = "default_height")]
    pub(crate) height: f64,
    #[serde(default)]
    pub(crate) lens: Option<LensDesc>,
    /// Shutter interval `[t0, t1]`.
    #[serde(default)]
    pub shutter: Option<[f64; 2]>,
}

fn default_up() -> V3 {
    [0.0, 1.0, 0.0]
}
fn default_vfov() -> f64 {
    40.0
}
fn default_height() -> f64 {
    2.0
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum LensShape {
    #[default]
    Square,
    Disk,
}

/// Thin lens (FCG 13.4.3).
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct LensDesc {
    #[serde(default)]
    pub(crate) shape: LensShape,
    /// Side of the square, or diameter of the disk.
    #[cfg_attr(feature = "schema", schemars(range(min = 0.0)))]
    pub(crate) size: f64,
    #[cfg_attr(feature = "schema", schemars(extend("exclusiveMinimum" = 0)))]
    pub(crate) focus_distance: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum FresnelKind {
    #[default]
    Schlick,
    Exact,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum SplitKind {
    /// Trace both branches, weight by R and 1 − R.
    #[default]
    Deterministic,
    /// Follow one branch, chosen with probability R.
    Stochastic,
}

/// A material; in the file, an object whose `type` names the variant.
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(remote = "Self", rename_all = "lowercase", deny_unknown_fields)]
#[cfg_attr(feature = "schema", schemars(tag = "type"))]
pub enum MaterialDesc {
    Diffuse {
        #[cfg_attr(feature = "schema", schemars(schema_with = "super::schema::unit_v3"))]
        albedo: V3,
    },
    Mirror {
        #[cfg_attr(feature = "schema", schemars(schema_with = "super::schema::unit_v3"))]
        reflectance: V3,
    },
    Dielectric {
        #[cfg_attr(feature = "schema", schemars(extend("exclusiveMinimum" = 0)))]
        ior: f64,
        #[serde(default = "ones")]
        #[cfg_attr(
            feature = "schema",
            schemars(schema_with = "super::schema::open_unit_v3")
        )]
        attenuation: V3,
        #[serde(default)]
        fresnel: FresnelKind,
        #[serde(default)]
        split: SplitKind,
    },
    Glossy {
        #[cfg_attr(feature = "schema", schemars(schema_with = "super::schema::unit_v3"))]
        reflectance: V3,
        #[cfg_attr(feature = "schema", schemars(range(min = 0.0)))]
        blur: f64,
    },
}

fn ones() -> V3 {
    [1.0, 1.0, 1.0]
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum ShadowKind {
    /// One shadow ray per pixel sample toward a random point on the light.
    #[default]
    Distribution,
    /// `grid_n × grid_n` point lights at the cell centres (biased; for comparison).
    Grid,
}

/// A light; in the file, an object whose `type` names the variant.
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(remote = "Self", rename_all = "lowercase", deny_unknown_fields)]
#[cfg_attr(feature = "schema", schemars(tag = "type"))]
pub enum LightDesc {
    Point {
        position: V3,
        #[cfg_attr(
            feature = "schema",
            schemars(schema_with = "super::schema::nonnegative_v3")
        )]
        intensity: V3,
    },
    Parallelogram {
        corner: V3,
        edge_a: V3,
        edge_b: V3,
        #[cfg_attr(
            feature = "schema",
            schemars(schema_with = "super::schema::nonnegative_v3")
        )]
        radiance: V3,
        #[serde(default)]
        two_sided: bool,
        #[serde(default)]
        shadow: ShadowKind,
        #[serde(default)]
        #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_GRID_N)))]
        grid_n: Option<u32>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum CsgOp {
    Union,
    Intersection,
    Difference,
}

/// A drawable object or named shape; in the file, an object whose `type` names the variant.
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(remote = "Self", rename_all = "snake_case", deny_unknown_fields)]
#[cfg_attr(feature = "schema", schemars(tag = "type"))]
pub enum ObjectDesc {
    Sphere {
        center: V3,
        #[cfg_attr(feature = "schema", schemars(extend("exclusiveMinimum" = 0)))]
        radius: f64,
        material: String,
    },
    Box {
        min: V3,
        max: V3,
        material: String,
    },
    /// Infinite plane; as a CSG operand, the half-space behind its normal.
    Plane {
        point: V3,
        normal: V3,
        material: String,
    },
    Parallelogram {
        corner: V3,
        edge_a: V3,
        edge_b: V3,
        material: String,
    },
    /// Triangle mesh from an OBJ file (relative to the scene file) or inline data.
    Mesh {
        #[serde(default)]
        obj: Option<String>,
        #[serde(default)]
        positions: Option<Vec<V3>>,
        #[serde(default)]
        indices: Option<Vec<[u32; 3]>>,
        material: String,
    },
    MovingSphere {
        center0: V3,
        center1: V3,
        #[cfg_attr(feature = "schema", schemars(extend("exclusiveMinimum" = 0)))]
        radius: f64,
        material: String,
    },
    Instance {
        of: String,
        #[serde(default)]
        transform: Vec<TransformStep>,
    },
    Csg {
        op: CsgOp,
        left: Box<ObjectDesc>,
        right: Box<ObjectDesc>,
    },
}

/// One step of an instance transform; steps apply first to last.
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum TransformStep {
    Scale(Scale),
    Rotate(Rotation),
    Translate(V3),
    /// 4×4, row-major.
    Matrix([[f64; 4]; 4]),
}

/// A uniform or per-axis scale (a number or an array of 3 numbers; see `tagged.rs`).
#[derive(Debug, Clone, Copy)]
pub enum Scale {
    Uniform(f64),
    PerAxis(V3),
}

#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Rotation {
    pub(crate) axis: V3,
    pub(crate) degrees: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default batch: the largest square leaving 16 batches, at least 2×2 strata from 16
    /// spp up for the stratified samplers; single samples below that and for the random
    /// sampler; a file's own batch wins.
    #[test]
    fn default_batch_is_the_largest_square_leaving_16_batches_and_at_least_2x2() {
        use SamplerKind::*;
        for (kind, spp, want) in [
            (Jittered, 16, 4),
            (Jittered, 64, 4),
            (Jittered, 128, 4),
            (Jittered, 256, 16),
            (Jittered, 1024, 64),
            (Jittered, 4096, 256),
            (Jittered, 400, 25),
            (Jittered, 144, 9),
            (Regular, 64, 4),
            (Regular, 1024, 64),
            (Jittered, 9, 1),
            (Jittered, 4, 1),
            (Jittered, 25, 1),
            (Random, 64, 1),
            (Random, 1024, 1),
        ] {
            let s = Settings {
                sampler: kind,
                spp,
                ..Settings::default()
            };
            assert_eq!(s.batch_size(), want, "{kind:?} at {spp} spp");
            assert!(spp.is_multiple_of(want));
        }
        let own = Settings {
            spp: 64,
            batch: Some(16),
            ..Settings::default()
        };
        assert_eq!(own.batch_size(), 16);
    }

    /// The variance's degrees of freedom: batches − 1, or spp − 1 for one batch.
    #[test]
    fn variance_dof_is_batches_minus_one_or_samples_minus_one() {
        let with = |spp, batch| Settings {
            spp,
            batch,
            ..Settings::default()
        };
        assert_eq!(with(1024, None).variance_dof(), 15);
        assert_eq!(with(64, None).variance_dof(), 15);
        assert_eq!(with(16, None).variance_dof(), 3);
        assert_eq!(with(64, Some(64)).variance_dof(), 63);
        assert_eq!(with(64, Some(1)).variance_dof(), 63);
        assert_eq!(with(1, None).variance_dof(), 0);
    }
}
