//! Instances (FCG 13.2): a shared definition seen through an affine transform `M`. Rays go to
//! object space by `M⁻¹` without renormalising the direction, so t is the same in both spaces;
//! normals come back by the inverse transpose `(M⁻¹)ᵀ`, then are renormalised.

use crate::accel::Accel;
use crate::geometry::{Aabb, SurfacePoint, aabb_from_f64};
use crate::math::{Ray, gamma};
use crate::mutant::{self, Mutant};
use glam::{DAffine3, DMat3, DVec3, Vec3A};
use std::sync::Arc;

#[derive(Debug, Clone)]
pub(crate) struct Instance {
    /// The shared definition (one BVH, however many instances use it).
    pub(crate) def: Arc<Accel>,
    pub(crate) to_world: DAffine3,
    pub(crate) to_object: DAffine3,
    /// `(M⁻¹)ᵀ`, the normal transform.
    normal: DMat3,
}

impl Instance {
    /// `m` must be invertible (validated when the scene is loaded).
    pub(crate) fn new(def: Arc<Accel>, m: DAffine3) -> Self {
        let inv = m.inverse();
        Instance {
            def,
            to_world: m,
            to_object: inv,
            normal: inv.matrix3.transpose(),
        }
    }

    /// World-space bounds: the transformed corners of the definition's bounds; `None` when
    /// the definition is unbounded.
    pub(crate) fn bounds(&self) -> Option<Aabb> {
        let b = self.def.total_bounds()?;
        let (lo, hi) = (b.min.as_dvec3(), b.max.as_dvec3());
        let mut wmin = DVec3::INFINITY;
        let mut wmax = DVec3::NEG_INFINITY;
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let w = self.to_world.transform_point3(c);
            wmin = wmin.min(w);
            wmax = wmax.max(w);
        }
        Some(aabb_from_f64(wmin, wmax))
    }

    /// The ray in object space: `M⁻¹a + t M⁻¹b`, direction not normalised.
    #[inline]
    pub(crate) fn ray_to_object(&self, ray: &Ray) -> Ray {
        let o = self.to_object.transform_point3(ray.origin.as_dvec3());
        let mut d = self.to_object.transform_vector3(ray.dir.as_dvec3());
        if mutant::active(Mutant::InstanceNormalizedDir) {
            d = d.normalize();
        }
        Ray {
            origin: o.as_vec3a(),
            dir: d.as_vec3a(),
            time: ray.time,
        }
    }

    /// An object-space surface point in world space. The point is transformed in f64; its error
    /// bound is the object-space bound carried through `|M|`, plus the f32 rounding of the
    /// result (`γ(2)|p|`, covering the f64 arithmetic too).
    pub(crate) fn surface_to_world(&self, sp: SurfacePoint) -> SurfacePoint {
        let p = self.to_world.transform_point3(sp.p.as_dvec3());
        let n = if mutant::active(Mutant::NormalByM) {
            self.to_world.matrix3 * sp.n.as_dvec3()
        } else {
            self.normal * sp.n.as_dvec3()
        };
        let n = if n.length_squared() > 0.0 {
            n.normalize()
        } else {
            DVec3::Z
        };
        let m = self.to_world.matrix3;
        let abs = DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        let p32 = p.as_vec3a();
        let err = (abs * sp.err.as_dvec3()).as_vec3a()
            + gamma(2) * p32.abs()
            + Vec3A::splat(f32::MIN_POSITIVE);
        SurfacePoint {
            p: p32,
            n: n.as_vec3a(),
            err,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::primitive::{Prim, Shape};

    /// World bounds hold the transformed definition: a unit sphere scaled by (2, 1, 1) and
    /// moved to (10, 0, 0) fits in [8, 12] × [−1, 1]², which must lie inside the bounds (the BVH
    /// culls an instance by them).
    #[test]
    fn bounds_hold_the_transformed_definition() {
        let def = Accel::build(vec![Prim {
            shape: Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0)),
            material: 0,
            object: 0,
            index: 0,
        }]);
        let m = DAffine3::from_translation(DVec3::new(10.0, 0.0, 0.0))
            * DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0));
        let b = Instance::new(Arc::new(def), m).bounds().expect("bounded");
        let (lo, hi) = (b.min, b.max);
        assert!(lo.x <= 8.0 && hi.x >= 12.0, "{b:?}");
        assert!(
            lo.y <= -1.0 && hi.y >= 1.0 && lo.z <= -1.0 && hi.z >= 1.0,
            "{b:?}"
        );
        assert!(lo.x > 7.9 && hi.x < 12.1, "tight: {b:?}");
    }
}
