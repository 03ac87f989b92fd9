//! snell scene JSON → Mitsuba 3 scene XML, for the subset the exported cases use, with every
//! convention that differs translated (each documented at its place and in docs/conformance.md).
//!
//! - Sensors (module `sensor`): the orthographic extent, the perspective `fov` on the y axis,
//!   and the thin lens's disk radius (half snell's `size`) and focus plane.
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
//! - Lights: snell's parallelogram light blocks nothing and reflects nothing; Mitsuba's area
//!   emitter is a shape: a `rectangle` with a black BSDF, placed where no ray the scene's light
//!   paths need passes through it (the exported scenes keep lights out of the camera's view and
//!   off the paths between objects). Mitsuba's area emitter is one-sided, emitting on the side
//!   of its normal: a one-sided snell light keeps its normal `a × b`; a two-sided one faces
//!   the scene's origin, where the exported scenes put what it lights.
//! - Dielectrics: `dielectric` with `int_ior` = snell's ior and `ext_ior` exactly 1 (Mitsuba's
//!   default exterior is air, 1.000277); only the exact Fresnel equations (Mitsuba has no
//!   Schlick). Either split of snell is an unbiased estimate of what Mitsuba's sampled lobe
//!   estimates. Beer attenuation `a` per unit distance is an absorbing interior medium
//!   (`homogeneous`, σt = −ln a, albedo 0) under the `volpath` integrator.
//! - Diffuse: snell's `diffuse` (albedo/π) is lit directly only, from the side the ray
//!   arrives; Mitsuba's is one-sided: `twosided` + `diffuse`. Mitsuba's `path` at `max_depth`
//!   2 is direct lighting of the camera ray's hit only, which is snell's diffuse at any
//!   `max_depth` when the camera ray's hit is the only lit point: a scene with a lit diffuse
//!   material is translated at snell `max_depth` 1 only (where the +1 rule gives 2).
//! - Parallelogram objects: a `rectangle` on the same corner and edges (any angle between
//!   them: the `to_world` columns are the half edges).
//! - Planes are infinite in snell: a `rectangle` 2·10⁴ wide centred on the plane's point
//!   (the exported scenes have nothing beyond that). Boxes are `cube`s scaled and translated.

mod sensor;

use serde_json::Value;
use std::fmt::Write as _;

/// A deliberate mistranslation, to show the suite's power against a wrong renderer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mistranslation {
    /// A Gaussian pixel filter (Mitsuba's default, σ = 0.5 px) instead of the box.
    Gaussian,
    /// Every light (and the background) 1 % dimmer.
    Dimmer,
    /// Every dielectric's index of refraction 2 % too high.
    Ior,
    /// Every area light facing the other way.
    Flipped,
    /// A disk lens's diameter (snell's `size`) given as Mitsuba's `aperture_radius`.
    Diameter,
}

/// Every mistranslation, in the order the docs list them.
pub(crate) const MISTRANSLATIONS: [Mistranslation; 5] = [
    Mistranslation::Gaussian,
    Mistranslation::Dimmer,
    Mistranslation::Ior,
    Mistranslation::Flipped,
    Mistranslation::Diameter,
];

impl Mistranslation {
    pub fn parse(s: &str) -> Option<Mistranslation> {
        MISTRANSLATIONS.into_iter().find(|m| m.name() == s)
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Mistranslation::Gaussian => "gaussian",
            Mistranslation::Dimmer => "dimmer",
            Mistranslation::Ior => "ior",
            Mistranslation::Flipped => "flipped",
            Mistranslation::Diameter => "diameter",
        }
    }
}

/// How to translate.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Options {
    /// A deliberate mistranslation (power checks only).
    pub(crate) wrong: Option<Mistranslation>,
    /// The case guarantees every ray meets its dielectrics at normal incidence, where
    /// Schlick's approximation is exact (`R0 = ((n − 1)/(n + 1))²`): Schlick materials are
    /// then translated as exact Fresnel.
    pub(crate) normal_incidence: bool,
}

/// Half the side of the rectangle standing for an infinite plane.
pub(crate) const PLANE_HALF_SIDE: f64 = 1e4;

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

fn rgb(name: &str, v: [f64; 3]) -> String {
    format!(
        r#"<rgb name="{name}" value="{}, {}, {}"/>"#,
        v[0], v[1], v[2]
    )
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a · s`, with −0 written as 0 (`+ 0.0`).
fn scaled(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| c * s + 0.0)
}

fn unit(a: [f64; 3], what: &str) -> Result<[f64; 3], String> {
    let l = dot(a, a).sqrt();
    if l > 0.0 && l.is_finite() {
        Ok(scaled(a, 1.0 / l))
    } else {
        Err(format!("{what}: zero vector"))
    }
}

/// `to_world` from local axes (the columns `x`, `y`, `z`) and an origin.
fn matrix(x: [f64; 3], y: [f64; 3], z: [f64; 3], o: [f64; 3]) -> String {
    let mut m = String::new();
    for r in 0..3 {
        let _ = write!(m, "{} {} {} {} ", x[r], y[r], z[r], o[r]);
    }
    format!(r#"<transform name="to_world"><matrix value="{m}0 0 0 1"/></transform>"#)
}

/// Mitsuba's `rectangle` spans [−1, 1]² in local x, y with normal +z: the parallelogram
/// `corner + ξ1 a + ξ2 b` with the normal `n` (unit, perpendicular to both, `(a × b)·n > 0`
/// or `< 0`; Mitsuba's normal is the local +z mapped by the inverse transpose, which is `n`
/// when `(x × y)·z > 0`, so the edges are swapped for the opposite orientation).
fn rectangle(corner: [f64; 3], a: [f64; 3], b: [f64; 3], n: [f64; 3]) -> String {
    let centre = [0, 1, 2].map(|k| corner[k] + (a[k] + b[k]) / 2.0);
    let (x, y) = if dot(cross(a, b), n) > 0.0 {
        (a, b)
    } else {
        (b, a)
    };
    matrix(scaled(x, 0.5), scaled(y, 0.5), n, centre)
}

/// The translation state of one scene: media collected from the materials.
struct Ctx<'a> {
    desc: &'a Value,
    wrong: Option<Mistranslation>,
    normal_incidence: bool,
    /// `(id, xml)` of each medium declared at the top level.
    media: Vec<(String, String)>,
}

impl Ctx<'_> {
    fn dim(&self) -> f64 {
        if self.wrong == Some(Mistranslation::Dimmer) {
            0.99
        } else {
            1.0
        }
    }

    /// The BSDF (and interior medium reference) of material `name`.
    fn material(&mut self, material: &Value) -> Result<String, String> {
        let name = material.as_str().ok_or("object material: not a name")?;
        let m = &self.desc["materials"][name];
        match m["type"].as_str() {
            Some("mirror")
                if vec3(&m["reflectance"], "reflectance").is_ok_and(|r| r == [0.0; 3]) =>
            {
                Ok(
                    r#"<bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>"#
                        .into(),
                )
            }
            Some("diffuse") => {
                // snell's diffuse is lit from whichever side the ray arrives (the normal faces
                // the ray); Mitsuba's `diffuse` is one-sided, so it is wrapped in `twosided`.
                let a = vec3(&m["albedo"], "albedo")?;
                Ok(format!(
                    r#"<bsdf type="twosided"><bsdf type="diffuse">{}</bsdf></bsdf>"#,
                    rgb("reflectance", a)
                ))
            }
            Some("dielectric") => {
                if m["fresnel"] != "exact" && !self.normal_incidence {
                    return Err(format!(
                        "material {name}: Schlick's approximation (Mitsuba 3's dielectric is \
                         exact Fresnel)"
                    ));
                }
                let mut ior = num(&m["ior"], "ior")?;
                if self.wrong == Some(Mistranslation::Ior) {
                    ior *= 1.02;
                }
                let mut x = format!(
                    r#"<bsdf type="dielectric"><float name="int_ior" value="{ior}"/><float name="ext_ior" value="1"/></bsdf>"#
                );
                if let Some(a) = m.get("attenuation") {
                    let a = vec3(a, "attenuation")?;
                    if a != [1.0; 3] {
                        let id = format!("medium_{}", self.media.len());
                        self.media.push((
                            id.clone(),
                            format!(
                                r#"<medium type="homogeneous" id="{id}">{}{}</medium>"#,
                                rgb("sigma_t", a.map(|c| 0.0 - c.ln())),
                                rgb("albedo", [0.0; 3])
                            ),
                        ));
                        let _ = write!(x, r#"<ref name="interior" id="{id}"/>"#);
                    }
                }
                Ok(x)
            }
            _ => Err(format!(
                "material {name}: only diffuse, dielectrics (exact Fresnel) and mirrors of \
                 reflectance 0 are translated"
            )),
        }
    }

    fn light(&self, l: &Value) -> Result<String, String> {
        if l["type"] != "parallelogram" {
            return Err(format!("light type {}: not translated", l["type"]));
        }
        if l.get("shadow").is_some_and(|s| s != "distribution") {
            return Err("light shadow grid: Mitsuba samples area lights only".into());
        }
        let c = vec3(&l["corner"], "corner")?;
        let a = vec3(&l["edge_a"], "edge_a")?;
        let b = vec3(&l["edge_b"], "edge_b")?;
        let mut n = unit(cross(a, b), "light normal")?;
        let centre = [0, 1, 2].map(|k| c[k] + (a[k] + b[k]) / 2.0);
        if l["two_sided"] == true && dot(n, centre) > 0.0 {
            // Face the origin (where the exported scenes put what the light lights).
            n = scaled(n, -1.0);
        }
        if self.wrong == Some(Mistranslation::Flipped) {
            n = scaled(n, -1.0);
        }
        let lr = scaled(vec3(&l["radiance"], "radiance")?, self.dim());
        Ok(format!(
            r#"<shape type="rectangle">{}<bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf><emitter type="area">{}</emitter></shape>"#,
            rectangle(c, a, b, n),
            rgb("radiance", lr)
        ))
    }

    fn object(&mut self, o: &Value) -> Result<String, String> {
        match o["type"].as_str() {
            Some("sphere") => Ok(format!(
                r#"<shape type="sphere">{}<float name="radius" value="{}"/>{}</shape>"#,
                xyz(r#"point name="center""#, vec3(&o["center"], "center")?),
                num(&o["radius"], "radius")?,
                self.material(&o["material"])?
            )),
            Some("plane") => {
                let p = vec3(&o["point"], "point")?;
                let n = unit(vec3(&o["normal"], "normal")?, "plane normal")?;
                // Any unit t ⟂ n, and b = n × t, so that t × b = n.
                let helper = if n[0].abs() < 0.9 {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                };
                let t = unit(cross(helper, n), "plane tangent")?;
                let b = cross(n, t);
                let (t, b) = (scaled(t, PLANE_HALF_SIDE), scaled(b, PLANE_HALF_SIDE));
                Ok(format!(
                    r#"<shape type="rectangle">{}{}</shape>"#,
                    matrix(t, b, n, p),
                    self.material(&o["material"])?
                ))
            }
            Some("parallelogram") => {
                let c = vec3(&o["corner"], "corner")?;
                let a = vec3(&o["edge_a"], "edge_a")?;
                let b = vec3(&o["edge_b"], "edge_b")?;
                let n = unit(cross(a, b), "parallelogram normal")?;
                Ok(format!(
                    r#"<shape type="rectangle">{}{}</shape>"#,
                    rectangle(c, a, b, n),
                    self.material(&o["material"])?
                ))
            }
            Some("box") => {
                let lo = vec3(&o["min"], "min")?;
                let hi = vec3(&o["max"], "max")?;
                let h = scaled(sub(hi, lo), 0.5);
                let c = [0, 1, 2].map(|k| (hi[k] + lo[k]) / 2.0);
                Ok(format!(
                    r#"<shape type="cube">{}{}</shape>"#,
                    matrix([h[0], 0.0, 0.0], [0.0, h[1], 0.0], [0.0, 0.0, h[2]], c),
                    self.material(&o["material"])?
                ))
            }
            Some("instance") => {
                let of = o["of"].as_str().ok_or("instance: no shape name")?;
                Ok(format!(
                    r#"<shape type="instance"><ref id="{of}"/><transform name="to_world">{}</transform></shape>"#,
                    steps(&o["transform"])?
                ))
            }
            other => Err(format!("object type {other:?}: not translated")),
        }
    }
}

/// The Mitsuba 3 XML of one exported snell scene.
pub(crate) fn to_mitsuba(desc: &Value, opts: &Options) -> Result<String, String> {
    let wrong = opts.wrong;
    let r = &desc["render"];
    let cam = &desc["camera"];
    let seed = r["seed"].as_u64().ok_or("render seed: not an integer")?;
    let depth = num(&r["max_depth"], "max_depth")?;
    if cam.get("shutter").is_some() {
        return Err("camera shutter: Mitsuba 3 has no motion blur of shapes".into());
    }
    let lit_diffuse = desc["materials"]
        .as_object()
        .into_iter()
        .flatten()
        .any(|(_, m)| {
            m["type"] == "diffuse" && vec3(&m["albedo"], "albedo").is_ok_and(|a| a != [0.0; 3])
        });
    // Any material that spawns rays (other than a black mirror) could reach a diffuse point
    // at level ≥ 1, which snell lights and Mitsuba's `path` at max_depth 2 does not.
    let spawning = desc["materials"]
        .as_object()
        .into_iter()
        .flatten()
        .any(|(_, m)| {
            m["type"] != "diffuse"
                && !(m["type"] == "mirror"
                    && vec3(&m["reflectance"], "reflectance").is_ok_and(|r| r == [0.0; 3]))
        });
    if lit_diffuse && (depth != 1.0 || spawning) {
        return Err(format!(
            "a diffuse material at max_depth {depth}{}: snell lights a diffuse point directly \
             at every level and never reflects light between diffuse surfaces; Mitsuba's `path` \
             agrees only when the camera ray's hit is the only lit point, at max_depth 2 \
             (snell's 1, with no reflecting or refracting material)",
            if spawning {
                " with a reflecting material"
            } else {
                ""
            }
        ));
    }
    let sampler = match r["sampler"].as_str() {
        Some("jittered") => "stratified",
        Some("random") => "independent",
        other => return Err(format!("sampler {other:?}: not translated")),
    };
    let filter = match wrong {
        Some(Mistranslation::Gaussian) => r#"<rfilter type="gaussian"/>"#,
        _ => r#"<rfilter type="box"/>"#,
    };
    let mut cx = Ctx {
        desc,
        wrong,
        normal_incidence: opts.normal_incidence,
        media: Vec::new(),
    };
    let mut body = String::new();
    if let Some(bg) = desc.get("background") {
        let b = vec3(bg, "background")?;
        if b != [0.0; 3] {
            let _ = writeln!(
                body,
                r#"  <emitter type="constant">{}</emitter>"#,
                rgb("radiance", scaled(b, cx.dim()))
            );
        }
    }
    for l in desc
        .get("lights")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        let _ = writeln!(body, "  {}", cx.light(l)?);
    }
    let shapes = desc.get("shapes").and_then(Value::as_object);
    for (name, sh) in shapes.into_iter().flatten() {
        if sh["type"] != "sphere" {
            return Err(format!(
                "shape {name}: only spheres are translated in shapes"
            ));
        }
        let _ = writeln!(
            body,
            r#"  <shape type="shapegroup" id="{name}">{}</shape>"#,
            cx.object(sh)?
        );
    }
    for o in desc["objects"].as_array().ok_or("objects: not a list")? {
        let _ = writeln!(body, "  {}", cx.object(o)?);
    }
    // Media need the volumetric path tracer; both count depth the same way.
    let integrator = if cx.media.is_empty() {
        "path"
    } else {
        "volpath"
    };
    let mut x = String::new();
    let _ = writeln!(x, r#"<scene version="3.0.0">"#);
    let _ = writeln!(
        x,
        r#"  <integrator type="{integrator}"><integer name="max_depth" value="{}"/><integer name="rr_depth" value="{}"/></integrator>"#,
        depth + 1.0,
        depth + 2.0
    );
    let _ = writeln!(
        x,
        "{}",
        sensor::sensor(desc, sampler, mitsuba_seed(seed), filter, wrong)?
    );
    for (_, m) in &cx.media {
        let _ = writeln!(x, "  {m}");
    }
    x.push_str(&body);
    x.push_str("</scene>\n");
    Ok(x)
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
        assert!(
            x.contains(r#"<float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>"#)
        );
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
}
