//! The translation, checked on hand-made scenes: conventions, refusals and mistranslations.

use super::*;
use serde_json::json;

fn wrong(m: Mistranslation) -> Options {
    Options {
        wrong: Some(m),
        ..Options::default()
    }
}

fn disk() -> Value {
    json!({
        "render": {"width": 96, "height": 64, "spp": 16, "sampler": "jittered",
                   "seed": 5_000_000_000u64, "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": 2.0},
        "background": [1, 1, 1],
        "materials": {"black": {"type": "mirror", "reflectance": [0, 0, 0]}},
        "objects": [{"type": "sphere", "center": [0.1, 0, 0], "radius": 0.5,
                     "material": "black"}]
    })
}

#[test]
fn conventions_are_translated() {
    let x = to_mitsuba(&disk(), &Options::default()).unwrap();
    // Sensor extent: (96/64)·2/2 = 1.5.
    assert!(x.contains(r#"<scale x="1.5" y="1.5" z="1"/>"#), "{x}");
    assert!(x.contains(r#"name="max_depth" value="2""#));
    assert!(x.contains(r#"<rfilter type="box"/>"#));
    assert!(x.contains(r#"type="stratified""#));
    assert!(x.contains(&format!(
        r#"name="seed" value="{}""#,
        5_000_000_000u64 % (1 << 31)
    )));
    assert!(x.contains(r#"value="1, 1, 1""#));
}

#[test]
fn mistranslations_change_what_they_name() {
    let g = to_mitsuba(&disk(), &wrong(Mistranslation::Gaussian)).unwrap();
    assert!(g.contains(r#"<rfilter type="gaussian"/>"#));
    let d = to_mitsuba(&disk(), &wrong(Mistranslation::Dimmer)).unwrap();
    assert!(d.contains(r#"value="0.99, 0.99, 0.99""#));
}

fn slab() -> Value {
    json!({
        "render": {"width": 4, "height": 4, "spp": 1, "sampler": "random", "seed": 3,
                   "max_depth": 8},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": 1.0},
        "background": [0, 0, 0],
        "materials": {"glass": {"type": "dielectric", "ior": 1.5, "fresnel": "exact",
                                "attenuation": [0.5, 1, 1]}},
        "lights": [{"type": "parallelogram", "corner": [-1, -1, -10], "edge_a": [2, 0, 0],
                    "edge_b": [0, 2, 0], "radiance": [1, 1, 1], "two_sided": true}],
        "objects": [{"type": "box", "min": [-2, -2, -1], "max": [2, 2, 0],
                     "material": "glass"}]
    })
}

#[test]
fn dielectrics_lights_and_boxes_are_translated() {
    let x = to_mitsuba(&slab(), &Options::default()).unwrap();
    assert!(x.contains(r#"<integrator type="volpath">"#), "{x}");
    assert!(x.contains(r#"name="max_depth" value="9""#));
    assert!(x.contains(r#"<float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>"#));
    // σt = −ln 0.5 on red, 0 where nothing is absorbed.
    assert!(
        x.contains(&format!(r#"value="{}, 0, 0""#, -(0.5f64.ln()))),
        "{x}"
    );
    assert!(x.contains(r#"<ref name="interior" id="medium_0"/>"#));
    // The cube: half-extents 2, 2, 0.5 around (0, 0, −0.5).
    assert!(
        x.contains(r#"<matrix value="2 0 0 0 0 2 0 0 0 0 0.5 -0.5 0 0 0 1"/>"#),
        "{x}"
    );
    // The two-sided light at z = −10 faces the origin (+z): edges a, b kept (a × b = +z).
    assert!(
        x.contains(r#"<matrix value="1 0 0 0 0 1 0 0 0 0 1 -10 0 0 0 1"/>"#),
        "{x}"
    );
    let f = to_mitsuba(&slab(), &wrong(Mistranslation::Flipped)).unwrap();
    assert!(
        f.contains(r#"<matrix value="0 1 0 0 1 0 0 0 0 0 -1 -10 0 0 0 1"/>"#),
        "{f}"
    );
    let i = to_mitsuba(&slab(), &wrong(Mistranslation::Ior)).unwrap();
    assert!(i.contains(r#"name="int_ior" value="1.53""#), "{i}");
    let d = to_mitsuba(&slab(), &wrong(Mistranslation::Dimmer)).unwrap();
    assert!(
        d.contains(r#"<rgb name="radiance" value="0.99, 0.99, 0.99"/>"#),
        "{d}"
    );
}

fn penumbra() -> Value {
    json!({
        "render": {"width": 8, "height": 8, "spp": 4, "sampler": "jittered", "seed": 1,
                   "max_depth": 1},
        "camera": {"projection": "orthographic", "eye": [0, 0.5, 0], "look_at": [0, 0, 0],
                   "up": [0, 0, -1], "height": 2.0},
        "background": [0, 0, 0],
        "materials": {"floor": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
        "lights": [{"type": "parallelogram", "corner": [-0.5, 2, -0.5],
                    "edge_a": [1, 0, 0], "edge_b": [0.6, 0, 1], "radiance": [3, 3, 3]}],
        "objects": [
            {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
            {"type": "parallelogram", "corner": [-0.1, 0.6, -0.3], "edge_a": [0.7, 0, 0.1],
             "edge_b": [0.1, 0, 0.5], "material": "floor"}
        ]
    })
}

#[test]
fn a_sheared_one_sided_light_diffuse_floor_and_occluder_are_translated() {
    let x = to_mitsuba(&penumbra(), &Options::default()).unwrap();
    assert!(x.contains(r#"name="max_depth" value="2""#), "{x}");
    assert!(x.contains(
        r#"<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></bsdf>"#
    ));
    // The light faces down (a × b = −y): the columns are the half edges a/2 and the
    // sheared b/2 (not perpendicular), then the normal, then the centre (0.3, 2, 0).
    let light = "0.5 0.3 0 0.30000000000000004 0 0 -1 2 0 0.5 0 0 0 0 0 1";
    assert!(x.contains(light), "{x}");
    // The occluder: a rectangle on its own sheared edges, normal a × b = −y.
    assert!(
        x.contains("0.35 0.05 0 0.29999999999999993 0 0 -1 0.6 0.05 0.25 0 0 0 0 0 1"),
        "{x}"
    );
    // Flipped: the normal +y, the edges swapped to keep the frame right-handed.
    let f = to_mitsuba(&penumbra(), &wrong(Mistranslation::Flipped)).unwrap();
    assert!(
        f.contains("0.3 0.5 0 0.30000000000000004 0 0 1 2 0.5 0 0 0 0 0 0 1"),
        "{f}"
    );
}

#[test]
fn a_diffuse_scene_is_refused_where_mitsubas_depth_would_differ() {
    let mut v = penumbra();
    v["render"]["max_depth"] = json!(0);
    assert!(
        to_mitsuba(&v, &Options::default())
            .unwrap_err()
            .contains("max_depth 0")
    );
    let mut v = penumbra();
    v["materials"]["chrome"] = json!({"type": "mirror", "reflectance": [0.9, 0.9, 0.9]});
    assert!(
        to_mitsuba(&v, &Options::default())
            .unwrap_err()
            .contains("reflecting")
    );
}

#[test]
fn what_mitsuba_cannot_express_is_refused_with_the_reason() {
    let mut v = slab();
    v["materials"]["glass"]["fresnel"] = json!("schlick");
    assert!(
        to_mitsuba(&v, &Options::default())
            .unwrap_err()
            .contains("Schlick")
    );
    let mut v = disk();
    v["camera"]["shutter"] = json!([0.0, 1.0]);
    assert!(
        to_mitsuba(&v, &Options::default())
            .unwrap_err()
            .contains("motion blur")
    );
    let mut v = disk();
    v["materials"]["black"]["reflectance"] = json!([0.5, 0.5, 0.5]);
    assert!(to_mitsuba(&v, &Options::default()).is_err());
}
