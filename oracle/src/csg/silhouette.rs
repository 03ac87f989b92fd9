//! Exact covered areas of orthographic CSG silhouettes, clipped to pixel squares.
//!
//! Seen along z by an orthographic camera, a ray at `(x, y)` meets a sphere of centre `c` and
//! radius `r` in the chord `z ∈ [c_z − h, c_z + h]`, `h = sqrt(r² − |(x, y) − c_xy|²)`. So
//! (FCG 4th ed. §13.3, the interval sets combined along each ray):
//! - the **intersection** of two spheres whose centres share one z has the chords
//!   `[c_z − h₁, c_z + h₁] ∩ [c_z − h₂, c_z + h₂]`, non-empty iff both are: its silhouette is the
//!   lens `disk₁ ∩ disk₂`;
//! - the **difference** sphere − box, where the box's z extent covers the sphere's, removes the
//!   whole chord inside the box's `(x, y)` rectangle and nothing outside it: the silhouette is
//!   `disk ∖ rectangle`, of area `|P ∩ disk| − |(P ∩ rectangle) ∩ disk|` in a pixel `P`.
//!
//! Both are areas of a convex polygon intersected with disks ([`convex_disks_area`]), computed
//! exactly by Green's theorem, `area = ½ ∮ (x dy − y dx)`: the boundary of an intersection of
//! convex sets, traversed counter-clockwise, is the part of each set's boundary that lies
//! inside all the others. A segment `A → B` contributes `½ (A × B)`; an arc of the circle
//! `(c_x + r cos θ, c_y + r sin θ)` from `θ_a` to `θ_b` contributes
//! `½ [r² (θ_b − θ_a) + r c_x (sin θ_b − sin θ_a) − r c_y (cos θ_b − cos θ_a)]`.
//! The tests check it against a fine 2-D midpoint rule, the closed-form lens of two circles and
//! `antialias::rect_disk_area`.

use crate::antialias::Rect;

/// A disk in the plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    pub c: [f64; 2],
    pub r: f64,
}

impl Disk {
    fn contains(&self, p: [f64; 2]) -> bool {
        (p[0] - self.c[0]).powi(2) + (p[1] - self.c[1]).powi(2) <= self.r * self.r
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Whether `p` is inside the convex polygon `poly` (counter-clockwise vertices).
fn in_polygon(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    (0..poly.len()).all(|k| {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        cross([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]) >= 0.0
    })
}

/// The parameters `t` where the line `p + t d` meets the circle of `disk` (none, or two).
fn line_circle(p: [f64; 2], d: [f64; 2], disk: &Disk) -> Option<(f64, f64)> {
    let o = [p[0] - disk.c[0], p[1] - disk.c[1]];
    let a = d[0] * d[0] + d[1] * d[1];
    let b = o[0] * d[0] + o[1] * d[1];
    let c = o[0] * o[0] + o[1] * o[1] - disk.r * disk.r;
    let disc = b * b - a * c;
    (a > 0.0 && disc > 0.0).then(|| {
        let s = disc.sqrt();
        ((-b - s) / a, (-b + s) / a)
    })
}

/// Area of the convex polygon `poly` (vertices counter-clockwise) ∩ every disk of `disks`,
/// exact (Green's theorem over the boundary pieces; see the module doc).
pub fn convex_disks_area(poly: &[[f64; 2]], disks: &[Disk]) -> f64 {
    let inside = |p: [f64; 2], skip: Option<usize>| {
        in_polygon(poly, p)
            && disks
                .iter()
                .enumerate()
                .all(|(k, d)| Some(k) == skip || d.contains(p))
    };
    let mut twice = 0.0;
    // Polygon edges: each clipped to every disk (one interval of t, a disk being convex).
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        let d = [q[0] - p[0], q[1] - p[1]];
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for disk in disks {
            match line_circle(p, d, disk) {
                Some((a, b)) => {
                    t0 = t0.max(a);
                    t1 = t1.min(b);
                }
                None => t1 = t0,
            }
        }
        if t1 > t0 {
            let a = [p[0] + t0 * d[0], p[1] + t0 * d[1]];
            let b = [p[0] + t1 * d[0], p[1] + t1 * d[1]];
            twice += cross(a, b);
        }
    }
    // Circles: split at every crossing with a polygon edge's line or another circle; an arc
    // between consecutive crossings is wholly inside the other sets or wholly outside.
    for (i, disk) in disks.iter().enumerate() {
        let angle = |p: [f64; 2]| (p[1] - disk.c[1]).atan2(p[0] - disk.c[0]);
        let mut cuts = Vec::new();
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let d = [q[0] - p[0], q[1] - p[1]];
            if let Some((a, b)) = line_circle(p, d, disk) {
                for t in [a, b] {
                    cuts.push(angle([p[0] + t * d[0], p[1] + t * d[1]]));
                }
            }
        }
        for (j, other) in disks.iter().enumerate() {
            if j == i {
                continue;
            }
            // The radical line of the two circles, met by circle i where they cross.
            let e = [other.c[0] - disk.c[0], other.c[1] - disk.c[1]];
            let dist2 = e[0] * e[0] + e[1] * e[1];
            if dist2 == 0.0 {
                continue;
            }
            let a = (disk.r * disk.r - other.r * other.r + dist2) / (2.0 * dist2.sqrt());
            let h2 = disk.r * disk.r - a * a;
            if h2 > 0.0 {
                let (u, h) = ([e[0] / dist2.sqrt(), e[1] / dist2.sqrt()], h2.sqrt());
                for s in [-1.0, 1.0] {
                    cuts.push(angle([
                        disk.c[0] + a * u[0] - s * h * u[1],
                        disk.c[1] + a * u[1] + s * h * u[0],
                    ]));
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let arcs: Vec<(f64, f64)> = if cuts.is_empty() {
            vec![(0.0, std::f64::consts::TAU)]
        } else {
            (0..cuts.len())
                .map(|k| {
                    let a = cuts[k];
                    let b = if k + 1 < cuts.len() {
                        cuts[k + 1]
                    } else {
                        cuts[0] + std::f64::consts::TAU
                    };
                    (a, b)
                })
                .collect()
        };
        for (a, b) in arcs {
            let m = 0.5 * (a + b);
            let mid = [disk.c[0] + disk.r * m.cos(), disk.c[1] + disk.r * m.sin()];
            if b > a && inside(mid, Some(i)) {
                let r = disk.r;
                twice += r * r * (b - a) + r * disk.c[0] * (b.sin() - a.sin())
                    - r * disk.c[1] * (b.cos() - a.cos());
            }
        }
    }
    0.5 * twice
}

/// A rectangle's corners, counter-clockwise in the (x, y) plane (y taken as up: the areas do
/// not depend on which way a raster's y points).
fn corners(r: Rect) -> [[f64; 2]; 4] {
    [[r.x0, r.y0], [r.x1, r.y0], [r.x1, r.y1], [r.x0, r.y1]]
}

/// `|rect ∩ a ∩ b|`: a pixel's covered area by the lens silhouette of two spheres' intersection.
pub fn rect_lens_area(rect: Rect, a: Disk, b: Disk) -> f64 {
    if rect.area() == 0.0 {
        return 0.0;
    }
    convex_disks_area(&corners(rect), &[a, b])
}

/// `|rect ∩ disk ∖ hole|`: a pixel's covered area by the silhouette of a sphere minus a box
/// whose `(x, y)` rectangle is `hole` (and whose z extent covers the sphere's).
pub fn rect_disk_minus_rect_area(rect: Rect, disk: Disk, hole: Rect) -> f64 {
    if rect.area() == 0.0 {
        return 0.0;
    }
    let whole = convex_disks_area(&corners(rect), &[disk]);
    let cut = Rect::new(
        rect.x0.max(hole.x0),
        rect.y0.max(hole.y0),
        rect.x1.min(hole.x1),
        rect.y1.min(hole.y1),
    );
    if cut.x1 <= cut.x0 || cut.y1 <= cut.y0 {
        return whole;
    }
    whole - convex_disks_area(&corners(cut), &[disk])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::antialias::rect_disk_area;

    const A: Disk = Disk {
        c: [3.3, 2.1],
        r: 2.2,
    };
    const B: Disk = Disk {
        c: [4.9, 2.9],
        r: 1.7,
    };

    /// `n × n` midpoint rule of an indicator over `rect`: error `O(perimeter / n)` at worst.
    fn midpoint(rect: Rect, n: usize, inside: impl Fn([f64; 2]) -> bool) -> f64 {
        let (w, h) = (rect.x1 - rect.x0, rect.y1 - rect.y0);
        let mut k = 0usize;
        for i in 0..n {
            for j in 0..n {
                let p = [
                    rect.x0 + (i as f64 + 0.5) * w / n as f64,
                    rect.y0 + (j as f64 + 0.5) * h / n as f64,
                ];
                k += usize::from(inside(p));
            }
        }
        k as f64 / (n * n) as f64 * w * h
    }

    #[test]
    fn one_disk_agrees_with_the_closed_form_rect_disk_area() {
        for i in 0..8 {
            for j in 0..6 {
                let px = Rect::pixel(i, j);
                let g = convex_disks_area(&corners(px), &[A]);
                let c = rect_disk_area(px, A.c, A.r);
                assert!((g - c).abs() < 1e-12, "({i}, {j}): {g} vs {c}");
            }
        }
    }

    #[test]
    fn a_rect_holding_the_whole_lens_gives_the_circle_circle_lens_area() {
        // Lens of two circles at distance d: Σ r² acos((d² + r² − R²)/(2dr)) − ½ sqrt(...).
        let d = ((B.c[0] - A.c[0]).powi(2) + (B.c[1] - A.c[1]).powi(2)).sqrt();
        let (r, s) = (A.r, B.r);
        let lens = r * r * ((d * d + r * r - s * s) / (2.0 * d * r)).acos()
            + s * s * ((d * d + s * s - r * r) / (2.0 * d * s)).acos()
            - 0.5 * ((-d + r + s) * (d + r - s) * (d - r + s) * (d + r + s)).sqrt();
        let got = rect_lens_area(Rect::new(-10.0, -10.0, 20.0, 20.0), A, B);
        assert!((got - lens).abs() < 1e-12, "{got} vs {lens}");
        // Disjoint disks, and one inside the other.
        let far = Disk {
            c: [20.0, 0.0],
            ..B
        };
        assert_eq!(
            rect_lens_area(Rect::new(-10.0, -10.0, 30.0, 20.0), A, far),
            0.0
        );
        let small = Disk { c: A.c, r: 0.5 };
        let got = rect_lens_area(Rect::new(-10.0, -10.0, 20.0, 20.0), A, small);
        assert!((got - std::f64::consts::PI * 0.25).abs() < 1e-12, "{got}");
    }

    /// The midpoint rule on 1024² points of a unit pixel: the indicator's error is at most
    /// about the boundary length inside the pixel over 1024 (< 3·10⁻³), typically far less
    /// (the errors of neighbouring rows cancel); this bounds it with room.
    const MIDPOINT_TOL: f64 = 1e-3;

    #[test]
    fn pixels_agree_with_a_fine_midpoint_rule() {
        let hole = Rect::new(2.6, 0.4, 4.1, 1.7);
        let mut worst: f64 = 0.0;
        let mut partial = 0;
        for i in 0..8 {
            for j in 0..6 {
                let px = Rect::pixel(i, j);
                let lens = rect_lens_area(px, A, B);
                let m = midpoint(px, 1024, |p| A.contains(p) && B.contains(p));
                worst = worst.max((lens - m).abs());
                let bite = rect_disk_minus_rect_area(px, A, hole);
                let inh = |p: [f64; 2]| {
                    p[0] >= hole.x0 && p[0] <= hole.x1 && p[1] >= hole.y0 && p[1] <= hole.y1
                };
                let m = midpoint(px, 1024, |p| A.contains(p) && !inh(p));
                worst = worst.max((bite - m).abs());
                partial += usize::from(lens > 0.0 && lens < 1.0);
                partial += usize::from(bite > 0.0 && bite < 1.0);
            }
        }
        eprintln!("max |exact − midpoint 1024²| = {worst:.2e} over {partial} partial pixels");
        assert!(worst < MIDPOINT_TOL, "{worst}");
        assert!(partial > 25, "{partial}");
    }
}
