//! Thin-lens depth of field for docs/conventions.md's camera: circle of confusion and the exact
//! edge-spread profile of a defocused straight edge, for square and disk lenses.
//!
//! Derivation (perspective camera; `forward`, `right`, `up` orthonormal). The pinhole ray of
//! image-plane point `w = (u, v)` has direction `d = forward + u·right + v·up`, so it meets the
//! focus plane (depth `F = focus_distance` along `forward`) at `P = eye + F d`. A lens ray starts
//! at `eye + ℓ_x right + ℓ_y up` (`ℓ` on the lens: the square `[−size/2, size/2]²` or the disk of
//! diameter `size`) and passes through `P`; at depth `z` it is at
//! `eye + z forward + (z w + (1 − z/F) ℓ)` in (right, up), whose pinhole image coordinate is
//!
//! `q = w − k ℓ`, with `k = 1/F − 1/z` (units: uv per unit of lens offset).
//!
//! So an object point at depth `z` with pinhole coordinate `q` is seen by the image points
//! `w = q + k ℓ`: the lens shape scaled by `|k|` (and point-mirrored when `z < F`). Its circle of
//! confusion in the normalised image-plane units `u, v` of docs/conventions.md's raster convention has
//! diameter (disk) or side (square) `size·|z − F| / (z F)`; in pixels multiply by `H/(2s)`
//! (`s = tan(vfov/2)`), since `du/dx = dv/dy (in magnitude) = 2s/H`. This is the classic
//! `size·|z − F|/z` blur on the focus plane, divided by `F` to bring it to unit distance.

pub mod edge_image;

use crate::antialias::{Rect, disk_halfplane_area, rect_halfplane_area};
use crate::quadrature::{GaussLegendre, V3, integrate_adaptive};

/// Lens aperture shapes of docs/conventions.md's thin lens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LensShape {
    /// Square of side `size`, axis-aligned with (right, up).
    Square,
    /// Disk of diameter `size`.
    Disk,
}

/// A thin lens: shape, `size` (side or diameter, world units) and `focus_distance` along forward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinLens {
    pub shape: LensShape,
    pub size: f64,
    pub focus_distance: f64,
}

/// docs/conventions.md's raster-to-image-plane map for a perspective camera:
/// `u = (2x/W − 1)(W/H) s`, `v = (1 − 2y/H) s`, `s = tan(vfov/2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterCamera {
    pub width: u32,
    pub height: u32,
    pub vfov_deg: f64,
}

impl RasterCamera {
    /// `s = tan(vfov/2)`.
    pub fn s(&self) -> f64 {
        (0.5 * self.vfov_deg.to_radians()).tan()
    }
    /// Raster point `(x, y)` to image-plane `(u, v)`.
    pub fn to_uv(&self, x: f64, y: f64) -> [f64; 2] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        [
            (2.0 * x / w - 1.0) * (w / h) * self.s(),
            (1.0 - 2.0 * y / h) * self.s(),
        ]
    }
    /// Image-plane `(u, v)` to raster `(x, y)` (inverse of `to_uv`).
    pub fn to_raster(&self, u: f64, v: f64) -> [f64; 2] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        [
            (u / ((w / h) * self.s()) + 1.0) * w / 2.0,
            (1.0 - v / self.s()) * h / 2.0,
        ]
    }
    /// Image-plane units per pixel: `2s/H` (the same along u and v).
    pub fn uv_per_pixel(&self) -> f64 {
        2.0 * self.s() / f64::from(self.height)
    }
}

/// Pinhole image coordinates and depth of a world point: `z = (p − eye)·forward`,
/// `u = (p − eye)·right / z`, `v = (p − eye)·up / z` (`None` for `z ≤ 0`, behind the camera).
pub fn pinhole_uv(eye: V3, forward: V3, right: V3, up: V3, p: V3) -> Option<([f64; 2], f64)> {
    let d = p - eye;
    let z = d.dot(forward);
    (z > 0.0).then(|| ([d.dot(right) / z, d.dot(up) / z], z))
}

impl ThinLens {
    /// The signed blur factor `k = 1/F − 1/z`: image points `w = q + k ℓ` see the depth-`z` point
    /// whose pinhole coordinate is `q`, through lens point `ℓ`.
    pub fn blur_factor(&self, z: f64) -> f64 {
        1.0 / self.focus_distance - 1.0 / z
    }

    /// Circle of confusion of a point at depth `z > 0` in image-plane (u, v) units: diameter of
    /// the blur disk or side of the blur square, `size·|z − F| / (z F)`.
    pub fn circle_of_confusion(&self, z: f64) -> f64 {
        self.size * (z - self.focus_distance).abs() / (z * self.focus_distance)
    }

    /// Fraction of the lens aperture through which an image point sees the covered side of a
    /// straight edge lying in the plane at depth `z` (perpendicular to forward).
    ///
    /// The edge's pinhole image is the line `m·q = c` (m a unit normal in (u, v), pointing into
    /// the covered side `m·q ≥ c`), and `delta = m·w − c` is the signed image-plane distance of the
    /// image point `w` from it (positive on the covered side). Lens point `ℓ` sees the covered
    /// side iff `m·(w − kℓ) ≥ c`, i.e. `k (m·ℓ) ≤ delta`; so the fraction is
    /// * disk: `A(delta/|k|)/(π R²)` with `R = size/2` and `A(h) = R²(asin(h/R) + (h/R)sqrt(1−(h/R)²) + π/2)`
    ///   the area of the disk on one side of a chord at distance `h` (`antialias::disk_halfplane_area`);
    /// * square: `area([−size/2, size/2]² ∩ {ℓ : −k m·ℓ ≥ −delta}) / size²` (`antialias::rect_halfplane_area`).
    ///
    /// In focus (`k = 0`) or for a pinhole (`size = 0`) it is the step `delta ≥ 0`.
    pub fn edge_spread(&self, z: f64, m: [f64; 2], delta: f64) -> f64 {
        let k = self.blur_factor(z);
        if k == 0.0 || self.size <= 0.0 {
            return if delta >= 0.0 { 1.0 } else { 0.0 };
        }
        let half = 0.5 * self.size;
        match self.shape {
            LensShape::Disk => {
                disk_halfplane_area(half, delta / k.abs()) / (std::f64::consts::PI * half * half)
            }
            LensShape::Square => {
                let sq = Rect::new(-half, -half, half, half);
                rect_halfplane_area(sq, [-k * m[0], -k * m[1]], -delta) / (self.size * self.size)
            }
        }
        .clamp(0.0, 1.0)
    }

    /// Box-filtered expected value of raster pixel `pixel` (raster coordinates) across the
    /// defocused edge `m·q = c` at depth `z`: `∫_pixel edge_spread(z, m, m·w(x, y) − c) dx dy / area`,
    /// by nested adaptive Gauss–Legendre quadrature (the integrand is continuous once `k ≠ 0`;
    /// an in-focus edge is a step, for which use `antialias::rect_halfplane_area` instead).
    /// Multiply by the radiance difference and add the uncovered radiance for a pixel value.
    pub fn pixel_edge_spread(
        &self,
        cam: &RasterCamera,
        pixel: Rect,
        z: f64,
        m: [f64; 2],
        c: f64,
    ) -> f64 {
        let rule = GaussLegendre::new(8);
        let f = |x: f64, y: f64| {
            let w = cam.to_uv(x, y);
            self.edge_spread(z, m, m[0] * w[0] + m[1] * w[1] - c)
        };
        let total = integrate_adaptive(&rule, pixel.x0, pixel.x1, 2, 1e-10, 24, |x| {
            integrate_adaptive(&rule, pixel.y0, pixel.y1, 2, 1e-11, 24, |y| f(x, y))
        });
        total / pixel.area()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    const EYE: V3 = V3::new(0.3, -0.2, 1.0);
    // forward = −z, up = +y, right = forward × up = +x
    const FWD: V3 = V3::new(0.0, 0.0, -1.0);
    const RIGHT: V3 = V3::new(1.0, 0.0, 0.0);
    const UP: V3 = V3::new(0.0, 1.0, 0.0);

    /// The tracer's lens ray for image point w and lens offset ℓ, built in 3D.
    fn lens_ray(lens: &ThinLens, w: [f64; 2], l: [f64; 2]) -> (V3, V3) {
        let o = EYE + RIGHT * l[0] + UP * l[1];
        let p = EYE + (FWD + RIGHT * w[0] + UP * w[1]) * lens.focus_distance;
        (o, p - o)
    }

    /// Points of the lens on a `m × m` midpoint grid (clipped to the disk for a disk lens).
    fn lens_grid(lens: &ThinLens, m: usize) -> Vec<[f64; 2]> {
        let h = lens.size / m as f64;
        let mut v = Vec::new();
        for i in 0..m {
            for j in 0..m {
                let l = [
                    -lens.size / 2.0 + (i as f64 + 0.5) * h,
                    -lens.size / 2.0 + (j as f64 + 0.5) * h,
                ];
                if lens.shape == LensShape::Square || l[0].hypot(l[1]) <= lens.size / 2.0 {
                    v.push(l);
                }
            }
        }
        v
    }

    #[test]
    fn raster_uv_map_round_trips_and_matches_design_md() {
        let cam = RasterCamera {
            width: 320,
            height: 200,
            vfov_deg: 40.0,
        };
        let s = (20f64).to_radians().tan();
        let c = cam.to_uv(160.0, 100.0);
        assert!(c[0].abs() < 1e-15 && c[1].abs() < 1e-15);
        let tl = cam.to_uv(0.0, 0.0);
        assert!((tl[0] + 1.6 * s).abs() < 1e-15 && (tl[1] - s).abs() < 1e-15);
        let r = cam.to_raster(0.123, -0.05);
        let back = cam.to_uv(r[0], r[1]);
        assert!((back[0] - 0.123).abs() < 1e-14 && (back[1] + 0.05).abs() < 1e-14);
        let a = cam.to_uv(10.0, 10.0);
        let b = cam.to_uv(11.0, 11.0);
        assert!(((b[0] - a[0]) - cam.uv_per_pixel()).abs() < 1e-15);
        assert!(((a[1] - b[1]) - cam.uv_per_pixel()).abs() < 1e-15);
    }

    #[test]
    fn circle_of_confusion_matches_traced_lens_rims() {
        for (shape, z) in [
            (LensShape::Disk, 2.0),
            (LensShape::Disk, 9.0),
            (LensShape::Square, 3.0),
        ] {
            let lens = ThinLens {
                shape,
                size: 0.4,
                focus_distance: 5.0,
            };
            let q = EYE + (FWD + RIGHT * 0.1 + UP * -0.05) * z; // object point at depth z
            // Image point whose lens ray from ℓ passes through q: intersect the line ℓ→q with
            // the focus plane and take its pinhole coordinates.
            let image_of = |l: [f64; 2]| {
                let o = EYE + RIGHT * l[0] + UP * l[1];
                let t = lens.focus_distance / (q - o).dot(FWD);
                pinhole_uv(EYE, FWD, RIGHT, UP, o + (q - o) * t).unwrap().0
            };
            let r = lens.size / 2.0;
            let (a, b) = match shape {
                LensShape::Disk => (image_of([r, 0.0]), image_of([-r, 0.0])),
                LensShape::Square => (image_of([r, -r]), image_of([-r, -r])),
            };
            let extent = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(
                (extent - lens.circle_of_confusion(z)).abs() < 1e-14,
                "{extent}"
            );
            // w = q_pinhole + k ℓ, with the sign of k
            let qw = pinhole_uv(EYE, FWD, RIGHT, UP, q).unwrap().0;
            let k = lens.blur_factor(z);
            assert!((a[0] - (qw[0] + k * r)).abs() < 1e-14);
        }
    }

    #[test]
    fn edge_spread_matches_traced_lens_grid_for_both_shapes() {
        let mut s = 21u64;
        for shape in [LensShape::Disk, LensShape::Square] {
            let lens = ThinLens {
                shape,
                size: 0.5,
                focus_distance: 4.0,
            };
            let grid = lens_grid(&lens, 160);
            for _ in 0..8 {
                let z = 1.5 + 8.0 * splitmix(&mut s);
                let ang = std::f64::consts::TAU * splitmix(&mut s);
                let m = [ang.cos(), ang.sin()];
                let c = 0.05 * (splitmix(&mut s) - 0.5);
                let w = [0.02, -0.01];
                let delta = m[0] * w[0] + m[1] * w[1] - c;
                // brute force: trace every lens ray to the plane at depth z and classify.
                let covered = grid
                    .iter()
                    .filter(|&&l| {
                        let (o, d) = lens_ray(&lens, w, l);
                        let t = (z - (o - EYE).dot(FWD)) / d.dot(FWD);
                        let q = pinhole_uv(EYE, FWD, RIGHT, UP, o + d * t).unwrap().0;
                        m[0] * q[0] + m[1] * q[1] >= c
                    })
                    .count();
                let brute = covered as f64 / grid.len() as f64;
                let exact = lens.edge_spread(z, m, delta);
                assert!(
                    (brute - exact).abs() < 1.5e-2,
                    "{shape:?} z={z}: {brute} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn edge_spread_is_a_step_in_focus_and_antisymmetric_about_the_edge() {
        let lens = ThinLens {
            shape: LensShape::Disk,
            size: 0.3,
            focus_distance: 3.0,
        };
        assert_eq!(lens.edge_spread(3.0, [1.0, 0.0], 1e-9), 1.0);
        assert_eq!(lens.edge_spread(3.0, [1.0, 0.0], -1e-9), 0.0);
        for shape in [LensShape::Disk, LensShape::Square] {
            let lens = ThinLens { shape, ..lens };
            let m = [0.6, 0.8];
            for k in 0..20 {
                let d = -0.05 + k as f64 * 0.005;
                let s = lens.edge_spread(6.0, m, d) + lens.edge_spread(6.0, m, -d);
                assert!((s - 1.0).abs() < 1e-13);
            }
            assert!((lens.edge_spread(6.0, m, 0.0) - 0.5).abs() < 1e-14);
            // fully covered once |delta| exceeds the blur half-width
            let half = lens.circle_of_confusion(6.0)
                * 0.5
                * if shape == LensShape::Square { 1.4 } else { 1.0 };
            assert_eq!(lens.edge_spread(6.0, m, half + 1e-9), 1.0);
        }
    }

    #[test]
    fn square_lens_edge_spread_is_linear_for_an_axis_aligned_edge() {
        // Edge normal along u: k m·ℓ = k ℓ_x uniform on [−k S/2, k S/2] ⇒ ramp.
        let lens = ThinLens {
            shape: LensShape::Square,
            size: 0.4,
            focus_distance: 2.0,
        };
        let z = 4.0;
        let width = lens.circle_of_confusion(z);
        for i in 0..=10 {
            let d = -width / 2.0 + width * i as f64 / 10.0;
            assert!((lens.edge_spread(z, [1.0, 0.0], d) - i as f64 / 10.0).abs() < 1e-13);
        }
    }

    #[test]
    fn pixel_average_matches_fine_midpoint_grid() {
        let cam = RasterCamera {
            width: 64,
            height: 48,
            vfov_deg: 50.0,
        };
        let lens = ThinLens {
            shape: LensShape::Disk,
            size: 0.2,
            focus_distance: 2.0,
        };
        let (z, m, c) = (8.0, [0.8, -0.6], 0.01);
        let px = Rect::pixel(33, 23);
        let exact = lens.pixel_edge_spread(&cam, px, z, m, c);
        let n = 200;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let w = cam.to_uv(
                    px.x0 + (i as f64 + 0.5) / n as f64,
                    px.y0 + (j as f64 + 0.5) / n as f64,
                );
                sum += lens.edge_spread(z, m, m[0] * w[0] + m[1] * w[1] - c);
            }
        }
        let grid = sum / (n * n) as f64;
        assert!((exact - grid).abs() < 1e-6, "{exact} vs {grid}");
        assert!(
            exact > 0.01 && exact < 0.99,
            "pixel should straddle the blurred edge: {exact}"
        );
    }
}
