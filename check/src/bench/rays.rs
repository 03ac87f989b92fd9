//! `snell bench rays`: single-thread nearest-hit and any-hit throughput of the BVH on a mesh,
//! for coherent (camera) and incoherent (random) rays.

use crate::Error as CliError;
use glam::Vec3A;
use snell_core::math::{Interval, Ray};
use snell_core::sampling::SampleRng;
use snell_core::scene::mesh;
use std::time::Instant;

/// Rays of two kinds aimed at a mesh's bounds.
pub(crate) fn bench_rays(bounds_min: Vec3A, bounds_max: Vec3A, n: u32) -> (Vec<Ray>, Vec<Ray>) {
    let center = 0.5 * (bounds_min + bounds_max);
    let radius = 0.5 * (bounds_max - bounds_min).length();
    let side = (n as f64).sqrt().ceil() as u32;
    let eye = center + Vec3A::new(0.3, 0.4, 1.0).normalize() * (3.0 * radius);
    let fwd = (center - eye).normalize();
    let right = fwd.cross(Vec3A::Y).normalize();
    let up = right.cross(fwd);
    let s = (radius / (3.0 * radius)) * 1.1;
    let mut coherent = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            let u = (2.0 * (i as f32 + 0.5) / side as f32 - 1.0) * s;
            let v = (1.0 - 2.0 * (j as f32 + 0.5) / side as f32) * s;
            coherent.push(Ray::new(eye, fwd + u * right + v * up));
        }
    }
    let mut rng = SampleRng::new(12345, 0, 0);
    let mut incoherent = Vec::with_capacity(n as usize);
    let ext = bounds_max - bounds_min;
    for _ in 0..n {
        let o = loop {
            let p = Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            if p.length_squared() <= 1.0 {
                break center + p * (2.0 * radius);
            }
        };
        let target = bounds_min + Vec3A::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * ext;
        incoherent.push(Ray::new(o, target - o));
    }
    (coherent, incoherent)
}

pub fn rays_bench(path: &std::path::Path, n: u32, repeat: u32) -> Result<(), CliError> {
    let data = mesh::load_obj(path, "--mesh")?;
    let t0 = Instant::now();
    let accel = snell_core::batch::mesh_accel(&data);
    let build = t0.elapsed().as_secs_f64();
    let b = accel.bounds();
    let (coherent, incoherent) = bench_rays(b.min, b.max, n);
    println!(
        "mesh {} ({} triangles), BVH build {:.3} s, single thread, best of {repeat}",
        path.display(),
        data.indices.len(),
        build
    );
    println!(
        "{:<12} {:<10} {:>10} {:>10} {:>8}",
        "rays", "query", "count", "Mrays/s", "hit %"
    );
    for (name, rays) in [("coherent", &coherent), ("incoherent", &incoherent)] {
        for query in ["nearest", "any-hit"] {
            let mut best = f64::INFINITY;
            let mut hits = 0usize;
            for _ in 0..repeat {
                let t = Instant::now();
                hits = if query == "nearest" {
                    rays.iter()
                        .filter(|r| accel.intersect(r, Interval::forward()).is_some())
                        .count()
                } else {
                    rays.iter()
                        .filter(|r| accel.occluded(r, Interval::forward()))
                        .count()
                };
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!(
                "{:<12} {:<10} {:>10} {:>10.2} {:>7.1}%",
                name,
                query,
                rays.len(),
                rays.len() as f64 / best / 1e6,
                100.0 * hits as f64 / rays.len() as f64
            );
        }
    }
    Ok(())
}
