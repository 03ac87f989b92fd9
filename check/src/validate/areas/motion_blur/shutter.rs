//! `motion_blur.shutter.offset`: a sphere moving during a shutter `[2, 3]` covers fixed points
//! for the exact fraction of the shutter (catches `shutter-unscaled`, `motion-bounds-t0`).

use crate::validate::case::{Case, test};
use crate::validate::scenes::{Pixels, build};
use crate::validate::suite::Ctx;
use serde_json::json;
use snell_oracle::motion::{covered_interval, stratified_count_variance};

/// Motion over an offset shutter: a black sphere (mirror of reflectance 0, radius 0.5) moves
/// from x = −1 to x = 1 during the shutter `[2, 3]`, seen orthographically through a tiny view
/// (1e-4 wide) centred on points of its path; the pixel is `1 − f` with `f` the exact fraction
/// of the shutter the point is covered. Pooled z over the points, with the exact variance of
/// jittered times (`stratified_count_variance`: only the strata holding an end of the covered
/// interval vary; the binomial variance would be conservative and its p-values not uniform).
pub(super) fn shutter(ctx: &Ctx) -> Case {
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
