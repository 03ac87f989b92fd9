//! Exact pixel coverage: the area of an axis-aligned rectangle (a pixel of docs/conventions.md's raster,
//! `[i, i+1] × [j, j+1]`) covered by a half-plane or by a disk, plus the 2D polygon clipping
//! and shoelace helpers other modules reuse (glossy, depth of field, penumbra).
//!
//! With docs/conventions.md's box filter, a pixel straddling a straight edge between radiance `L_in`
//! (inside) and `L_out` has the exact expected value `c·L_in + (1 − c)·L_out` with `c` the
//! covered fraction of the pixel (`mix`). Any unbiased sampler (random, jittered, regular
//! excepted) must average to it.

/// A point or vector of the plane.
pub type P2 = [f64; 2];

/// An axis-aligned rectangle `[x0, x1] × [y0, y1]` (inverted bounds are treated as empty).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub const fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Rect { x0, y0, x1, y1 }
    }
    /// Pixel `(i, j)` of docs/conventions.md's raster: `[i, i+1] × [j, j+1]` (row `j = 0` at the top).
    pub fn pixel(i: u32, j: u32) -> Self {
        let (x, y) = (f64::from(i), f64::from(j));
        Rect::new(x, y, x + 1.0, y + 1.0)
    }
    pub fn area(&self) -> f64 {
        (self.x1 - self.x0).max(0.0) * (self.y1 - self.y0).max(0.0)
    }
    /// The corners counter-clockwise (in a y-up frame): (x0,y0), (x1,y0), (x1,y1), (x0,y1).
    pub fn polygon(&self) -> Vec<P2> {
        vec![
            [self.x0, self.y0],
            [self.x1, self.y0],
            [self.x1, self.y1],
            [self.x0, self.y1],
        ]
    }
}

/// Signed area by the shoelace formula `A = ½ Σ_i (x_i y_{i+1} − x_{i+1} y_i)`; positive
/// for counter-clockwise vertices (Gauss's area formula; O'Rourke, "Computational Geometry
/// in C", §1.3).
pub fn signed_area(poly: &[P2]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum::<f64>()
        * 0.5
}

/// Sutherland–Hodgman clip (Sutherland & Hodgman 1974, "Reentrant polygon clipping") of a
/// polygon of any point type by the closed region `side(p) ≥ 0` of an affine function `side`:
/// vertices inside are kept, and each edge `p → q` crossing the boundary contributes
/// `lerp(p, q, t)` with `t = side(p)/(side(p) − side(q))`. Fewer than 3 vertices left means
/// nothing is left (an empty result).
pub fn sutherland_hodgman<P: Copy>(
    poly: &[P],
    side: impl Fn(P) -> f64,
    lerp: impl Fn(P, P, f64) -> P,
) -> Vec<P> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            out.push(lerp(p, q, sp / (sp - sq)));
        }
    }
    if out.len() < 3 { Vec::new() } else { out }
}

/// Clip of a polygon by the closed half-plane `{p : n·p ≥ c}` ([`sutherland_hodgman`]). Each
/// edge crossing the line contributes the crossing point `p + (c − n·p)/(n·(q − p)) (q − p)`.
/// The result of a convex polygon is convex; an empty result means nothing is left. `n` need
/// not be unit; with `n = 0` the half-plane is everything (`c ≤ 0`) or nothing.
pub fn clip_halfplane(poly: &[P2], n: P2, c: f64) -> Vec<P2> {
    sutherland_hodgman(
        poly,
        |p: P2| n[0] * p[0] + n[1] * p[1] - c,
        |p, q, t| [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])],
    )
}

/// `subject ∩ clip` for a convex `clip` polygon of either winding: the subject is clipped by the
/// inner half-plane of every edge of `clip` (Sutherland–Hodgman). Degenerate (zero-area) clip
/// polygons give an empty result.
pub fn clip_convex(subject: &[P2], clip: &[P2]) -> Vec<P2> {
    let orient = signed_area(clip);
    if orient == 0.0 || !orient.is_finite() {
        return Vec::new();
    }
    let s = orient.signum();
    let mut poly = subject.to_vec();
    for i in 0..clip.len() {
        let (p, q) = (clip[i], clip[(i + 1) % clip.len()]);
        // Inner normal of edge p→q for a CCW polygon is (−(q_y−p_y), q_x−p_x).
        let n = [-(q[1] - p[1]) * s, (q[0] - p[0]) * s];
        poly = clip_halfplane(&poly, n, n[0] * p[0] + n[1] * p[1]);
        if poly.is_empty() {
            break;
        }
    }
    poly
}

/// Area of `rect ∩ {p : n·p ≥ c}`: the rectangle clipped by the half-plane (Sutherland–Hodgman)
/// and measured by the shoelace formula. Exact up to rounding. Divide by `rect.area()` for the
/// coverage fraction of a pixel.
pub fn rect_halfplane_area(rect: Rect, n: P2, c: f64) -> f64 {
    if rect.area() == 0.0 {
        return 0.0;
    }
    signed_area(&clip_halfplane(&rect.polygon(), n, c)).abs()
}

/// Area of `rect ∩ poly` for a convex polygon `poly` of either winding: the rectangle clipped
/// by the inner half-plane of every edge of `poly` ([`clip_convex`], Sutherland–Hodgman) and
/// measured by the shoelace formula ([`signed_area`]). Exact up to rounding; a pixel's covered
/// fraction near a polygon's corner, where two edges cross it, as well as along one edge.
pub fn rect_convex_area(rect: Rect, poly: &[P2]) -> f64 {
    if rect.area() == 0.0 {
        return 0.0;
    }
    signed_area(&clip_convex(&rect.polygon(), poly)).abs()
}

/// Area of the part of a disk of radius `r` on the side `x ≤ h` of a line at signed distance
/// `h` from the centre (a circular segment or its complement):
/// `A(h) = r² (asin(h/r) + (h/r)·sqrt(1 − (h/r)²) + π/2)` for `|h| ≤ r`, 0 below, `πr²` above
/// (from `∫_{−r}^{h} 2 sqrt(r² − x²) dx`).
pub fn disk_halfplane_area(r: f64, h: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    let t = (h / r).clamp(-1.0, 1.0);
    r * r * (t.asin() + t * (1.0 - t * t).sqrt() + std::f64::consts::FRAC_PI_2)
}

/// `∫_0^x ∫_0^y 1[u² + v² ≤ r²] dv du` with oriented integrals. For `x, y ≥ 0` (clamped to `r`)
/// it is `xy` when the corner `(x, y)` is inside the disk, else
/// `y·x_s + S(x) − S(x_s)` with `x_s = sqrt(r² − y²)` and `S(u) = ½(u sqrt(r² − u²) + r² asin(u/r))`,
/// a primitive of `sqrt(r² − u²)`. The disk's symmetry makes it odd in `x` and in `y`.
fn disk_corner(x: f64, y: f64, r: f64) -> f64 {
    let sgn = x.signum() * y.signum();
    let (x, y) = (x.abs().min(r), y.abs().min(r));
    if x == 0.0 || y == 0.0 {
        return 0.0;
    }
    if x * x + y * y <= r * r {
        return sgn * x * y;
    }
    let prim = |u: f64| {
        0.5 * (u * (r * r - u * u).max(0.0).sqrt() + r * r * (u / r).clamp(-1.0, 1.0).asin())
    };
    let xs = (r * r - y * y).max(0.0).sqrt().min(x);
    sgn * (y * xs + prim(x) - prim(xs))
}

/// Area of `rect ∩ disk(center, r)`, exact in closed form: with the oriented corner integral
/// `K(x, y) = ∫_0^x ∫_0^y χ_disk` (centre at the origin; see `disk_corner`), inclusion–exclusion
/// gives `K(x1, y1) − K(x0, y1) − K(x1, y0) + K(x0, y0)` in centre-relative coordinates.
/// Each `K` is a rectangle plus a circular-segment integral `∫ sqrt(r² − u²) du`.
pub fn rect_disk_area(rect: Rect, center: P2, r: f64) -> f64 {
    if rect.area() == 0.0 || r <= 0.0 || !r.is_finite() {
        return 0.0;
    }
    let (x0, x1) = (rect.x0 - center[0], rect.x1 - center[0]);
    let (y0, y1) = (rect.y0 - center[1], rect.y1 - center[1]);
    let a = disk_corner(x1, y1, r) - disk_corner(x0, y1, r) - disk_corner(x1, y0, r)
        + disk_corner(x0, y0, r);
    a.clamp(0.0, rect.area().min(std::f64::consts::PI * r * r))
}

/// Box-filtered value of a pixel of which the fraction `coverage` sees `inside` and the rest
/// `outside`: `coverage·inside + (1 − coverage)·outside`.
pub fn mix(coverage: f64, inside: f64, outside: f64) -> f64 {
    coverage * inside + (1.0 - coverage) * outside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;
    use std::f64::consts::PI;

    /// Midpoint-grid area of {p ∈ rect : inside(p)} with `m × m` cells.
    fn grid_area(rect: Rect, m: usize, inside: impl Fn(f64, f64) -> bool) -> f64 {
        let (hx, hy) = (
            (rect.x1 - rect.x0) / m as f64,
            (rect.y1 - rect.y0) / m as f64,
        );
        let mut count = 0usize;
        for i in 0..m {
            let x = rect.x0 + (i as f64 + 0.5) * hx;
            for j in 0..m {
                if inside(x, rect.y0 + (j as f64 + 0.5) * hy) {
                    count += 1;
                }
            }
        }
        count as f64 * hx * hy
    }

    #[test]
    fn halfplane_hand_computed_pixel_coverages() {
        let p = Rect::pixel(0, 0);
        assert!((rect_halfplane_area(p, [1.0, 0.0], 0.3) - 0.7).abs() < 1e-15);
        assert!((rect_halfplane_area(p, [1.0, 1.0], 1.0) - 0.5).abs() < 1e-15);
        assert!((rect_halfplane_area(p, [1.0, 1.0], 1.5) - 0.125).abs() < 1e-15);
        assert!((rect_halfplane_area(p, [-2.0, -2.0], -3.0) - 0.875).abs() < 1e-15);
        assert_eq!(rect_halfplane_area(p, [1.0, 0.0], 2.0), 0.0);
        assert_eq!(rect_halfplane_area(Rect::pixel(3, 7), [0.0, 1.0], 0.0), 1.0);
        assert_eq!(rect_halfplane_area(p, [0.0, 0.0], 0.0), 1.0);
        assert_eq!(rect_halfplane_area(p, [0.0, 0.0], 1e-9), 0.0);
    }

    #[test]
    fn halfplane_area_matches_fine_grid_for_random_lines() {
        let mut s = 11u64;
        for _ in 0..12 {
            let rect = Rect::new(2.0, 5.0, 3.0, 6.0);
            let ang = 2.0 * PI * splitmix(&mut s);
            let n = [ang.cos(), ang.sin()];
            let q = [2.0 + splitmix(&mut s), 5.0 + splitmix(&mut s)];
            let c = n[0] * q[0] + n[1] * q[1];
            let exact = rect_halfplane_area(rect, n, c);
            let grid = grid_area(rect, 800, |x, y| n[0] * x + n[1] * y >= c);
            assert!((exact - grid).abs() < 3e-3, "{exact} vs {grid}");
            // complementary half-planes partition the pixel
            let comp = rect_halfplane_area(rect, [-n[0], -n[1]], -c);
            assert!((exact + comp - 1.0).abs() < 1e-14);
        }
    }

    /// A wedge (the convex quadrilateral with corner `c` and edges `big·d1`, `big·d2`).
    fn wedge(c: P2, d1: P2, d2: P2, big: f64) -> Vec<P2> {
        vec![
            c,
            [c[0] + big * d1[0], c[1] + big * d1[1]],
            [c[0] + big * (d1[0] + d2[0]), c[1] + big * (d1[1] + d2[1])],
            [c[0] + big * d2[0], c[1] + big * d2[1]],
        ]
    }

    #[test]
    fn convex_area_near_a_wedge_corner_matches_a_fine_grid_and_splits_a_half_plane() {
        let mut s = 99u64;
        for _ in 0..200 {
            let rect = Rect::pixel(0, 0);
            let c = [splitmix(&mut s) * 1.6 - 0.3, splitmix(&mut s) * 1.6 - 0.3];
            let (t1, t2) = (
                splitmix(&mut s) * std::f64::consts::TAU,
                0.3 + splitmix(&mut s) * 2.5,
            );
            let d1 = [t1.cos(), t1.sin()];
            let d2 = [(t1 + t2).cos(), (t1 + t2).sin()];
            let w = wedge(c, d1, d2, 1e3);
            let exact = rect_convex_area(rect, &w);
            // The wedge is the intersection of the half-planes left of d1 and right of d2
            // through c; a 800² midpoint grid is off by at most the perimeter / 800.
            let (n1, n2) = ([-d1[1], d1[0]], [d2[1], -d2[0]]);
            let dot = |n: P2, x: f64, y: f64| n[0] * (x - c[0]) + n[1] * (y - c[1]);
            let grid = grid_area(rect, 800, |x, y| {
                dot(n1, x, y) >= 0.0 && dot(n2, x, y) >= 0.0
            });
            assert!((exact - grid).abs() < 3e-3, "{exact} vs {grid}");
            // Second method: the wedge from d1 to d2 and the one from d2 to −d1 tile the
            // half-plane left of d1 near the pixel, whose area is the one-edge clip.
            let rest = wedge(c, d2, [-d1[0], -d1[1]], 1e3);
            let half = rect_halfplane_area(rect, n1, n1[0] * c[0] + n1[1] * c[1]);
            let sum = exact + rect_convex_area(rect, &rest);
            assert!((sum - half).abs() < 1e-12, "{sum} vs {half}");
        }
    }

    #[test]
    fn clip_convex_of_square_and_rotated_square_is_regular_octagon() {
        let sq = Rect::new(-0.5, -0.5, 0.5, 0.5).polygon();
        let h = 0.5 * 2f64.sqrt();
        let diamond_cw = vec![[0.0, h], [h, 0.0], [0.0, -h], [-h, 0.0]];
        let oct = clip_convex(&sq, &diamond_cw);
        assert_eq!(oct.len(), 8);
        // regular octagon with inradius 1/2: 8 (1/2)² tan(π/8) = 2(√2 − 1)
        assert!((signed_area(&oct).abs() - 2.0 * (2f64.sqrt() - 1.0)).abs() < 1e-14);
        assert!(clip_convex(&sq, &[[5.0, 5.0], [6.0, 5.0], [6.0, 6.0]]).is_empty());
    }

    #[test]
    fn disk_area_special_cases() {
        let r = 0.7;
        let big = Rect::new(-1.0, -1.0, 1.0, 1.0);
        assert!((rect_disk_area(big, [0.0, 0.0], r) - PI * r * r).abs() < 1e-14);
        assert!((rect_disk_area(big, [0.1, -0.2], r) - PI * r * r).abs() < 1e-14);
        let half = Rect::new(0.0, -1.0, 1.0, 1.0);
        assert!((rect_disk_area(half, [0.0, 0.0], r) - PI * r * r / 2.0).abs() < 1e-14);
        let quarter = Rect::new(0.0, 0.0, 5.0, 5.0);
        assert!((rect_disk_area(quarter, [0.0, 0.0], r) - PI * r * r / 4.0).abs() < 1e-14);
        // rectangle entirely inside the disk
        let inner = Rect::new(-0.2, -0.3, 0.3, 0.1);
        assert!((rect_disk_area(inner, [0.0, 0.0], r) - inner.area()).abs() < 1e-15);
        assert_eq!(
            rect_disk_area(Rect::new(2.0, 2.0, 3.0, 3.0), [0.0, 0.0], r),
            0.0
        );
        // a strip |x| ≤ w through the centre: 4 ∫_0^w sqrt(r²−u²) du
        let w = 0.3;
        let strip = Rect::new(-w, -1.0, w, 1.0);
        let s = 2.0 * (w * (r * r - w * w).sqrt() + r * r * (w / r).asin());
        assert!((rect_disk_area(strip, [0.0, 0.0], r) - s).abs() < 1e-14);
    }

    #[test]
    fn disk_area_matches_fine_grid_for_random_disks() {
        let mut s = 5u64;
        for _ in 0..12 {
            let rect = Rect::pixel(10, 20);
            let c = [9.5 + 2.0 * splitmix(&mut s), 19.5 + 2.0 * splitmix(&mut s)];
            let r = 0.2 + 1.0 * splitmix(&mut s);
            let exact = rect_disk_area(rect, c, r);
            let grid = grid_area(rect, 800, |x, y| {
                (x - c[0]).powi(2) + (y - c[1]).powi(2) <= r * r
            });
            assert!(
                (exact - grid).abs() < 3e-3,
                "c={c:?} r={r}: {exact} vs {grid}"
            );
        }
    }

    #[test]
    fn disk_halfplane_area_is_segment_area_and_matches_clip_of_fine_polygon() {
        let r = 1.3;
        assert_eq!(disk_halfplane_area(r, -2.0), 0.0);
        assert!((disk_halfplane_area(r, 0.0) - PI * r * r / 2.0).abs() < 1e-15);
        assert!((disk_halfplane_area(r, 5.0) - PI * r * r).abs() < 1e-15);
        // segment of height r − h: r² acos(h/r) − h sqrt(r² − h²) for {x ≥ h}
        let h = 0.4;
        let seg = r * r * (h / r).acos() - h * (r * r - h * h).sqrt();
        assert!((PI * r * r - disk_halfplane_area(r, h) - seg).abs() < 1e-14);
        // a 4096-gon inscribed in the disk, clipped by x ≤ h (second method)
        let m = 4096;
        let poly: Vec<P2> = (0..m)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / m as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let clipped = signed_area(&clip_halfplane(&poly, [-1.0, 0.0], -h));
        assert!((clipped - disk_halfplane_area(r, h)).abs() < 1e-5);
    }

    #[test]
    fn mix_interpolates_between_outside_and_inside() {
        assert_eq!(mix(0.0, 3.0, 1.0), 1.0);
        assert_eq!(mix(1.0, 3.0, 1.0), 3.0);
        assert!((mix(0.25, 3.0, 1.0) - 1.5).abs() < 1e-15);
    }
}
