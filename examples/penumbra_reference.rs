//! The exact image of a soft-shadow scene, from the penumbra oracle (`snell_oracle::penumbra`),
//! for peer races and benchmarks that need ground truth rather than a high-spp render:
//!
//! ```sh
//! cargo run --release --example penumbra_reference -- SCENE.json OUT.exr [SUBPIXELS]
//! ```
//!
//! The scene must be one the oracle solves exactly: an **orthographic** camera that sees only
//! a diffuse receiver `plane`, one `parallelogram` light, and parallelogram occluders (objects
//! of type `parallelogram`) in planes parallel to the light; the light must not be visible.
//! Each pixel is docs/conventions.md's box filter over the pixel's area, `albedo/π · E_visible(x)`,
//! integrated by the midpoint rule on `SUBPIXELS × SUBPIXELS` points (default 16); the
//! integrand is continuous (only its derivative jumps at the umbra and penumbra edges), so the
//! rule's error falls as `SUBPIXELS⁻²` — the program prints the change from half as many
//! subpixels so the caller can see it is negligible.
//!
//! Only the scene *description* is read here (with `serde_json`, not snell's loader), and the
//! camera is docs/conventions.md's raster convention in f64: no code that renders is involved.

use serde_json::Value;
use snell_oracle::penumbra::{ParallelogramLight, diffuse_radiance};
use snell_oracle::quadrature::V3;
use std::process::ExitCode;

fn v3(v: &Value, what: &str) -> Result<V3, String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or(format!("{what}: expected [x, y, z]"))?;
    let f = |i: usize| a[i].as_f64().ok_or(format!("{what}[{i}]: not a number"));
    Ok(V3::new(f(0)?, f(1)?, f(2)?))
}

fn num(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64().ok_or(format!("{what}: expected a number"))
}

/// Receiver plane, light, occluders and camera, from the scene description.
struct Setup {
    width: usize,
    height: usize,
    eye: V3,
    forward: V3,
    right: V3,
    up: V3,
    half_height: f64,
    plane_point: V3,
    plane_normal: V3,
    albedo: [f64; 3],
    light: ParallelogramLight,
    light_rgb: [f64; 3],
    occluders: Vec<Vec<V3>>,
}

fn setup(scene: &Value) -> Result<Setup, String> {
    let r = &scene["render"];
    let width = num(&r["width"], "render.width")? as usize;
    let height = num(&r["height"], "render.height")? as usize;
    let cam = &scene["camera"];
    if cam["projection"].as_str() != Some("orthographic") {
        return Err("camera.projection: this oracle needs an orthographic camera".into());
    }
    let eye = v3(&cam["eye"], "camera.eye")?;
    let forward = (v3(&cam["look_at"], "camera.look_at")? - eye)
        .normalized()
        .ok_or("camera: eye = look_at")?;
    let right = forward
        .cross(v3(&cam["up"], "camera.up")?)
        .normalized()
        .ok_or("camera.up: parallel to forward")?;
    let up = right.cross(forward);
    let half_height = num(&cam["height"], "camera.height")? / 2.0;
    let lights = scene["lights"]
        .as_array()
        .ok_or("lights: expected a list")?;
    let [l] = lights.as_slice() else {
        return Err("lights: expected exactly one parallelogram light".into());
    };
    if l["type"].as_str() != Some("parallelogram") {
        return Err("lights[0]: expected a parallelogram light".into());
    }
    let rgb = v3(&l["radiance"], "lights[0].radiance")?.to_array();
    let light = ParallelogramLight {
        corner: v3(&l["corner"], "lights[0].corner")?,
        edge_a: v3(&l["edge_a"], "lights[0].edge_a")?,
        edge_b: v3(&l["edge_b"], "lights[0].edge_b")?,
        radiance: 1.0,
        two_sided: l["two_sided"].as_bool().unwrap_or(false),
    };
    let mut plane = None;
    let mut occluders = Vec::new();
    for (i, o) in scene["objects"]
        .as_array()
        .ok_or("objects: expected a list")?
        .iter()
        .enumerate()
    {
        match o["type"].as_str() {
            Some("plane") if plane.is_none() => {
                let n = v3(&o["normal"], "plane.normal")?
                    .normalized()
                    .ok_or("plane.normal: zero")?;
                let m = o["material"].as_str().ok_or("plane.material")?;
                let mat = &scene["materials"][m];
                if mat["type"].as_str() != Some("diffuse") {
                    return Err(format!("materials.{m}: the receiver must be diffuse"));
                }
                let albedo = v3(&mat["albedo"], "albedo")?.to_array();
                plane = Some((v3(&o["point"], "plane.point")?, n, albedo));
            }
            Some("parallelogram") => {
                let c = v3(&o["corner"], "corner")?;
                let a = v3(&o["edge_a"], "edge_a")?;
                let b = v3(&o["edge_b"], "edge_b")?;
                occluders.push(vec![c, c + a, c + a + b, c + b]);
            }
            _ => return Err(format!("objects[{i}]: not a receiver plane or an occluder")),
        }
    }
    let (plane_point, plane_normal, albedo) = plane.ok_or("objects: no receiver plane")?;
    Ok(Setup {
        width,
        height,
        eye,
        forward,
        right,
        up,
        half_height,
        plane_point,
        plane_normal,
        albedo,
        light,
        light_rgb: rgb,
        occluders,
    })
}

impl Setup {
    /// Radiance (for unit light radiance and unit albedo) of the receiver point seen at raster
    /// point (x, y): `E_visible / π`.
    fn radiance(&self, x: f64, y: f64) -> Result<f64, String> {
        let (w, h) = (self.width as f64, self.height as f64);
        let u = (2.0 * x / w - 1.0) * (w / h) * self.half_height;
        let v = (1.0 - 2.0 * y / h) * self.half_height;
        let o = self.eye + self.right * u + self.up * v;
        let denom = self.forward.dot(self.plane_normal);
        let t = (self.plane_point - o).dot(self.plane_normal) / denom;
        if t.is_nan() || t <= 0.0 || denom >= 0.0 {
            return Err(format!(
                "pixel ({x:.1}, {y:.1}) does not see the receiver's front"
            ));
        }
        let p = o + self.forward * t;
        // Irradiance is additive over disjoint parts of the light; occluders whose shadows on
        // the light overlap would be subtracted twice, so only one occluder is supported.
        let e = match self.occluders.as_slice() {
            [] => self.light.irradiance(p, self.plane_normal),
            [occ] => self
                .light
                .irradiance_occluded(p, self.plane_normal, occ)
                .ok_or("occluder not parallel to the light")?,
            _ => return Err("at most one occluder is supported".into()),
        };
        Ok(diffuse_radiance(1.0, e))
    }

    /// The box-filtered image (grey, per unit albedo and light radiance), midpoint rule.
    fn image(&self, sub: usize) -> Result<Vec<f64>, String> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for j in 0..self.height {
            for i in 0..self.width {
                let mut s = 0.0;
                for b in 0..sub {
                    for a in 0..sub {
                        let x = i as f64 + (a as f64 + 0.5) / sub as f64;
                        let y = j as f64 + (b as f64 + 0.5) / sub as f64;
                        s += self.radiance(x, y)?;
                    }
                }
                out.push(s / (sub * sub) as f64);
            }
        }
        Ok(out)
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (scene, out, sub) = match args.as_slice() {
        [s, o] => (s, o, 16),
        [s, o, n] => (s, o, n.parse().map_err(|_| format!("SUBPIXELS: {n}"))?),
        _ => return Err("usage: penumbra_reference SCENE.json OUT.exr [SUBPIXELS]".into()),
    };
    let text = std::fs::read_to_string(scene).map_err(|e| format!("{scene}: {e}"))?;
    let desc: Value = serde_json::from_str(&text).map_err(|e| format!("{scene}: {e}"))?;
    let s = setup(&desc).map_err(|e| format!("{scene}: {e}"))?;
    let fine = s.image(sub)?;
    let coarse = s.image((sub / 2).max(1))?;
    let scale: Vec<f64> = (0..3).map(|c| s.albedo[c] * s.light_rgb[c]).collect();
    let change = fine
        .iter()
        .zip(&coarse)
        .map(|(f, c)| (f - c).abs())
        .fold(0.0, f64::max)
        * scale.iter().cloned().fold(0.0, f64::max);
    let mut channels = Vec::new();
    for (c, name) in ["R", "G", "B"].iter().enumerate() {
        let v = fine.iter().map(|&x| (x * scale[c]) as f32).collect();
        channels.push((name.to_string(), v));
    }
    let img = snell_core::output::ExrImage {
        width: s.width,
        height: s.height,
        channels,
        variance_dof: None,
    };
    snell_core::output::write_exr(std::path::Path::new(out), &img).map_err(|e| e.to_string())?;
    println!(
        "wrote {out} ({}x{}, {sub}x{sub} subpixels; max change from {h}x{h}: {change:.3e})",
        s.width,
        s.height,
        h = (sub / 2).max(1)
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("penumbra_reference: {e}");
            ExitCode::from(2)
        }
    }
}
