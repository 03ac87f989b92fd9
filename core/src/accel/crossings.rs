//! Every crossing of a solid's boundary along a whole line, for CSG: the leaf shapes' own
//! crossings, and the triangles' found by a traversal from an origin moved back before the
//! accelerator's bounds.

use super::traverse::{TraversalRay, traverse};
use super::{Accel, Hit, Shape, leaf_range};
use crate::geometry::WatertightRay;
use crate::math::Ray;

impl Accel {
    /// Every boundary crossing `(t, entering, hit)` of this accelerator's solids along the whole
    /// line through the ray (negative t included), for CSG. Triangles count as entering when
    /// the ray meets their front (outward, counter-clockwise) side.
    pub(crate) fn crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        for k in 0..self.prims.len() {
            let mut local = Vec::new();
            match self.prims[k].shape {
                Shape::Instance(i) => {
                    let inst = &self.instances[i as usize];
                    inst.def.crossings(&inst.ray_to_object(ray), &mut local);
                }
                Shape::Csg(i) => self.csgs[i as usize].crossings(ray, &mut local),
                Shape::Triangle(_) => continue,
                s => s.leaf_crossings(ray, &mut local),
            }
            out.extend(
                local
                    .into_iter()
                    .map(|(t, e, h)| (t, e, h.prepend(k as u32))),
            );
        }
        self.triangle_crossings(ray, out);
    }

    /// Triangle crossings along the whole line: the origin is moved back before the bounds
    /// (the watertight test only reports t > 0), and t is shifted back afterwards.
    fn triangle_crossings(&self, ray: &Ray, out: &mut Vec<(f32, bool, Hit)>) {
        let Some(bvh) = &self.bvh else { return };
        if !self.prims[..self.bounded]
            .iter()
            .any(|p| matches!(p.shape, Shape::Triangle(_)))
        {
            return;
        }
        let b = self.bounds;
        let d = ray.dir.as_dvec3();
        let o = ray.origin.as_dvec3();
        let mut t_lo = f64::INFINITY;
        for c in [b.min.as_dvec3(), b.max.as_dvec3()] {
            for axis in 0..3 {
                if d[axis] != 0.0 {
                    t_lo = t_lo.min((c[axis] - o[axis]) / d[axis]);
                }
            }
        }
        let extent = (b.max - b.min).length() as f64 / d.length().max(f64::MIN_POSITIVE);
        let shift = if t_lo.is_finite() {
            t_lo.min(0.0) - extent - 1.0
        } else {
            0.0
        };
        let shifted = Ray::new((o + shift * d).as_vec3a(), ray.dir).with_time(ray.time);
        let wr = WatertightRay::new(&shifted);
        let tr = TraversalRay::new(&shifted);
        traverse::<false>(bvh, &tr, 0.0, f32::INFINITY, &mut |leaf, t_max| {
            for id in leaf_range(bvh, leaf) {
                if let Shape::Triangle(tri) = self.prims[id].shape
                    && let Some(h) = tri.intersect(&wr, f32::INFINITY)
                {
                    let t = (h.t as f64 + shift) as f32;
                    let entering = tri.cross().dot(ray.dir) < 0.0;
                    out.push((t, entering, Hit::leaf(t, h.b1, h.b2).prepend(id as u32)));
                }
            }
            t_max
        });
    }
}
