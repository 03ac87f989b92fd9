//! Cameras per docs/conventions.md's raster convention (FCG 4.3, 13.4.3): perspective or orthographic,
//! optionally a thin lens, and a shutter interval.

use crate::math::Ray;
use crate::scene::format::{CameraDesc, LensShape, Projection};
use glam::{DVec3, Vec2, Vec3A};

/// A thin lens: aperture shape and size (side or diameter), and the focus distance along
/// `forward`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lens {
    pub shape: LensShape,
    pub size: f32,
    pub focus_distance: f32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub(crate) projection: Projection,
    pub(crate) eye: Vec3A,
    pub forward: Vec3A,
    pub(crate) right: Vec3A,
    pub(crate) up: Vec3A,
    /// `tan(vfov/2)` (perspective) or `height/2` (orthographic).
    pub(crate) s: f32,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) lens: Option<Lens>,
    /// `[t0, t1]`; `None` for a static camera (all rays at time 0).
    pub(crate) shutter: Option<[f32; 2]>,
}

impl Camera {
    /// Build from a validated description (eye ≠ look_at, up not parallel to forward).
    pub(crate) fn new(desc: &CameraDesc, width: u32, height: u32) -> Self {
        let eye = DVec3::from(desc.eye);
        let forward = (DVec3::from(desc.look_at) - eye).normalize();
        use crate::mutant::{Mutant, active};
        let (right, up) = if active(Mutant::CameraRightFlipped) {
            let right = DVec3::from(desc.up).cross(forward).normalize();
            (right, forward.cross(right))
        } else {
            let right = forward.cross(DVec3::from(desc.up)).normalize();
            (right, right.cross(forward))
        };
        let s = match desc.projection {
            Projection::Perspective if active(Mutant::VfovFullAngle) => {
                desc.vfov.to_radians().tan()
            }
            Projection::Perspective => (desc.vfov.to_radians() / 2.0).tan(),
            Projection::Orthographic if active(Mutant::OrthoHeightFull) => desc.height,
            Projection::Orthographic => desc.height / 2.0,
        };
        Camera {
            projection: desc.projection,
            eye: eye.as_vec3a(),
            forward: forward.as_vec3a(),
            right: right.as_vec3a(),
            up: up.as_vec3a(),
            s: s as f32,
            width,
            height,
            lens: desc.lens.as_ref().map(|l| Lens {
                shape: l.shape,
                size: l.size as f32,
                focus_distance: l.focus_distance as f32,
            }),
            shutter: desc.shutter.map(|[a, b]| [a as f32, b as f32]),
        }
    }

    /// Image-plane coordinates `(u, v)` of raster point `(x, y)`:
    /// `u = (2x/W − 1)(W/H)s`, `v = (1 − 2y/H)s`.
    #[inline]
    pub(crate) fn uv(&self, x: f32, y: f32) -> (f32, f32) {
        let w = self.width as f32;
        let h = self.height as f32;
        (
            (2.0 * x / w - 1.0) * (w / h) * self.s,
            (1.0 - 2.0 * y / h) * self.s,
        )
    }

    /// The pinhole ray through raster point `(x, y)` (direction not normalised).
    #[inline]
    pub(crate) fn pinhole_ray(&self, x: f32, y: f32) -> Ray {
        let (u, v) = self.uv(x, y);
        match self.projection {
            Projection::Perspective => {
                Ray::new(self.eye, self.forward + u * self.right + v * self.up)
            }
            Projection::Orthographic => {
                Ray::new(self.eye + u * self.right + v * self.up, self.forward)
            }
        }
    }

    /// The camera ray for raster point `(x, y)`, lens sample `lens ∈ [0,1)²` (ignored without a
    /// lens) and shutter sample `time ∈ [0,1)` (ignored without a shutter).
    ///
    /// Thin lens: the ray starts at a point of the aperture (square of side `size`, or disk of
    /// diameter `size`, centred at the pinhole origin in the right/up plane) and passes through
    /// the point where the pinhole ray meets the plane at `focus_distance` along `forward`.
    #[inline]
    pub(crate) fn ray(&self, x: f32, y: f32, lens: Vec2, time: f32) -> Ray {
        let mut ray = self.pinhole_ray(x, y);
        if let Some(l) = &self.lens {
            let (a, b) = lens_offset(l, lens);
            if crate::mutant::active(crate::mutant::Mutant::LensFocusAfterOffset) {
                // The focus point taken from the moved origin: every lens ray stays parallel
                // to the pinhole ray.
                ray.origin += a * self.right + b * self.up;
                let focus = ray.at(l.focus_distance / ray.dir.dot(self.forward));
                ray.dir = focus - ray.origin;
            } else {
                let focus = ray.at(l.focus_distance / ray.dir.dot(self.forward));
                ray.origin += a * self.right + b * self.up;
                ray.dir = focus - ray.origin;
            }
        }
        if let Some([t0, t1]) = self.shutter {
            ray.time = if crate::mutant::active(crate::mutant::Mutant::ShutterUnscaled) {
                time
            } else {
                t0 + time * (t1 - t0)
            };
        }
        ray
    }
}

/// Offset on the aperture, in (right, up) units, for a sample of the unit square. The disk
/// uses the polar map `r = (size/2)√ξ1, φ = 2πξ2`, which is uniform in area.
pub fn lens_offset(lens: &Lens, xi: Vec2) -> (f32, f32) {
    match lens.shape {
        LensShape::Square => ((xi.x - 0.5) * lens.size, (xi.y - 0.5) * lens.size),
        LensShape::Disk => {
            let r = if crate::mutant::active(crate::mutant::Mutant::LensDiskLinear) {
                0.5 * lens.size * xi.x
            } else if crate::mutant::active(crate::mutant::Mutant::LensDiskSizeAsRadius) {
                lens.size * xi.x.sqrt()
            } else {
                0.5 * lens.size * xi.x.sqrt()
            };
            let phi = std::f32::consts::TAU * xi.y;
            (r * phi.cos(), r * phi.sin())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(projection: Projection) -> Camera {
        let desc: CameraDesc = serde_json::from_str(&format!(
            r#"{{"projection": "{}", "eye": [0,0,5], "look_at": [0,0,0], "vfov": 90, "height": 4}}"#,
            match projection {
                Projection::Perspective => "perspective",
                Projection::Orthographic => "orthographic",
            }
        ))
        .unwrap();
        Camera::new(&desc, 200, 100)
    }

    #[test]
    fn raster_corners_map_to_the_image_plane_edges() {
        let c = cam(Projection::Perspective);
        let (u, v) = c.uv(0.0, 0.0);
        assert!((u + 2.0).abs() < 1e-6 && (v - 1.0).abs() < 1e-6);
        let (u, v) = c.uv(200.0, 100.0);
        assert!((u - 2.0).abs() < 1e-6 && (v + 1.0).abs() < 1e-6);
    }

    #[test]
    fn perspective_rays_start_at_eye_and_right_is_plus_x() {
        let c = cam(Projection::Perspective);
        let r = c.pinhole_ray(200.0, 50.0);
        assert_eq!(r.origin, Vec3A::new(0.0, 0.0, 5.0));
        assert!((r.dir - Vec3A::new(2.0, 0.0, -1.0)).length() < 1e-6);
    }

    #[test]
    fn orthographic_rays_are_parallel_and_offset() {
        let c = cam(Projection::Orthographic);
        let r = c.pinhole_ray(100.0, 0.0);
        assert!((r.origin - Vec3A::new(0.0, 2.0, 5.0)).length() < 1e-6);
        assert_eq!(r.dir, Vec3A::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn lens_rays_meet_the_pinhole_ray_on_the_focus_plane() {
        let mut c = cam(Projection::Perspective);
        c.lens = Some(Lens {
            shape: LensShape::Disk,
            size: 0.5,
            focus_distance: 3.0,
        });
        let pin = c.pinhole_ray(37.0, 81.0);
        let focus = pin.at(3.0 / pin.dir.dot(c.forward));
        for xi in [Vec2::new(0.1, 0.9), Vec2::new(0.7, 0.2)] {
            let r = c.ray(37.0, 81.0, xi, 0.0);
            let t = (focus - r.origin).dot(r.dir) / r.dir.length_squared();
            assert!((r.at(t) - focus).length() < 1e-5);
            assert!((r.origin - c.eye).length() <= 0.25 + 1e-6);
        }
    }
}
