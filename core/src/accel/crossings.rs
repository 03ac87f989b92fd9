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
        if !self.prims[..self.in_tree]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Triangle;
    use crate::primitive::Prim;
    use glam::{Vec3A, vec3a};

    /// A closed tetrahedron (outward, counter-clockwise faces) from the corners `0, x, y, z`.
    fn tetra() -> Accel {
        let v = [Vec3A::ZERO, Vec3A::X, Vec3A::Y, Vec3A::Z];
        let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        Accel::build(
            faces
                .iter()
                .enumerate()
                .map(|(i, f)| Prim {
                    shape: Shape::Triangle(Triangle::new(v[f[0]], v[f[1]], v[f[2]])),
                    material: 0,
                    object: 0,
                    index: i as u32,
                })
                .collect(),
        )
    }

    /// Every crossing of the whole line, before the origin as after it, whatever the
    /// direction's length: the line x = y = 0.2 along z enters the tetrahedron at z = 0 and
    /// leaves it at z = 0.6.
    #[test]
    fn triangle_crossings_cover_the_whole_line() {
        let acc = tetra();
        let cases = [
            (-3.0f32, 1.0f32),
            (5.0, 0.01),
            (0.3, 100.0),
            (40.0, 0.5),
            (-0.001, 0.01),
            (0.3, 0.01),
        ];
        for (oz, len) in cases {
            let ray = Ray::new(vec3a(0.2, 0.2, oz), vec3a(0.0, 0.0, len));
            let mut out = Vec::new();
            acc.crossings(&ray, &mut out);
            let mut got: Vec<(f32, bool)> =
                out.iter().map(|(t, e, _)| (oz + t * len, *e)).collect();
            got.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert_eq!(got.len(), 2, "origin z {oz}, |d| {len}: {got:?}");
            assert!((got[0].0 - 0.0).abs() < 1e-4 && got[0].1, "{got:?}");
            assert!((got[1].0 - 0.6).abs() < 1e-4 && !got[1].1, "{got:?}");
        }
    }
}
