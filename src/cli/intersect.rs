//! `snell intersect`: batch ray queries against a triangle mesh (`snell_core::batch` has the
//! file formats and the query semantics; `docs/intersect.md` the user's guide).

use super::CliError;
use clap::{Args, ValueEnum};
use snell_core::batch::{
    self, HIT_COLS, MAX_TRIANGLES, Query, RAY_COLS, RowTable, mesh_accel, nearest_row,
    nearest_rows_packet, occluded_packet, parse_rays, run_packets_ordered, run_queries_ordered,
};
use snell_core::output::{npy, write_atomically};
use snell_core::scene::mesh;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Args)]
pub struct IntersectArgs {
    /// Triangle mesh (OBJ).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Rays: float32 .npy of shape (N, 8): origin xyz, direction xyz, tmin, tmax.
    #[arg(long)]
    pub rays: PathBuf,
    /// Output .npy: (N, 8) float32 hits (t, prim, u, v, Ng xyz, 0), or (N,) uint8 with --occluded.
    #[arg(long)]
    pub out: PathBuf,
    /// Any-hit queries: write 1 where the ray is blocked, 0 where it is not.
    #[arg(long)]
    pub occluded: bool,
    /// Worker threads (default 1). The output is identical for any count.
    #[arg(long, default_value_t = 1, value_parser = super::threads_parser())]
    pub threads: usize,
    /// Print the query time (excluding file I/O and BVH build) to stderr.
    #[arg(long)]
    pub timing: bool,
    /// Order the rays are traced in. The output is identical for either.
    #[arg(long, value_enum, default_value_t = Order::Input)]
    pub order: Order,
    /// Trace 8 rays (consecutive in the order) at a time, their traversals interleaved so
    /// that their memory waits overlap. The output is identical.
    #[arg(long)]
    pub packets: bool,
}

/// The order `snell intersect` traces a batch in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Order {
    /// One ray after another as given (as a loop over Embree's rtcIntersect1).
    Input,
    /// Sorted by direction octant and entry point into the mesh's bounds, so consecutive rays
    /// share the BVH nodes in cache; the sort is timed with the queries.
    Coherent,
}

impl From<Order> for batch::Order {
    fn from(o: Order) -> Self {
        match o {
            Order::Input => batch::Order::Input,
            Order::Coherent => batch::Order::Coherent,
        }
    }
}

/// Largest rays file read: 2^22 rays of 32 bytes (128 MiB) and its header. Read through a
/// bounded reader, so a device (`/dev/zero`) or a huge file is refused, not swallowed.
const MAX_RAYS_BYTES: u64 = (1 << 27) + 65_536;

fn read_rays(path: &Path) -> Result<Vec<Query>, CliError> {
    use std::io::Read;
    let cannot =
        |e: std::io::Error| CliError::Input(format!("cannot read {}: {e}", path.display()));
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(MAX_RAYS_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_RAYS_BYTES {
        return Err(CliError::Input(format!(
            "{}: more than {MAX_RAYS_BYTES} bytes (2^22 rays); split the queries",
            path.display()
        )));
    }
    let arr = npy::read_f32_2d(&bytes, RAY_COLS)
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    parse_rays(&arr).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

pub fn run(a: IntersectArgs) -> Result<(), CliError> {
    snell_core::output::refuse_overwrite(
        &[("--mesh", &a.mesh), ("--rays", &a.rays)],
        &[("--out", &a.out)],
    )
    .map_err(CliError::Input)?;
    let data = mesh::load_obj(&a.mesh, "--mesh")?;
    if data.indices.len() > MAX_TRIANGLES {
        return Err(CliError::Input(format!(
            "{}: {} triangles, more than the 2^24 whose indices float32 holds exactly",
            a.mesh.display(),
            data.indices.len()
        )));
    }
    let queries = read_rays(&a.rays)?;
    let t0 = Instant::now();
    let accel = mesh_accel(&data);
    let table = (!a.occluded).then(|| RowTable::new(&accel));
    let build = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let order = a.order.into();
    let bytes = if a.occluded {
        let out = if a.packets {
            run_packets_ordered(&queries, order, &accel, a.threads, 1, |qs, o: &mut [u8]| {
                occluded_packet(&accel, qs, o)
            })
        } else {
            run_queries_ordered(&queries, order, &accel, a.threads, 1, |q, o: &mut [u8]| {
                o[0] = (q.range.max > q.range.min && accel.occluded(&q.ray, q.range)) as u8;
            })
        }
        .map_err(CliError::Input)?;
        let secs = t1.elapsed().as_secs_f64();
        report_timing(a.timing, queries.len(), build, secs);
        npy::encode_u8_1d(&out)
    } else {
        let table = table.as_ref().expect("built for nearest-hit queries");
        let out = if a.packets {
            run_packets_ordered(&queries, order, &accel, a.threads, HIT_COLS, |qs, o| {
                nearest_rows_packet(&accel, table, qs, o)
            })
        } else {
            run_queries_ordered(&queries, order, &accel, a.threads, HIT_COLS, |q, o| {
                o.copy_from_slice(&nearest_row(&accel, table, q))
            })
        }
        .map_err(CliError::Input)?;
        let secs = t1.elapsed().as_secs_f64();
        report_timing(a.timing, queries.len(), build, secs);
        npy::encode_f32_2d(queries.len(), HIT_COLS, &out)
    };
    write_atomically(&a.out, |w| std::io::Write::write_all(w, &bytes))
        .map_err(|e| CliError::Input(e.to_string()))
}

fn report_timing(on: bool, n: usize, build: f64, query: f64) {
    if on {
        eprintln!(
            "timing: rays={n} build_s={build:.6} query_s={query:.6} mrays_per_s={:.4}",
            n as f64 / query.max(1e-12) / 1e6
        );
    }
}
