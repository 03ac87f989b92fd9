//! The rendered image: per-pixel mean radiance and variance of the mean, in f64.

use super::PixelStats;
use glam::DVec3;

#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Row-major, row 0 at the top.
    pub mean: Vec<DVec3>,
    pub var_of_mean: Vec<DVec3>,
    /// Samples that came out NaN or infinite and were dropped (a bug if ever nonzero).
    pub non_finite: u64,
}

impl Film {
    pub fn from_rows(width: u32, height: u32, rows: Vec<Vec<PixelStats>>) -> Self {
        let n = width as usize * height as usize;
        let mut f = Film {
            width,
            height,
            mean: Vec::with_capacity(n),
            var_of_mean: Vec::with_capacity(n),
            non_finite: 0,
        };
        for p in rows.into_iter().flatten() {
            f.mean.push(p.mean);
            f.var_of_mean.push(p.var_of_mean);
            f.non_finite += p.non_finite as u64;
        }
        assert_eq!(f.mean.len(), n);
        f
    }

    pub fn pixel(&self, i: u32, j: u32) -> DVec3 {
        self.mean[(j * self.width + i) as usize]
    }

    /// Mean over all pixels and channels.
    pub fn average(&self) -> f64 {
        let s: f64 = self.mean.iter().map(|p| p.x + p.y + p.z).sum();
        s / (3.0 * self.mean.len() as f64)
    }
}
