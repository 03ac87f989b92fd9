//! The rendered image: per-pixel mean radiance and variance of the mean, in f64.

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
    /// Degrees of freedom of `var_of_mean` ([`crate::scene::Settings::variance_dof`]); `None`
    /// when unknown (a film not made by one render).
    pub variance_dof: Option<u32>,
}

impl Film {
    /// A black film, or an error saying how much memory it needed if that cannot be had.
    pub fn try_new(width: u32, height: u32) -> Result<Self, String> {
        let n = width as usize * height as usize;
        let zeros = || {
            let mut v: Vec<DVec3> = Vec::new();
            v.try_reserve_exact(n).map_err(|_| {
                format!(
                    "cannot allocate the {width} × {height} film: it needs {} MiB",
                    (2 * n * std::mem::size_of::<DVec3>()) >> 20
                )
            })?;
            v.resize(n, DVec3::ZERO);
            Ok::<_, String>(v)
        };
        Ok(Film {
            width,
            height,
            mean: zeros()?,
            var_of_mean: zeros()?,
            non_finite: 0,
            variance_dof: None,
        })
    }

    /// Mean over all pixels and channels.
    pub fn average(&self) -> f64 {
        let s: f64 = self.mean.iter().map(|p| p.x + p.y + p.z).sum();
        s / (3.0 * self.mean.len() as f64)
    }
}
