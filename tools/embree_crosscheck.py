"""Cross-check `snell intersect` against Embree (through the `embreex` package), and time both.

Meshes: the fixture icosphere (81 920 triangles), a generated, rotated and off-centre icosphere
of the same size, a random triangle soup, and the fixture icosphere scaled by 1e-3 and by 1e4.
Rays of every kind: camera rays, random rays (random origins, directions and direction lengths),
rays exactly through vertices and through edge points, grazing rays, rays starting on the
surface, rays from inside the closed meshes, and rays from far away.

Both engines get identical float32 rays with tmin = 0, because embreex fixes Embree's tnear at 0.
Rays that start on a surface are therefore offset *by this script*, the same way for both
engines: the origin moves off the triangle along its unit geometric normal, toward the side the
ray leaves by, by `SURFACE_OFFSET` times the largest coordinate of the point (far above the
rounding error of the point and of either engine's own self-hit guard).

Reported per mesh and ray kind: hit/miss agreement, t agreement, primitive agreement with ties
(same t on triangles sharing a vertex, as happens on edges and vertices) counted apart from
errors, barycentric and normal agreement on the same triangle, leaks of each engine (rays from
inside a closed mesh that escape) and self-hits (rays leaving a convex mesh's surface outward
that hit it). Exits 1 when a count exceeds the tolerances below.

Timing: both engines on the same rays (coherent camera rays and incoherent random rays on the
fixture icosphere), one thread each, queries only (no file I/O, no BVH build): snell through
`snell intersect --threads 1 --timing`, Embree by timing `EmbreeScene.run` after a first call
that commits the scene (embreex builds the BVH lazily, on the first query). embreex 4.4.0.post1
gives no control over Embree's device configuration (it calls `rtcNewDevice(NULL)`) and no
thread count, but its `run` is a serial loop calling `rtcIntersect1`/`rtcOccluded1` once per
ray, so queries run on one thread. Both timed regions allocate the output arrays (embreex's
`run` makes its `u`, `v`, `Ng`, `primID`, `geomID` arrays; snell's `query_s` includes its
output array) and neither includes a build (Embree's BVH; snell's BVH and per-triangle table); to keep the build's TBB pool and snell on one core as well,
the whole process (and so the snell subprocess) is pinned to a single CPU with
`os.sched_setaffinity`. Embree is timed in its default mode and in robust mode
(`RTC_SCENE_FLAG_ROBUST`, watertight, as snell's test is). The ratio snell/Embree is reported,
not checked: it measures speed, not correctness. snell is timed twice: tracing the rays in
input order, one after another as the Embree loop does (the baseline), with `--order coherent`
(`sorted`: the rays sorted by direction octant and entry point so that consecutive rays share
cached nodes, the sort timed with the queries, the answers written in input order), and each
of those with `--packets` (`packets`, `sorted+pk`: 8 rays at a time, their traversals
interleaved so that their memory waits overlap); all four must give identical answers, which
counts as a check. Only `snell` is Embree's baseline (one ray after another); the other three
are batch-ordered figures, reported apart.

`--full` times more (issue 13's table; not run by tools/test.sh): three meshes, the fixture
icosphere, a level-8 icosphere of 1 310 720 triangles and a non-convex stack of 32 wavy sheets
(262 144 triangles, a ray through the stack crosses up to 32 layers: high depth complexity),
1 048 576 rays of each kind, best of 5 with the range over the runs; the timing rays' answers
are also compared (hit/miss, t, primitive, as in the agreement checks) and count as checks.
`--quick` shrinks every size (with `--full`: level-6 icosphere, 8 sheets, 128² rays, best of 2),
which checks the script, not the speed.

usage: python tools/embree_crosscheck.py path/to/snell [--quick] [--full]
"""

import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# ---------------------------------------------------------------------------------------------
# Tolerances, each with its reason.

# t agreement when both engines hit: |t_snell - t_embree| <= T_REL * t + T_ABS * diag / |d|.
# Both compute t in float32 from the same vertices; their formulas differ (watertight shear vs
# Moeller-Trumbore / Pluecker), so t differs by a few ulps, and by more at grazing incidence,
# where t is ill-conditioned. 1e-4 relative is far above that and far below any real error
# (a hit on the wrong surface). The absolute term, a millionth of the mesh's bounding-box
# diagonal in units of the ray's direction length, covers t near 0.
T_REL = 1e-4
T_ABS = 1e-6

# A hit is "on an edge" (a borderline case) when its distance to the nearest edge of its
# triangle is within what float32 rounding can move it: EDGE_REL times the magnitude L of the
# coordinates involved (the largest of |origin|, |hit point| and t|d|), divided by |cos| of the
# angle between the ray and the triangle's normal (at grazing incidence a tiny change of the ray
# moves the hit point a long way). There, which of two adjacent triangles is hit, and whether a
# ray through a silhouette hits at all, is decided by rounding, differently by each engine; both
# answers are correct. EDGE_REL is about 64 float32 ulps (2**-24 each).
EDGE_REL = 64 * 2.0**-24

# Hit/miss disagreements: none allowed away from edges; on edges, at most this fraction of a
# kind's rays. Rays through vertices and edges, and grazing rays, are *all* borderline, and the
# engines break such cases differently: measured, up to 0.7% of vertex/edge rays and 2% of
# grazing rays (which touch the icosphere tangentially, so whether they clip it is rounding).
MAX_CLEAR_HITMISS = 0
MAX_BORDER_HITMISS_FRACTION = 0.05

# Primitive or t disagreements that are not ties (different t, or the same t on triangles
# sharing no vertex): none allowed away from edges; on edges, at most this fraction (grazing
# rays skim many triangles, and where they enter is decided by rounding: measured, up to 5%
# of grazing rays on the icospheres).
MAX_CLEAR_PRIM_ERRORS = 0
MAX_BORDER_PRIM_ERROR_FRACTION = 0.25

# Barycentrics u, v and the normal Ng on the same triangle. The engines compute them from
# vertices relative to the ray origin (snell's Ng is exact for the float32 triangle, Embree's
# robust-mode Ng is built from origin-relative vertices), so they agree to a few ulps of
# L / h, where h is the triangle's smallest altitude: |dNg| / |Ng| must stay within
# ATTR_ULPS * 2**-24 * (1 + L / h), and |du|, |dv| within ATTR_ULPS * 2**-24 * (1 + L / (h |cos|))
# (at grazing incidence rounding moves the hit point 1 / |cos| times further).
ATTR_ULPS = 64

# Leaks: snell's watertight test guarantees none. Embree in robust mode is watertight too;
# its default mode is not, but the comparison runs in robust mode, so none is allowed either.
MAX_SNELL_LEAKS = 0
MAX_EMBREE_LEAKS = 0
# Self-hits (a ray leaving a convex mesh's surface outward that hits the mesh): the offset
# origin is far above rounding, so none is allowed for either engine.
MAX_SELF_HITS = 0

# Origin offset of rays that start on a surface, relative to the point's largest coordinate
# (about 500 float32 ulps).
SURFACE_OFFSET = 2.0**-14

# Rays per kind and mesh in the agreement checks, and rays per kind in the timing.
RAYS_PER_KIND = 4096
TIMING_SIDE = 512  # coherent: a TIMING_SIDE x TIMING_SIDE camera grid
TIMING_RAYS = TIMING_SIDE * TIMING_SIDE  # incoherent
TIMING_REPEAT = 3  # best of, to be least disturbed by other load
# `--full`: 1M rays of each kind, best of 5; the big icosphere's level and the sheet stack.
FULL_TIMING_SIDE = 1024
FULL_TIMING_REPEAT = 5
BIG_ICOSPHERE_LEVEL = 8  # 20 * 4**8 = 1 310 720 triangles
SHEETS, SHEET_GRID = 32, 64  # 32 sheets of 64 x 64 quads: 262 144 triangles

# Embree mode used for the agreement checks (robust = watertight, like snell).
EMBREE_ROBUST = True

# ---------------------------------------------------------------------------------------------
# Meshes


@dataclass
class Mesh:
    """A triangle mesh: float32 vertices (V, 3), int32 faces (F, 3), and its OBJ file."""

    name: str
    verts: np.ndarray
    faces: np.ndarray
    closed: bool  # a closed, convex, outward-wound mesh (leak and self-hit checks apply)
    obj: Path = None

    @property
    def center(self):
        return 0.5 * (self.verts.min(0).astype(np.float64) + self.verts.max(0))

    @property
    def diag(self):
        return float(np.linalg.norm(self.verts.max(0).astype(np.float64) - self.verts.min(0)))

    @property
    def radius(self):
        return 0.5 * self.diag


def load_obj(path):
    """Vertices and triangle faces of a triangles-only OBJ file (1-based `f a b c`)."""
    verts, faces = [], []
    for line in Path(path).read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            verts.append([float(x) for x in parts[1:4]])
        elif parts[0] == "f":
            idx = [int(p.split("/")[0]) - 1 for p in parts[1:]]
            if len(idx) != 3:
                raise ValueError(f"{path}: only triangles are supported")
            faces.append(idx)
    return np.array(verts, np.float32), np.array(faces, np.int32)


def write_obj(mesh, path):
    """Write the mesh so that parsing each coordinate as float32 gives back the same value."""
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.verts.astype(np.float64)]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.faces]
    Path(path).write_text("\n".join(lines) + "\n")
    mesh.obj = Path(path)


def icosphere(level):
    """Unit icosphere, outward (counter-clockwise) winding, 20 * 4**level triangles (float64)."""
    t = (1 + 5**0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    faces = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
             [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
             [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(level):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = verts[a] + verts[b]
                verts.append(p / np.linalg.norm(p))
                mid[key] = len(verts) - 1
            return mid[key]

        nxt = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            nxt += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = nxt
    return np.array(verts), np.array(faces, np.int32)


def layered_sheets(layers, n):
    """A non-convex mesh of high depth complexity: `layers` wavy height-field sheets stacked in
    y over [-1, 1]², each an n x n grid of quads (two triangles each). Each sheet's wave
    (amplitude 0.4 of the spacing, a phase of its own) keeps the sheets apart, so a ray through
    the stack crosses every sheet once; open, so no leak or self-hit checks apply."""
    g = np.linspace(-1.0, 1.0, n + 1)
    x, z = np.meshgrid(g, g)
    verts, faces = [], []
    for k in range(layers):
        y = -1 + 2 * (k + 0.5) / layers + (0.8 / layers) * np.sin(3 * x + 1.7 * k) * np.cos(
            2 * z - k)
        verts.append(np.stack([x.ravel(), y.ravel(), z.ravel()], 1))
        i, j = np.meshgrid(np.arange(n), np.arange(n))
        a = (k * (n + 1) ** 2 + j * (n + 1) + i).ravel()
        b, c, d = a + 1, a + n + 1, a + n + 2
        faces.append(np.concatenate([np.stack([a, c, b], 1), np.stack([b, c, d], 1)]))
    return np.concatenate(verts).astype(np.float32), np.concatenate(faces).astype(np.int32)


def timing_meshes(first, tmp, quick):
    """The meshes `--full` times: the fixture icosphere (`first`), a big icosphere, the stack
    of sheets; each generated one is written to an OBJ file in `tmp`."""
    level, layers, grid = (6, 8, 32) if quick else (BIG_ICOSPHERE_LEVEL, SHEETS, SHEET_GRID)
    bv, bf = icosphere(level)
    big = Mesh(f"icosphere L{level}", bv.astype(np.float32), bf, closed=True)
    sv, sf = layered_sheets(layers, grid)
    sheets = Mesh(f"{layers} sheets", sv, sf, closed=False)
    for m in (big, sheets):
        write_obj(m, Path(tmp) / (re.sub(r"\W+", "_", m.name) + ".obj"))
    return [first, big, sheets]


def random_rotation(rng):
    """A uniformly random rotation matrix (QR of a Gaussian matrix, signs fixed)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def make_meshes(root, tmp, rng):
    """The meshes of the agreement checks, each written to an OBJ file in `tmp`."""
    fixture = Path(root) / "fixtures/meshes/icosphere.obj"
    fv, ff = load_obj(fixture)
    meshes = [Mesh("icosphere (fixture)", fv, ff, closed=True, obj=fixture)]

    sv, sf = icosphere(6)
    sv = (sv @ random_rotation(rng).T) * 1.5 + np.array([0.5, -0.25, 2.0])
    meshes.append(Mesh("icosphere L6 rotated", sv.astype(np.float32), sf, closed=True))

    n = 20000
    centers = rng.uniform(-1, 1, size=(n, 1, 3))
    soup = centers + rng.normal(scale=0.05, size=(n, 3, 3))
    meshes.append(Mesh("triangle soup", soup.reshape(-1, 3).astype(np.float32),
                       np.arange(3 * n, dtype=np.int32).reshape(n, 3), closed=False))

    for s in (1e-3, 1e4):
        meshes.append(Mesh(f"icosphere x {s:g}", (fv * np.float32(s)).astype(np.float32), ff,
                           closed=True))
    for m in meshes:
        if m.obj is None:
            write_obj(m, Path(tmp) / (re.sub(r"\W+", "_", m.name) + ".obj"))
    return meshes


# ---------------------------------------------------------------------------------------------
# Rays: float32 (N, 8) arrays of origin, direction, tmin (always 0), tmax.


def rays(o, d, tmax=np.inf):
    """Pack origins and directions (float64 or float32) into a float32 (N, 8) ray array."""
    r = np.zeros((len(o), 8), np.float32)
    r[:, 0:3] = o
    r[:, 3:6] = d
    r[:, 7] = tmax
    return r


def unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def face_normals(mesh, f):
    """Unit geometric normals (float64) of faces `f`."""
    v = mesh.verts.astype(np.float64)[mesh.faces[f]]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def surface_points(mesh, rng, n):
    """Random faces and float32 points on them (random barycentrics)."""
    f = rng.integers(0, len(mesh.faces), n)
    b = rng.uniform(size=(n, 2))
    flip = b.sum(1) > 1
    b[flip] = 1 - b[flip]
    v = mesh.verts.astype(np.float64)[mesh.faces[f]]
    p = (1 - b[:, :1] - b[:, 1:]) * v[:, 0] + b[:, :1] * v[:, 1] + b[:, 1:] * v[:, 2]
    return f, p.astype(np.float32)


def camera_rays(center, radius, side, eye_dir=(0.3, 0.4, 1.0)):
    """A pinhole camera grid from 3 radii away looking at the centre (as `snell bench rays`)."""
    eye_dir = np.array(eye_dir) / np.linalg.norm(eye_dir)
    eye = center + eye_dir * 3 * radius
    fwd = (center - eye) / np.linalg.norm(center - eye)
    right = np.cross(fwd, [0, 1, 0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    s = 1.1 / 3
    i, j = np.meshgrid(np.arange(side), np.arange(side))
    u = ((2 * (i.ravel() + 0.5) / side) - 1) * s
    v = (1 - 2 * (j.ravel() + 0.5) / side) * s
    d = fwd + u[:, None] * right + v[:, None] * up
    return rays(np.broadcast_to(eye, d.shape), d)


def incoherent_rays(mesh, rng, n):
    """Origins in a ball of twice the radius, aimed at random points of the bounding box."""
    c, r = mesh.center, mesh.radius
    o = c + unit_vectors(rng, n) * (2 * r * rng.uniform(size=(n, 1)) ** (1 / 3))
    lo, hi = mesh.verts.min(0), mesh.verts.max(0)
    target = lo + rng.uniform(size=(n, 3)) * (hi - lo)
    return rays(o, target - o)


def through(points, rng, mesh):
    """Rays exactly through float32 `points`: half axis-aligned (the origin differs from the
    point in one coordinate only, so the ray meets it exactly), half from random far-off
    origins aimed at it (meeting it to within float32 rounding)."""
    n = len(points)
    r = mesh.radius
    p = points.astype(np.float64)
    o = p.copy()
    axis = rng.integers(0, 3, n)
    sign = rng.choice([-1.0, 1.0], n)
    d = np.zeros((n, 3))
    d[np.arange(n), axis] = -sign * 2.0 ** rng.integers(-3, 4, n)
    o[np.arange(n), axis] += sign * 3 * r
    half = n // 2
    o2 = mesh.center + unit_vectors(rng, n - half) * 3 * r
    o[half:] = o2
    d[half:] = p[half:] - o2.astype(np.float32)
    return rays(o, d)


def kinds(mesh, rng, n):
    """Every kind of ray for a mesh, as {kind: (rays, extra)}; `extra` marks the rays whose
    outcome is known: 'must_hit' (inside a closed mesh) and 'must_miss' (leaving it)."""
    c, r = mesh.center, mesh.radius
    out = {}
    side = int(np.sqrt(n))
    out["camera"] = (camera_rays(c, r, side), {})

    o = c + unit_vectors(rng, n) * (2 * r * rng.uniform(size=(n, 1)) ** (1 / 3))
    d = unit_vectors(rng, n) * 10.0 ** rng.uniform(-2, 2, size=(n, 1))
    out["random"] = (rays(o, d), {})

    vidx = rng.integers(0, len(mesh.verts), n)
    out["vertices"] = (through(mesh.verts[vidx], rng, mesh), {})

    f = rng.integers(0, len(mesh.faces), n)
    k = rng.integers(0, 3, n)
    a = mesh.verts[mesh.faces[f, k]].astype(np.float64)
    b = mesh.verts[mesh.faces[f, (k + 1) % 3]].astype(np.float64)
    lam = np.where(rng.uniform(size=(n, 1)) < 0.5, 0.5, rng.uniform(size=(n, 1)))
    edge_pts = (a + lam * (b - a)).astype(np.float32)
    out["edges"] = (through(edge_pts, rng, mesh), {})

    # Grazing: through a surface point, along a tangent of its triangle tilted by at most
    # 1e-3 radians, from two radii back.
    f, p = surface_points(mesh, rng, n)
    nrm = face_normals(mesh, f)
    t = np.cross(nrm, unit_vectors(rng, n))
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    d = t + nrm * rng.uniform(-1e-3, 1e-3, size=(n, 1))
    out["grazing"] = (rays(p - 2 * r * d, d), {})

    # On the surface: half leave outward, half go inward; origins offset along the normal.
    f, p = surface_points(mesh, rng, n)
    nrm = face_normals(mesh, f)
    d = unit_vectors(rng, n)
    side_sign = np.sign(np.sum(d * nrm, axis=1))
    outward = np.arange(n) < n // 2
    want = np.where(outward, 1.0, -1.0)
    d *= (side_sign * want)[:, None]
    delta = SURFACE_OFFSET * np.abs(p.astype(np.float64)).max(1, keepdims=True)
    o = p + want[:, None] * nrm * delta
    d *= 10.0 ** rng.uniform(-1, 1, size=(n, 1))
    extra = {}
    if mesh.closed:
        extra = {"must_miss": outward, "must_hit": ~outward}
    out["surface"] = (rays(o, d), extra)

    if mesh.closed:
        # Inside: uniform in a ball of 0.99 times the inradius about the centre (the distance
        # to the nearest face plane: the mesh is convex).
        v = mesh.verts.astype(np.float64)[mesh.faces]
        inradius = np.min(np.abs(np.sum((v[:, 0] - c) * face_normals(mesh, slice(None)), 1)))
        o = c + unit_vectors(rng, n) * (0.99 * inradius * rng.uniform(size=(n, 1)) ** (1 / 3))
        d = unit_vectors(rng, n) * 10.0 ** rng.uniform(-2, 2, size=(n, 1))
        out["inside"] = (rays(o, d), {"must_hit": np.ones(n, bool)})

    # From far away: 1e3 to 1e4 radii out, aimed at random points of the bounding box.
    o = c + unit_vectors(rng, n) * r * 10.0 ** rng.uniform(3, 4, size=(n, 1))
    lo, hi = mesh.verts.min(0), mesh.verts.max(0)
    target = lo + rng.uniform(size=(n, 3)) * (hi - lo)
    out["far"] = (rays(o, target - o), {})
    return out


# ---------------------------------------------------------------------------------------------
# Engines


@dataclass
class Hits:
    """Nearest hits: t (inf on a miss), prim (-1 on a miss), u, v, Ng (N, 3)."""

    t: np.ndarray
    prim: np.ndarray
    u: np.ndarray
    v: np.ndarray
    ng: np.ndarray

    @property
    def hit(self):
        return self.prim >= 0


def run_snell(snell, mesh, ray_array, tmp, occluded=False, order="input", packets=False):
    """`snell intersect` on one thread, tracing the rays in `order` (`input`, or `coherent`:
    sorted, the sort timed with the queries), with `packets` 8 at a time; returns (Hits or
    occluded bool array, query seconds)."""
    rp, hp = Path(tmp) / "rays.npy", Path(tmp) / "hits.npy"
    np.save(rp, ray_array)
    cmd = [snell, "intersect", "--mesh", str(mesh.obj), "--rays", str(rp), "--out", str(hp),
           "--threads", "1", "--timing", "--order", order] + (["--occluded"] if occluded else [])
    if packets:
        cmd.append("--packets")
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"snell intersect failed ({p.returncode}): {p.stderr.strip()}")
    m = re.search(r"query_s=([0-9.eE+-]+)", p.stderr)
    secs = float(m.group(1))
    out = np.load(hp)
    if occluded:
        assert out.shape == (len(ray_array),) and out.dtype == np.uint8
        return out.astype(bool), secs
    assert out.shape == (len(ray_array), 8) and out.dtype == np.float32
    prim = out[:, 1].astype(np.int64)
    return Hits(out[:, 0], prim, out[:, 2], out[:, 3], out[:, 4:7]), secs


class Embree:
    """An embreex scene over one mesh. The BVH is built (committed) here, by a first query."""

    def __init__(self, mesh, robust):
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        self.scene = rtcore_scene.EmbreeScene(robust=robust)
        # embreex reads vertices as float32 (V, 3) and indices as (F, 3), C-contiguous.
        self.geometry = TriangleMesh(self.scene, np.ascontiguousarray(mesh.verts, np.float32),
                                     np.ascontiguousarray(mesh.faces, np.int32))
        one = np.zeros((1, 3), np.float32)
        t0 = time.perf_counter()
        self.scene.run(one, one + 1, output=1)
        self.build_s = time.perf_counter() - t0

    def _args(self, ray_array):
        if np.any(ray_array[:, 6] != 0):
            raise ValueError("embreex fixes tnear at 0: offset origins instead of using tmin")
        o = np.ascontiguousarray(ray_array[:, 0:3])
        d = np.ascontiguousarray(ray_array[:, 3:6])
        tfar = np.ascontiguousarray(ray_array[:, 7]).copy()  # embreex writes into it
        return o, d, tfar

    def nearest(self, ray_array):
        """Nearest hits (Hits) and query seconds. Misses keep tfar: mask on geomID."""
        o, d, tfar = self._args(ray_array)
        t0 = time.perf_counter()
        r = self.scene.run(o, d, dists=tfar, output=1)
        secs = time.perf_counter() - t0
        hit = r["geomID"] != -1  # RTC_INVALID_GEOMETRY_ID (0xFFFFFFFF) read as int32
        t = np.where(hit, r["tfar"], np.float32(np.inf)).astype(np.float32)
        prim = np.where(hit, r["primID"], -1).astype(np.int64)
        zero = np.float32(0)
        return Hits(t, prim, np.where(hit, r["u"], zero), np.where(hit, r["v"], zero),
                    np.where(hit[:, None], r["Ng"], zero)), secs

    def occluded(self, ray_array):
        o, d, tfar = self._args(ray_array)
        t0 = time.perf_counter()
        r = self.scene.run(o, d, dists=tfar, query="OCCLUDED")
        secs = time.perf_counter() - t0
        return r != -1, secs


# ---------------------------------------------------------------------------------------------
# Comparison


@dataclass
class Counts:
    """Agreement figures for one mesh and ray kind."""

    n: int = 0
    both_hit: int = 0
    both_miss: int = 0
    hitmiss_clear: int = 0
    hitmiss_border: int = 0
    same_prim: int = 0
    ties: int = 0
    prim_err_clear: int = 0
    prim_err_border: int = 0
    max_t_rel: float = 0.0
    max_uv: float = 0.0
    max_ng: float = 0.0
    leaks_snell: int = 0
    leaks_embree: int = 0
    self_snell: int = 0
    self_embree: int = 0
    occluded_mismatch: int = 0
    examples: list = field(default_factory=list)


@dataclass
class Geometry:
    """Conditioning of hits: |cos| to the normal, distance to the nearest edge, the magnitude
    L of the coordinates involved, and the triangle's smallest altitude."""

    cos: np.ndarray
    d_edge: np.ndarray
    mag: np.ndarray
    h_min: np.ndarray

    @property
    def border(self):
        """On an edge, to within what rounding can move the hit point (see EDGE_REL)."""
        return self.d_edge * self.cos <= EDGE_REL * self.mag

    @property
    def ng_tol(self):
        """Tolerance of Ng's relative error (see ATTR_ULPS)."""
        return ATTR_ULPS * 2.0**-24 * (1 + self.mag / self.h_min)

    @property
    def uv_tol(self):
        """Tolerance of barycentrics: as Ng's, and larger at grazing incidence, where rounding
        moves the hit point by 1 / |cos| times more (see ATTR_ULPS)."""
        return ATTR_ULPS * 2.0**-24 * (1 + self.mag / (self.h_min * np.maximum(self.cos, 1e-30)))


def geometry(mesh, hits, idx, ray_array):
    """The Geometry of hits `idx` of `hits` (all must be hits)."""
    v = mesh.verts.astype(np.float64)[mesh.faces[hits.prim[idx]]]
    cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    edges = np.stack([np.linalg.norm(v[:, (k + 2) % 3] - v[:, (k + 1) % 3], axis=1)
                      for k in range(3)], axis=1)  # edge k is opposite vertex k
    alt = area2[:, None] / np.maximum(edges, 1e-300)  # altitude onto edge k
    u, v_ = hits.u[idx].astype(np.float64), hits.v[idx].astype(np.float64)
    bary = np.stack([1 - u - v_, u, v_], axis=1)
    d_edge = np.min(np.abs(bary) * alt, axis=1)
    o = ray_array[idx, 0:3].astype(np.float64)
    d = ray_array[idx, 3:6].astype(np.float64)
    t = hits.t[idx].astype(np.float64)[:, None]
    p = o + t * d
    mag = np.max(np.abs(np.concatenate([o, p, t * np.abs(d)], axis=1)), axis=1)
    dn = d / np.linalg.norm(d, axis=1, keepdims=True)
    cos = np.abs(np.sum(dn * cross, axis=1)) / np.maximum(area2, 1e-300)
    return Geometry(cos, d_edge, mag, np.min(alt, axis=1))


def compare(mesh, ray_array, s, e, extra, occ_s, occ_e):
    """Count agreements between snell's hits `s` and Embree's `e` on `ray_array`."""
    c = Counts(n=len(ray_array))
    c.both_hit = int(np.sum(s.hit & e.hit))
    c.both_miss = int(np.sum(~s.hit & ~e.hit))
    for who, h, only in (("snell", s, s.hit & ~e.hit), ("embree", e, e.hit & ~s.hit)):
        idx = np.nonzero(only)[0]
        b = geometry(mesh, h, idx, ray_array).border
        c.hitmiss_border += int(b.sum())
        c.hitmiss_clear += int((~b).sum())
        for i in idx[~b][:3]:
            c.examples.append(f"only {who} hits ray {i} (prim {h.prim[i]}, t {h.t[i]:.9g})")

    both = np.nonzero(s.hit & e.hit)[0]
    if len(both) == 0:
        return finish(c, extra, s, e, occ_s, occ_e)
    gs, ge = geometry(mesh, s, both, ray_array), geometry(mesh, e, both, ray_array)
    dlen = np.linalg.norm(ray_array[both, 3:6].astype(np.float64), axis=1)
    ts, te = s.t[both].astype(np.float64), e.t[both].astype(np.float64)
    t_ok = np.abs(ts - te) <= T_REL * np.maximum(ts, te) + T_ABS * mesh.diag / dlen
    c.max_t_rel = float(np.max(np.abs(ts - te) / np.maximum(te, 1e-30)))
    same = s.prim[both] == e.prim[both]
    c.same_prim = int(np.sum(same))
    fs, fe = mesh.faces[s.prim[both]], mesh.faces[e.prim[both]]
    adjacent = (fs[:, :, None] == fe[:, None, :]).any(axis=(1, 2))
    tie = ~same & t_ok & adjacent
    c.ties = int(np.sum(tie))
    err = ~(same & t_ok) & ~tie
    b = gs.border | ge.border
    c.prim_err_border = int(np.sum(err & b))
    c.prim_err_clear = int(np.sum(err & ~b))
    for i in both[err & ~b][:3]:
        c.examples.append(f"ray {i}: snell prim {s.prim[i]} t {s.t[i]:.9g}, "
                          f"embree prim {e.prim[i]} t {e.t[i]:.9g}")

    # Barycentrics and normals where both hit the same triangle, against their conditioning.
    k = same
    if k.any():
        du = np.maximum(np.abs(s.u[both][k] - e.u[both][k]), np.abs(s.v[both][k] - e.v[both][k]))
        ng_e = e.ng[both][k].astype(np.float64)
        dng = np.linalg.norm(s.ng[both][k] - ng_e, axis=1) / np.linalg.norm(ng_e, axis=1)
        c.max_uv = float(np.max(du / ge.uv_tol[k]))
        c.max_ng = float(np.max(dng / ge.ng_tol[k]))
    return finish(c, extra, s, e, occ_s, occ_e)


def finish(c, extra, s, e, occ_s, occ_e):
    """Leaks, self-hits and any-hit consistency of `c`."""
    if "must_hit" in extra:
        m = extra["must_hit"]
        c.leaks_snell = int(np.sum(m & ~s.hit))
        c.leaks_embree = int(np.sum(m & ~e.hit))
    if "must_miss" in extra:
        m = extra["must_miss"]
        c.self_snell = int(np.sum(m & s.hit))
        c.self_embree = int(np.sum(m & e.hit))
    # Each engine's any-hit answer must agree with its own nearest-hit answer.
    c.occluded_mismatch = int(np.sum(occ_s != s.hit) + np.sum(occ_e != e.hit))
    return c


def check(c):
    """Failures of one mesh-and-kind's counts against the tolerances."""
    f = []
    if c.hitmiss_clear > MAX_CLEAR_HITMISS:
        f.append(f"{c.hitmiss_clear} hit/miss disagreements away from edges")
    if c.hitmiss_border > MAX_BORDER_HITMISS_FRACTION * c.n:
        f.append(f"{c.hitmiss_border} hit/miss disagreements on edges or grazing")
    if c.prim_err_clear > MAX_CLEAR_PRIM_ERRORS:
        f.append(f"{c.prim_err_clear} primitive/t disagreements away from edges")
    if c.prim_err_border > MAX_BORDER_PRIM_ERROR_FRACTION * c.n:
        f.append(f"{c.prim_err_border} primitive/t disagreements on edges")
    if c.max_uv > 1:
        f.append(f"barycentrics differ by {c.max_uv:.3g} times their tolerance")
    if c.max_ng > 1:
        f.append(f"Ng differs by {c.max_ng:.3g} times its tolerance")
    if c.leaks_snell > MAX_SNELL_LEAKS:
        f.append(f"snell leaks {c.leaks_snell} rays")
    if c.leaks_embree > MAX_EMBREE_LEAKS:
        f.append(f"embree leaks {c.leaks_embree} rays")
    if max(c.self_snell, c.self_embree) > MAX_SELF_HITS:
        f.append(f"self-hits: snell {c.self_snell}, embree {c.self_embree}")
    if c.occluded_mismatch:
        f.append(f"{c.occluded_mismatch} any-hit answers disagree with nearest-hit")
    return f


# ---------------------------------------------------------------------------------------------
# Timing


def timing(snell, mesh, tmp, rng, side, n_incoherent, repeat, check_answers=False):
    """Query throughput (Mrays/s) of both engines, one thread: for each ray set, query and
    engine, (best, worst) over `repeat` runs. With `check_answers`, also the agreement counts
    of the last runs' answers (snell against robust Embree) per ray set. `snell` traces the
    rays in input order, as the Embree loop does; `snell-sorted` in coherent order (the sort
    timed); `snell-packets` and `snell-sorted-packets` the same with `--packets`. Their answers
    must equal input order's exactly (else a failure in `mismatches`)."""
    sets = {"coherent": camera_rays(mesh.center, mesh.radius, side),
            "incoherent": incoherent_rays(mesh, rng, n_incoherent)}
    engines = {"embree": Embree(mesh, robust=False), "embree-robust": Embree(mesh, robust=True)}
    rows, checks, mismatches = [], {}, []
    for kind, r in sets.items():
        answers = {}
        for query in ("nearest", "occluded"):
            runs = {}
            for _ in range(repeat):
                for name, order, packets in SNELL_RUNS:
                    ans, secs = run_snell(snell, mesh, r, tmp, occluded=query == "occluded",
                                          order=order, packets=packets)
                    runs.setdefault(name, []).append(secs)
                    answers[(name, query)] = ans
            for name, order, packets in SNELL_RUNS[1:]:
                if not same_answers(answers[("snell", query)], answers[(name, query)]):
                    mismatches.append(f"{kind} {query}: --order {order}"
                                      f"{' --packets' if packets else ''} changed snell's answers")
            for name, eng in engines.items():
                f = eng.nearest if query == "nearest" else eng.occluded
                for _ in range(repeat):
                    ans, secs = f(r)
                    runs.setdefault(name, []).append(secs)
                    answers[(name, query)] = ans
            rate = {k: (len(r) / min(v) / 1e6, len(r) / max(v) / 1e6) for k, v in runs.items()}
            rows.append((kind, query, len(r), rate))
        if check_answers:
            checks[kind] = compare(mesh, r, answers[("snell", "nearest")],
                                   answers[("embree-robust", "nearest")], {},
                                   answers[("snell", "occluded")],
                                   answers[("embree-robust", "occluded")])
    return rows, {k: e.build_s for k, e in engines.items()}, checks, mismatches


# snell's timed runs: (engine name, --order, --packets); the first is Embree's baseline.
SNELL_RUNS = (("snell", "input", False), ("snell-sorted", "coherent", False),
              ("snell-packets", "input", True), ("snell-sorted-packets", "coherent", True))


def same_answers(a, b):
    """Whether two snell answers (Hits, or occluded bool arrays) are identical, bit for bit."""
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    return all(np.ascontiguousarray(x).tobytes() == np.ascontiguousarray(y).tobytes()
               for x, y in ((a.t, b.t), (a.prim, b.prim), (a.u, b.u), (a.v, b.v),
                            (a.ng, b.ng)))


def print_timing(mesh, rows, builds, repeat):
    """The timing table of one mesh: best Mrays/s [worst] per engine, and the ratios of the
    best runs (snell in input order, as Embree's loop; `sorted`: snell in coherent order, the
    sort included; `packets` and `sorted+pk`: each of those 8 rays at a time)."""
    print(f"\ntiming on {mesh.name} ({len(mesh.faces)} triangles), one thread, queries only, "
          f"best [worst] of {repeat} (Embree BVH build: "
          + ", ".join(f"{k} {v:.3f} s" for k, v in builds.items()) + ")")
    print(f"{'rays':<11} {'query':<9} {'count':>7} {'snell':>15} {'sorted':>15} "
          f"{'packets':>15} {'sorted+pk':>15} {'embree':>15} {'robust':>15} "
          f"{'snell/embree':>12} {'snell/robust':>12} {'sorted/embree':>13} "
          f"{'packets/embree':>14} {'sorted+pk/embree':>16}   (Mrays/s)")
    for kind, query, count, m in rows:
        cell = {k: f"{v[0]:.2f} [{v[1]:.2f}]" for k, v in m.items()}
        ratio = {k: m[k][0] / m["embree"][0] for k in m}
        print(f"{kind:<11} {query:<9} {count:>7} {cell['snell']:>15} {cell['snell-sorted']:>15} "
              f"{cell['snell-packets']:>15} {cell['snell-sorted-packets']:>15} "
              f"{cell['embree']:>15} {cell['embree-robust']:>15} "
              f"{ratio['snell']:>11.2f}x "
              f"{m['snell'][0] / m['embree-robust'][0]:>11.2f}x "
              f"{ratio['snell-sorted']:>12.2f}x {ratio['snell-packets']:>13.2f}x "
              f"{ratio['snell-sorted-packets']:>15.2f}x")


# ---------------------------------------------------------------------------------------------


def main():
    """Run the agreement checks and the timing; print the tables and the closing line."""
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    full = "--full" in sys.argv
    if len(args) != 1:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    snell = str(Path(args[0]).resolve())
    root = Path(__file__).resolve().parent.parent

    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    import embreex.rtcore

    print(f"embree_crosscheck: {embreex.rtcore.EmbreeDevice()!r} (embreex), snell {snell}")
    print(f"pinned to CPU {cpu}; agreement checks against Embree "
          f"{'robust' if EMBREE_ROBUST else 'default'} mode")
    rng = np.random.default_rng(20240607)
    n = RAYS_PER_KIND // 4 if quick else RAYS_PER_KIND
    passed, failed = 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        meshes = make_meshes(root, tmp, rng)
        hdr = (f"{'mesh':<22} {'rays':<9} {'n':>5} {'hit':>5} {'miss':>5} {'hm-clr':>6} "
               f"{'hm-edg':>6} {'prim=':>5} {'ties':>4} {'err-c':>5} {'err-e':>5} "
               f"{'max t rel':>9} {'uv/tol':>7} {'Ng/tol':>7} {'leak s/e':>8} {'self s/e':>8}")
        print("\n" + hdr)
        for mesh in meshes:
            emb = Embree(mesh, robust=EMBREE_ROBUST)
            for kind, (r, extra) in kinds(mesh, rng, n).items():
                s, _ = run_snell(snell, mesh, r, tmp)
                e, _ = emb.nearest(r)
                occ_s, _ = run_snell(snell, mesh, r, tmp, occluded=True)
                occ_e, _ = emb.occluded(r)
                c = compare(mesh, r, s, e, extra, occ_s, occ_e)
                leaks = f"{c.leaks_snell}/{c.leaks_embree}" if "must_hit" in extra else "-"
                selfh = f"{c.self_snell}/{c.self_embree}" if "must_miss" in extra else "-"
                print(f"{mesh.name:<22} {kind:<9} {c.n:>5} {c.both_hit:>5} {c.both_miss:>5} "
                      f"{c.hitmiss_clear:>6} {c.hitmiss_border:>6} {c.same_prim:>5} "
                      f"{c.ties:>4} {c.prim_err_clear:>5} {c.prim_err_border:>5} "
                      f"{c.max_t_rel:>9.2e} {c.max_uv:>7.3f} {c.max_ng:>7.3f} {leaks:>8} "
                      f"{selfh:>8}")
                fails = check(c)
                if fails:
                    failed += 1
                    for msg in fails + c.examples:
                        print(f"    FAIL {mesh.name} / {kind}: {msg}")
                else:
                    passed += 1
        print("\ncolumns: hit/miss = both engines hit/miss; hm-clr, hm-edg = hit/miss "
              "disagreements away from / on edges or grazing; prim= same triangle; ties = same t "
              "on triangles sharing a vertex; err-c, err-e = other primitive or t disagreements "
              "away from / on edges; uv/tol, Ng/tol = largest difference on the same triangle over its tolerance; leak, self = rays escaping from inside / hitting the "
              "surface they leave (snell/embree)")

        if full:
            side = 128 if quick else FULL_TIMING_SIDE
            repeat = 2 if quick else FULL_TIMING_REPEAT
            for mesh in timing_meshes(meshes[0], tmp, quick):
                rows, builds, checks, mismatches = timing(snell, mesh, tmp, rng, side,
                                                          side * side, repeat,
                                                          check_answers=True)
                print_timing(mesh, rows, builds, repeat)
                for msg in mismatches:
                    print(f"  FAIL {mesh.name}: {msg}")
                failed, passed = failed + bool(mismatches), passed + (not mismatches)
                for kind, c in checks.items():
                    fails = check(c)
                    print(f"  answers, {kind}: {c.both_hit} both hit, {c.both_miss} both miss, "
                          f"{c.hitmiss_clear}/{c.hitmiss_border} hit/miss disagreements "
                          f"(clear/edge), {c.ties} ties, {c.prim_err_clear}/{c.prim_err_border} "
                          f"primitive or t errors: {'FAIL ' + '; '.join(fails) if fails else 'ok'}")
                    failed, passed = failed + bool(fails), passed + (not fails)
        else:
            mesh = meshes[0]
            side = TIMING_SIDE // 2 if quick else TIMING_SIDE
            rows, builds, _, mismatches = timing(snell, mesh, tmp, rng, side, side * side,
                                                 TIMING_REPEAT)
            print_timing(mesh, rows, builds, TIMING_REPEAT)
            for msg in mismatches:
                print(f"  FAIL {mesh.name}: {msg}")
            failed, passed = failed + bool(mismatches), passed + (not mismatches)
    print(f"embree_crosscheck: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
