//! The analytic ellipse/ellipsoid of FCG 4th ed. §13.2 ("Instancing"), computed directly from
//! its quadric, independently of the tracer (which transforms rays into a unit sphere's frame).
//!
//! A unit sphere scaled by `s`, rotated by `R` and translated by `c` (docs/scene-format.md's transform order:
//! scale, then rotate, then translate) is the quadric `(x − c)ᵀ A (x − c) = 1` with
//! `A = R diag(1/s²) Rᵀ`; more generally the image `x = M y + c` of the unit sphere `|y| = 1`
//! under an invertible linear map `M` has `A = (M Mᵀ)⁻¹`. A ray `a + t b` (any non-zero `b`;
//! docs/conventions.md: `b` need not be unit length) meets it where
//! `(bᵀAb) t² + 2 (oᵀAb) t + (oᵀAo − 1) = 0`, `o = a − c`; the outward normal is the gradient
//! `2A(x − c)`, normalised. The same code serves `N = 2` (ellipse) and `N = 3` (ellipsoid).

/// The quadric `(x − center)ᵀ A (x − center) = 1` with `A` symmetric positive definite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadric<const N: usize> {
    pub center: [f64; N],
    pub a: [[f64; N]; N],
}

/// A 3D ellipsoid.
pub type Ellipsoid = Quadric<3>;
/// A 2D ellipse.
pub type Ellipse = Quadric<2>;

/// A ray hit: parameter `t`, point `a + t b`, outward unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadricHit<const N: usize> {
    pub t: f64,
    pub point: [f64; N],
    pub normal: [f64; N],
}

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn mat_vec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| dot(&m[i], v))
}

/// `R D Rᵀ` with `D = diag(d)`.
fn conjugate_diag<const N: usize>(r: &[[f64; N]; N], d: &[f64; N]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..N).map(|k| r[i][k] * d[k] * r[j][k]).sum()))
}

/// Rotation by `degrees` about unit-normalised `axis`, right-hand rule (Rodrigues' formula
/// `R = cosθ I + sinθ [k]× + (1 − cosθ) k kᵀ`); `None` for a zero axis.
pub fn rotation_matrix(axis: [f64; 3], degrees: f64) -> Option<[[f64; 3]; 3]> {
    let l = dot(&axis, &axis).sqrt();
    if !(l > 0.0 && l.is_finite()) {
        return None;
    }
    let k = axis.map(|x| x / l);
    let (s, c) = degrees.to_radians().sin_cos();
    let cross = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    Some(std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (if i == j { c } else { 0.0 }) + s * cross[i][j] + (1.0 - c) * k[i] * k[j]
        })
    }))
}

impl Quadric<3> {
    /// The unit sphere scaled by `semi_axes`, then rotated by `rotation` (axis, degrees; right-hand
    /// rule), then translated to `center`: `A = R diag(1/s²) Rᵀ`. `None` for a zero semi-axis
    /// or a zero rotation axis.
    pub fn ellipsoid(
        semi_axes: [f64; 3],
        rotation: Option<([f64; 3], f64)>,
        center: [f64; 3],
    ) -> Option<Self> {
        if semi_axes.iter().any(|&s| s == 0.0 || !s.is_finite()) {
            return None;
        }
        let r = match rotation {
            Some((axis, deg)) => rotation_matrix(axis, deg)?,
            None => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        };
        Some(Quadric {
            center,
            a: conjugate_diag(&r, &semi_axes.map(|s| 1.0 / (s * s))),
        })
    }

    /// The image `x = M y + center` of the unit sphere: `A = (M Mᵀ)⁻¹` (inverse by the adjugate,
    /// `None` if `M` is singular to working precision).
    pub fn ellipsoid_from_linear(m: [[f64; 3]; 3], center: [f64; 3]) -> Option<Self> {
        let g: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| dot(&m[i], &m[j])));
        let cof = |i: usize, j: usize| {
            let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
            let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
            g[r0][c0] * g[r1][c1] - g[r0][c1] * g[r1][c0]
        };
        let det = (0..3).map(|j| g[0][j] * cof(0, j)).sum::<f64>();
        let scale = (0..3).map(|i| dot(&g[i], &g[i])).sum::<f64>().powf(1.5);
        if det.abs() <= 1e-14 * scale || !det.is_finite() {
            return None;
        }
        Some(Quadric {
            center,
            a: std::array::from_fn(|i| std::array::from_fn(|j| cof(j, i) / det)),
        })
    }
}

impl Quadric<2> {
    /// The unit circle scaled by `semi_axes`, rotated by `degrees` (counter-clockwise, x toward
    /// y) and translated to `center`.
    pub fn ellipse(semi_axes: [f64; 2], degrees: f64, center: [f64; 2]) -> Option<Self> {
        if semi_axes.iter().any(|&s| s == 0.0 || !s.is_finite()) {
            return None;
        }
        let (s, c) = degrees.to_radians().sin_cos();
        let r = [[c, -s], [s, c]];
        Some(Quadric {
            center,
            a: conjugate_diag(&r, &semi_axes.map(|s| 1.0 / (s * s))),
        })
    }
}

impl<const N: usize> Quadric<N> {
    /// The implicit function `(x − c)ᵀ A (x − c) − 1`: zero on the surface, negative inside.
    pub fn value(&self, x: [f64; N]) -> f64 {
        let d: [f64; N] = std::array::from_fn(|i| x[i] - self.center[i]);
        dot(&d, &mat_vec(&self.a, &d)) - 1.0
    }

    /// Outward unit normal at `x`: `A(x − c) / |A(x − c)|` (the gradient of `value`, halved).
    pub fn normal_at(&self, x: [f64; N]) -> [f64; N] {
        let d: [f64; N] = std::array::from_fn(|i| x[i] - self.center[i]);
        let g = mat_vec(&self.a, &d);
        let l = dot(&g, &g).sqrt();
        g.map(|v| v / l)
    }

    /// Nearest hit of the ray `a + t b` with `t ∈ (tmin, tmax)`: the roots of
    /// `α t² + 2β t + γ = 0` (`α = bᵀAb`, `β = oᵀAb`, `γ = oᵀAo − 1`, `o = a − c`) in the
    /// cancellation-free form `q = −(β + sign(β) sqrt(β² − αγ))`, `t = q/α, γ/q`. `None` on a miss,
    /// for `b = 0`, or if neither root is in range.
    pub fn hit(&self, a: [f64; N], b: [f64; N], tmin: f64, tmax: f64) -> Option<QuadricHit<N>> {
        let o: [f64; N] = std::array::from_fn(|i| a[i] - self.center[i]);
        let ab = mat_vec(&self.a, &b);
        let (alpha, beta, gamma) = (
            dot(&b, &ab),
            dot(&o, &ab),
            dot(&o, &mat_vec(&self.a, &o)) - 1.0,
        );
        if alpha <= 0.0 || alpha.is_nan() {
            return None;
        }
        let disc = beta * beta - alpha * gamma;
        if disc < 0.0 {
            return None;
        }
        let q = -(beta + beta.signum() * disc.sqrt());
        let (r1, r2) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            (q / alpha, gamma / q)
        };
        let (lo, hi) = (r1.min(r2), r1.max(r2));
        let t = [lo, hi].into_iter().find(|&t| t > tmin && t < tmax)?;
        let point: [f64; N] = std::array::from_fn(|i| a[i] + t * b[i]);
        Some(QuadricHit {
            t,
            point,
            normal: self.normal_at(point),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::splitmix;

    const INF: f64 = f64::INFINITY;

    fn close<const N: usize>(a: [f64; N], b: [f64; N], tol: f64) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < tol)
    }

    /// Brute force: march along the ray in small steps, then bisect the first sign change.
    fn march<const N: usize>(q: &Quadric<N>, a: [f64; N], b: [f64; N], tmax: f64) -> Option<f64> {
        let f = |t: f64| q.value(std::array::from_fn(|i| a[i] + t * b[i]));
        let steps = 20_000;
        let h = tmax / steps as f64;
        let s0 = f(1e-9).signum();
        for k in 1..=steps {
            let (mut lo, mut hi) = ((k - 1) as f64 * h, k as f64 * h);
            if f(hi).signum() != s0 {
                for _ in 0..80 {
                    let m = 0.5 * (lo + hi);
                    if f(m).signum() == s0 { lo = m } else { hi = m }
                }
                return Some(0.5 * (lo + hi));
            }
        }
        None
    }

    #[test]
    fn hand_computed_sphere_and_axis_aligned_ellipsoid() {
        let sphere = Ellipsoid::ellipsoid([2.0; 3], None, [0.0; 3]).unwrap();
        let h = sphere
            .hit([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, INF)
            .unwrap();
        assert!((h.t - 3.0).abs() < 1e-15 && close(h.normal, [-1.0, 0.0, 0.0], 1e-15));
        let e = Ellipsoid::ellipsoid([2.0, 1.0, 1.0], None, [0.0; 3]).unwrap();
        assert!(
            (e.hit([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, INF)
                .unwrap()
                .t
                - 3.0)
                .abs()
                < 1e-15
        );
        assert!(
            (e.hit([0.0, 0.0, 5.0], [0.0, 0.0, -1.0], 0.0, INF)
                .unwrap()
                .t
                - 4.0)
                .abs()
                < 1e-15
        );
        // a ray starting inside leaves through the far root
        let inside = e.hit([0.0; 3], [0.0, 1.0, 0.0], 0.0, INF).unwrap();
        assert!((inside.t - 1.0).abs() < 1e-15 && close(inside.normal, [0.0, 1.0, 0.0], 1e-15));
        // window and misses
        assert!(e.hit([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, 2.9).is_none());
        assert!(
            (e.hit([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0], 3.5, INF)
                .unwrap()
                .t
                - 7.0)
                .abs()
                < 1e-14
        );
        assert!(e.hit([-5.0, 1.5, 0.0], [1.0, 0.0, 0.0], 0.0, INF).is_none());
        assert!(e.hit([-5.0, 0.0, 0.0], [0.0; 3], 0.0, INF).is_none());
        assert!(Ellipsoid::ellipsoid([0.0, 1.0, 1.0], None, [0.0; 3]).is_none());
    }

    #[test]
    fn design_md_instance_scale_rotate_translate() {
        // scale [2,1,1], rotate 45° about +z (x toward y), translate [1,0,0]
        let e = Ellipsoid::ellipsoid(
            [2.0, 1.0, 1.0],
            Some(([0.0, 0.0, 1.0], 45.0)),
            [1.0, 0.0, 0.0],
        )
        .unwrap();
        let u = [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0];
        let a = [1.0 + 10.0 * u[0], 10.0 * u[1], 0.0];
        let h = e.hit(a, u.map(|x| -x), 0.0, INF).unwrap();
        assert!((h.t - 8.0).abs() < 1e-13 && close(h.normal, u, 1e-14));
        // the minor axis is along (−sin45, cos45, 0) with semi-axis 1
        let w = [-u[0], u[1], 0.0];
        let h = e
            .hit([1.0 + 5.0 * w[0], 5.0 * w[1], 0.0], w.map(|x| -x), 0.0, INF)
            .unwrap();
        assert!((h.t - 4.0).abs() < 1e-13);
        // the same ellipsoid from its linear map M = R S
        let r = rotation_matrix([0.0, 0.0, 1.0], 45.0).unwrap();
        let m: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| r[i][j] * [2.0, 1.0, 1.0][j]));
        let e2 = Ellipsoid::ellipsoid_from_linear(m, [1.0, 0.0, 0.0]).unwrap();
        for i in 0..3 {
            assert!(close(e.a[i], e2.a[i], 1e-14));
        }
        assert!(
            Ellipsoid::ellipsoid_from_linear(
                [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                [0.0; 3]
            )
            .is_none()
        );
    }

    fn random_ellipsoid(s: &mut u64) -> Ellipsoid {
        let mut g = || splitmix(s);
        Ellipsoid::ellipsoid(
            [0.3 + 2.0 * g(), 0.3 + 2.0 * g(), 0.3 + 2.0 * g()],
            Some(([g() - 0.5, g() - 0.5, g() - 0.5], 360.0 * g())),
            [g() - 0.5, g() - 0.5, g() - 0.5],
        )
        .unwrap()
    }

    #[test]
    fn hits_lie_on_the_surface_and_match_ray_marching() {
        let mut s = 51u64;
        let mut hits = 0;
        for _ in 0..20 {
            let e = random_ellipsoid(&mut s);
            let a = [
                6.0 * (splitmix(&mut s) - 0.5),
                6.0 * (splitmix(&mut s) - 0.5),
                8.0,
            ];
            let b = [
                e.center[0] - a[0] + splitmix(&mut s) - 0.5,
                e.center[1] - a[1],
                e.center[2] - a[2],
            ];
            let got = e.hit(a, b, 0.0, INF);
            let brute = march(&e, a, b, 3.0);
            assert_eq!(got.is_some(), brute.is_some());
            if let (Some(h), Some(t)) = (got, brute) {
                hits += 1;
                assert!(e.value(h.point).abs() < 1e-12);
                assert!((h.t - t).abs() < 1e-10, "{} vs {t}", h.t);
                // outward: the normal points away from the centre's side
                let d: [f64; 3] = std::array::from_fn(|i| h.point[i] - e.center[i]);
                assert!(dot(&h.normal, &d) > 0.0 && dot(&h.normal, &b) < 0.0);
            }
        }
        assert!(hits >= 10, "too few hits to mean anything: {hits}");
    }

    #[test]
    fn normals_are_orthogonal_to_finite_difference_tangents_and_match_gradient() {
        let mut s = 61u64;
        for _ in 0..10 {
            let (sx, sy, sz) = (
                0.5 + splitmix(&mut s),
                0.5 + splitmix(&mut s),
                0.5 + splitmix(&mut s),
            );
            let (axis, deg) = (
                [splitmix(&mut s), 1.0, -splitmix(&mut s)],
                300.0 * splitmix(&mut s),
            );
            let c = [0.2, -0.3, 0.7];
            let e = Ellipsoid::ellipsoid([sx, sy, sz], Some((axis, deg)), c).unwrap();
            let r = rotation_matrix(axis, deg).unwrap();
            // surface parameterisation x(θ, φ) = R diag(s) y(θ, φ) + c
            let x = |th: f64, ph: f64| {
                let y = [
                    sx * th.sin() * ph.cos(),
                    sy * th.sin() * ph.sin(),
                    sz * th.cos(),
                ];
                let ry = mat_vec(&r, &y);
                [ry[0] + c[0], ry[1] + c[1], ry[2] + c[2]]
            };
            let (th, ph) = (0.3 + 2.5 * splitmix(&mut s), 6.0 * splitmix(&mut s));
            let p = x(th, ph);
            assert!(e.value(p).abs() < 1e-13);
            let n = e.normal_at(p);
            let h = 1e-6;
            for (d1, d2) in [(h, 0.0), (0.0, h)] {
                let (p1, p0) = (x(th + d1, ph + d2), x(th - d1, ph - d2));
                let t: [f64; 3] = std::array::from_fn(|i| (p1[i] - p0[i]) / (2.0 * h));
                let tl = dot(&t, &t).sqrt();
                assert!(dot(&n, &t).abs() < 1e-8 * tl.max(1.0));
            }
            // central-difference gradient of the implicit function, normalised
            let g: [f64; 3] = std::array::from_fn(|i| {
                let mut hi = p;
                let mut lo = p;
                hi[i] += h;
                lo[i] -= h;
                (e.value(hi) - e.value(lo)) / (2.0 * h)
            });
            let gl = dot(&g, &g).sqrt();
            assert!(close(n, g.map(|v| v / gl), 1e-8));
        }
    }

    #[test]
    fn hit_parameter_scales_inversely_with_direction_length() {
        let mut s = 71u64;
        for _ in 0..10 {
            let e = random_ellipsoid(&mut s);
            let a = [0.1, 0.2, 6.0];
            let b = [e.center[0] - 0.1, e.center[1] - 0.2, e.center[2] - 6.0];
            let h1 = e.hit(a, b, 0.0, INF).unwrap();
            for k in [1e-3, 0.37, 4.0, 1e3] {
                let hk = e.hit(a, b.map(|x| x * k), 0.0, INF).unwrap();
                assert!((hk.t * k - h1.t).abs() < 1e-12 * h1.t.max(1.0));
                assert!(close(hk.point, h1.point, 1e-12) && close(hk.normal, h1.normal, 1e-12));
            }
        }
    }

    #[test]
    fn ellipse_in_2d_hand_values_and_surface() {
        let e = Ellipse::ellipse([3.0, 1.0], 90.0, [1.0, 1.0]).unwrap();
        // rotated 90°: the long axis is along y
        let h = e.hit([1.0, -5.0], [0.0, 2.0], 0.0, INF).unwrap();
        assert!((h.t - 1.5).abs() < 1e-14 && close(h.normal, [0.0, -1.0], 1e-14));
        let h = e.hit([-4.0, 1.0], [1.0, 0.0], 0.0, INF).unwrap();
        assert!((h.t - 4.0).abs() < 1e-14 && close(h.normal, [-1.0, 0.0], 1e-14));
        let e = Ellipse::ellipse([2.0, 0.5], 30.0, [0.0, 0.0]).unwrap();
        let h = e.hit([-3.0, 0.1], [1.0, 0.05], 0.0, INF).unwrap();
        assert!(e.value(h.point).abs() < 1e-13);
        let t = march(&e, [-3.0, 0.1], [1.0, 0.05], 6.0).unwrap();
        assert!((h.t - t).abs() < 1e-10);
    }
}
