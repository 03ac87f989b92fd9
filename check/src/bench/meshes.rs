//! The meshes `snell bench rays` times: an OBJ file, or a set of them named by the issue's
//! cross-check, built in memory as `tools/embree_crosscheck.py --full` builds its timing meshes
//! (`timing_meshes`): the fixture icosphere, a unit icosphere of level
//! [`BIG_ICOSPHERE_LEVEL`] and a stack of [`SHEETS`] wavy sheets of [`SHEET_GRID`]² quads.

use crate::Error as CliError;
use glam::{DVec3, Vec3A};
use snell_core::scene::mesh::{self, MeshData};
use std::path::PathBuf;

/// The big icosphere's subdivision level: 20·4⁸ = 1 310 720 triangles (as the script's).
pub(crate) const BIG_ICOSPHERE_LEVEL: u32 = 8;
/// Sheets in the stack and quads along each sheet's side: 32·64²·2 = 262 144 triangles.
pub(crate) const SHEETS: u32 = 32;
pub(crate) const SHEET_GRID: u32 = 64;
/// The fixture icosphere (level 6, 81 920 triangles), relative to the repository's root.
pub(crate) const FIXTURE: &str = "fixtures/meshes/icosphere.obj";

/// A named set of meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshSet {
    /// The fixture icosphere alone.
    Default,
    /// The fixture icosphere, the icosphere of level 8 and the 32 sheets: the meshes of the
    /// cross-check's `--full` timing.
    Full,
}

/// Where the benchmark's meshes come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshSource {
    /// One OBJ file (`--mesh`).
    Obj(PathBuf),
    /// A named set (`--set`).
    Set(MeshSet),
}

/// One mesh to time, not yet built.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Spec {
    /// An OBJ file and the option that named it (for errors).
    Obj(PathBuf, &'static str),
    /// [`icosphere`] of this level.
    Icosphere(u32),
    /// [`layered_sheets`] of this many layers and quads per side.
    Sheets(u32, u32),
}

impl Spec {
    /// The meshes of `source`, in the order they are timed.
    pub(crate) fn all(source: &MeshSource) -> Vec<Spec> {
        match source {
            MeshSource::Obj(p) => vec![Spec::Obj(p.clone(), "--mesh")],
            MeshSource::Set(set) => {
                let mut v = vec![Spec::Obj(FIXTURE.into(), "--set")];
                if *set == MeshSet::Full {
                    v.push(Spec::Icosphere(BIG_ICOSPHERE_LEVEL));
                    v.push(Spec::Sheets(SHEETS, SHEET_GRID));
                }
                v
            }
        }
    }

    /// The mesh's name in the table and the JSON (the script's names for generated ones).
    pub(crate) fn name(&self) -> String {
        match self {
            Spec::Obj(p, _) => p.display().to_string(),
            Spec::Icosphere(level) => format!("icosphere L{level}"),
            Spec::Sheets(layers, _) => format!("{layers} sheets"),
        }
    }

    /// Read or generate the mesh; only an OBJ file can fail, with an error naming it.
    pub(crate) fn build(&self) -> Result<MeshData, CliError> {
        match self {
            Spec::Obj(p, "--mesh") => Ok(mesh::load_obj(p, "--mesh")?),
            Spec::Obj(p, place) => mesh::load_obj(p, place).map_err(|e| {
                CliError::Input(format!(
                    "{e} (run from the repository's root, or name a mesh with --mesh)"
                ))
            }),
            Spec::Icosphere(level) => Ok(icosphere(*level)),
            Spec::Sheets(layers, n) => Ok(layered_sheets(*layers, *n)),
        }
    }
}

/// The script's `icosphere(level)`: the unit icosahedron subdivided `level` times, each new
/// vertex the normalised midpoint of an edge (one per edge, shared by both its triangles), in
/// f64, then rounded to f32. The generator is the tracer's own, which the fixture came from.
pub(crate) fn icosphere(level: u32) -> MeshData {
    mesh::icosphere(Vec3A::ZERO, 1.0, level)
}

/// The script's `layered_sheets(layers, n)`: `layers` height-field sheets stacked in y over
/// [-1, 1]², sheet k at `y = -1 + 2(k + ½)/layers + (0.8/layers)·sin(3x + 1.7k)·cos(2z − k)`,
/// each an n × n grid of quads split into two triangles, computed in f64 and rounded to f32.
/// Vertices are not shared between sheets; faces come as the script's: per sheet, every quad's
/// `(a, c, b)` triangle, then every quad's `(b, c, d)`.
pub(crate) fn layered_sheets(layers: u32, n: u32) -> MeshData {
    let side = n + 1;
    // numpy's linspace: i·step + start, the last point exactly the end.
    let g = |i: u32| {
        if i == n {
            1.0
        } else {
            -1.0 + i as f64 * (2.0 / n as f64)
        }
    };
    let mut out = MeshData::default();
    for k in 0..layers {
        let kf = k as f64;
        for row in 0..side {
            for col in 0..side {
                let (x, z) = (g(col), g(row));
                let y = -1.0
                    + 2.0 * (kf + 0.5) / layers as f64
                    + (0.8 / layers as f64) * (3.0 * x + 1.7 * kf).sin() * (2.0 * z - kf).cos();
                out.positions.push(DVec3::new(x, y, z).as_vec3a());
            }
        }
        let quad = |j: u32, i: u32| {
            let a = k * side * side + j * side + i;
            (a, a + 1, a + side, a + side + 1)
        };
        for j in 0..n {
            out.indices
                .extend((0..n).map(|i| quad(j, i)).map(|(a, b, c, _)| [a, c, b]));
        }
        for j in 0..n {
            out.indices
                .extend((0..n).map(|i| quad(j, i)).map(|(_, b, c, d)| [b, c, d]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use snell_core::math::{Interval, Ray};

    #[test]
    fn icosphere_has_20_times_4_to_the_level_triangles_on_the_unit_sphere() {
        for level in 0..=4 {
            let m = icosphere(level);
            assert_eq!(m.indices.len(), 20 * 4usize.pow(level));
            // Euler: V − E + F = 2 with E = 3F/2, so each edge's midpoint is made once.
            assert_eq!(m.positions.len(), m.indices.len() / 2 + 2);
            for p in &m.positions {
                let r = p.as_dvec3().length();
                assert!((r - 1.0).abs() <= 2.0 * f32::EPSILON as f64, "|p| = {r}");
            }
        }
    }

    #[test]
    fn sheets_have_layers_times_n_squared_times_two_triangles() {
        for (layers, n) in [(1, 1), (3, 4), (SHEETS, SHEET_GRID)] {
            let m = layered_sheets(layers, n);
            assert_eq!(m.indices.len(), (layers * n * n * 2) as usize);
            assert_eq!(m.positions.len(), (layers * (n + 1) * (n + 1)) as usize);
            assert!(
                m.indices
                    .iter()
                    .flatten()
                    .all(|&i| (i as usize) < m.positions.len())
            );
        }
        assert_eq!(SHEETS * SHEET_GRID * SHEET_GRID * 2, 262_144);
    }

    #[test]
    fn a_vertical_ray_through_the_stack_crosses_every_sheet_once_in_order() {
        let m = layered_sheets(SHEETS, SHEET_GRID);
        let accel = snell_core::batch::mesh_accel(&m);
        let spacing = 2.0 / SHEETS as f32;
        // Points off the grid lines, so that no ray runs along an edge.
        for (x, z) in [(0.013, -0.021), (-0.517, 0.333), (0.9, 0.71)] {
            let ray = Ray::new(Vec3A::new(x, 2.0, z), Vec3A::NEG_Y);
            let mut t = 0.0;
            let mut ys = Vec::new();
            while let Some(h) = accel.intersect(&ray, Interval::new(t, f32::INFINITY)) {
                t = h.t;
                ys.push(2.0 - h.t);
            }
            assert_eq!(ys.len(), SHEETS as usize, "at ({x}, {z}): {ys:?}");
            // Top sheet first; each hit within its own sheet's band (its wave is 0.4 spacing).
            for (i, y) in ys.iter().enumerate() {
                let k = SHEETS as usize - 1 - i;
                let centre = -1.0 + spacing * (k as f32 + 0.5);
                assert!((y - centre).abs() <= 0.41 * spacing, "sheet {k} at y = {y}");
            }
        }
    }

    #[test]
    fn sets_name_their_meshes_and_only_the_full_set_generates() {
        let full = Spec::all(&MeshSource::Set(MeshSet::Full));
        let names: Vec<String> = full.iter().map(Spec::name).collect();
        assert_eq!(names, [FIXTURE, "icosphere L8", "32 sheets"]);
        assert_eq!(Spec::all(&MeshSource::Set(MeshSet::Default)), full[..1]);
        let missing = Spec::Obj("no/such.obj".into(), "--set")
            .build()
            .unwrap_err();
        assert!(missing.to_string().contains("no/such.obj"), "{missing}");
    }
}
