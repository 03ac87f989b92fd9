//! Lights: each kind's checks and its runtime [`Light`], in one match.

use super::checks::{MAX_GRID_N, edges, err, nonnegative, vec3};
use super::materials::v3;
use crate::geometry::Parallelogram;
use crate::light::{AreaLight, Light};
use crate::scene::format::{LightDesc, SceneError, ShadowKind};
use glam::DVec3;

/// Checks a light (finite positions, non-negative emission, parallelogram edges with area, a
/// `grid_n` exactly when the shadows are `grid`) and converts it to the tracer's [`Light`].
pub(super) fn light(path: &str, l: &LightDesc) -> Result<Light, SceneError> {
    Ok(match *l {
        LightDesc::Point {
            position,
            intensity,
        } => {
            vec3(&format!("{path}.position"), &position)?;
            nonnegative(&format!("{path}.intensity"), &intensity)?;
            Light::Point {
                position: DVec3::from(position).as_vec3a(),
                intensity: v3(intensity),
            }
        }
        LightDesc::Parallelogram {
            corner,
            edge_a,
            edge_b,
            radiance,
            two_sided,
            shadow,
            grid_n,
        } => {
            vec3(&format!("{path}.corner"), &corner)?;
            edges(path, &edge_a, &edge_b)?;
            nonnegative(&format!("{path}.radiance"), &radiance)?;
            let p = format!("{path}.grid_n");
            let grid = match (shadow, grid_n) {
                (ShadowKind::Grid, None) => {
                    return Err(err(p, "required when \"shadow\" is \"grid\""));
                }
                (ShadowKind::Grid, Some(0)) => return Err(err(p, "must be at least 1")),
                (ShadowKind::Grid, Some(n)) if n > MAX_GRID_N => {
                    return Err(err(p, format!("{n} exceeds the limit of {MAX_GRID_N}")));
                }
                (ShadowKind::Grid, Some(n)) => Some(n),
                (ShadowKind::Distribution, Some(_)) => {
                    return Err(err(
                        p,
                        "only meaningful with \"shadow\": \"grid\"; remove it or set the shadow",
                    ));
                }
                (ShadowKind::Distribution, None) => None,
            };
            Light::Area(AreaLight::new(
                Parallelogram::new(corner.into(), edge_a.into(), edge_b.into()),
                v3(radiance),
                two_sided,
                grid,
            ))
        }
    })
}
