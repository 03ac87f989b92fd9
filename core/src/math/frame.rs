//! Orthonormal bases (FCG 2.4.6), built without branches that lose precision (Duff et al. 2017).

use glam::Vec3A;

/// An orthonormal basis `(u, v, w)` with `w` given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub u: Vec3A,
    pub v: Vec3A,
    pub(crate) w: Vec3A,
}

impl Frame {
    /// A right-handed basis with `w = normalize(w)` (Duff et al., "Building an Orthonormal
    /// Basis, Revisited", JCGT 2017). Continuous except across `w.z = 0` sign flips.
    pub fn from_w(w: Vec3A) -> Self {
        let w = w.normalize();
        let sign = 1.0f32.copysign(w.z);
        let a = -1.0 / (sign + w.z);
        let b = w.x * w.y * a;
        let u = Vec3A::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x);
        let v = Vec3A::new(b, sign + w.y * w.y * a, -w.y);
        Frame { u, v, w }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed_for_many_directions() {
        for i in 0..200 {
            let a = i as f32 * 0.7;
            let b = i as f32 * 1.3;
            let w = Vec3A::new(a.sin() * b.cos(), a.sin() * b.sin(), a.cos());
            let f = Frame::from_w(w);
            for (x, y) in [(f.u, f.v), (f.v, f.w), (f.u, f.w)] {
                assert!(x.dot(y).abs() < 1e-5);
            }
            for x in [f.u, f.v, f.w] {
                assert!((x.length() - 1.0).abs() < 1e-5);
            }
            assert!((f.u.cross(f.v) - f.w).length() < 1e-4);
        }
    }
}
