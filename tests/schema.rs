//! The JSON Schema of the scene file (docs/scene.schema.json, `snell schema`) cannot go stale,
//! accepts every scene the repository holds that the loader accepts (fixtures, test scenes,
//! the examples in docs/), and refuses what the loader refuses where a schema can say so.

mod common;

use common::json_blocks;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn committed_text() -> String {
    let path = root().join("docs/scene.schema.json");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn validator() -> jsonschema::Validator {
    let schema: Value = serde_json::from_str(&committed_text()).unwrap();
    jsonschema::validator_for(&schema).expect("docs/scene.schema.json is a valid schema")
}

/// The schema's complaints about `scene`, one line each.
fn complaints(v: &jsonschema::Validator, scene: &Value) -> Vec<String> {
    v.iter_errors(scene)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

#[test]
fn committed_schema_equals_snell_schema_output() {
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .arg("schema")
        .output()
        .unwrap();
    assert!(out.status.success(), "snell schema failed");
    let printed = String::from_utf8(out.stdout).unwrap();
    assert!(
        printed == committed_text(),
        "docs/scene.schema.json is stale: regenerate it with \
         `cargo run --release -- schema > docs/scene.schema.json`"
    );
}

#[test]
fn schema_is_valid_draft_2020_12() {
    let schema: Value = serde_json::from_str(&committed_text()).unwrap();
    assert_eq!(
        schema["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
    jsonschema::meta::validate(&schema).expect("the schema passes its meta-schema");
}

/// Every `.json` file below `dir` (recursively) that has a top-level `camera` (a scene).
fn scene_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let path = e.path();
        if path.is_dir() {
            scene_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "json") {
            let text = std::fs::read_to_string(&path).unwrap();
            if serde_json::from_str::<Value>(&text).is_ok_and(|v| v.get("camera").is_some()) {
                out.push(path);
            }
        }
    }
}

#[test]
fn every_scene_the_loader_accepts_is_valid_against_the_schema() {
    let v = validator();
    let mut files = Vec::new();
    for dir in ["fixtures/scenes", "tests/scenes", "tests/hostile"] {
        scene_files(&root().join(dir), &mut files);
    }
    let mut checked = 0;
    for path in &files {
        if snell_core::scene::load_and_validate(path).is_err() {
            continue; // a hostile scene the loader refuses: nothing to agree on
        }
        let scene: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let bad = complaints(&v, &scene);
        assert!(bad.is_empty(), "{}: {bad:#?}", path.display());
        checked += 1;
    }
    assert!(checked >= 14, "only {checked} scene files checked");
    // The examples of the documents: every ```json block with a camera.
    let mut examples = 0;
    for doc in [
        "scene-format.md",
        "conventions.md",
        "cli.md",
        "conformance.md",
    ] {
        let text = std::fs::read_to_string(root().join("docs").join(doc)).unwrap_or_default();
        for (line, block) in json_blocks(&text) {
            let Ok(scene) = serde_json::from_str::<Value>(&block) else {
                continue;
            };
            if scene.get("camera").is_none() {
                continue;
            }
            let bad = complaints(&v, &scene);
            assert!(bad.is_empty(), "docs/{doc}:{line}: {bad:#?}");
            examples += 1;
        }
    }
    assert!(examples >= 10, "only {examples} examples checked");
}

/// A small scene the loader accepts.
fn base() -> Value {
    json!({
        "render": {"width": 32, "height": 24, "spp": 4, "sampler": "jittered"},
        "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
        "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "lights": [{"type": "point", "position": [0, 5, 5], "intensity": [10, 10, 10]}],
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]
    })
}

fn loader_accepts(scene: &Value) -> Result<(), String> {
    snell_core::scene::parse_and_validate(&scene.to_string())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn base_scene_and_a_dollar_schema_key_are_accepted_by_both() {
    let v = validator();
    let mut scene = base();
    assert_eq!(loader_accepts(&scene), Ok(()));
    assert_eq!(complaints(&v, &scene), Vec::<String>::new());
    scene["$schema"] = json!("../docs/scene.schema.json");
    assert_eq!(loader_accepts(&scene), Ok(()));
    assert_eq!(complaints(&v, &scene), Vec::<String>::new());
}

#[test]
fn scenes_the_loader_refuses_the_schema_refuses_too() {
    let v = validator();
    let edits: [(&str, fn(&mut Value)); 14] = [
        ("unknown sampler", |s| {
            s["render"]["sampler"] = json!("sobol")
        }),
        ("negative radius", |s| s["objects"][0]["radius"] = json!(-1)),
        ("zero radius", |s| s["objects"][0]["radius"] = json!(0)),
        ("spp 0", |s| s["render"]["spp"] = json!(0)),
        ("spp above 2^20", |s| s["render"]["spp"] = json!(1 << 21)),
        ("width 0", |s| s["render"]["width"] = json!(0)),
        ("width above 65536", |s| s["render"]["width"] = json!(65537)),
        ("max_depth 65", |s| s["render"]["max_depth"] = json!(65)),
        ("unknown top-level field", |s| s["objcts"] = json!([])),
        ("unknown object field", |s| {
            s["objects"][0]["radus"] = json!(1)
        }),
        ("unknown object type", |s| {
            s["objects"][0]["type"] = json!("cone")
        }),
        ("albedo above 1", |s| {
            s["materials"]["m"]["albedo"] = json!([1.5, 0.5, 0.5])
        }),
        ("number beyond 1e15", |s| {
            s["objects"][0]["center"] = json!([2e15, 0, 0])
        }),
        ("no camera", |s| {
            s.as_object_mut().unwrap().remove("camera");
        }),
    ];
    for (what, edit) in edits {
        let mut scene = base();
        edit(&mut scene);
        assert!(
            loader_accepts(&scene).is_err(),
            "{what}: the loader accepts it"
        );
        assert!(!v.is_valid(&scene), "{what}: the schema accepts {scene}");
    }
}
