//! snell's camera → Mitsuba 3's sensor (`orthographic`, `perspective` or `thinlens`).
//!
//! - Orthographic: Mitsuba's sensor spans x ∈ [−1, 1] (y by the aspect ratio) before
//!   `to_world`; snell's spans ±(W/H)·height/2, so `to_world` = look_at · scale(s, s, 1) with
//!   s = (W/H)·height/2.
//! - Perspective: snell's `vfov` is the full vertical angle (`s = tan(vfov/2)` is the image
//!   plane's half-height at unit distance); Mitsuba's `fov` applies to the x axis unless
//!   `fov_axis` says otherwise: `fov` = vfov with `fov_axis` `y`. Both look along
//!   `look_at − eye` with `up` re-orthogonalised, raster x to the right and row 0 at the top.
//! - Thin lens: snell's disk of *diameter* `size` is Mitsuba's `thinlens` of
//!   `aperture_radius` = size/2 (a disk: Mitsuba maps its sample concentrically, snell
//!   polarly; both are uniform in area, so the expected image is the same). Both focus on the
//!   *plane* at `focus_distance` along the view axis (Mitsuba: `focus_p = near_p ·
//!   focus_distance / near_p.z` in camera space), and both start the ray on the lens in the
//!   plane through the eye perpendicular to the axis. Mitsuba's lens has no square aperture:
//!   a `square` lens is refused. A lens of size 0 is a pinhole (`perspective`; Mitsuba's
//!   `thinlens` would replace a zero radius by ε).

use super::Mistranslation;
use super::xml::{num, vec3};
use serde_json::Value;

/// The `<sensor>` element of `desc` (its camera, film and sampler), `spp` samples per pixel
/// drawn by Mitsuba's `sampler` with `seed`, through the pixel filter `filter`.
pub(super) fn sensor(
    desc: &Value,
    sampler: &str,
    seed: u64,
    filter: &str,
    wrong: Option<Mistranslation>,
) -> Result<String, String> {
    let r = &desc["render"];
    let cam = &desc["camera"];
    let (w, h) = (num(&r["width"], "width")?, num(&r["height"], "height")?);
    let spp = num(&r["spp"], "spp")?;
    let eye = vec3(&cam["eye"], "eye")?;
    let at = vec3(&cam["look_at"], "look_at")?;
    let up = match cam.get("up") {
        Some(u) => vec3(u, "up")?,
        None => [0.0, 1.0, 0.0],
    };
    let lookat = format!(
        r#"<lookat origin="{}, {}, {}" target="{}, {}, {}" up="{}, {}, {}"/>"#,
        eye[0], eye[1], eye[2], at[0], at[1], at[2], up[0], up[1], up[2]
    );
    let (kind, optics) = match cam["projection"].as_str().unwrap_or("perspective") {
        "orthographic" => {
            let s = w / h * num(&cam["height"], "camera height")? / 2.0;
            (
                "orthographic",
                format!(
                    r#"<transform name="to_world"><scale x="{s}" y="{s}" z="1"/>{lookat}</transform>"#
                ),
            )
        }
        "perspective" => {
            let vfov = match cam.get("vfov") {
                Some(v) => num(v, "vfov")?,
                None => 40.0,
            };
            let fov = format!(
                r#"<float name="fov" value="{vfov}"/><string name="fov_axis" value="y"/><transform name="to_world">{lookat}</transform>"#
            );
            match cam.get("lens") {
                None => ("perspective", fov),
                Some(l) => {
                    let size = num(&l["size"], "lens size")?;
                    let focus = num(&l["focus_distance"], "lens focus_distance")?;
                    match l["shape"].as_str().unwrap_or("square") {
                        _ if size == 0.0 => ("perspective", fov),
                        "disk" => {
                            let radius = match wrong {
                                Some(Mistranslation::Diameter) => size,
                                _ => size / 2.0,
                            };
                            (
                                "thinlens",
                                format!(
                                    r#"{fov}<float name="aperture_radius" value="{radius}"/><float name="focus_distance" value="{focus}"/>"#
                                ),
                            )
                        }
                        other => {
                            return Err(format!(
                                "camera lens shape {other:?}: Mitsuba 3's thinlens aperture is \
                                 a disk (no square aperture)"
                            ));
                        }
                    }
                }
            }
        }
        other => return Err(format!("camera projection {other:?}: not translated")),
    };
    Ok(format!(
        r#"  <sensor type="{kind}">
    <float name="near_clip" value="0.001"/>
    <float name="far_clip" value="100000"/>
    {optics}
    <sampler type="{sampler}"><integer name="sample_count" value="{spp}"/><integer name="seed" value="{seed}"/></sampler>
    <film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="{h}"/><string name="pixel_format" value="rgb"/><string name="component_format" value="float32"/>{filter}</film>
  </sensor>"#
    ))
}

#[cfg(test)]
mod tests {
    use super::super::{Mistranslation, Options, to_mitsuba};
    use serde_json::{Value, json};

    fn lens_scene(shape: &str, size: f64) -> Value {
        json!({
            "render": {"width": 64, "height": 48, "spp": 16, "sampler": "jittered", "seed": 5,
                       "max_depth": 1},
            "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "vfov": 40,
                       "lens": {"shape": shape, "size": size, "focus_distance": 2.5}},
            "background": [1, 1, 1],
            "materials": {"black": {"type": "mirror", "reflectance": [0, 0, 0]}},
            "objects": [{"type": "parallelogram", "corner": [-2, -2, 0], "edge_a": [1, 0, 0],
                         "edge_b": [0, 4, 0], "material": "black"}]
        })
    }

    #[test]
    fn a_disk_lens_is_a_thinlens_of_half_the_diameter_with_the_vertical_fov() {
        let x = to_mitsuba(&lens_scene("disk", 1.0), &Options::default()).unwrap();
        assert!(x.contains(r#"<sensor type="thinlens">"#), "{x}");
        assert!(
            x.contains(r#"<float name="aperture_radius" value="0.5"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<float name="focus_distance" value="2.5"/>"#),
            "{x}"
        );
        assert!(x.contains(r#"<float name="fov" value="40"/><string name="fov_axis" value="y"/>"#));
        // No scale in the thin lens's to_world (Mitsuba refuses one).
        assert!(!x.contains("<scale"), "{x}");
        let wrong = Options {
            wrong: Some(Mistranslation::Diameter),
            ..Options::default()
        };
        let d = to_mitsuba(&lens_scene("disk", 1.0), &wrong).unwrap();
        assert!(
            d.contains(r#"<float name="aperture_radius" value="1"/>"#),
            "{d}"
        );
    }

    #[test]
    fn a_pinhole_is_a_perspective_sensor_and_a_square_lens_is_refused() {
        let x = to_mitsuba(&lens_scene("disk", 0.0), &Options::default()).unwrap();
        assert!(x.contains(r#"<sensor type="perspective">"#), "{x}");
        assert!(!x.contains("aperture_radius"));
        let mut v = lens_scene("disk", 1.0);
        v["camera"].as_object_mut().unwrap().remove("lens");
        let p = to_mitsuba(&v, &Options::default()).unwrap();
        assert!(p.contains(r#"<sensor type="perspective">"#), "{p}");
        let e = to_mitsuba(&lens_scene("square", 1.0), &Options::default()).unwrap_err();
        assert!(e.contains("disk"), "{e}");
    }
}
