//! The JSON Schema of the scene file (feature `schema`; `snell schema` prints it, and
//! docs/scene.schema.json is its committed copy).
//!
//! It is derived with `schemars` from the serde description types in `desc.rs` and
//! `settings.rs`, so it follows
//! them: field names, types, defaults, required fields, the choices of every enum, the `type`
//! tag of materials, lights and objects, and `additionalProperties: false` where the loader
//! refuses unknown fields. The limits a schema can state are added to it: the render settings'
//! ranges and `grid_n` ([`limits`](super::limits)), strictly positive radii, index of
//! refraction and focus distance, colours in [0, 1] or (0, 1], non-negative emission, and
//! [`MAX_MAGNITUDE`] on every number (by [`BoundNumbers`]). What needs more than one value at a
//! time (`width × height`, a square `spp` for stratified samplers, parallel edges, references
//! to materials and shapes, instance and CSG depth) only the loader checks.

use super::desc::{SceneDesc, V3};
use super::limits::MAX_MAGNITUDE;
use schemars::generate::SchemaSettings;
use schemars::transform::{Transform, transform_subschemas};
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use std::borrow::Cow;

/// The JSON Schema (draft 2020-12) of a scene file.
pub fn scene_schema() -> serde_json::Value {
    let generator = SchemaSettings::draft2020_12()
        .with_transform(BoundNumbers)
        .into_generator();
    let mut schema = generator.into_root_schema_for::<SceneDesc>();
    schema.insert("title".into(), "snell scene file".into());
    schema.insert(
        "description".into(),
        "A scene for the snell ray tracer; see docs/scene-format.md. The loader also checks \
         what a schema cannot say (width × height ≤ 2^26 pixels, a square spp for the regular \
         and jittered samplers, references, edges and nesting)."
            .into(),
    );
    schema.to_value()
}

/// Bounds every `number` that has no bound of its own to [−MAX_MAGNITUDE, MAX_MAGNITUDE], as
/// the loader does (`scene::build::checks::num`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoundNumbers;

impl Transform for BoundNumbers {
    fn transform(&mut self, schema: &mut Schema) {
        transform_subschemas(self, schema);
        if schema.get("type").and_then(|t| t.as_str()) != Some("number") {
            return;
        }
        if schema.get("minimum").is_none() && schema.get("exclusiveMinimum").is_none() {
            schema.insert("minimum".into(), (-MAX_MAGNITUDE).into());
        }
        if schema.get("maximum").is_none() && schema.get("exclusiveMaximum").is_none() {
            schema.insert("maximum".into(), MAX_MAGNITUDE.into());
        }
    }
}

/// Three numbers, each in `range` (a JSON Schema fragment such as `{"minimum": 0}`).
fn v3_with(generator: &mut SchemaGenerator, range: serde_json::Value) -> Schema {
    let mut schema = generator.subschema_for::<V3>();
    let mut item = json_schema!({ "type": "number" });
    if let serde_json::Value::Object(bounds) = range {
        for (k, v) in bounds {
            item.insert(k, v);
        }
    }
    schema.insert("items".into(), item.to_value());
    schema
}

/// A colour whose components are in [0, 1] (albedo, reflectance).
pub(crate) fn unit_v3(generator: &mut SchemaGenerator) -> Schema {
    v3_with(generator, serde_json::json!({ "minimum": 0, "maximum": 1 }))
}

/// A colour whose components are in (0, 1] (a dielectric's attenuation).
pub(crate) fn open_unit_v3(generator: &mut SchemaGenerator) -> Schema {
    v3_with(
        generator,
        serde_json::json!({ "exclusiveMinimum": 0, "maximum": 1 }),
    )
}

/// Three non-negative numbers (emission, background).
pub(crate) fn nonnegative_v3(generator: &mut SchemaGenerator) -> Schema {
    v3_with(generator, serde_json::json!({ "minimum": 0 }))
}

impl JsonSchema for super::desc::Scale {
    fn schema_name() -> Cow<'static, str> {
        "Scale".into()
    }

    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A uniform scale (a number) or a per-axis scale (3 numbers).",
            "oneOf": [
                { "type": "number" },
                generator.subschema_for::<V3>(),
            ]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A colour is three numbers each in [0, 1], an emission three non-negative numbers.
    #[test]
    fn colours_are_three_numbers_in_their_range() {
        let mut generator = SchemaSettings::draft2020_12().into_generator();
        let unit = unit_v3(&mut generator).to_value();
        assert_eq!(unit["items"]["type"], "number", "{unit}");
        assert_eq!(unit["items"]["minimum"], 0, "{unit}");
        assert_eq!(unit["items"]["maximum"], 1, "{unit}");
        let open = open_unit_v3(&mut generator).to_value();
        assert_eq!(open["items"]["exclusiveMinimum"], 0, "{open}");
        let emission = nonnegative_v3(&mut generator).to_value();
        assert_eq!(emission["items"]["minimum"], 0, "{emission}");
        assert!(emission["items"].get("maximum").is_none(), "{emission}");
    }

    #[test]
    fn every_unbounded_number_gets_the_magnitude_limit() {
        let schema = scene_schema();
        let text = serde_json::to_string(&schema).unwrap();
        // Every "type":"number" schema carries a lower and an upper bound.
        fn walk(v: &serde_json::Value, bad: &mut usize) {
            match v {
                serde_json::Value::Object(m) => {
                    if m.get("type").and_then(|t| t.as_str()) == Some("number") {
                        let low = m.contains_key("minimum") || m.contains_key("exclusiveMinimum");
                        let high = m.contains_key("maximum") || m.contains_key("exclusiveMaximum");
                        if !(low && high) {
                            *bad += 1;
                        }
                    }
                    m.values().for_each(|x| walk(x, bad));
                }
                serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, bad)),
                _ => {}
            }
        }
        let mut bad = 0;
        walk(&schema, &mut bad);
        assert_eq!(bad, 0, "unbounded numbers in {text}");
        assert!(text.contains("1000000000000000"), "{text}");
    }
}
