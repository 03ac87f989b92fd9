//! Hostile scenes: random corruptions of a valid scene that uses every feature (hostile values
//! at random places, deleted and unknown keys, wrong types, truncated or spliced text) go
//! through the loader, the validator and the world builder. Nothing may panic, and every error
//! must name the place (a JSON path or a line and column). `cargo fuzz` needs a nightly
//! toolchain, which this project does not assume; this proptest is the fuzzer. 256 cases by
//! default (`PROPTEST_CASES=N` for a campaign, e.g. in `--release`).

use proptest::prelude::*;
use serde_json::{Value, json};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::with_cases(cases)
    }
}

/// A valid scene using every object, material, light and camera feature.
fn base() -> Value {
    json!({
      "render": {"width": 8, "height": 6, "spp": 4, "sampler": "jittered", "seed": 3, "max_depth": 4},
      "camera": {"projection": "perspective", "eye": [0, 1, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
                 "vfov": 40, "lens": {"shape": "disk", "size": 0.2, "focus_distance": 5},
                 "shutter": [0, 1]},
      "background": [0.1, 0.1, 0.1],
      "materials": {
        "white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
        "chrome": {"type": "mirror", "reflectance": [0.9, 0.9, 0.9]},
        "glass": {"type": "dielectric", "ior": 1.5, "attenuation": [0.8, 1.0, 0.8],
                  "fresnel": "schlick", "split": "stochastic"},
        "brushed": {"type": "glossy", "reflectance": [0.9, 0.9, 0.9], "blur": 0.2}
      },
      "lights": [
        {"type": "point", "position": [0, 4, 0], "intensity": [10, 10, 10]},
        {"type": "parallelogram", "corner": [-1, 3, -1], "edge_a": [2, 0, 0], "edge_b": [0, 0, 2],
         "radiance": [5, 5, 5], "shadow": "grid", "grid_n": 2}
      ],
      "shapes": {"unit": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"},
                 "nest": {"type": "instance", "of": "unit", "transform": [{"scale": 0.5}]}},
      "objects": [
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "white"},
        {"type": "instance", "of": "nest",
         "transform": [{"scale": [2, 1, 1]}, {"rotate": {"axis": [0, 0, 1], "degrees": 45}},
                       {"translate": [1, 0, 0]},
                       {"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]},
        {"type": "csg", "op": "difference",
         "left": {"type": "box", "min": [-1, 0, -1], "max": [1, 2, 1], "material": "white"},
         "right": {"type": "sphere", "center": [0, 2, 0], "radius": 1.2, "material": "chrome"}},
        {"type": "moving_sphere", "center0": [2, 1, 0], "center1": [2.5, 1, 0], "radius": 0.5,
         "material": "brushed"},
        {"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
         "indices": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], "material": "white"},
        {"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [1, 0, 0], "edge_b": [0, 1, 0],
         "material": "white"}
      ]
    })
}

/// Values that break assumptions: extremes, signs, wrong types, strings that look numeric.
fn hostile() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(json!(0)),
        Just(json!(-1)),
        Just(json!(-0.0)),
        Just(json!(1e308)),
        Just(json!(-1e308)),
        Just(json!(1e-320)),
        Just(json!(4294967296u64)),
        Just(json!(18446744073709551615u64)),
        Just(json!(-9223372036854775807i64)),
        Just(json!(0.5)),
        Just(json!(3)),
        Just(json!(65536)),
        Just(json!("NaN")),
        Just(json!("inf")),
        Just(json!("")),
        Just(json!(null)),
        Just(json!(true)),
        Just(json!([])),
        Just(json!({})),
        Just(json!([0, 0, 0])),
        Just(json!([1e300, -1e300, 1e300])),
        Just(json!([
            [0, 0, 0, 0],
            [0, 0, 0, 0],
            [0, 0, 0, 0],
            [0, 0, 0, 1]
        ])),
        Just(json!([
            [1e-9, 0, 0, 0],
            [0, 1, 0, 0],
            [0, 0, 1, 0],
            [0, 0, 0, 1]
        ])),
        Just(json!([[0, 1, 2], [2, 2, 2], [0, 0, 99]])),
        Just(json!({"type": "instance", "of": "nest"})),
        Just(json!("unit")),
        Just(json!("nest")),
        Just(json!("white")),
        (-1e6f64..1e6).prop_map(|x| json!(x)),
        any::<i64>().prop_map(|x| json!(x)),
    ]
}

/// Every place (path of keys and indices) in a JSON value.
fn places(v: &Value, here: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                here.push(Step::Key(k.clone()));
                places(c, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                here.push(Step::Index(i));
                places(c, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn at<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, s| match s {
        Step::Key(k) => v.get_mut(k.as_str()),
        Step::Index(i) => v.get_mut(*i),
    })
}

/// One corruption: `kind` picks replace / delete / add-unknown-key / duplicate an array entry.
#[derive(Clone, Debug)]
struct Edit {
    place: usize,
    kind: u8,
    value: Value,
}

fn apply(v: &mut Value, e: &Edit) {
    let mut all = Vec::new();
    places(v, &mut Vec::new(), &mut all);
    let path = all[e.place % all.len()].clone();
    match e.kind % 4 {
        0 => {
            if let Some(t) = at(v, &path) {
                *t = e.value.clone();
            }
        }
        1 => {
            if let Some((last, parent)) = path.split_last()
                && let Some(p) = at(v, parent)
            {
                match (p, last) {
                    (Value::Object(m), Step::Key(k)) => {
                        m.remove(k);
                    }
                    (Value::Array(a), Step::Index(i)) if *i < a.len() => {
                        a.remove(*i);
                    }
                    _ => {}
                }
            }
        }
        2 => {
            if let Some(Value::Object(m)) = at(v, &path) {
                m.insert("surprise".into(), e.value.clone());
            }
        }
        _ => {
            if let Some(Value::Array(a)) = at(v, &path)
                && let Some(x) = a.first().cloned()
            {
                a.push(x);
            }
        }
    }
}

fn edit() -> impl Strategy<Value = Edit> {
    (any::<usize>(), any::<u8>(), hostile()).prop_map(|(place, kind, value)| Edit {
        place,
        kind,
        value,
    })
}

/// Load, validate and build; nothing may panic, and an error must name its place.
fn check(text: &str) -> Result<(), TestCaseError> {
    let r = catch_unwind(AssertUnwindSafe(|| {
        snell_core::scene::parse_and_validate(text).and_then(|d| {
            snell_core::scene::Scene::build(&d, Path::new(".")).map(|s| s.accel.prims().len())
        })
    }));
    match r {
        Err(_) => Err(TestCaseError::fail(format!("panic on:\n{text}"))),
        Ok(Ok(_)) => Ok(()),
        Ok(Err(e)) => {
            prop_assert!(!e.message.is_empty(), "empty message for {text}");
            prop_assert!(
                !e.path.is_empty() || e.line_col.is_some(),
                "error names no place: {e}\n{text}"
            );
            Ok(())
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn corrupted_values_never_panic_and_errors_name_the_place(edits in prop::collection::vec(edit(), 1..5)) {
        let mut v = base();
        for e in &edits {
            apply(&mut v, e);
        }
        check(&v.to_string())?;
    }

    #[test]
    fn corrupted_text_never_panics(cut in any::<usize>(), pos in any::<usize>(), junk in "[\\[\\]{}:,\"0-9eE.+-]{0,4}") {
        let text = serde_json::to_string_pretty(&base()).unwrap();
        let p = pos % text.len();
        let spliced = format!("{}{}{}", &text[..p], junk, &text[p..]);
        check(&spliced)?;
        let c = cut % text.len();
        check(&text[..c])?;
    }
}

#[test]
fn the_base_scene_is_valid() {
    let text = base().to_string();
    let d = snell_core::scene::parse_and_validate(&text).expect("valid");
    snell_core::scene::Scene::build(&d, Path::new(".")).expect("builds");
}

/// An instance of a unit sphere with the given transform steps.
fn with_transform(steps: Value) -> String {
    let mut v = base();
    v["objects"] = json!([{"type": "instance", "of": "unit", "transform": steps}]);
    v.to_string()
}

#[test]
fn near_singular_transforms_are_rejected_and_extreme_but_sound_ones_accepted() {
    for steps in [
        json!([{"scale": [1e-12, 1, 1]}]),
        json!([{"matrix": [[1, 1, 0, 0], [1, 1.0000001, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]),
        // Two well-conditioned-looking steps whose product is nearly singular.
        json!([{"scale": [1e4, 1, 1]}, {"rotate": {"axis": [0, 0, 1], "degrees": 45}},
               {"matrix": [[1, 0, 0, 0], [0, 1e-7, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]),
    ] {
        let e = snell_core::scene::parse_and_validate(&with_transform(steps.clone()))
            .expect_err(&format!("{steps} must be rejected"));
        assert!(e.path.starts_with("objects[0].transform"), "{e}");
        assert!(e.message.contains("singular"), "{e}");
    }
    let ok = with_transform(json!([{"scale": [1e-3, 1e3, 1]},
                                   {"rotate": {"axis": [0, 0, 1], "degrees": 30}}]));
    let d = snell_core::scene::parse_and_validate(&ok).expect("extreme non-uniform scale is sound");
    snell_core::scene::Scene::build(&d, Path::new(".")).expect("builds");
}

/// Found by the campaign: subnormal edges passed the direction checks, then the area
/// underflowed and `Parallelogram::new` panicked.
#[test]
fn subnormal_parallelogram_edges_are_an_error_not_a_panic() {
    let mut v = base();
    v["objects"][5]["edge_a"] = json!([1e-320, 0, 0]);
    v["objects"][5]["edge_b"] = json!([0, 1e-320, 0]);
    let e = snell_core::scene::parse_and_validate(&v.to_string()).expect_err("rejected");
    assert_eq!(e.path, "objects[5].edge_b", "{e}");
    let mut v = base();
    v["lights"][1]["edge_a"] = json!([1e-320, 0, 0]);
    let e = snell_core::scene::parse_and_validate(&v.to_string()).expect_err("rejected");
    assert!(e.path.starts_with("lights[1]"), "{e}");
}
