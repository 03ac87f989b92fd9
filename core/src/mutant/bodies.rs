//! The wrong implementations that some mutants swap in, kept out of the production files.
//! Compiled only with the `mutants` feature.

use crate::math::Ray;
use glam::DVec3;

/// `sphere-naive`: the textbook f32 quadratic `(−b ± √(b² − 4ac))/2a` for a sphere of centre
/// `center` and radius `radius`. Loses the near root to cancellation for distant origins and
/// misses grazing hits (what `Sphere::roots`' stable f64 form exists to avoid).
#[cold]
pub(crate) fn sphere_roots_naive(center: DVec3, radius: f64, ray: &Ray) -> Option<(f64, f64)> {
    let f = ray.origin - center.as_vec3a();
    let d = ray.dir;
    let r = radius as f32;
    let (a, b, c) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - r * r);
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some((((-b - s) / (2.0 * a)) as f64, ((-b + s) / (2.0 * a)) as f64))
}
