//! Triangle meshes from OBJ files (through `tobj`) or inline vertex data.

use super::error::SceneError;
use super::obj_prescan::prescan;
use glam::Vec3A;
use std::io::Read;
use std::path::Path;

/// Vertex positions and triangle indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshData {
    pub positions: Vec<Vec3A>,
    pub indices: Vec<[u32; 3]>,
}

/// Largest OBJ file read (256 MiB, as for scene files): an endless or huge file (`/dev/zero`)
/// is refused after reading at most this much, before anything is parsed.
pub(crate) const MAX_OBJ_FILE_BYTES: u64 = 256 << 20;

/// Most triangles one OBJ file may hold (2^24, after triangulating polygons), counted before the
/// parser allocates: the limit `snell intersect` needs (its triangle indices are exact in
/// float32), and the most a rendered scene takes from one file.
pub(crate) const MAX_OBJ_TRIANGLES: usize = 1 << 24;

/// Load every model of an OBJ file into one triangle list (polygons are triangulated).
/// `place` is the JSON path named in errors, which name the file, the line where one is at
/// fault and the operating system's reason. Bytes that are not UTF-8 (a Latin-1 comment or
/// group name) are read as U+FFFD: OBJ data is ASCII, so only names and comments hold them.
pub fn load_obj(path: &Path, place: &str) -> Result<MeshData, SceneError> {
    load_obj_bounded(path, place, MAX_OBJ_FILE_BYTES, MAX_OBJ_TRIANGLES)
}

fn load_obj_bounded(
    path: &Path,
    place: &str,
    max_bytes: u64,
    max_triangles: usize,
) -> Result<MeshData, SceneError> {
    let fail =
        |message: String| SceneError::new(place, format!("OBJ file {}: {message}", path.display()));
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max_bytes + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(format!("cannot read it: {e}")))?;
    if bytes.len() as u64 > max_bytes {
        return Err(fail(format!(
            "larger than the limit of {} MiB",
            max_bytes >> 20
        )));
    }
    // `from_utf8` checks ASCII a word at a time; the lossy conversion only when it fails.
    let text = match std::str::from_utf8(&bytes) {
        Ok(text) => std::borrow::Cow::Borrowed(text),
        Err(_) => String::from_utf8_lossy(&bytes),
    };
    prescan(&text, max_triangles).map_err(fail)?;
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    // Materials are not used; `mtllib` lines are skipped.
    let no_materials = |_: &Path| Err(tobj::LoadError::OpenFileFailed);
    let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &opts, no_materials)
        .map_err(|e| fail(format!("{e}")))?;
    let mut out = MeshData::default();
    for m in models {
        let base = out.positions.len() as u32;
        let pos = &m.mesh.positions;
        for p in pos.chunks_exact(3) {
            let v = Vec3A::new(p[0], p[1], p[2]);
            if !v.is_finite() {
                return Err(fail("a vertex is not finite in 32-bit floats".to_owned()));
            }
            out.positions.push(v);
        }
        let n = (pos.len() / 3) as u32;
        for t in m.mesh.indices.chunks_exact(3) {
            if t.iter().any(|&i| i >= n) {
                return Err(fail("a face index is out of range".to_owned()));
            }
            out.indices.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    if out.indices.is_empty() {
        return Err(fail("no triangles".to_owned()));
    }
    Ok(out)
}

/// Write a mesh as OBJ text (used to generate fixtures).
pub fn to_obj(mesh: &MeshData) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in &mesh.indices {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// An icosphere: the icosahedron subdivided `level` times, projected onto the sphere
/// (`20·4^level` triangles). Closed and consistently wound (normals outward).
pub fn icosphere(center: Vec3A, radius: f32, level: u32) -> MeshData {
    use std::collections::HashMap;
    let t = (1.0 + 5.0f64.sqrt()) / 2.0;
    let mut pos: Vec<glam::DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| glam::DVec3::from(*p).normalize())
    .collect();
    let mut tris: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(tris.len() * 4);
        let mut midpoint = |a: u32, b: u32, pos: &mut Vec<glam::DVec3>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                pos.push(((pos[a as usize] + pos[b as usize]) * 0.5).normalize());
                (pos.len() - 1) as u32
            })
        };
        for [a, b, c] in tris {
            let ab = midpoint(a, b, &mut pos);
            let bc = midpoint(b, c, &mut pos);
            let ca = midpoint(c, a, &mut pos);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        tris = next;
    }
    MeshData {
        positions: pos
            .iter()
            .map(|p| center + (*p * radius as f64).as_vec3a())
            .collect(),
        indices: tris,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icosphere_has_20_times_4_to_the_level_outward_triangles() {
        let m = icosphere(Vec3A::ZERO, 2.0, 2);
        assert_eq!(m.indices.len(), 320);
        for t in &m.indices {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let n = (b - a).cross(c - a);
            assert!(n.dot(a + b + c) > 0.0, "inward triangle");
        }
        for p in &m.positions {
            assert!((p.length() - 2.0).abs() < 1e-5);
        }
    }

    #[test]
    fn obj_round_trips_through_text() {
        let m = icosphere(Vec3A::new(1.0, 2.0, 3.0), 0.5, 1);
        let dir = std::env::temp_dir().join(format!("snell-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.obj");
        std::fs::write(&path, to_obj(&m)).unwrap();
        let back = load_obj(&path, "objects[0].obj").unwrap();
        assert_eq!(back.indices.len(), m.indices.len());
        for (a, b) in back.indices.iter().zip(&m.indices) {
            for k in 0..3 {
                let (pa, pb) = (back.positions[a[k] as usize], m.positions[b[k] as usize]);
                assert!((pa - pb).length() < 1e-6, "vertex moved");
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Writes `text` as an OBJ file in a fresh temporary directory.
    fn obj_file(name: &str, text: &[u8]) -> (std::path::PathBuf, std::path::PathBuf) {
        let dir = std::env::temp_dir().join(format!("snell-obj-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.obj");
        std::fs::write(&path, text).unwrap();
        (dir, path)
    }

    #[test]
    fn more_triangles_than_the_limit_are_refused_at_the_line_that_passes_it() {
        let (dir, path) = obj_file(
            "limit",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 2 4 3\nf 1 2 3\n",
        );
        assert!(load_obj_bounded(&path, "o", 1 << 20, 4).is_ok());
        let e = load_obj_bounded(&path, "o", 1 << 20, 3).unwrap_err();
        assert!(
            e.message
                .ends_with("line 7: more than 3 triangles, the most one OBJ file may hold"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_file_larger_than_the_byte_limit_is_refused_unparsed() {
        let (dir, path) = obj_file("bytes", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        let e = load_obj_bounded(&path, "o", 8, MAX_OBJ_TRIANGLES).unwrap_err();
        assert!(e.message.ends_with("larger than the limit of 0 MiB"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn negative_indices_count_back_from_the_last_vertex() {
        let (dir, path) = obj_file(
            "neg",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nf -4 -2 -1\n",
        );
        let e = load_obj(&path, "o").unwrap_err();
        assert!(e.message.contains("line 5: face vertex \"-4\""), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_obj_file_names_the_place() {
        let e = load_obj(Path::new("/nonexistent/x.obj"), "objects[3].obj").unwrap_err();
        assert_eq!(e.path, "objects[3].obj");
        assert!(e.message.contains("No such file or directory"), "{e}");
    }
}
