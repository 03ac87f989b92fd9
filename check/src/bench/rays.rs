//! `snell bench rays`: single-thread nearest-hit and any-hit throughput of the BVH on each mesh
//! ([`super::meshes`]), for coherent (camera) and incoherent (random) rays, best and worst of a
//! few runs, as a table and optionally JSON: the snell side of `tools/embree_crosscheck.py
//! --full`'s timing, without Python.

use super::meshes::{MeshSource, Spec};
use crate::Error as CliError;
use crate::json::write_json;
use glam::Vec3A;
use serde::{Deserialize, Serialize};
use snell_core::accel::Accel;
use snell_core::accel::PACKET_RAYS;
use snell_core::batch::{
    Order, Query, nearest_packet, occluded_packet, run_packets_ordered, run_queries_ordered,
};
use snell_core::math::{Interval, Ray};
use snell_core::output::refuse_overwrite;
use snell_core::sampling::SampleRng;
use std::path::PathBuf;
use std::time::Instant;

/// Most rays of each kind: 2^22, as `snell intersect` takes. Rays of both kinds take 48 bytes
/// each, and one kind at a time its queries and their coherent-order copy 64 more: 0.6 GB.
pub(crate) const MAX_RAYS: u32 = 1 << 22;

/// What `snell bench rays` times and how.
#[derive(Debug, Clone)]
pub struct RaysOptions {
    /// The meshes.
    pub meshes: MeshSource,
    /// Rays per kind (coherent rays come as a square grid of about this many).
    pub rays: u32,
    /// Runs of each query; the best and the worst are reported.
    pub repeat: u32,
    /// Also write the table as JSON here.
    pub json: Option<PathBuf>,
    /// No progress lines on stderr.
    pub quiet: bool,
}

/// One mesh, ray kind and query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RaysRow {
    pub(crate) mesh: String,
    pub(crate) triangles: usize,
    /// `coherent` or `incoherent`.
    pub(crate) rays: String,
    /// `nearest` or `any-hit`.
    pub(crate) query: String,
    /// `input` (one ray after another, as generated) or `coherent` (sorted by
    /// `snell_core::batch::coherent_order` first, the sort timed with the queries).
    pub(crate) order: String,
    /// Rays traced together: 1 (one after another) or `PACKET_RAYS` (`snell intersect --packets`).
    pub(crate) packet: usize,
    pub(crate) count: usize,
    /// Millions of rays per second of the fastest and the slowest run.
    pub(crate) best_mrays: f64,
    pub(crate) worst_mrays: f64,
    /// The fraction of the rays that hit (nearest) or are blocked (any-hit).
    pub(crate) hit_fraction: f64,
    pub(crate) repeat: u32,
}

/// What one mesh cost to set up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshInfo {
    pub(crate) name: String,
    pub(crate) triangles: usize,
    /// Seconds to build (or read) the mesh, and to build its BVH.
    pub(crate) mesh_s: f64,
    pub(crate) build_s: f64,
}

/// The JSON report.
#[derive(Debug, Serialize)]
struct Report<'a> {
    tool: &'static str,
    threads: usize,
    rays_per_kind: u32,
    repeat: u32,
    meshes: &'a [MeshInfo],
    rows: &'a [RaysRow],
}

/// The queries timed, by their names in the table.
const QUERIES: [&str; 2] = ["nearest", "any-hit"];

/// Rays of two kinds aimed at a mesh's bounds.
pub fn bench_rays(bounds_min: Vec3A, bounds_max: Vec3A, n: u32) -> (Vec<Ray>, Vec<Ray>) {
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

pub fn run(a: RaysOptions) -> Result<Vec<RaysRow>, CliError> {
    if a.repeat == 0 || a.rays == 0 || a.rays > MAX_RAYS {
        return Err(CliError::Input(format!(
            "--rays {} --repeat {}: both must be at least 1, and --rays at most {MAX_RAYS}",
            a.rays, a.repeat
        )));
    }
    let specs = Spec::all(&a.meshes);
    if let Some(json) = &a.json {
        let inputs: Vec<(&str, &std::path::Path)> = specs
            .iter()
            .filter_map(|s| match s {
                Spec::Obj(p, place) => Some((*place, p.as_path())),
                _ => None,
            })
            .collect();
        refuse_overwrite(&inputs, &[("--json", json)]).map_err(CliError::Input)?;
    }
    let say = |m: String| {
        if !a.quiet {
            eprintln!("bench rays: {m}");
        }
    };
    let (mut infos, mut rows) = (Vec::new(), Vec::new());
    for (k, spec) in specs.iter().enumerate() {
        let name = spec.name();
        say(format!("building {name}"));
        let t0 = Instant::now();
        let data = spec.build()?;
        let mesh_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let accel = snell_core::batch::mesh_accel(&data);
        let info = MeshInfo {
            name,
            triangles: data.indices.len(),
            mesh_s,
            build_s: t1.elapsed().as_secs_f64(),
        };
        drop(data);
        say(format!(
            "{}: {} triangles in {:.3} s, BVH build {:.3} s",
            info.name, info.triangles, info.mesh_s, info.build_s
        ));
        let mesh_rows = time_mesh(&accel, &info, a.rays, a.repeat, &say);
        if k > 0 {
            println!();
        }
        print!("{}", table(&info, &mesh_rows));
        rows.extend(mesh_rows);
        infos.push(info);
    }
    if let Some(path) = &a.json {
        write_json(path, &report(&infos, &rows, a.rays, a.repeat))?;
        println!("wrote {}", path.display());
    }
    Ok(rows)
}

/// The report of the runs, as written to `--json`.
fn report<'a>(meshes: &'a [MeshInfo], rows: &'a [RaysRow], rays: u32, repeat: u32) -> Report<'a> {
    Report {
        tool: "snell bench rays",
        threads: 1,
        rays_per_kind: rays,
        repeat,
        meshes,
        rows,
    }
}

/// Time both queries on both kinds of rays aimed at `accel`'s bounds, `repeat` runs each.
fn time_mesh(
    accel: &Accel,
    info: &MeshInfo,
    n: u32,
    repeat: u32,
    say: &dyn Fn(String),
) -> Vec<RaysRow> {
    let b = accel.bounds();
    let (coherent, incoherent) = bench_rays(b.min, b.max, n);
    let mut rows = Vec::new();
    for (kind, rays) in [("coherent", &coherent), ("incoherent", &incoherent)] {
        let queries: Vec<Query> = rays
            .iter()
            .map(|&ray| Query {
                ray,
                range: Interval::forward(),
            })
            .collect();
        for query in QUERIES {
            for (order, how, packet) in ORDERS {
                say(format!(
                    "{}: {kind} {query}, {order} order, packets of {packet} x {repeat}",
                    info.name
                ));
                let (mut best, mut worst, mut hits) = (f64::INFINITY, 0.0f64, 0);
                for _ in 0..repeat {
                    let t = Instant::now();
                    hits = trace(accel, &queries, query == "nearest", how, packet);
                    let secs = t.elapsed().as_secs_f64();
                    best = best.min(secs);
                    worst = worst.max(secs);
                }
                let count = rays.len();
                rows.push(RaysRow {
                    mesh: info.name.clone(),
                    triangles: info.triangles,
                    rays: kind.into(),
                    query: query.into(),
                    order: order.into(),
                    packet,
                    count,
                    best_mrays: count as f64 / best / 1e6,
                    worst_mrays: count as f64 / worst / 1e6,
                    hit_fraction: hits as f64 / count as f64,
                    repeat,
                });
            }
        }
    }
    rows
}

/// The orders a batch is traced in, by their names in the table (`snell intersect --order`),
/// each one ray at a time and in packets (`--packets`).
const ORDERS: [(&str, Order, usize); 4] = [
    ("input", Order::Input, 1),
    ("coherent", Order::Coherent, 1),
    ("input", Order::Input, PACKET_RAYS),
    ("coherent", Order::Coherent, PACKET_RAYS),
];

/// Trace `queries` on one thread into one byte a ray, as `snell intersect` does (in
/// `coherent` order: sorted, traced, each answer written to its input place; `packet` rays
/// at a time), and count the hits (`nearest`: nearest-hit queries; else any-hit).
fn trace(accel: &Accel, queries: &[Query], nearest: bool, order: Order, packet: usize) -> usize {
    // One thread starts no pool, so neither can fail.
    let out = if packet == 1 {
        let f = |q: &Query, o: &mut [u8]| {
            o[0] = if nearest {
                accel.intersect(&q.ray, q.range).is_some()
            } else {
                accel.occluded(&q.ray, q.range)
            } as u8;
        };
        run_queries_ordered(queries, order, accel, 1, 1, f)
    } else {
        let f = |qs: &[Query], o: &mut [u8]| {
            if nearest {
                let mut hits = [None; PACKET_RAYS];
                nearest_packet(accel, qs, &mut hits[..qs.len()]);
                for (o, h) in o.iter_mut().zip(hits) {
                    *o = h.is_some() as u8;
                }
            } else {
                occluded_packet(accel, qs, o);
            }
        };
        run_packets_ordered(queries, order, accel, 1, 1, f)
    };
    out.expect("one-thread queries")
        .iter()
        .map(|&h| usize::from(h))
        .sum()
}

/// One mesh's rows as a text table under a line naming the mesh.
pub(crate) fn table(info: &MeshInfo, rows: &[RaysRow]) -> String {
    let repeat = rows.first().map_or(0, |r| r.repeat);
    let mut out = format!(
        "mesh {} ({} triangles), BVH build {:.3} s, single thread, best [worst] of {repeat}\n",
        info.name, info.triangles, info.build_s
    );
    out.push_str(&format!(
        "{:<12} {:<10} {:<10} {:>6} {:>10} {:>10} {:>10} {:>8}\n",
        "rays", "query", "order", "packet", "count", "Mrays/s", "[worst]", "hit %"
    ));
    for r in rows {
        out.push_str(&format!(
            "{:<12} {:<10} {:<10} {:>6} {:>10} {:>10.2} {:>10} {:>7.1}%\n",
            r.rays,
            r.query,
            r.order,
            r.packet,
            r.count,
            r.best_mrays,
            format!("[{:.2}]", r.worst_mrays),
            100.0 * r.hit_fraction
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info() -> MeshInfo {
        MeshInfo {
            name: "icosphere L8".into(),
            triangles: 1_310_720,
            mesh_s: 0.5,
            build_s: 1.25,
        }
    }

    fn row(query: &str) -> RaysRow {
        RaysRow {
            mesh: "icosphere L8".into(),
            triangles: 1_310_720,
            rays: "incoherent".into(),
            query: query.into(),
            order: "coherent".into(),
            packet: 8,
            count: 1 << 20,
            best_mrays: 1.0 / 3.0,
            worst_mrays: 0.1 + 0.2,
            hit_fraction: 0.123_456_789,
            repeat: 3,
        }
    }

    #[test]
    fn json_rows_and_meshes_round_trip() {
        let (meshes, rows) = ([info()], [row("nearest"), row("any-hit")]);
        let text = serde_json::to_string_pretty(&report(&meshes, &rows, 1 << 20, 3)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["tool"], "snell bench rays");
        assert_eq!(
            (v["threads"].as_u64(), v["repeat"].as_u64()),
            (Some(1), Some(3))
        );
        let back: Vec<RaysRow> = serde_json::from_value(v["rows"].clone()).unwrap();
        assert_eq!(back, rows);
        let back: Vec<MeshInfo> = serde_json::from_value(v["meshes"].clone()).unwrap();
        assert_eq!(back, meshes);
    }

    #[test]
    fn table_has_a_header_and_a_line_per_row_with_best_and_worst() {
        let t = table(&info(), &[row("nearest"), row("any-hit")]);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 4, "{t}");
        assert!(lines[0].contains("icosphere L8 (1310720 triangles)") && lines[0].contains("of 3"));
        assert!(
            lines[3].contains("any-hit") && lines[3].contains("0.33 "),
            "{}",
            lines[3]
        );
        assert!(
            lines[3].contains("[0.30]") && lines[3].ends_with("12.3%"),
            "{}",
            lines[3]
        );
    }

    #[test]
    fn bad_counts_and_an_input_as_output_are_refused_before_any_work() {
        let opts = |rays, repeat, json: Option<&str>| RaysOptions {
            meshes: MeshSource::Obj("no/such/mesh.obj".into()),
            rays,
            repeat,
            json: json.map(PathBuf::from),
            quiet: true,
        };
        for (rays, repeat) in [(0, 1), (1, 0), (MAX_RAYS + 1, 1)] {
            let e = run(opts(rays, repeat, None)).unwrap_err();
            assert!(matches!(e, CliError::Input(_)) && e.to_string().contains("--rays"));
        }
        let e = run(opts(8, 1, Some("no/such/mesh.obj"))).unwrap_err();
        assert!(
            e.to_string().contains("refusing to overwrite an input"),
            "{e}"
        );
        let e = run(opts(8, 1, None)).unwrap_err();
        assert!(e.to_string().contains("no/such/mesh.obj"), "{e}");
    }
}
