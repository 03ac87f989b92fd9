//! Cases added because a mutant of the catalogue (`snell_core::mutant`) got through the rest of the
//! suite: each closes one hole in the suite's power. They belong to the DESIGN.md area whose
//! estimator they check.
//!
//! - `antialiasing.regular.exact` (mutant `regular-corner`): the regular sampler is
//!   deterministic, so each edge pixel must equal the exact fraction of its cell *centres*
//!   on the lit side.
//! - `soft_shadows.sample_sets.decorrelated` (`unshuffled`): sample k of the light, lens, time
//!   and per-bounce sets must be uncorrelated with sample k of the pixel set (FCG 13.4.2).
//! - `motion_blur.shutter.offset` (`shutter-unscaled`, `motion-bounds-t0`): a sphere moving
//!   during a shutter `[2, 3]` covers fixed points for the exact fraction of the shutter.
//! - `depth_of_field.edge.per_column` (`lens-correlated`): the defocused-edge profile tested
//!   column by column (Fisher's combination), not only pooled — lens samples correlated with
//!   pixel samples change the profile's shape symmetrically, which a pooled mean cannot see.

use crate::validate::areas::depth_of_field::{SIZE, edge_profile, edge_scene};
use crate::validate::case::{Case, test};
use crate::validate::scenes::{Pixels, build, light};
use crate::validate::stat;
use crate::validate::suite::{CaseDef, Ctx, Kind};
use serde_json::json;
use snell_core::sampling::{PixelSampler, dim};
use snell_core::scene::format::SamplerKind;
use snell_oracle::motion::{covered_interval, stratified_count_variance};

pub fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new(
            "antialiasing.regular.exact",
            "antialiasing",
            Kind::Deterministic,
            |_| regular_exact(),
        ),
        CaseDef::new(
            "soft_shadows.sample_sets.decorrelated",
            "soft_shadows",
            Kind::Null,
            decorrelated,
        ),
        CaseDef::new(
            "motion_blur.shutter.offset",
            "motion_blur",
            Kind::Null,
            shutter,
        ),
        CaseDef::new(
            "depth_of_field.edge.per_column",
            "depth_of_field",
            Kind::Null,
            dof_columns,
        ),
    ]
}

/// A 64 × 64 orthographic view of a light covering the half-plane `n·(x, y) ≥ c` (black
/// elsewhere), regular sampler with 16 spp: pixel `(i, j)` must be exactly the fraction of
/// the raster points `(i + (p + ½)/4, j + (q + ½)/4)` on the lit side. Pixels with a point
/// within 1e-4 pixel of the edge (where f32 rounding may decide) are skipped.
fn regular_exact() -> Case {
    let size = 64u32;
    let view = 2.0;
    let ang: f64 = 0.3719;
    let n = [ang.cos(), ang.sin()];
    let c = 0.0211;
    let e = [-n[1], n[0]];
    let p0 = [c * n[0], c * n[1]];
    let big = 100.0;
    let sc = build(json!({
        "render": {"width": size, "height": size, "spp": 16, "sampler": "regular", "max_depth": 0},
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0],
                   "height": view},
        "background": [0, 0, 0],
        "lights": [light([p0[0] - big * e[0], p0[1] - big * e[1], 0.0],
                         [2.0 * big * e[0], 2.0 * big * e[1], 0.0],
                         [big * n[0], big * n[1], 0.0], 1.0)]
    }));
    let px = Pixels::new(&sc);
    // World (u, v) of raster (x, y): u = (2x/W − 1) s, v = (1 − 2y/H) s, s = view/2.
    let s = view / 2.0;
    let world = |x: f64, y: f64| {
        [
            (2.0 * x / size as f64 - 1.0) * s,
            (1.0 - 2.0 * y / size as f64) * s,
        ]
    };
    let side = |x: f64, y: f64| {
        let w = world(x, y);
        n[0] * w[0] + n[1] * w[1] - c
    };
    let (mut bad, mut checked, mut worst) = (0u64, 0u64, (0.0f64, 0.0, 0.0));
    for j in 0..size {
        for i in 0..size {
            let pts: Vec<f64> = (0..16)
                .map(|k| {
                    side(
                        i as f64 + (k % 4) as f64 * 0.25 + 0.125,
                        j as f64 + (k / 4) as f64 * 0.25 + 0.125,
                    )
                })
                .collect();
            let lit = pts.iter().filter(|d| **d >= 0.0).count();
            if lit == 0 || lit == 16 || pts.iter().any(|d| d.abs() < 1e-4 * 2.0 * s / size as f64) {
                continue;
            }
            checked += 1;
            let want = lit as f64 / 16.0;
            let got = px.pixel(i, j).mean.x;
            let err = (got - want).abs();
            if err > worst.0 || err.is_nan() {
                worst = (err, want, got);
            }
            bad += (err > 1e-6 || err.is_nan()) as u64;
        }
    }
    Case::tolerance(worst.1, worst.2, bad as f64, 0.0)
        .samples(checked * 16)
        .note(format!(
            "{bad} of {checked} edge pixels differ from the cell-centre count"
        ))
}

/// Pearson correlation of the first coordinate of two equally long point lists.
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Decorrelation: for `P` pixels (jittered, 16 spp), the correlation `r` between coordinate
/// `a` of the pixel set and of dimension `d`'s set, for the lens, time and first two
/// per-bounce dimensions. Given the points, a uniformly random pairing has `E r = 0` and
/// `Var r = 1/(n − 1)` exactly, so `Z = Σr / √(P·D/(n − 1))` is standard normal (the
/// dimensions are independent permutations). Šidák over the two coordinates.
fn decorrelated(ctx: &Ctx) -> Case {
    let pixels = ctx.pick(2000u64, 20000);
    let spp = 16u32;
    let dims = [dim::LENS, dim::TIME, dim::FIRST_FREE, dim::FIRST_FREE + 1];
    let mut sums = [0.0f64; 2];
    for pixel in 0..pixels {
        let s = PixelSampler {
            kind: SamplerKind::Jittered,
            spp,
            seed: ctx.seed,
            pixel,
        };
        let p = s.pixel_set();
        for &d in &dims {
            let q = s.dimension_set(d);
            for (axis, sum) in sums.iter_mut().enumerate() {
                let a: Vec<f64> = p.iter().map(|v| v[axis] as f64).collect();
                let b: Vec<f64> = q.iter().map(|v| v[axis] as f64).collect();
                *sum += pearson(&a, &b);
            }
        }
    }
    let m = (pixels * dims.len() as u64) as f64;
    let se = (1.0 / (spp as f64 - 1.0) / m).sqrt();
    let zs = sums.map(|s| s / m / se);
    let k = if zs[0].abs() >= zs[1].abs() { 0 } else { 1 };
    let p_min = stat::normal_two_sided_p(zs[k]);
    let mut c = Case::custom(test::Z);
    c.oracle = 0.0;
    c.estimate = sums[k] / m;
    c.stderr = se;
    c.statistic = zs[k];
    c.p_value = 1.0 - (1.0 - p_min).powi(2);
    c.alpha = ctx.alpha;
    c.pass = c.p_value >= ctx.alpha;
    c.samples(pixels * spp as u64 * dims.len() as u64)
        .note(format!(
            "mean correlation pixel×{{lens,time,light,glossy}}, axis {k}; Šidák over 2"
        ))
}

/// Motion over an offset shutter: a black sphere (mirror of reflectance 0, radius 0.5) moves
/// from x = −1 to x = 1 during the shutter `[2, 3]`, seen orthographically through a tiny view
/// (1e-4 wide) centred on points of its path; the pixel is `1 − f` with `f` the exact fraction
/// of the shutter the point is covered. Pooled z over the points, with the exact variance of
/// jittered times (`stratified_count_variance`: only the strata holding an end of the covered
/// interval vary; the binomial variance would be conservative and its p-values not uniform).
fn shutter(ctx: &Ctx) -> Case {
    let spp = ctx.pick(256u32, 1024);
    let side = (spp as f64).sqrt() as u32;
    let (c0, c1, r) = ([-1.0, 0.0], [1.0, 0.0], 0.5);
    // Points the sphere reaches only after the shutter opens (a shutter ignored, or bounds
    // at t0 only, leave them uncovered): six by hand, and a 6 × 3 grid across the path. The
    // count statistic moves in steps of one sample, so enough points that the steps are small
    // against its spread (≈ 0.1 sd) and its p-values near uniform.
    let mut points = vec![
        [-0.2, 0.0],
        [0.0, 0.3],
        [0.4, 0.0],
        [0.6, 0.35],
        [0.9, -0.1],
        [1.3, 0.2],
    ];
    for a in 0..6 {
        for b in 0..3 {
            points.push([-0.33 + 0.29 * a as f64, -0.31 + 0.3 * b as f64]);
        }
    }
    let (mut d, mut v, mut want_sum) = (0.0, 0.0, 0.0);
    for (k, p) in points.iter().enumerate() {
        let sc = build(json!({
            "render": {"width": 1, "height": 1, "spp": spp, "sampler": "jittered",
                       "seed": ctx.sub_seed(k as u64), "max_depth": 1},
            "camera": {"projection": "orthographic", "eye": [p[0], p[1], 5.0],
                       "look_at": [p[0], p[1], 0.0], "height": 1e-4, "shutter": [2.0, 3.0]},
            "background": [1, 1, 1],
            "materials": {"black": {"type": "mirror", "reflectance": [0, 0, 0]}},
            "objects": [{"type": "moving_sphere", "center0": [c0[0], c0[1], 0.0],
                         "center1": [c1[0], c1[1], 0.0], "radius": r, "material": "black"}]
        }));
        let (a, b) = covered_interval(*p, c0, c1, r).unwrap_or((0.0, 0.0));
        let f = b - a;
        let got = 1.0 - Pixels::new(&sc).pixel(0, 0).mean.x;
        d += (got - f) * spp as f64;
        // Times are the x of an n × n jittered set: n strata of n points each.
        v += stratified_count_variance(a, b, side, side);
        want_sum += f;
    }
    let n = points.len() as f64;
    let se = v.sqrt() / (spp as f64 * n);
    Case::z(
        test::POOLED_Z,
        want_sum / n,
        want_sum / n + d / (spp as f64 * n),
        se.max(1e-12),
        ctx.alpha,
    )
    .samples(spp as u64 * points.len() as u64)
    .note(format!(
        "covered fraction of {} points, shutter [2, 3]",
        points.len()
    ))
}

/// The defocused edge of the `depth_of_field` area (square lens of side 1.5 focused at 3, an
/// emitting half-plane `x ≥ 0` at distance 5, 64 × 64, jittered), tested per blurred column:
/// each column's mean over its rows (independent pixels, `reps` renders) against the exact
/// pixel-integrated edge-spread profile by a t-test, combined by Fisher's method
/// (`−2 Σ ln pᵢ ~ χ²(2C)`).
fn dof_columns(ctx: &Ctx) -> Case {
    let (spp, reps) = ctx.pick((16u32, 2u64), (64, 8));
    let (profile, cols) = edge_profile("square");
    let mut diffs: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for r in 0..reps {
        let sc = edge_scene("square", spp, ctx.sub_seed(r));
        let px = Pixels::new(&sc);
        for (k, &i) in cols.iter().enumerate() {
            for j in 0..SIZE {
                diffs[k].push(px.pixel(i, j).mean.x - profile[i as usize]);
            }
        }
    }
    let mut fisher = 0.0;
    let mut worst = (0.0f64, 0.0, 0.0, 0u32);
    for (k, d) in diffs.iter().enumerate() {
        let (m, se) = stat::mean_se(d);
        let t = m / se;
        let p = stat::t_two_sided_p(t, d.len() as f64 - 1.0).max(1e-300);
        fisher -= 2.0 * p.ln();
        if t.abs() > worst.0.abs() {
            worst = (t, m, se, cols[k]);
        }
    }
    let p = snell_oracle::stats::chi2_sf(fisher, 2.0 * cols.len() as f64);
    let (t, m, se, col) = worst;
    let o = profile[col as usize];
    let mut c = Case::custom(test::PER_PIXEL_T);
    c.oracle = o;
    c.estimate = o + m;
    c.stderr = se;
    c.statistic = t;
    c.p_value = p;
    c.alpha = ctx.alpha;
    c.pass = p >= ctx.alpha;
    c.samples(cols.len() as u64 * SIZE as u64 * reps * spp as u64)
        .note(format!(
            "{} columns × {} rows; Fisher χ² = {fisher:.1} on {} dof; worst column {col}",
            cols.len(),
            SIZE as u64 * reps,
            2 * cols.len()
        ))
}
