//! Unit tests across the loader and builder: the founding contract's example scene
//! (docs/scene-format.md), and hostile input.

use super::format::*;
use super::{Scene, locate, parse_scene};

/// Parses `text` and checks that it builds, with mesh paths relative to `fixtures/`.
fn parse_and_validate(text: &str) -> Result<SceneDesc, SceneError> {
    let desc = parse_scene(text)?;
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures");
    Scene::build(&desc, std::path::Path::new(base)).map_err(|e| locate(e, text))?;
    Ok(desc)
}

/// The founding contract's example scene, verbatim (docs/scene-format.md's complete scene is
/// this with the mesh path resolvable from fixtures/scenes/ and a mirror parallelogram).
pub(crate) const DESIGN_EXAMPLE: &str = r#"{
  "render":  {"width": 256, "height": 256, "spp": 16, "sampler": "jittered", "seed": 0, "max_depth": 8},
  "camera":  {"projection": "perspective", "eye": [0,1,5], "look_at": [0,0,0], "up": [0,1,0], "vfov": 40,
              "lens": {"shape": "disk", "size": 0.2, "focus_distance": 5}, "shutter": [0, 1]},
  "background": [0, 0, 0],
  "materials": {
    "white":  {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
    "chrome": {"type": "mirror", "reflectance": [0.9, 0.9, 0.9]},
    "glass":  {"type": "dielectric", "ior": 1.5, "attenuation": [0.8, 1.0, 0.8], "fresnel": "schlick"},
    "brushed":{"type": "glossy", "reflectance": [0.9, 0.9, 0.9], "blur": 0.2}
  },
  "lights": [
    {"type": "point", "position": [0, 4, 0], "intensity": [10, 10, 10]},
    {"type": "parallelogram", "corner": [-1, 3, -1], "edge_a": [2, 0, 0], "edge_b": [0, 0, 2], "radiance": [5, 5, 5]}
  ],
  "shapes": {"unit": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"}},
  "objects": [
    {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "white"},
    {"type": "instance", "of": "unit",
     "transform": [{"scale": [2, 1, 1]}, {"rotate": {"axis": [0, 0, 1], "degrees": 45}}, {"translate": [1, 0, 0]}]},
    {"type": "csg", "op": "difference",
     "left":  {"type": "box", "min": [-1, 0, -1], "max": [1, 2, 1], "material": "white"},
     "right": {"type": "sphere", "center": [0, 2, 0], "radius": 1.2, "material": "white"}},
    {"type": "moving_sphere", "center0": [2, 1, 0], "center1": [2.5, 1, 0], "radius": 0.5, "material": "white"},
    {"type": "mesh", "obj": "meshes/icosphere.obj", "material": "white"},
    {"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [1, 0, 0], "edge_b": [0, 1, 0], "material": "white"}
  ]
}"#;

#[test]
fn design_example_parses_and_validates() {
    let d = parse_and_validate(DESIGN_EXAMPLE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (d.render.width, d.render.spp, d.render.sampler),
        (256, 16, SamplerKind::Jittered)
    );
    assert_eq!(
        d.camera.lens.as_ref().map(|l| (l.shape, l.size)),
        Some((LensShape::Disk, 0.2))
    );
    assert_eq!(d.camera.shutter, Some([0.0, 1.0]));
    assert!(matches!(
        d.materials["glass"],
        MaterialDesc::Dielectric {
            ior: 1.5,
            fresnel: FresnelKind::Schlick,
            ..
        }
    ));
    assert!(matches!(
        d.materials["brushed"],
        MaterialDesc::Glossy { blur: 0.2, .. }
    ));
    assert!(matches!(d.materials["chrome"], MaterialDesc::Mirror { .. }));
    assert!(matches!(
        d.lights[1],
        LightDesc::Parallelogram {
            two_sided: false,
            shadow: ShadowKind::Distribution,
            ..
        }
    ));
    assert!(matches!(
        d.shapes["unit"],
        ObjectDesc::Sphere { radius: 1.0, .. }
    ));
    let kinds: Vec<&str> = d
        .objects
        .iter()
        .map(|o| match o {
            ObjectDesc::Plane { .. } => "plane",
            ObjectDesc::Instance { .. } => "instance",
            ObjectDesc::Csg {
                op: CsgOp::Difference,
                ..
            } => "csg",
            ObjectDesc::MovingSphere { .. } => "moving_sphere",
            ObjectDesc::Mesh { obj: Some(_), .. } => "mesh",
            ObjectDesc::Parallelogram { .. } => "parallelogram",
            _ => "other",
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "plane",
            "instance",
            "csg",
            "moving_sphere",
            "mesh",
            "parallelogram"
        ]
    );
    let ObjectDesc::Instance { transform, .. } = &d.objects[1] else {
        unreachable!()
    };
    assert!(matches!(
        transform[0],
        TransformStep::Scale(Scale::PerAxis([2.0, 1.0, 1.0]))
    ));
    assert!(matches!(&transform[1], TransformStep::Rotate(r) if r.degrees == 45.0));
    assert!(matches!(
        transform[2],
        TransformStep::Translate([1.0, 0.0, 0.0])
    ));
}

#[test]
fn key_order_does_not_matter() {
    let text = r#"{"camera": {"eye": [0,1,5], "look_at": [0,0,0]},
      "materials": {"m": {"albedo": [1,1,1], "type": "diffuse"}},
      "objects": [{"op": "union", "right": {"radius": 1, "center": [0,0,0], "material": "m", "type": "sphere"},
                   "left": {"material": "m", "min": [0,0,0], "max": [1,1,1], "type": "box"}, "type": "csg"}]}"#;
    let d = parse_and_validate(text).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(
        d.objects[0],
        ObjectDesc::Csg {
            op: CsgOp::Union,
            ..
        }
    ));
    // Errors deep inside reordered objects keep their full path.
    let bad = text.replace("\"radius\": 1", "\"radius\": \"1\"");
    let e = parse_scene(&bad).unwrap_err();
    assert_eq!(e.path, "objects[0].right.radius");
    assert_eq!(e.line_col, Some((3, 45)));
}

/// A small scene using most kinds of value, for mutation.
const SMALL: &str = r#"{"render": {"width": 4, "height": 3, "spp": 4, "sampler": "regular", "max_depth": 2},
"camera": {"eye": [0, 1, 5], "look_at": [0, 0, 0], "lens": {"size": 0.1, "focus_distance": 5}},
"materials": {"w": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}, "g": {"type": "dielectric", "ior": 1.5}},
"lights": [{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [0, 0, 1],
  "radiance": [1, 1, 1], "shadow": "grid", "grid_n": 2}],
"shapes": {"s": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "g"}},
"objects": [{"type": "instance", "of": "s", "transform": [{"scale": 2}, {"rotate": {"axis": [0, 1, 0], "degrees": 30}}]},
  {"type": "csg", "op": "intersection", "left": {"type": "instance", "of": "s"},
   "right": {"type": "mesh", "positions": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], "indices": [[0,2,1],[0,1,3],[0,3,2],[1,2,3]], "material": "w"}}]}"#;

fn check(text: &str) -> bool {
    match parse_and_validate(text) {
        Ok(_) => true,
        Err(e) => {
            assert!(!e.message.is_empty(), "empty message for {text:?}");
            assert!(!e.to_string().is_empty());
            false
        }
    }
}

#[test]
fn small_scene_is_valid() {
    assert!(check(SMALL), "{}", parse_and_validate(SMALL).unwrap_err());
}

#[test]
fn truncations_never_panic() {
    for end in (0..SMALL.len()).filter(|i| SMALL.is_char_boundary(*i)) {
        assert!(!check(&SMALL[..end]), "truncated at {end} should fail");
    }
}

/// Byte ranges of every scalar token (number, string, literal) in `text`.
fn scalar_tokens(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += 1;
            }
            out.push((start, i + 1));
        } else if b[i].is_ascii_alphanumeric() || b[i] == b'-' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b"-+.".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
            continue;
        }
        i += 1;
    }
    out
}

#[test]
fn swapped_values_never_panic() {
    let replacements = [
        "\"x\"",
        "\"NaN\"",
        "\"inf\"",
        "NaN",
        "0",
        "-1",
        "1.5",
        "1e999",
        "-1e999",
        "1e308",
        "1e-320",
        "null",
        "true",
        "[]",
        "{}",
        "[1,2]",
        "[0,0,0]",
        "4294967296",
        "-0",
        "\"\"",
        "{\"type\": \"csg\"}",
        "[[0,0,0]]",
    ];
    let mut valid = 0;
    for (s, e) in scalar_tokens(SMALL) {
        for r in replacements {
            let text = format!("{}{r}{}", &SMALL[..s], &SMALL[e..]);
            valid += usize::from(check(&text));
        }
    }
    assert!(valid > 0, "some swaps (e.g. other numbers) stay valid");
}

#[test]
fn inserted_garbage_and_deletions_never_panic() {
    let garbage = [
        ",",
        "}",
        "]",
        "{",
        "[",
        "\"",
        ":",
        " x ",
        "\"k\": 1,",
        "\\u0000",
        "\u{0}",
        "é",
        "//",
    ];
    for at in (0..=SMALL.len()).filter(|i| SMALL.is_char_boundary(*i)) {
        for g in garbage {
            check(&format!("{}{g}{}", &SMALL[..at], &SMALL[at..]));
        }
        if at < SMALL.len() {
            check(&format!("{}{}", &SMALL[..at], &SMALL[at + 1..]));
        }
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    for depth in [100, 127, 200, 100_000] {
        check(&"[".repeat(depth));
        check(&format!("{{\"camera\": {}", "{\"a\": ".repeat(depth)));
        // Nested CSG, with `type` last so every level takes the buffered path.
        let leaf = r#"{"center": [0,0,0], "radius": 1, "material": "m", "type": "sphere"}"#;
        let mut obj = leaf.to_owned();
        for _ in 0..depth.min(300) {
            obj = format!(r#"{{"op": "union", "left": {obj}, "right": {leaf}, "type": "csg"}}"#);
        }
        let text = format!(
            r#"{{"camera": {{"eye": [0,1,5], "look_at": [0,0,0]}}, "materials": {{"m": {{"type": "diffuse", "albedo": [1,1,1]}}}}, "objects": [{obj}]}}"#
        );
        assert!(!check(&text));
    }
}

#[test]
fn long_instance_chain_is_bounded() {
    let mut shapes = vec![
        r#""s0": {"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}"#.to_owned(),
    ];
    for i in 1..5000 {
        shapes.push(format!(
            r#""s{i}": {{"type": "instance", "of": "s{}"}}"#,
            i - 1
        ));
    }
    let text = format!(
        r#"{{"camera": {{"eye": [0,1,5], "look_at": [0,0,0]}}, "materials": {{"m": {{"type": "diffuse", "albedo": [1,1,1]}}}},
        "shapes": {{{}}}, "objects": [{{"type": "instance", "of": "s4999"}}]}}"#,
        shapes.join(",")
    );
    let e = parse_and_validate(&text).unwrap_err();
    assert!(e.message.contains("limit is 32"), "{e}");
}

/// The scene with `camera` and one sphere, parsed and built; its error if any.
fn camera_error(camera: &str) -> Option<SceneError> {
    let text = format!(
        r#"{{"camera": {camera}, "materials": {{"w": {{"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}}}},
        "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "w"}}]}}"#
    );
    parse_and_validate(&text).err()
}

/// An up vector within 1e-10 rad of the viewing direction is refused, naming both vectors; one
/// at a clear angle is accepted.
#[test]
fn up_parallel_to_the_view_is_refused_with_both_vectors() {
    let e = camera_error(r#"{"eye": [-5, 0, 0], "look_at": [0, 0, 0], "up": [1, 1e-10, 0]}"#)
        .expect("nearly parallel");
    assert_eq!(e.path, "camera.up");
    assert!(e.message.starts_with("[1, "), "{e}");
    assert!(e.message.contains("= [5, 0, 0]"), "{e}");
    assert!(
        camera_error(r#"{"eye": [-5, 0, 0], "look_at": [0, 0, 0], "up": [1, 1, 0]}"#).is_none()
    );
}

/// A zero scale in an instance's transform makes it singular and is refused at its place.
#[test]
fn zero_scale_is_refused() {
    let text = r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"w": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
    "shapes": {"s": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "w"}},
    "objects": [{"type": "instance", "of": "s", "transform": [{"scale": [1, 0, 1]}]}]}"#;
    let e = parse_and_validate(text).unwrap_err();
    assert!(e.path.starts_with("objects[0].transform[0].scale"), "{e}");
    assert!(e.message.contains("singular"), "{e}");
    // Not zero but below the smallest scale a transform may have: refused as singular too.
    let tiny = text.replace("[1, 0, 1]", "[1, 1e-12, 1]");
    let e = parse_and_validate(&tiny).unwrap_err();
    assert!(e.message.contains("singular transform"), "{e}");
}

/// A scale that is neither a number nor three numbers says what it expected.
#[test]
fn a_scale_of_the_wrong_type_says_what_it_expected() {
    let text = r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"w": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
    "shapes": {"s": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "w"}},
    "objects": [{"type": "instance", "of": "s", "transform": [{"scale": "big"}]}]}"#;
    let e = parse_and_validate(text).unwrap_err();
    assert!(
        e.message.contains("a number or an array of 3 numbers"),
        "{e}"
    );
}

/// `max_depth` above its limit is refused; at the limit it is accepted.
#[test]
fn max_depth_above_its_limit_is_refused() {
    use super::format::limits::MAX_DEPTH;
    let scene = |d: u32| {
        format!(
            r#"{{"render": {{"max_depth": {d}}}, "camera": {{"eye": [0, 0, 5], "look_at": [0, 0, 0]}},
            "materials": {{"w": {{"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}}}},
            "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "w"}}]}}"#
        )
    };
    assert!(parse_and_validate(&scene(MAX_DEPTH)).is_ok());
    let e = parse_and_validate(&scene(MAX_DEPTH + 1)).unwrap_err();
    assert_eq!(e.path, "render.max_depth", "{e}");
}

/// A reference to a material that does not exist lists the ones that do.
#[test]
fn an_unknown_material_lists_the_known_ones() {
    let text = r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"w": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "gold"}]}"#;
    let e = parse_and_validate(text).unwrap_err();
    assert!(e.message.contains("(known: w)"), "{e}");
}
