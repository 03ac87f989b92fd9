//! snell scene JSON → Mitsuba 3 scene XML, for the subset the exported cases use, with every
//! convention that differs translated (each documented at its place and in docs/conformance.md).
//!
//! - Sensor extent: Mitsuba's `orthographic` sensor spans x ∈ [−1, 1] (y by the aspect ratio)
//!   before `to_world`; snell's spans ±(W/H)·height/2, so `to_world` = look_at · scale(s, s, 1)
//!   with s = (W/H)·height/2.
//! - Pixel filter: snell's pixel is the plain mean of its samples: `rfilter box` (radius ½).
//! - Depth: snell counts interactions (the camera ray is level 0); Mitsuba's `max_depth` counts
//!   path segments (1 = directly visible emitters only): Mitsuba `max_depth` = snell + 1, and
//!   Russian roulette off (`rr_depth` above `max_depth`).
//! - Background: snell's constant background radiance is Mitsuba's `constant` emitter.
//! - A mirror of reflectance 0 reflects nothing; Mitsuba's `diffuse` of reflectance 0 neither.
//! - Samplers: snell `jittered` → `stratified`, `random` → `independent`; the seed is the
//!   scene's (reduced below 2³¹, Mitsuba's seed being a 32-bit integer).
//! - Instances: snell's transform steps apply first to last, as Mitsuba's XML transform
//!   operations do; a sphere under a non-uniform scale goes through `shapegroup` + `instance`
//!   (Mitsuba's `sphere` forbids non-uniform scales in its own `to_world`).

use serde_json::Value;
use std::fmt::Write as _;

/// A deliberate mistranslation, to show the suite's power against a wrong renderer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mistranslation {
    /// A Gaussian pixel filter (Mitsuba's default, σ = 0.5 px) instead of the box.
    Gaussian,
    /// Every light (here the background) 1 % dimmer.
    Dimmer,
}

impl Mistranslation {
    pub fn parse(s: &str) -> Option<Mistranslation> {
        match s {
            "gaussian" => Some(Mistranslation::Gaussian),
            "dimmer" => Some(Mistranslation::Dimmer),
            _ => None,
        }
    }
}

/// Mitsuba's seeds are 32-bit: the scene's seed reduced below 2³¹.
pub(crate) fn mitsuba_seed(seed: u64) -> u64 {
    seed % (1 << 31)
}

fn num(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| format!("{what}: not a number"))
}

fn vec3(v: &Value, what: &str) -> Result<[f64; 3], String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| format!("{what}: not a 3-vector"))?;
    Ok([num(&a[0], what)?, num(&a[1], what)?, num(&a[2], what)?])
}

fn xyz(name: &str, v: [f64; 3]) -> String {
    format!(r#"<{name} x="{}" y="{}" z="{}"/>"#, v[0], v[1], v[2])
}

fn black_bsdf(desc: &Value, material: &Value) -> Result<&'static str, String> {
    let name = material.as_str().ok_or("object material: not a name")?;
    let m = &desc["materials"][name];
    let black = m["type"] == "mirror"
        && vec3(&m["reflectance"], "reflectance").is_ok_and(|r| r == [0.0; 3]);
    if !black {
        return Err(format!(
            "material {name}: only a mirror of reflectance 0 is translated"
        ));
    }
    Ok(r#"<bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>"#)
}

/// The Mitsuba 3 XML of one exported snell scene.
pub(crate) fn to_mitsuba(desc: &Value, wrong: Option<Mistranslation>) -> Result<String, String> {
    let r = &desc["render"];
    let cam = &desc["camera"];
    let (w, h) = (num(&r["width"], "width")?, num(&r["height"], "height")?);
    let spp = num(&r["spp"], "spp")?;
    let seed = r["seed"].as_u64().ok_or("render seed: not an integer")?;
    let depth = num(&r["max_depth"], "max_depth")?;
    if cam["projection"] != "orthographic" {
        return Err("camera: only the orthographic projection is translated".into());
    }
    if cam.get("shutter").is_some() {
        return Err("camera shutter: Mitsuba 3 has no motion blur of shapes".into());
    }
    let eye = vec3(&cam["eye"], "eye")?;
    let at = vec3(&cam["look_at"], "look_at")?;
    let up = match cam.get("up") {
        Some(u) => vec3(u, "up")?,
        None => [0.0, 1.0, 0.0],
    };
    let s = w / h * num(&cam["height"], "camera height")? / 2.0;
    let sampler = match r["sampler"].as_str() {
        Some("jittered") => "stratified",
        Some("random") => "independent",
        other => return Err(format!("sampler {other:?}: not translated")),
    };
    let filter = match wrong {
        Some(Mistranslation::Gaussian) => r#"<rfilter type="gaussian"/>"#,
        _ => r#"<rfilter type="box"/>"#,
    };
    let dim = if wrong == Some(Mistranslation::Dimmer) {
        0.99
    } else {
        1.0
    };
    let mut x = String::new();
    let _ = writeln!(x, r#"<scene version="3.0.0">"#);
    let _ = writeln!(
        x,
        r#"  <integrator type="path"><integer name="max_depth" value="{}"/><integer name="rr_depth" value="{}"/></integrator>"#,
        depth + 1.0,
        depth + 2.0
    );
    let _ = writeln!(
        x,
        r#"  <sensor type="orthographic">
    <float name="near_clip" value="0.001"/>
    <float name="far_clip" value="1000"/>
    <transform name="to_world"><scale x="{s}" y="{s}" z="1"/><lookat origin="{}, {}, {}" target="{}, {}, {}" up="{}, {}, {}"/></transform>
    <sampler type="{sampler}"><integer name="sample_count" value="{spp}"/><integer name="seed" value="{}"/></sampler>
    <film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="{h}"/><string name="pixel_format" value="rgb"/><string name="component_format" value="float32"/>{filter}</film>
  </sensor>"#,
        eye[0],
        eye[1],
        eye[2],
        at[0],
        at[1],
        at[2],
        up[0],
        up[1],
        up[2],
        mitsuba_seed(seed)
    );
    if let Some(bg) = desc.get("background") {
        let b = vec3(bg, "background")?.map(|c| c * dim);
        let _ = writeln!(
            x,
            r#"  <emitter type="constant"><rgb name="radiance" value="{}, {}, {}"/></emitter>"#,
            b[0], b[1], b[2]
        );
    }
    if desc
        .get("lights")
        .is_some_and(|l| l != &Value::Array(vec![]))
    {
        return Err("lights: not translated for these cases".into());
    }
    let shapes = desc.get("shapes").and_then(Value::as_object);
    for (name, sh) in shapes.into_iter().flatten() {
        let _ = writeln!(
            x,
            r#"  <shape type="shapegroup" id="{name}">{}</shape>"#,
            sphere(desc, sh)?
        );
    }
    for o in desc["objects"].as_array().ok_or("objects: not a list")? {
        match o["type"].as_str() {
            Some("sphere") => {
                let _ = writeln!(x, "  {}", sphere(desc, o)?);
            }
            Some("instance") => {
                let of = o["of"].as_str().ok_or("instance: no shape name")?;
                let _ = writeln!(
                    x,
                    r#"  <shape type="instance"><ref id="{of}"/><transform name="to_world">{}</transform></shape>"#,
                    steps(&o["transform"])?
                );
            }
            other => return Err(format!("object type {other:?}: not translated")),
        }
    }
    x.push_str("</scene>\n");
    Ok(x)
}

fn sphere(desc: &Value, o: &Value) -> Result<String, String> {
    if o["type"] != "sphere" {
        return Err(format!("shape type {}: not translated", o["type"]));
    }
    Ok(format!(
        r#"<shape type="sphere">{}<float name="radius" value="{}"/>{}</shape>"#,
        xyz(r#"point name="center""#, vec3(&o["center"], "center")?),
        num(&o["radius"], "radius")?,
        black_bsdf(desc, &o["material"])?
    ))
}

/// snell's transform steps (first to last) as Mitsuba XML operations (applied in order).
fn steps(t: &Value) -> Result<String, String> {
    let mut s = String::new();
    for step in t.as_array().ok_or("transform: not a list")? {
        if let Some(v) = step.get("scale") {
            s += &xyz("scale", vec3(v, "scale")?);
        } else if let Some(v) = step.get("translate") {
            s += &xyz("translate", vec3(v, "translate")?);
        } else if let Some(r) = step.get("rotate") {
            let a = vec3(&r["axis"], "rotate axis")?;
            let d = num(&r["degrees"], "rotate degrees")?;
            let _ = write!(
                s,
                r#"<rotate x="{}" y="{}" z="{}" angle="{d}"/>"#,
                a[0], a[1], a[2]
            );
        } else {
            return Err(format!("transform step {step}: not translated"));
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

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
        let x = to_mitsuba(&disk(), None).unwrap();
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
        let g = to_mitsuba(&disk(), Some(Mistranslation::Gaussian)).unwrap();
        assert!(g.contains(r#"<rfilter type="gaussian"/>"#));
        let d = to_mitsuba(&disk(), Some(Mistranslation::Dimmer)).unwrap();
        assert!(d.contains(r#"value="0.99, 0.99, 0.99""#));
    }

    #[test]
    fn what_mitsuba_cannot_express_is_refused_with_the_reason() {
        let mut v = disk();
        v["camera"]["shutter"] = json!([0.0, 1.0]);
        assert!(to_mitsuba(&v, None).unwrap_err().contains("motion blur"));
        let mut v = disk();
        v["materials"]["black"]["reflectance"] = json!([0.5, 0.5, 0.5]);
        assert!(to_mitsuba(&v, None).is_err());
    }
}
