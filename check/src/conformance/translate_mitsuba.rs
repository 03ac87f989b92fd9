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
mod xml;

use serde_json::Value;
use std::fmt::Write as _;
use xml::{cross, dot, matrix, num, rectangle, rgb, scaled, sub, unit, vec3, xyz};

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
mod tests;
