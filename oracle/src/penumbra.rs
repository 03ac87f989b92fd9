//! Exact soft shadows: irradiance from a polygonal area light of uniform radiance by Lambert's
//! formula, for docs/conventions.md's parallelogram light, with and without a planar polygonal occluder
//! parallel to the light (whose shadow on the light is an exactly computable polygon).
//!
//! Lambert (1760, "Photometria"; Arvo 1995, "Applications of irradiance tensors to the
//! simulation of non-Lambertian phenomena", §3; Baum, Rushmeier & Winget 1989): for a polygon with
//! vertices `v_1..v_m` of uniform radiance `L`, seen from `x`, the irradiance vector is
//! `Φ = ½ Σ_i Θ_i Γ_i`, with `Θ_i` the angle subtended at `x` by edge `(v_i, v_{i+1})` and `Γ_i`
//! the unit normal `normalize((v_i − x) × (v_{i+1} − x))` of the plane through `x` and that edge.
//! The irradiance on a surface of unit normal `n` at `x` is `E = L |Φ·n|`, provided the whole
//! polygon lies in the half-space above `x`'s tangent plane (`(p − x)·n ≥ 0`): then `cosθ ≥ 0`
//! over the polygon and the sign of `Φ·n` only reflects the winding. Callers must clip first —
//! `clip_to_horizon` does it, and every function below clips for you.

use crate::antialias::{P2, clip_convex, sutherland_hodgman};
use crate::quadrature::V3;

/// Sutherland–Hodgman clip of a planar 3D polygon to the closed half-space `(p − x)·n ≥ 0`
/// above `x`'s tangent plane (the part of a light a receiver at `x` can see at all).
pub fn clip_to_horizon(x: V3, n: V3, poly: &[V3]) -> Vec<V3> {
    sutherland_hodgman(poly, |p: V3| (p - x).dot(n), |p, q, t| p + (q - p) * t)
}

/// Lambert's irradiance `E = L |½ Σ_i Θ_i Γ_i · n|` at `x` (unit normal `n`) from a planar
/// polygon of radiance `radiance` **already clipped** to the half-space above `x`
/// (`clip_to_horizon`). `Θ_i = atan2(|c × d|, c·d)` for `c = v_i − x`, `d = v_{i+1} − x`.
/// Either winding gives the same value. Zero-length edges and edges through `x` contribute 0.
pub fn lambert_irradiance(x: V3, n: V3, poly: &[V3], radiance: f64) -> f64 {
    let m = poly.len();
    let mut phi_n = 0.0;
    for i in 0..m {
        let (c, d) = (poly[i] - x, poly[(i + 1) % m] - x);
        let cr = c.cross(d);
        if let Some(gamma) = cr.normalized() {
            let theta = cr.length().atan2(c.dot(d));
            phi_n += theta * gamma.dot(n);
        }
    }
    radiance * (0.5 * phi_n).abs()
}

/// `lambert_irradiance` of the polygon after `clip_to_horizon`: valid for any placement.
pub fn polygon_irradiance(x: V3, n: V3, poly: &[V3], radiance: f64) -> f64 {
    lambert_irradiance(x, n, &clip_to_horizon(x, n, poly), radiance)
}

/// docs/conventions.md's parallelogram light: points `c + ξ1 a + ξ2 b`, `ξ ∈ [0, 1]²`, radiance `L` from the
/// side of `normalize(a × b)` (both sides if `two_sided`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParallelogramLight {
    pub corner: V3,
    pub edge_a: V3,
    pub edge_b: V3,
    pub radiance: f64,
    pub two_sided: bool,
}

impl ParallelogramLight {
    /// Vertices `c, c + a, c + a + b, c + b`.
    pub fn polygon(&self) -> Vec<V3> {
        let (c, a, b) = (self.corner, self.edge_a, self.edge_b);
        vec![c, c + a, c + a + b, c + b]
    }
    /// Point `c + ξ1 a + ξ2 b`.
    pub fn point(&self, xi1: f64, xi2: f64) -> V3 {
        self.corner + self.edge_a * xi1 + self.edge_b * xi2
    }
    /// `|a × b|`.
    pub fn area(&self) -> f64 {
        self.edge_a.cross(self.edge_b).length()
    }
    /// Unit emitting normal `normalize(a × b)` (`None` for a degenerate light).
    pub fn normal(&self) -> Option<V3> {
        self.edge_a.cross(self.edge_b).normalized()
    }
    /// Whether `x` receives light: strictly on the emitting side (either side if two-sided).
    pub fn illuminates(&self, x: V3) -> bool {
        let h = (x - self.corner).dot(self.edge_a.cross(self.edge_b));
        h > 0.0 || (self.two_sided && h < 0.0)
    }
    /// Unoccluded irradiance at `x` with unit normal `n`: Lambert's formula on the parallelogram
    /// clipped to `x`'s horizon, or 0 when `x` is not on an emitting side.
    pub fn irradiance(&self, x: V3, n: V3) -> f64 {
        if !self.illuminates(x) {
            return 0.0;
        }
        polygon_irradiance(x, n, &self.polygon(), self.radiance)
    }

    /// The part of the light hidden from `x` by a planar polygonal occluder parallel to the light:
    /// the occluder's central projection from `x` onto the light's plane,
    /// `P = x + (o − x) h_L / h_o` (`h_L = (c − x)·N`, `h_o = (o − x)·N`, `N = a × b`), clipped to the
    /// parallelogram by Sutherland–Hodgman in the light's `(ξ1, ξ2)` coordinates (where the light is
    /// the unit square). Empty when the occluder is not strictly between `x`'s plane and the light
    /// (`0 < h_o/h_L < 1`). `None` if the occluder has fewer than 3 vertices, is not parallel to
    /// the light (relative tolerance 1e-9), or the light is degenerate.
    pub fn shadow_on_light(&self, x: V3, occluder: &[V3]) -> Option<Vec<V3>> {
        let nl = self.edge_a.cross(self.edge_b);
        let scale = nl.length();
        if occluder.len() < 3 || scale == 0.0 {
            return None;
        }
        let h_l = (self.corner - x).dot(nl);
        let h_o = (occluder[0] - x).dot(nl);
        let tol = 1e-9 * (h_o.abs() + scale * (occluder[0] - x).length());
        if occluder
            .iter()
            .any(|&o| ((o - x).dot(nl) - h_o).abs() > tol)
        {
            return None;
        }
        let ratio = h_o / h_l;
        if !(ratio > 0.0 && ratio < 1.0) {
            return Some(Vec::new());
        }
        let (a, b) = (self.edge_a, self.edge_b);
        let (aa, ab, bb) = (a.dot(a), a.dot(b), b.dot(b));
        let det = aa * bb - ab * ab;
        let to_xi = |p: V3| -> P2 {
            let d = p - self.corner;
            let (da, db) = (d.dot(a), d.dot(b));
            [(bb * da - ab * db) / det, (aa * db - ab * da) / det]
        };
        let projected: Vec<P2> = occluder
            .iter()
            .map(|&o| to_xi(x + (o - x) * (1.0 / ratio)))
            .collect();
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        Some(
            clip_convex(&projected, &square)
                .into_iter()
                .map(|[u, v]| self.point(u, v))
                .collect(),
        )
    }

    /// Irradiance at `x` (unit normal `n`) with the occluder in place:
    /// `E = E(light) − E(light ∩ projected occluder)`, each by Lambert's formula after clipping to
    /// `x`'s horizon (irradiance is additive over disjoint parts of the light). `None` as in
    /// `shadow_on_light`.
    pub fn irradiance_occluded(&self, x: V3, n: V3, occluder: &[V3]) -> Option<f64> {
        let shadow = self.shadow_on_light(x, occluder)?;
        if !self.illuminates(x) {
            return Some(0.0);
        }
        let full = polygon_irradiance(x, n, &self.polygon(), self.radiance);
        let hidden = polygon_irradiance(x, n, &shadow, self.radiance);
        Some((full - hidden).max(0.0))
    }

    /// FCG 13.4.2's "N point lights" stand-in for the area light, and the midpoint rule for its
    /// irradiance: the light's `(ξ1, ξ2)` unit square cut into `g × g` cells, each replaced by a
    /// point light at its centre `q` carrying the cell's share of the light,
    /// `E_g(x) = (A/g²) Σ_q L cosθ_x cosθ_q V(x, q) / r²`, with `ω = q − x`, `r = |ω|`,
    /// `cosθ_x = max(0, n·ω/r)`, `cosθ_q` the light's cosine toward `x` (0 from behind a one-sided
    /// light) and `V = 0` when the segment from `x` to `q` crosses the convex planar `occluder`
    /// (empty: no occluder). It converges to [`irradiance_occluded`](Self::irradiance_occluded)
    /// as `g` grows (tested below), and for finite `g` it is the exact expected value of a
    /// renderer's grid of point lights.
    ///
    /// `margin` is the smallest distance, in the occluder's plane, from a crossing point of a
    /// segment to the occluder's boundary (`∞` if no segment crosses its plane between `x` and
    /// the light): a grid point whose segment grazes the boundary may be seen either way by a
    /// renderer's f32 shadow ray, so callers skip receivers with a small margin.
    pub fn grid_irradiance(&self, x: V3, n: V3, occluder: &[V3], g: usize) -> GridIrradiance {
        let nl = self.normal().expect("a non-degenerate light");
        let dual = self.edge_a.cross(self.edge_b);
        let k = occluder.len();
        let mut margin = f64::INFINITY;
        let mut sum = 0.0;
        for i in 0..g {
            for j in 0..g {
                let y = self.point((i as f64 + 0.5) / g as f64, (j as f64 + 0.5) / g as f64);
                let w = y - x;
                let r2 = w.dot(w);
                let r = r2.sqrt();
                let cos_r = (w.dot(n) / r).max(0.0);
                let cos_l = -w.dot(nl) / r; // > 0 when x is on the emitting side
                let cos_l = if self.two_sided {
                    cos_l.abs()
                } else {
                    cos_l.max(0.0)
                };
                if k >= 3 {
                    let s = (occluder[0] - x).dot(dual) / w.dot(dual);
                    if s > 0.0 && s < 1.0 {
                        let q = x + w * s;
                        // Signed distances to the edges' lines, in the occluder's plane.
                        let d: Vec<f64> = (0..k)
                            .map(|e| {
                                let edge = occluder[(e + 1) % k] - occluder[e];
                                edge.cross(q - occluder[e]).dot(dual)
                                    / (edge.length() * dual.length())
                            })
                            .collect();
                        margin = margin.min(d.iter().fold(f64::INFINITY, |m, v| m.min(v.abs())));
                        if d.iter().all(|&v| v >= 0.0) || d.iter().all(|&v| v <= 0.0) {
                            continue;
                        }
                    }
                }
                sum += self.radiance * cos_r * cos_l / r2;
            }
        }
        GridIrradiance {
            irradiance: sum * self.area() / (g * g) as f64,
            margin,
        }
    }

    /// Point-light limit of a small or distant light: `L · area · cosθ · cosθ' / r²` with the
    /// light's centre `c + (a + b)/2` (docs/conventions.md's one-sample estimator at the centre).
    pub fn point_limit(&self, x: V3, n: V3) -> f64 {
        if !self.illuminates(x) {
            return 0.0;
        }
        let Some(nl) = self.normal() else { return 0.0 };
        let w = self.point(0.5, 0.5) - x;
        let r2 = w.dot(w);
        let cos_r = (w.dot(n) / r2.sqrt()).max(0.0);
        let cos_l = (w.dot(nl) / r2.sqrt()).abs();
        self.radiance * self.area() * cos_r * cos_l / r2
    }
}

/// [`ParallelogramLight::grid_irradiance`]'s result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridIrradiance {
    /// `E_g(x)`.
    pub irradiance: f64,
    /// Smallest distance of a shadow segment's crossing from the occluder's boundary.
    pub margin: f64,
}

/// Radiance leaving a diffuse receiver: `albedo/π · E` (docs/conventions.md's diffuse BRDF).
pub fn diffuse_radiance(albedo: f64, irradiance: f64) -> f64 {
    albedo / std::f64::consts::PI * irradiance
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn light() -> ParallelogramLight {
        // 2 × 1.5 light at height 3 with a shear, emitting downward (a × b ∝ −y)
        ParallelogramLight {
            corner: V3::new(-1.0, 3.0, -0.5),
            edge_a: V3::new(2.0, 0.0, 0.0),
            edge_b: V3::new(0.3, 0.0, 1.5),
            radiance: 5.0,
            two_sided: false,
        }
    }

    /// One cell is one point light at the centre carrying the whole light: the point-light
    /// limit, by its own formula; and with the occluder over the centre, nothing.
    #[test]
    fn one_cell_grid_is_the_point_light_at_the_centre() {
        let l = light();
        let (x, up) = (V3::new(0.2, 0.0, 0.1), V3::new(0.0, 1.0, 0.0));
        let g = l.grid_irradiance(x, up, &[], 1);
        assert!((g.irradiance - l.point_limit(x, up)).abs() < 1e-14 * g.irradiance);
        assert_eq!(g.margin, f64::INFINITY);
        let c = l.point(0.5, 0.5);
        let m = x + (c - x) * 0.5; // halfway up, on the segment to the centre
        let occ = [
            m + V3::new(-0.1, 0.0, -0.1),
            m + V3::new(0.1, 0.0, -0.1),
            m + V3::new(0.1, 0.0, 0.1),
            m + V3::new(-0.1, 0.0, 0.1),
        ];
        let g = l.grid_irradiance(x, up, &occ, 1);
        assert_eq!(g.irradiance, 0.0);
        assert!((g.margin - 0.1).abs() < 1e-12, "{}", g.margin);
    }

    #[test]
    fn corner_rectangle_matches_the_classic_form_factor() {
        // Differential element under a corner of a parallel a × b rectangle at height h:
        // F = (1/2π)[A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))], A = a/h, B = b/h
        // (Howell, "A catalog of radiation heat transfer configuration factors", B-3); E = πLF.
        let (a, b, h, l) = (1.3, 0.7, 2.0, 3.0);
        let light = ParallelogramLight {
            corner: V3::new(0.0, 0.0, h),
            edge_a: V3::new(0.0, b, 0.0),
            edge_b: V3::new(a, 0.0, 0.0),
            radiance: l,
            two_sided: false,
        };
        let (aa, bb) = (a / h, b / h);
        let (sa, sb) = ((1.0 + aa * aa).sqrt(), (1.0 + bb * bb).sqrt());
        let f = (aa / sa * (bb / sa).atan() + bb / sb * (aa / sb).atan()) / (2.0 * PI);
        let e = light.irradiance(V3::default(), V3::new(0.0, 0.0, 1.0));
        assert!((e - PI * l * f).abs() < 1e-14, "{e} vs {}", PI * l * f);
        // the winding does not matter for the bare formula
        let mut rev = light.polygon();
        rev.reverse();
        assert!(
            (lambert_irradiance(V3::default(), V3::new(0.0, 0.0, 1.0), &rev, l) - e).abs() < 1e-15
        );
    }

    #[test]
    fn one_sided_light_is_dark_behind_and_two_sided_is_symmetric() {
        let l = light();
        let up = V3::new(0.0, 1.0, 0.0);
        let below = V3::new(0.2, 0.0, 0.1);
        let above = V3::new(0.2, 6.0, 0.1); // mirror image of `below` in the light's plane y = 3
        assert!(l.illuminates(below) && l.irradiance(below, up) > 0.0);
        // facing away: the whole light is below the horizon
        assert_eq!(l.irradiance(below, -up), 0.0);
        // behind the emitting side
        assert!(!l.illuminates(above));
        assert_eq!(l.irradiance(above, -up), 0.0);
        let two = ParallelogramLight {
            two_sided: true,
            ..l
        };
        let e = two.irradiance(above, -up);
        assert!(e > 0.0 && (e - two.irradiance(below, up)).abs() < 1e-14);
    }

    #[test]
    fn unoccluded_irradiance_matches_brute_force_including_below_horizon_parts() {
        let l = light();
        for (x, n) in [
            (V3::new(0.1, 0.0, 0.2), V3::new(0.0, 1.0, 0.0)),
            (V3::new(-2.0, 0.5, 1.0), V3::new(0.6, 0.8, 0.0)),
            // tilted so the light straddles the horizon of x
            (
                V3::new(0.0, 1.0, 0.0),
                V3::new(0.8, 0.2, 0.3).normalized().unwrap(),
            ),
            (V3::new(0.5, 2.5, 0.5), V3::new(1.0, 0.0, 0.0)),
        ] {
            let exact = l.irradiance(x, n);
            let grid = l.grid_irradiance(x, n, &[], 400).irradiance;
            assert!(
                (exact - grid).abs() < 2e-5 * exact.max(1.0),
                "{x:?}: {exact} vs {grid}"
            );
            let clipped = clip_to_horizon(x, n, &l.polygon());
            assert!(clipped.iter().all(|&p| (p - x).dot(n) >= -1e-12));
        }
    }

    #[test]
    fn partly_and_fully_occluded_points_match_brute_force_with_visibility() {
        let l = light();
        let up = V3::new(0.0, 1.0, 0.0);
        // a square occluder at y = 1.5, parallel to the light
        let occ = |x0: f64, z0: f64, s: f64| {
            vec![
                V3::new(x0, 1.5, z0),
                V3::new(x0 + s, 1.5, z0),
                V3::new(x0 + s, 1.5, z0 + s),
                V3::new(x0, 1.5, z0 + s),
            ]
        };
        for (x, o) in [
            (V3::new(0.0, 0.0, 0.0), occ(0.0, 0.0, 0.5)), // penumbra: part of the light hidden
            (V3::new(0.8, 0.0, -0.6), occ(-0.4, -0.2, 0.6)), // penumbra, shadow straddling an edge
            (V3::new(0.2, 0.0, 0.3), occ(-2.0, -2.0, 5.0)), // umbra
        ] {
            let exact = l.irradiance_occluded(x, up, &o).unwrap();
            let grid = l.grid_irradiance(x, up, &o, 500).irradiance;
            assert!(
                (exact - grid).abs() < 1e-3 * l.irradiance(x, up),
                "{x:?}: {exact} vs {grid}"
            );
            assert!(exact <= l.irradiance(x, up));
        }
        let umbra = l
            .irradiance_occluded(V3::new(0.2, 0.0, 0.3), up, &occ(-2.0, -2.0, 5.0))
            .unwrap();
        assert!(umbra.abs() < 1e-12);
        let pen = l
            .irradiance_occluded(V3::default(), up, &occ(0.0, 0.0, 0.5))
            .unwrap();
        assert!(
            pen > 0.1 * l.irradiance(V3::default(), up)
                && pen < 0.95 * l.irradiance(V3::default(), up)
        );
        // an occluder beyond the light or below the receiver casts nothing
        let beyond: Vec<V3> = occ(-2.0, -2.0, 5.0)
            .iter()
            .map(|p| V3::new(p.x, 4.0, p.z))
            .collect();
        assert_eq!(
            l.irradiance_occluded(V3::default(), up, &beyond),
            Some(l.irradiance(V3::default(), up))
        );
        // a tilted occluder is refused
        let tilted = vec![
            V3::new(0.0, 1.0, 0.0),
            V3::new(1.0, 1.2, 0.0),
            V3::new(1.0, 1.2, 1.0),
        ];
        assert!(l.irradiance_occluded(V3::default(), up, &tilted).is_none());
    }

    #[test]
    fn small_distant_light_tends_to_the_point_light_limit() {
        let l = ParallelogramLight {
            corner: V3::new(3.0, 20.0, -1.0),
            edge_a: V3::new(0.0, 0.0, 0.05),
            edge_b: V3::new(0.04, 0.01, 0.0),
            radiance: 100.0,
            two_sided: true,
        };
        let (x, n) = (
            V3::new(0.0, 0.0, 0.0),
            V3::new(0.1, 1.0, 0.2).normalized().unwrap(),
        );
        let (e, p) = (l.irradiance(x, n), l.point_limit(x, n));
        assert!((e - p).abs() < 1e-5 * p, "{e} vs {p}");
    }

    #[test]
    fn irradiance_is_additive_over_a_split_light_and_diffuse_radiance_is_albedo_over_pi() {
        let l = light();
        let (x, n) = (V3::new(0.3, 0.2, -0.4), V3::new(0.0, 1.0, 0.0));
        let half_a = ParallelogramLight {
            edge_a: l.edge_a * 0.4,
            ..l
        };
        let half_b = ParallelogramLight {
            corner: l.corner + l.edge_a * 0.4,
            edge_a: l.edge_a * 0.6,
            ..l
        };
        assert!(
            (half_a.irradiance(x, n) + half_b.irradiance(x, n) - l.irradiance(x, n)).abs() < 1e-14
        );
        assert!((diffuse_radiance(0.8, 2.0) - 1.6 / PI).abs() < 1e-16);
    }
}
