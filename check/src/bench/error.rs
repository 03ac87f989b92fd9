//! `snell bench error`: run time against error. Each benchmark scene is rendered at increasing
//! spp by each sampler and each alternative strategy (grid vs distribution shadows,
//! deterministic vs stochastic dielectric split), and compared with a high-spp reference of the
//! unbiased estimator. Writes a CSV and a log–log SVG plot of RMSE against time.

use crate::Error as CliError;
use crate::plot::{Plot, Series, svg_row};
use crate::progress::progress_bar;
use snell_core::output::{Staged, WriteError};
use snell_core::render::{Film, render};
use snell_core::scene::build::MAX_PIXELS;
use snell_core::scene::format::{
    LightDesc, MaterialDesc, SamplerKind, SceneDesc, ShadowKind, SplitKind,
};
use snell_core::scene::{Scene, parse_and_validate};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `snell bench error` sweeps and where it writes.
#[derive(Debug, Clone)]
pub struct ErrorOptions {
    /// Directory for error.csv and error.svg.
    pub out: PathBuf,
    /// Image width (height follows the scene's aspect ratio).
    pub width: u32,
    /// Samples per pixel of the reference (16× the sweep's largest, so its noise, which is
    /// subtracted, stays well below the errors measured).
    pub ref_spp: u32,
    /// Largest spp of the sweep (1, 4, 16, … up to this).
    pub max_spp: u32,
    /// No progress bars.
    pub quiet: bool,
}

/// One strategy of one scene.
struct Variant {
    name: &'static str,
    sampler: SamplerKind,
    edit: fn(&mut SceneDesc),
}

fn none(_: &mut SceneDesc) {}

fn grid_shadows(d: &mut SceneDesc) {
    for l in &mut d.lights {
        if let LightDesc::Parallelogram { shadow, grid_n, .. } = l {
            *shadow = ShadowKind::Grid;
            *grid_n = Some(3);
        }
    }
}

fn stochastic_split(d: &mut SceneDesc) {
    for m in d.materials.values_mut() {
        if let MaterialDesc::Dielectric { split, .. } = m {
            *split = SplitKind::Stochastic;
        }
    }
}

const SAMPLERS: [(&str, SamplerKind); 2] = [
    ("random", SamplerKind::Random),
    ("jittered", SamplerKind::Jittered),
];

fn variants(scene: &str) -> Vec<Variant> {
    let mut v: Vec<Variant> = SAMPLERS
        .iter()
        .map(|&(name, sampler)| Variant {
            name,
            sampler,
            edit: none,
        })
        .collect();
    v.push(Variant {
        name: "regular",
        sampler: SamplerKind::Regular,
        edit: none,
    });
    match scene {
        "soft_shadow" => v.push(Variant {
            name: "grid 3x3 (jittered)",
            sampler: SamplerKind::Jittered,
            edit: grid_shadows,
        }),
        "glass" => v.push(Variant {
            name: "stochastic split (jittered)",
            sampler: SamplerKind::Jittered,
            edit: stochastic_split,
        }),
        _ => {}
    }
    v
}

/// The benchmark scenes: copies of fixtures/scenes/NAME.json built into the binary, so the
/// benchmark runs from any working directory (none of them names a mesh file).
const SCENES: [(&str, &str); 5] = [
    (
        "soft_shadow",
        include_str!("../../../fixtures/scenes/soft_shadow.json"),
    ),
    ("dof", include_str!("../../../fixtures/scenes/dof.json")),
    (
        "glossy",
        include_str!("../../../fixtures/scenes/glossy.json"),
    ),
    (
        "motion",
        include_str!("../../../fixtures/scenes/motion.json"),
    ),
    ("glass", include_str!("../../../fixtures/scenes/glass.json")),
];

/// Where `bench error` writes by default: under `target/` of the working directory, as cargo's
/// own outputs, never over the tracked figures in benchmarks/.
pub const DEFAULT_OUT: &str = "target/bench";

struct Row {
    scene: &'static str,
    variant: &'static str,
    spp: u32,
    seconds: f64,
    rmse: f64,
    rmse_raw: f64,
}

fn scene_at(
    desc: &SceneDesc,
    base: &Path,
    width: u32,
    spp: u32,
    sampler: SamplerKind,
    seed: u64,
) -> Result<Scene, CliError> {
    let mut d = desc.clone();
    let height = height_at(desc, width)?;
    d.render.width = width;
    d.render.height = height as u32;
    d.render.spp = spp;
    d.render.sampler = sampler;
    d.render.seed = seed;
    Ok(Scene::build(&d, base)?)
}

/// RMSE against the reference, with the reference's own noise (its variance of the mean)
/// subtracted from the mean squared error, and the raw value.
fn rmse(test: &Film, reference: &Film) -> (f64, f64) {
    let n = (test.mean.len() * 3) as f64;
    let mut se = 0.0;
    let mut var = 0.0;
    for (k, (t, r)) in test.mean.iter().zip(&reference.mean).enumerate() {
        se += (*t - *r).length_squared();
        let v = reference.var_of_mean[k];
        var += v.x + v.y + v.z;
    }
    (((se - var) / n).max(0.0).sqrt(), (se / n).sqrt())
}

/// The height of `desc` rendered `width` wide (its aspect ratio kept), within the pixel limit.
fn height_at(desc: &SceneDesc, width: u32) -> Result<f64, CliError> {
    let aspect = desc.render.height as f64 / desc.render.width as f64;
    let height = (width as f64 * aspect).round().max(1.0);
    if width as f64 * height > MAX_PIXELS as f64 {
        return Err(CliError::Input(format!(
            "--width {width}: {width} × {height} pixels exceeds the limit of {MAX_PIXELS} (2^26)"
        )));
    }
    Ok(height)
}

pub fn run(a: ErrorOptions) -> Result<(), CliError> {
    for (name, v) in [
        ("--width", a.width),
        ("--ref-spp", a.ref_spp),
        ("--max-spp", a.max_spp),
    ] {
        if v == 0 {
            return Err(CliError::Input(format!("{name} must be at least 1")));
        }
    }
    if !snell_core::sampling::is_square(a.ref_spp) {
        return Err(CliError::Input(format!(
            "--ref-spp {}: the reference's jittered sampler needs a square sample count",
            a.ref_spp
        )));
    }
    let mut spps = vec![];
    let mut s = 1;
    while s <= a.max_spp.max(1) {
        spps.push(s);
        s *= 4;
    }
    let mut rows = Vec::new();
    let total: u64 = SCENES
        .iter()
        .map(|(s, _)| (variants(s).len() * spps.len() + 1) as u64)
        .sum();
    // Every input is loaded and sized before any work (or progress) starts.
    let mut descs = Vec::new();
    for &(name, text) in &SCENES {
        let file = format!("fixtures/scenes/{name}.json (built in)");
        let desc = parse_and_validate(text).map_err(|e| e.in_file(&file))?;
        height_at(&desc, a.width)?;
        descs.push((name, desc));
    }
    let pb = progress_bar(total, a.quiet, "bench error");
    for (name, desc) in descs {
        let base = Path::new(".");
        let reference = render(
            &scene_at(
                &desc,
                base,
                a.width,
                a.ref_spp,
                SamplerKind::Jittered,
                0x5eed,
            )?,
            &|| {},
        );
        pb.inc(1);
        for v in variants(name) {
            let mut d = desc.clone();
            (v.edit)(&mut d);
            for &spp in &spps {
                let scene = scene_at(&d, base, a.width, spp, v.sampler, 1)?;
                let t = Instant::now();
                let film = render(&scene, &|| {});
                let seconds = t.elapsed().as_secs_f64();
                let (rmse, rmse_raw) = rmse(&film, &reference);
                rows.push(Row {
                    scene: name,
                    variant: v.name,
                    spp,
                    seconds,
                    rmse,
                    rmse_raw,
                });
                pb.inc(1);
            }
        }
    }
    pb.finish_and_clear();
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.out.display())))?;
    let mut csv = String::from("scene,variant,spp,seconds,rmse,rmse_raw\n");
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{:.6},{:.6e},{:.6e}",
            r.scene, r.variant, r.spp, r.seconds, r.rmse, r.rmse_raw
        );
    }
    let csv_path = a.out.join("error.csv");
    let svg_path = a.out.join("error.svg");
    let io = |e: WriteError| CliError::Input(e.to_string());
    let svg = plot(&rows);
    let mut staged = Staged::new();
    staged.stage_bytes(&csv_path, csv.as_bytes()).map_err(io)?;
    staged.stage_bytes(&svg_path, svg.as_bytes()).map_err(io)?;
    staged.commit().map_err(io)?;
    println!(
        "{:<12} {:<28} {:>6} {:>10} {:>12}",
        "scene", "variant", "spp", "seconds", "rmse"
    );
    for r in &rows {
        println!(
            "{:<12} {:<28} {:>6} {:>10.4} {:>12.4e}",
            r.scene, r.variant, r.spp, r.seconds, r.rmse
        );
    }
    println!("wrote {} and {}", csv_path.display(), svg_path.display());
    Ok(())
}

/// One log–log panel per scene: RMSE against seconds, one joined curve per variant.
fn plot(rows: &[Row]) -> String {
    let mut plots = Vec::new();
    for &(scene, _) in &SCENES {
        let pts: Vec<&Row> = rows
            .iter()
            .filter(|r| r.scene == scene && r.rmse > 0.0)
            .collect();
        if pts.is_empty() {
            continue;
        }
        let mut names: Vec<&str> = pts.iter().map(|r| r.variant).collect();
        names.dedup();
        let series = names
            .into_iter()
            .map(|name| Series {
                name: name.to_string(),
                points: pts
                    .iter()
                    .filter(|r| r.variant == name)
                    .map(|r| (r.seconds.max(1e-6), r.rmse))
                    .collect(),
                fit: None,
                joined: true,
            })
            .collect();
        plots.push(Plot {
            title: format!("{scene}: RMSE vs seconds"),
            x_label: "seconds".into(),
            y_label: "RMSE".into(),
            series,
        });
    }
    svg_row(&plots)
}
