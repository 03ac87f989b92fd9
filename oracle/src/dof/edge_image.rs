//! The exact image of a defocused straight edge: a half-plane lying in a plane perpendicular to
//! a perspective thin-lens camera's forward axis (docs/conventions.md, "Raster and camera").
//!
//! Formula (FCG 13.4.3, the thin lens as a disk or square of ray origins all passing through
//! the pinhole ray's point on the focus plane; pbrt-v4 §5.2.3, the same camera with its lens
//! sample): an image point `w = (u, v)` sees a scene point of pinhole image `q` at depth `z`
//! through lens offset `ℓ` iff `q = w − k ℓ`, `k = 1/F − 1/z` (derived in [`super`]). The
//! half-plane's pinhole image is the half-plane `m·q ≥ c` ([`image_edge`]: a plane at constant
//! depth `z` projects by the similarity `q = ((p − eye)·right, (p − eye)·up')/z`, so its straight
//! edge stays straight), and the fraction of the lens through which `w` sees it is
//! [`ThinLens::edge_spread`] at `delta = m·w − c`. A pixel's expected value is that fraction
//! box-filtered over the pixel's raster square ([`ThinLens::pixel_edge_spread`]); a pixel whose
//! every point is farther than the blur's half-extent from the edge's image is exactly 0 or 1.
//!
//! The tests trace the lens rays in 3-D (origin on the lens, through the focus point, to the
//! plane, inside or outside the world half-plane) by Monte Carlo, independently of the image
//! line and the edge-spread formulas.

use super::{LensShape, RasterCamera, ThinLens};
use crate::antialias::Rect;
use crate::quadrature::V3;

/// A perspective camera as docs/conventions.md defines it: `forward = normalize(look_at − eye)`,
/// `right = normalize(forward × up)`, `up' = right × forward`, the raster map of `raster`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub eye: V3,
    pub look_at: V3,
    pub up: V3,
    pub raster: RasterCamera,
}

impl View {
    /// `[forward, right, up']`, or `None` when `look_at = eye` or `up` is parallel to forward.
    pub fn basis(&self) -> Option<[V3; 3]> {
        let f = (self.look_at - self.eye).normalized()?;
        let r = f.cross(self.up).normalized()?;
        Some([f, r, r.cross(f)])
    }
}

/// A half-plane: bounded by the line through `point` along `dir`, on the side of `inside` (the
/// three in one plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    pub point: V3,
    pub dir: V3,
    pub inside: V3,
}

/// A half-plane's pinhole image `m·q ≥ c` (`m` unit, in image-plane units) at depth `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageEdge {
    pub m: [f64; 2],
    pub c: f64,
    pub z: f64,
}

/// The pinhole image of `hp` seen by `view`. Errors when the view's basis is degenerate, the
/// half-plane is degenerate, its plane is not perpendicular to forward (to 10⁻¹² in the unit
/// normals' cross product: the exact image needs one depth) or not in front of the eye.
pub fn image_edge(view: &View, hp: &HalfPlane) -> Result<ImageEdge, &'static str> {
    let [f, r, u] = view.basis().ok_or("degenerate camera basis")?;
    let n = hp
        .dir
        .cross(hp.inside - hp.point)
        .normalized()
        .ok_or("degenerate half-plane")?;
    if n.cross(f).length() > 1e-12 {
        return Err("the half-plane's plane is not perpendicular to the view's forward axis");
    }
    let z = (hp.point - view.eye).dot(f);
    if z <= 0.0 {
        return Err("the half-plane is not in front of the eye");
    }
    let uv = |p: V3| {
        let d = p - view.eye;
        [d.dot(r) / z, d.dot(u) / z]
    };
    let t = [hp.dir.dot(r), hp.dir.dot(u)];
    let len = t[0].hypot(t[1]);
    let mut m = [-t[1] / len, t[0] / len];
    let q0 = uv(hp.point);
    let qi = uv(hp.inside);
    if m[0] * (qi[0] - q0[0]) + m[1] * (qi[1] - q0[1]) < 0.0 {
        m = [-m[0], -m[1]];
    }
    Ok(ImageEdge {
        m,
        c: m[0] * q0[0] + m[1] * q0[1],
        z,
    })
}

/// The defocused image of a half-plane through a thin lens: [`DefocusedEdge::pixel`] is the
/// box-filtered fraction of the lens through which a pixel sees the half-plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefocusedEdge {
    pub view: View,
    pub lens: ThinLens,
    pub edge: ImageEdge,
}

impl DefocusedEdge {
    /// The edge image of `hp` (errors as [`image_edge`]).
    pub fn new(view: View, lens: ThinLens, hp: &HalfPlane) -> Result<Self, &'static str> {
        Ok(DefocusedEdge {
            view,
            lens,
            edge: image_edge(&view, hp)?,
        })
    }

    /// Signed image-plane distance `m·w − c` of raster point `(x, y)` from the edge's image.
    pub fn delta(&self, x: f64, y: f64) -> f64 {
        let w = self.view.raster.to_uv(x, y);
        self.edge.m[0] * w[0] + self.edge.m[1] * w[1] - self.edge.c
    }

    /// Largest `|k m·ℓ|` over the lens (image-plane units): farther than this from the edge's
    /// image, every lens ray sees the same side. Disk: `|k|·size/2`; square:
    /// `|k|·(size/2)(|m_u| + |m_v|)`.
    pub fn half_extent(&self) -> f64 {
        let k = self.lens.blur_factor(self.edge.z).abs();
        let half = 0.5 * self.lens.size;
        match self.lens.shape {
            LensShape::Disk => k * half,
            LensShape::Square => k * half * (self.edge.m[0].abs() + self.edge.m[1].abs()),
        }
    }

    /// Pixel `(i, j)`'s covered fraction: exactly 1 (or 0) when its four corners are all more
    /// than [`half_extent`](Self::half_extent) inside (outside) the edge's image (`delta` is
    /// affine in raster coordinates, so its extremes are at corners), else the box-filtered
    /// edge spread ([`ThinLens::pixel_edge_spread`], adaptive Gauss–Legendre).
    pub fn pixel(&self, i: u32, j: u32) -> f64 {
        let (x, y) = (f64::from(i), f64::from(j));
        let d = [
            self.delta(x, y),
            self.delta(x + 1.0, y),
            self.delta(x, y + 1.0),
            self.delta(x + 1.0, y + 1.0),
        ];
        let h = self.half_extent();
        if d.iter().all(|&v| v >= h) {
            return 1.0;
        }
        if d.iter().all(|&v| v <= -h) {
            return 0.0;
        }
        self.lens.pixel_edge_spread(
            &self.view.raster,
            Rect::pixel(i, j),
            self.edge.z,
            self.edge.m,
            self.edge.c,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    fn view() -> View {
        View {
            eye: V3::new(0.2, 0.1, 5.0),
            look_at: V3::new(0.2, 0.1, 0.0),
            up: V3::new(0.1, 1.0, 0.0),
            raster: RasterCamera {
                width: 40,
                height: 32,
                vfov_deg: 40.0,
            },
        }
    }

    fn half_plane() -> HalfPlane {
        HalfPlane {
            point: V3::new(-0.9, 1.0, 0.0),
            dir: V3::new(0.3, -1.0, 0.0),
            inside: V3::new(-3.0, 0.0, 0.0),
        }
    }

    /// The lens ray of raster point `(x, y)` and lens sample `xi`, built in 3-D from
    /// docs/conventions.md's words (not from the image-plane derivation), traced to the plane
    /// `z = 0`: whether it lands in the world half-plane.
    fn traced(v: &View, lens: &ThinLens, hp: &HalfPlane, x: f64, y: f64, xi: [f64; 2]) -> bool {
        let [f, r, u] = v.basis().unwrap();
        let w = v.raster.to_uv(x, y);
        let l = match lens.shape {
            LensShape::Disk => {
                let (rad, phi) = (
                    0.5 * lens.size * xi[0].sqrt(),
                    std::f64::consts::TAU * xi[1],
                );
                [rad * phi.cos(), rad * phi.sin()]
            }
            LensShape::Square => [(xi[0] - 0.5) * lens.size, (xi[1] - 0.5) * lens.size],
        };
        let focus = v.eye + (f + r * w[0] + u * w[1]) * lens.focus_distance;
        let o = v.eye + r * l[0] + u * l[1];
        let d = focus - o;
        let t = -o.z / d.z; // the half-plane lies in z = 0
        let p = o + d * t;
        let n = hp.dir.cross(hp.inside - hp.point);
        hp.dir.cross(p - hp.point).dot(n) >= 0.0
    }

    #[test]
    fn the_image_edge_passes_through_the_edges_images_and_faces_inside() {
        let v = view();
        let hp = half_plane();
        let e = image_edge(&v, &hp).unwrap();
        let [f, r, u] = v.basis().unwrap();
        for p in [hp.point, hp.point + hp.dir * 2.5, hp.inside] {
            let d = p - v.eye;
            let z = d.dot(f);
            assert!((z - 5.0).abs() < 1e-12);
            let s = e.m[0] * d.dot(r) / z + e.m[1] * d.dot(u) / z - e.c;
            if p == hp.inside {
                assert!(s > 0.1, "{s}");
            } else {
                assert!(s.abs() < 1e-14, "{s}");
            }
        }
        let mut tilted = hp;
        tilted.inside.z = 0.1;
        assert!(image_edge(&v, &tilted).is_err());
        let mut behind = hp;
        for p in [&mut behind.point, &mut behind.inside] {
            p.z = 6.0;
        }
        assert!(image_edge(&v, &behind).is_err());
    }

    /// Monte Carlo over the pixel and the lens (independent uniform samples, traced in 3-D)
    /// against [`DefocusedEdge::pixel`]: `N` rays per pixel, so a covered fraction's standard
    /// error is `≤ 0.5/√N`; the tolerance is 5 of them (the seed is fixed).
    #[test]
    fn pixels_agree_with_lens_rays_traced_in_3d() {
        const N: usize = 1 << 17;
        let tol = 5.0 * 0.5 / (N as f64).sqrt();
        let v = view();
        let hp = half_plane();
        let mut s = 11u64;
        for shape in [LensShape::Disk, LensShape::Square] {
            let lens = ThinLens {
                shape,
                size: 0.8,
                focus_distance: 2.5,
            };
            let img = DefocusedEdge::new(v, lens, &hp).unwrap();
            let (mut partial, mut whole) = (0, 0);
            for j in (0..32).step_by(5) {
                for i in 0..40 {
                    let exact = img.pixel(i, j);
                    if exact > 0.0 && exact < 1.0 {
                        partial += 1;
                        if i % 3 != 0 {
                            continue;
                        }
                    } else {
                        whole += 1;
                        if i % 7 != 0 {
                            continue;
                        }
                    }
                    let hits = (0..N)
                        .filter(|_| {
                            let (x, y) = (
                                f64::from(i) + splitmix(&mut s),
                                f64::from(j) + splitmix(&mut s),
                            );
                            traced(&v, &lens, &hp, x, y, [splitmix(&mut s), splitmix(&mut s)])
                        })
                        .count();
                    let mc = hits as f64 / N as f64;
                    assert!(
                        (mc - exact).abs() < tol,
                        "{shape:?} pixel ({i}, {j}): traced {mc} vs {exact}"
                    );
                }
            }
            assert!(partial > 40 && whole > 40, "{partial} {whole}");
        }
    }

    #[test]
    fn pixels_past_the_blur_are_exactly_what_the_quadrature_gives() {
        let lens = ThinLens {
            shape: LensShape::Disk,
            size: 0.8,
            focus_distance: 2.5,
        };
        let img = DefocusedEdge::new(view(), lens, &half_plane()).unwrap();
        let mut checked = 0;
        for j in 0..32 {
            for i in 0..40 {
                let v = img.pixel(i, j);
                if v == 0.0 || v == 1.0 {
                    let q = lens.pixel_edge_spread(
                        &img.view.raster,
                        Rect::pixel(i, j),
                        img.edge.z,
                        img.edge.m,
                        img.edge.c,
                    );
                    assert!((q - v).abs() < 1e-12, "({i}, {j}): {q} vs {v}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 300, "{checked}");
    }
}
