//! `snell intersect`: hand-made rays against known hits, the miss encoding, any-hit output,
//! thread-count independence, and bad input (exit 2, nothing written).
//!
//! The .npy files are built and parsed here byte by byte, independently of snell's own reader.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

fn snell() -> Command {
    Command::new(env!("CARGO_BIN_EXE_snell"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-intersect-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A version 1.0 .npy file with the given header dict and raw data.
fn npy(dict: &str, data: &[u8]) -> Vec<u8> {
    let mut header = dict.to_string();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut f = b"\x93NUMPY\x01\x00".to_vec();
    f.extend_from_slice(&(header.len() as u16).to_le_bytes());
    f.extend_from_slice(header.as_bytes());
    f.extend_from_slice(data);
    f
}

fn rays_file(name: &str, rows: &[[f32; 8]]) -> PathBuf {
    let data: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let dict = format!(
        "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, 8), }}",
        rows.len()
    );
    let p = tmp(name);
    std::fs::write(&p, npy(&dict, &data)).unwrap();
    p
}

/// Header text and data of a .npy file.
fn parse(path: &Path) -> (String, Vec<u8>) {
    let f = std::fs::read(path).unwrap();
    assert_eq!(&f[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([f[8], f[9]]) as usize;
    assert!((10 + len).is_multiple_of(64), "data not 64-byte aligned");
    (
        String::from_utf8(f[10..10 + len].to_vec()).unwrap(),
        f[10 + len..].to_vec(),
    )
}

fn hits(path: &Path) -> Vec<[f32; 8]> {
    let (header, data) = parse(path);
    assert!(header.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': ("));
    let v: Vec<f32> = data
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert!(header.contains(&format!("({}, 8)", v.len() / 8)));
    v.chunks_exact(8).map(|r| r.try_into().unwrap()).collect()
}

/// Two triangles side by side in z = 0 (one with a tilted second vertex) and a quad face that
/// the OBJ loader triangulates into triangles 2 and 3.
fn mesh() -> PathBuf {
    // One file per call: the tests run in parallel.
    static N: AtomicUsize = AtomicUsize::new(0);
    let p = tmp(&format!("mesh{}.obj", N.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(
        &p,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n\
         v 0 0 5\nv 4 0 5\nv 4 4 5\nv 0 4 5\n\
         f 1 2 3\nf 2 4 5\nf 6 7 8 9\n",
    )
    .unwrap();
    p
}

fn run(args: &[&str], rays: &Path, out: &Path) -> Output {
    snell()
        .args(["intersect", "--mesh"])
        .arg(mesh())
        .arg("--rays")
        .arg(rays)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

const INF: f32 = f32::INFINITY;

fn hand_made_rays() -> Vec<[f32; 8]> {
    vec![
        // Straight down onto triangle 0 at (0.25, 0.5): t = 2, u = 0.25, v = 0.5.
        [0.25, 0.5, 2.0, 0.0, 0.0, -1.0, 0.0, INF],
        // Onto triangle 1 at (1.5, 0.25) with a non-unit direction: t = 1 / 4.
        [1.5, 0.25, 1.0, 0.0, 0.0, -4.0, 0.0, INF],
        // Misses everything.
        [5.0, 5.0, 2.0, 0.0, 0.0, -1.0, 0.0, INF],
        // The hit at t = 2 lies beyond tmax.
        [0.25, 0.5, 2.0, 0.0, 0.0, -1.0, 0.0, 1.5],
        // Upward from below: the quad at z = 5 (t = 6), at (1, 3), its second triangle.
        [1.0, 3.0, -1.0, 0.0, 0.0, 1.0, 0.0, INF],
        // Same ray, but tmin skips the first triangle (t = 1) and finds the quad at t = 6.
        [0.25, 0.5, -1.0, 0.0, 0.0, 1.0, 1.5, INF],
        // An empty interval.
        [0.25, 0.5, 2.0, 0.0, 0.0, -1.0, 3.0, 1.0],
    ]
}

#[test]
fn nearest_hits_match_hand_computed_values() {
    let rays = rays_file("hand.npy", &hand_made_rays());
    let out = tmp("hand-hits.npy");
    let o = run(&[], &rays, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let h = hits(&out);
    assert_eq!(h.len(), 7);
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
    // t, prim, u, v, Ng (unnormalised (v1 − v0) × (v2 − v0)), reserved 0.
    let expect: [Option<[f32; 8]>; 7] = [
        Some([2.0, 0.0, 0.25, 0.5, 0.0, 0.0, 1.0, 0.0]),
        Some([0.25, 1.0, 0.25, 0.25, 0.0, 0.0, 1.0, 0.0]),
        None,
        None,
        // Quad 6 7 8 9 fans into (6 7 8) and (6 8 9); (1, 3) lies in (6 8 9):
        // p = v6 + u (v8 − v6) + v (v9 − v6) = (4u, 4u + 4v) → u = 0.25, v = 0.5.
        Some([6.0, 3.0, 0.25, 0.5, 0.0, 0.0, 16.0, 0.0]),
        Some([6.0, 3.0, 0.0625, 0.0625, 0.0, 0.0, 16.0, 0.0]),
        None,
    ];
    for (i, (row, e)) in h.iter().zip(expect).enumerate() {
        match e {
            None => assert_eq!(row, &[INF, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "row {i}"),
            Some(e) => {
                assert!(
                    row.iter().zip(e).all(|(a, b)| close(*a, b)),
                    "row {i}: {row:?}, expected {e:?}"
                );
            }
        }
    }
}

#[test]
fn occluded_writes_one_byte_per_ray_and_threads_do_not_change_output() {
    let rays = rays_file("occ.npy", &hand_made_rays());
    let out = tmp("occ-hits.npy");
    let o = run(&["--occluded", "--timing"], &rays, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("timing: rays=7 ") && stderr.contains("mrays_per_s="));
    let (header, data) = parse(&out);
    assert!(header.starts_with("{'descr': '|u1', 'fortran_order': False, 'shape': (7,), }"));
    assert_eq!(data, [1, 1, 0, 0, 1, 1, 0]);

    // Many rays, so that several threads share them; the bytes must not change.
    let grid: Vec<[f32; 8]> = (0..5000)
        .map(|k| {
            let (x, y) = ((k % 71) as f32 / 16.0 - 0.3, (k / 71) as f32 / 16.0 - 0.2);
            [x, y, 3.0, 0.01, -0.02, -1.0, 0.0, INF]
        })
        .collect();
    let rays = rays_file("grid.npy", &grid);
    let (a, b) = (tmp("grid1.npy"), tmp("grid2.npy"));
    assert!(run(&["--threads", "1"], &rays, &a).status.success());
    assert!(run(&["--threads", "2"], &rays, &b).status.success());
    let ha = std::fs::read(&a).unwrap();
    assert_eq!(ha, std::fs::read(&b).unwrap());
    assert!(hits(&a).iter().any(|r| r[0].is_finite()));
}

/// `--order coherent` traces the rays sorted and writes each answer to its input row, and
/// `--packets` traces them 8 at a time: the nearest-hit and occluded files are byte-identical
/// to input order's, on rays from every side (every direction octant, some missing the mesh's
/// bounds), on 1 and 2 threads.
#[test]
fn coherent_order_and_packets_write_the_same_bytes_as_input_order() {
    let rays: Vec<[f32; 8]> = (0..6000)
        .map(|k| {
            let a = k as f32 * 0.618;
            let (x, y, z) = (
                3.0 * a.cos(),
                3.0 * (1.7 * a).sin(),
                2.5 + 4.0 * (0.3 * a).sin(),
            );
            let (tx, ty, tz) = (
                (k % 37) as f32 / 8.0,
                (k % 41) as f32 / 9.0,
                (k % 3) as f32 * 2.5,
            );
            [x, y, z, tx - x, ty - y, tz - z, 0.0, INF]
        })
        .chain(hand_made_rays())
        .collect();
    let rays = rays_file("order.npy", &rays);
    for occluded in [false, true] {
        let q: &[&str] = if occluded { &["--occluded"] } else { &[] };
        let mut files = Vec::new();
        let runs = [
            ("input", "1", false),
            ("coherent", "1", false),
            ("coherent", "2", false),
            ("input", "1", true),
            ("input", "2", true),
            ("coherent", "1", true),
            ("coherent", "2", true),
        ];
        for (order, threads, packets) in runs {
            let out = tmp(&format!("order-{order}-{threads}-{packets}-{occluded}.npy"));
            let mut args = vec!["--order", order, "--threads", threads];
            if packets {
                args.push("--packets");
            }
            args.extend_from_slice(q);
            let o = run(&args, &rays, &out);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            files.push(std::fs::read(&out).unwrap());
        }
        for (f, run) in files.iter().zip(runs).skip(1) {
            assert!(*f == files[0], "occluded {occluded}: {run:?} differs");
        }
    }
    let h = hits(&tmp("order-input-1-false-false.npy"));
    let n_hit = h.iter().filter(|r| r[0].is_finite()).count();
    assert!(
        n_hit > 500 && n_hit < h.len() - 500,
        "{n_hit} of {} hit",
        h.len()
    );
}

#[test]
fn bad_input_exits_2_names_the_file_and_writes_nothing() {
    let good_row = [0.25, 0.5, 2.0, 0.0, 0.0, -1.0, 0.0, INF];
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("notnpy.npy", b"hello world".to_vec(), "magic"),
        (
            "shape7.npy",
            npy(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 7), }",
                &[0; 28],
            ),
            "shape",
        ),
        (
            "f8.npy",
            npy(
                "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 8), }",
                &[0; 64],
            ),
            "'<f8'",
        ),
        (
            "short.npy",
            npy(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 8), }",
                &[0; 32],
            ),
            "bytes",
        ),
    ];
    let mut files: Vec<(PathBuf, &str)> = cases
        .into_iter()
        .map(|(name, bytes, why)| {
            let p = tmp(name);
            std::fs::write(&p, bytes).unwrap();
            (p, why)
        })
        .collect();
    let mut nan = good_row;
    nan[4] = f32::NAN;
    files.push((rays_file("nan.npy", &[good_row, nan]), "row 1: dy is NaN"));
    let mut zero = good_row;
    zero[5] = 0.0;
    files.push((
        rays_file("zero.npy", &[zero]),
        "row 0: the direction is zero",
    ));
    let mut neg = good_row;
    neg[6] = -1.0;
    files.push((rays_file("neg.npy", &[neg]), "row 0: tmin"));
    files.push((tmp("missing.npy"), "cannot read"));

    for (rays, why) in files {
        let out = tmp("never.npy");
        let o = run(&[], &rays, &out);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {stderr}", rays.display());
        assert!(
            stderr.contains(&rays.display().to_string()) && stderr.contains(why),
            "{}: {stderr}",
            rays.display()
        );
        assert!(!out.exists(), "{} wrote output", rays.display());
    }

    // A missing mesh is named too.
    let out = tmp("never.npy");
    let o = snell()
        .args(["intersect", "--mesh", "no/such.obj", "--rays"])
        .arg(rays_file("ok.npy", &[good_row]))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such.obj"));
    assert!(!out.exists());
}

#[test]
fn hits_at_small_t_are_found() {
    // obvhs's node test culls boxes left before t = 1e-4 (in units of |d|); snell scales the
    // traversal's t so that such hits survive: a 1e-5-sized triangle 1e-6 below the origin
    // (t = 1e-6), and the same along a direction 100 times longer (t = 1e-8).
    let m = tmp("tiny.obj");
    std::fs::write(&m, "v 0 0 0\nv 1e-5 0 0\nv 0 1e-5 0\nf 1 2 3\n").unwrap();
    let rays = rays_file(
        "tiny-rays.npy",
        &[
            [2e-6, 2e-6, 1e-6, 0.0, 0.0, -1.0, 0.0, INF],
            [2e-6, 2e-6, 1e-6, 0.0, 0.0, -100.0, 0.0, INF],
        ],
    );
    for occluded in [false, true] {
        let out = tmp(if occluded {
            "tiny-occ.npy"
        } else {
            "tiny-hits.npy"
        });
        let o = snell()
            .args(["intersect", "--mesh"])
            .arg(&m)
            .arg("--rays")
            .arg(&rays)
            .arg("--out")
            .arg(&out)
            .args(occluded.then_some("--occluded"))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        if occluded {
            assert_eq!(parse(&out).1, [1, 1]);
        } else {
            let h = hits(&out);
            for (row, t) in h.iter().zip([1e-6f32, 1e-8]) {
                assert!((row[0] - t).abs() <= 1e-4 * t, "{row:?}, expected t = {t}");
                assert_eq!(row[1], 0.0);
            }
        }
    }
}
