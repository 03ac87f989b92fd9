//! Every kind of bad scene input gives an error that names the place; the messages are
//! snapshotted (tests/snapshots/scene_errors__*.snap).

use snell_core::scene::{SceneError, load_and_validate, parse_and_validate};

/// A small valid scene, one top-level key per line, with `overrides` replacing (or, when the
/// value is empty, removing) top-level keys.
fn scene(overrides: &[(&str, &str)]) -> String {
    let defaults = [
        (
            "render",
            r#"{"width": 8, "height": 6, "spp": 4, "sampler": "jittered", "max_depth": 4}"#,
        ),
        ("camera", r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0]}"#),
        (
            "materials",
            r#"{"white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}}"#,
        ),
        (
            "lights",
            r#"[{"type": "point", "position": [0, 4, 0], "intensity": [10, 10, 10]}]"#,
        ),
        (
            "shapes",
            r#"{"ball": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"},
             "quad": {"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [1, 0, 0], "edge_b": [0, 1, 0], "material": "white"}}"#,
        ),
        (
            "objects",
            r#"[{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"}]"#,
        ),
    ];
    let mut lines: Vec<String> = Vec::new();
    for (key, value) in defaults {
        let value = overrides
            .iter()
            .find(|(k, _)| *k == key)
            .map_or(value, |(_, v)| v);
        if !value.is_empty() {
            lines.push(format!("  \"{key}\": {value}"));
        }
    }
    for (key, value) in overrides {
        if !defaults.iter().any(|(k, _)| k == key) {
            lines.push(format!("  \"{key}\": {value}"));
        }
    }
    format!("{{\n{}\n}}\n", lines.join(",\n"))
}

/// A scene whose only object is `object`.
fn object(object: &str) -> String {
    scene(&[("objects", &format!("[{object}]"))])
}

/// An instance of `ball` with the given transform list.
fn transform(steps: &str) -> String {
    object(&format!(
        r#"{{"type": "instance", "of": "ball", "transform": {steps}}}"#
    ))
}

fn error(text: &str) -> SceneError {
    match parse_and_validate(text) {
        Ok(_) => panic!("expected an error for\n{text}"),
        Err(e) => e,
    }
}

/// Snapshots the error; it must name a path (or, for whole-document syntax errors, a position).
macro_rules! case {
    ($name:ident, $text:expr) => {
        #[test]
        fn $name() {
            let e = error(&$text);
            assert!(!e.message.is_empty());
            assert!(!e.path.is_empty(), "no path in: {e}");
            insta::assert_snapshot!(e.to_string());
        }
    };
    ($name:ident, $text:expr, document) => {
        #[test]
        fn $name() {
            let e = error(&$text);
            assert!(e.line_col.is_some(), "no position in: {e}");
            insta::assert_snapshot!(e.to_string());
        }
    };
}

#[test]
fn the_base_scene_is_valid() {
    parse_and_validate(&scene(&[])).unwrap_or_else(|e| panic!("{e}"));
}

// Malformed JSON.
case!(
    syntax_missing_comma,
    scene(&[("camera", r#"{"eye": [0, 1, 5] "look_at": [0, 0, 0]}"#)])
);
case!(
    syntax_trailing_comma,
    object(r#"{"type": "sphere", "center": [0, 0, 0,], "radius": 1, "material": "white"}"#)
);
case!(
    syntax_bare_nan,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": NaN, "material": "white"}"#)
);
case!(
    syntax_unterminated,
    "{\n  \"camera\": {\"eye\": [0, 1",
    document
);
case!(syntax_empty_file, "", document);
case!(
    syntax_trailing_characters,
    format!("{} }}", scene(&[])),
    document
);
case!(
    number_too_large,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1e999, "material": "white"}"#)
);

// Unknown fields, wrong types, missing fields, unknown variants.
case!(unknown_top_level_field, scene(&[("camrea", "{}")]));
case!(
    unknown_object_field,
    object(
        r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "radiuss": 2, "material": "white"}"#
    )
);
case!(
    unknown_lens_field,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "lens": {"size": 1, "focus_distance": 5, "aperture": 2}}"#
    )])
);
case!(
    wrong_type_radius_string,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": "1", "material": "white"}"#)
);
case!(
    wrong_type_nan_string,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": "NaN", "material": "white"}"#)
);
case!(
    wrong_type_lens_size,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "lens": {"size": "big", "focus_distance": 5}}"#
    )])
);
case!(
    wrong_type_ior,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "glass": {"type": "dielectric", "ior": "1.5"}}"#
    )])
);
case!(
    wrong_type_degrees,
    transform(r#"[{"rotate": {"axis": [0, 0, 1], "degrees": "45"}}]"#)
);
case!(
    wrong_length_vector,
    object(r#"{"type": "sphere", "center": [0, 0], "radius": 1, "material": "white"}"#)
);
case!(wrong_length_scale, transform(r#"[{"scale": [1, 2]}]"#));
case!(negative_width, scene(&[("render", r#"{"width": -8}"#)]));
case!(fractional_spp, scene(&[("render", r#"{"spp": 4.5}"#)]));
case!(
    unknown_type_variant,
    object(r#"{"type": "sphear", "center": [0, 0, 0], "radius": 1, "material": "white"}"#)
);
case!(
    unknown_sampler,
    scene(&[("render", r#"{"sampler": "stratified"}"#)])
);
case!(
    unknown_transform_step,
    transform(r#"[{"shear": [1, 0, 0]}]"#)
);
case!(
    missing_type,
    object(r#"{"center": [0, 0, 0], "radius": 1, "material": "white"}"#)
);
case!(
    missing_field,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "material": "white"}"#)
);
case!(missing_camera, scene(&[("camera", "")]));
case!(
    type_not_first_inner_error,
    object(
        r#"{"op": "union", "left": {"center": [0, 0, 0], "radius": -1, "material": "white", "type": "sphere"},
      "right": {"radius": "x", "type": "sphere", "center": [0, 0, 0], "material": "white"}, "type": "csg"}"#
    )
);

// References.
case!(
    missing_material,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "gold"}"#)
);
case!(
    missing_shape,
    object(r#"{"type": "instance", "of": "cube"}"#)
);
case!(
    instance_cycle,
    scene(&[(
        "shapes",
        r#"{"a": {"type": "instance", "of": "b"}, "b": {"type": "csg", "op": "union",
      "left": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"}, "right": {"type": "instance", "of": "a"}}}"#
    )])
);
case!(
    instance_self_cycle,
    scene(&[("shapes", r#"{"a": {"type": "instance", "of": "a"}}"#)])
);

// Geometry.
case!(
    negative_radius,
    object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": -1, "material": "white"}"#)
);
case!(
    zero_radius_moving_sphere,
    object(
        r#"{"type": "moving_sphere", "center0": [0, 0, 0], "center1": [1, 0, 0], "radius": 0, "material": "white"}"#
    )
);
case!(
    huge_coordinate,
    object(r#"{"type": "sphere", "center": [0, 1e300, 0], "radius": 1, "material": "white"}"#)
);
case!(
    box_min_not_below_max,
    object(r#"{"type": "box", "min": [0, 2, 0], "max": [1, 2, 1], "material": "white"}"#)
);
case!(
    plane_zero_normal,
    object(r#"{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0], "material": "white"}"#)
);
case!(
    parallelogram_parallel_edges,
    object(
        r#"{"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [1, 0, 0], "edge_b": [-2, 0, 0], "material": "white"}"#
    )
);
case!(
    parallelogram_zero_edge,
    object(
        r#"{"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [0, 0, 0], "edge_b": [0, 1, 0], "material": "white"}"#
    )
);
case!(
    mesh_obj_and_inline,
    object(
        r#"{"type": "mesh", "obj": "a.obj", "positions": [[0, 0, 0]], "indices": [[0, 0, 0]], "material": "white"}"#
    )
);
case!(
    mesh_no_data,
    object(r#"{"type": "mesh", "material": "white"}"#)
);
case!(
    mesh_positions_without_indices,
    object(r#"{"type": "mesh", "positions": [[0, 0, 0]], "material": "white"}"#)
);
case!(
    mesh_index_out_of_range,
    object(
        r#"{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [[0, 1, 2], [2, 1, 3]], "material": "white"}"#
    )
);
case!(
    mesh_negative_index,
    object(
        r#"{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [[0, -1, 2]], "material": "white"}"#
    )
);
case!(
    mesh_no_triangles,
    object(r#"{"type": "mesh", "positions": [[0, 0, 0]], "indices": [], "material": "white"}"#)
);

// Render settings and bounds.
case!(
    spp_not_square_jittered,
    scene(&[("render", r#"{"spp": 10, "sampler": "jittered"}"#)])
);
case!(
    spp_not_square_regular,
    scene(&[("render", r#"{"spp": 2, "sampler": "regular"}"#)])
);
case!(
    spp_zero,
    scene(&[("render", r#"{"spp": 0, "sampler": "random"}"#)])
);
case!(
    spp_too_many,
    scene(&[("render", r#"{"spp": 2000000, "sampler": "random"}"#)])
);
case!(width_zero, scene(&[("render", r#"{"width": 0}"#)]));
case!(
    height_too_large,
    scene(&[("render", r#"{"height": 100000}"#)])
);
case!(
    too_many_pixels,
    scene(&[("render", r#"{"width": 65536, "height": 65536}"#)])
);
case!(
    too_many_samples,
    scene(&[("render", r#"{"width": 8192, "height": 8192, "spp": 65536}"#)])
);
case!(
    max_depth_too_large,
    scene(&[("render", r#"{"max_depth": 1000}"#)])
);

// Camera.
case!(
    camera_eye_is_look_at,
    scene(&[("camera", r#"{"eye": [1, 2, 3], "look_at": [1, 2, 3]}"#)])
);
case!(
    camera_up_parallel,
    scene(&[("camera", r#"{"eye": [0, 5, 0], "look_at": [0, 0, 0]}"#)])
);
case!(
    camera_vfov_zero,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "vfov": 0}"#
    )])
);
case!(
    camera_vfov_180,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "vfov": 180}"#
    )])
);
case!(
    camera_ortho_height,
    scene(&[(
        "camera",
        r#"{"projection": "orthographic", "eye": [0, 1, 5], "look_at": [0, 0, 0], "height": 0}"#
    )])
);
case!(
    camera_lens_negative,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "lens": {"size": -0.1, "focus_distance": 5}}"#
    )])
);
case!(
    camera_focus_zero,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "lens": {"size": 0.1, "focus_distance": 0}}"#
    )])
);
case!(
    camera_shutter_reversed,
    scene(&[(
        "camera",
        r#"{"eye": [0, 1, 5], "look_at": [0, 0, 0], "shutter": [1, 0.5]}"#
    )])
);
case!(
    background_negative,
    scene(&[("background", "[0, -0.5, 0]")])
);

// Materials.
case!(
    ior_zero,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "glass": {"type": "dielectric", "ior": 0}}"#
    )])
);
case!(
    attenuation_zero,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "glass": {"type": "dielectric", "ior": 1.5, "attenuation": [1, 0, 1]}}"#
    )])
);
case!(
    attenuation_above_one,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "glass": {"type": "dielectric", "ior": 1.5, "attenuation": [1, 1, 1.2]}}"#
    )])
);
case!(
    albedo_above_one,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [0.5, 1.5, 0.5]}}"#
    )])
);
case!(
    reflectance_negative,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "chrome": {"type": "mirror", "reflectance": [-0.1, 1, 1]}}"#
    )])
);
case!(
    blur_negative,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "brushed": {"type": "glossy", "reflectance": [1, 1, 1], "blur": -0.2}}"#
    )])
);
case!(
    unknown_fresnel,
    scene(&[(
        "materials",
        r#"{"white": {"type": "diffuse", "albedo": [1, 1, 1]}, "glass": {"type": "dielectric", "ior": 1.5, "fresnel": "schlik"}}"#
    )])
);

// Lights.
case!(
    intensity_negative,
    scene(&[(
        "lights",
        r#"[{"type": "point", "position": [0, 4, 0], "intensity": [10, -1, 10]}]"#
    )])
);
case!(
    radiance_negative,
    scene(&[(
        "lights",
        r#"[{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [0, 0, 1], "radiance": [-5, 5, 5]}]"#
    )])
);
case!(
    light_degenerate,
    scene(&[(
        "lights",
        r#"[{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [3, 0, 0], "radiance": [5, 5, 5]}]"#
    )])
);
case!(
    grid_without_grid_n,
    scene(&[(
        "lights",
        r#"[{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [0, 0, 1], "radiance": [5, 5, 5], "shadow": "grid"}]"#
    )])
);
case!(
    grid_n_zero,
    scene(&[(
        "lights",
        r#"[{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [0, 0, 1], "radiance": [5, 5, 5], "shadow": "grid", "grid_n": 0}]"#
    )])
);
case!(
    grid_n_without_grid,
    scene(&[(
        "lights",
        r#"[{"type": "parallelogram", "corner": [0, 3, 0], "edge_a": [1, 0, 0], "edge_b": [0, 0, 1], "radiance": [5, 5, 5], "grid_n": 4}]"#
    )])
);

// Transforms.
case!(
    rotate_zero_axis,
    transform(r#"[{"rotate": {"axis": [0, 0, 0], "degrees": 45}}]"#)
);
case!(scale_zero, transform(r#"[{"scale": [1, 0, 1]}]"#));
case!(
    scale_uniform_zero,
    transform(r#"[{"translate": [1, 0, 0]}, {"scale": 0}]"#)
);
case!(
    matrix_not_affine,
    transform(r#"[{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}]"#)
);
case!(
    matrix_singular,
    transform(r#"[{"matrix": [[1, 0, 1, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]]}]"#)
);
case!(
    matrix_near_singular,
    transform(r#"[{"matrix": [[1, 1, 0, 0], [0, 1e-9, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]"#)
);
case!(
    transform_overflows,
    transform(r#"[{"scale": 1e12}, {"scale": 1e12}]"#)
);
case!(
    matrix_wrong_shape,
    transform(r#"[{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}]"#)
);

// CSG operands.
case!(
    csg_parallelogram_operand,
    object(
        r#"{"type": "csg", "op": "union",
      "left": {"type": "parallelogram", "corner": [0, 0, 0], "edge_a": [1, 0, 0], "edge_b": [0, 1, 0], "material": "white"},
      "right": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"}}"#
    )
);
case!(
    csg_moving_sphere_operand,
    object(
        r#"{"type": "csg", "op": "difference",
      "left": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"},
      "right": {"type": "moving_sphere", "center0": [0, 0, 0], "center1": [1, 0, 0], "radius": 1, "material": "white"}}"#
    )
);
case!(
    csg_instance_of_non_solid,
    object(
        r#"{"type": "csg", "op": "intersection",
      "left": {"type": "instance", "of": "quad"}, "right": {"type": "instance", "of": "ball"}}"#
    )
);
case!(
    csg_open_mesh_operand,
    object(
        r#"{"type": "csg", "op": "union",
      "left": {"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "indices": [[0, 1, 2]], "material": "white"},
      "right": {"type": "instance", "of": "ball"}}"#
    )
);

// Files.
#[test]
fn missing_file_names_the_file() {
    let e = load_and_validate("no/such/scene.json".as_ref()).unwrap_err();
    assert_eq!(e.file.as_deref(), Some("no/such/scene.json"));
    insta::assert_snapshot!(e.to_string());
}

fn temp_file(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

#[test]
fn file_errors_give_file_line_column() {
    let path = temp_file(
        "scene_errors_radius.json",
        object(r#"{"type": "sphere", "center": [0, 0, 0], "radius": -1, "material": "white"}"#)
            .as_bytes(),
    );
    let e = load_and_validate(&path).unwrap_err();
    let shown = e.to_string().replace(&path.display().to_string(), "SCENE");
    insta::assert_snapshot!(shown);
}

#[test]
fn non_utf8_file() {
    let path = temp_file(
        "scene_errors_latin1.json",
        b"{\n  \"camera\": \"caf\xe9\"\n}",
    );
    let e = load_and_validate(&path).unwrap_err();
    insta::assert_snapshot!(e.to_string().replace(&path.display().to_string(), "SCENE"));
}

#[test]
fn valid_file_loads() {
    let path = temp_file("scene_errors_valid.json", scene(&[]).as_bytes());
    load_and_validate(&path).unwrap_or_else(|e| panic!("{e}"));
}
