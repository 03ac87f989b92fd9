//! `depth_of_field.edge.per_column`: the defocused-edge profile tested column by column
//! (Fisher's combination), not only pooled: lens samples correlated with pixel samples change
//! the profile's shape symmetrically, which a pooled mean cannot see (catches `lens-correlated`
//! with the square lens). The disk lens gets the same test: a wrong disk mapping (`r = ξ1`
//! instead of `√ξ1`, catching `lens-disk-linear`) sharpens the profile, darkening the columns on
//! one side of the edge and brightening those on the other, which cancels in the pooled mean
//! over columns placed symmetrically about the edge but not column by column.

use crate::validate::areas::depth_of_field::{SIZE, edge_profile, edge_scene};
use crate::validate::case::{Case, test};
use crate::validate::scenes::Pixels;
use crate::validate::stat;
use crate::validate::suite::Ctx;

/// The defocused edge of the `depth_of_field` area (`shape` lens of size 1.5 focused at 3, an
/// emitting half-plane `x ≥ 0` at distance 5, 64 × 64, jittered), tested per blurred column:
/// each column's mean over its rows (independent pixels, `reps` renders) against the exact
/// pixel-integrated edge-spread profile by a t-test, combined by Fisher's method
/// (`−2 Σ ln pᵢ ~ χ²(2C)`).
pub(super) fn dof_columns(ctx: &Ctx, shape: &str) -> Case {
    let (spp, reps) = ctx.pick((16u32, 2u64), (64, 8));
    let (profile, cols) = edge_profile(shape);
    let mut diffs: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for r in 0..reps {
        let sc = edge_scene(shape, spp, ctx.sub_seed(r));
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
            "{shape} lens: {} columns × {} rows; Fisher χ² = {fisher:.1} on {} dof; worst column {col}",
            cols.len(),
            SIZE as u64 * reps,
            2 * cols.len()
        ))
}
