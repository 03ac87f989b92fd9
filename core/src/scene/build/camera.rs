//! The camera: its checks (a viewing direction, an `up` off it, field of view or view height,
//! lens and shutter in range), then the runtime [`Camera`].

use super::checks::{
    PARALLEL_TOLERANCE, err, num, positive, show, show_v, sin_between, unit, vec3,
};
use crate::camera::Camera;
use crate::scene::format::{CameraDesc, Projection, SceneError};

/// Checks the camera and builds it for an image of `width × height` pixels.
pub(super) fn camera(c: &CameraDesc, width: u32, height: u32) -> Result<Camera, SceneError> {
    vec3("camera.eye", &c.eye)?;
    vec3("camera.look_at", &c.look_at)?;
    vec3("camera.up", &c.up)?;
    let forward = std::array::from_fn(|i| c.look_at[i] - c.eye[i]);
    if unit(&forward).is_none() {
        return Err(err(
            "camera.look_at",
            "equals camera.eye, so the camera has no viewing direction",
        ));
    }
    if unit(&c.up).is_none() {
        return Err(err("camera.up", "must not be the zero vector"));
    }
    if sin_between(&forward, &c.up) <= PARALLEL_TOLERANCE {
        let message = format!(
            "{} is parallel to the viewing direction look_at − eye = {}; choose another up",
            show_v(&c.up),
            show_v(&forward)
        );
        return Err(err("camera.up", message));
    }
    let vfov = num("camera.vfov", c.vfov)?;
    if c.projection == Projection::Perspective && !(vfov > 0.0 && vfov < 180.0) {
        let message = format!(
            "must be between 0 and 180 degrees (exclusive); got {}",
            show(vfov)
        );
        return Err(err("camera.vfov", message));
    }
    if c.projection == Projection::Orthographic {
        positive("camera.height", c.height, "the orthographic view height")?;
    }
    if let Some(lens) = &c.lens {
        if num("camera.lens.size", lens.size)? < 0.0 {
            return Err(err(
                "camera.lens.size",
                format!("must not be negative; got {}", show(lens.size)),
            ));
        }
        positive(
            "camera.lens.focus_distance",
            lens.focus_distance,
            "the focus distance",
        )?;
    }
    if let Some([t0, t1]) = c.shutter {
        num("camera.shutter[0]", t0)?;
        num("camera.shutter[1]", t1)?;
        if t0 > t1 {
            let message = format!(
                "opens at {} after it closes at {}; need t0 ≤ t1",
                show(t0),
                show(t1)
            );
            return Err(err("camera.shutter", message));
        }
    }
    Ok(Camera::new(c, width, height))
}
