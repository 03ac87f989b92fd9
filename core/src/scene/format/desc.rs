//! The scene file's data model: plain serde structs that mirror docs/scene-format.md one to one.
//!
//! Field names are the JSON keys. Unknown fields are rejected everywhere. Vectors are `[f64; 3]`
//! here; `scene::build` checks values (ranges, references) as it converts them to the tracer's
//! types, and names the JSON path of anything wrong. The small enums (projection, lens shape,
//! Fresnel and split modes, and the sampler in `settings.rs`, beside the `render` object) are
//! shared with the tracer as they are.

use super::settings::Settings;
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
