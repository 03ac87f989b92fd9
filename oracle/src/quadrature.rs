//! Deterministic quadrature: Gauss–Legendre rules of any order, composite (panel) and adaptive
//! 1D integration, tensor-product 2D integration over rectangles — plus the tiny `V3` vector
//! type shared by the geometric modules of this crate.
//!
//! Gauss–Legendre nodes are the roots of the Legendre polynomial `P_n`, found by Newton
//! iteration on the three-term recurrence `(k+1) P_{k+1}(x) = (2k+1) x P_k(x) − k P_{k−1}(x)`,
//! with weights `w_i = 2 / ((1 − x_i²) P_n'(x_i)²)` (Abramowitz & Stegun 25.4.29; Press et al.,
//! "Numerical Recipes", 3rd ed., §4.6 `gauleg`). An `n`-point rule integrates every polynomial
//! of degree `≤ 2n − 1` exactly.
//!
//! Integrands with kinks or jumps (pixel coverage, shutter coverage) converge slowly under a
//! single high-order rule; split the domain at the kinks (`integrate_breaks`) or let
//! `integrate_adaptive` bisect until two levels agree.

use std::ops::{Add, Mul, Neg, Sub};

/// A 3-vector of f64, used by every geometric oracle in this crate.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct V3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl V3 {
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        V3 { x, y, z }
    }
    pub const fn from_array(a: [f64; 3]) -> Self {
        V3::new(a[0], a[1], a[2])
    }
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn cross(self, o: V3) -> V3 {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    pub fn length(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// The unit vector along `self`, or `None` for a zero or non-finite vector.
    pub fn normalized(self) -> Option<V3> {
        let l = self.length();
        (l > 0.0 && l.is_finite()).then(|| self * (1.0 / l))
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for V3 {
    type Output = V3;
    fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f64> for V3 {
    type Output = V3;
    fn mul(self, s: f64) -> V3 {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for V3 {
    type Output = V3;
    fn neg(self) -> V3 {
        V3::new(-self.x, -self.y, -self.z)
    }
}

/// An `n`-point Gauss–Legendre rule on `[−1, 1]`: nodes ascending, with their weights.
#[derive(Clone, Debug)]
pub struct GaussLegendre {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

/// `(P_n(x), P_n'(x))` by the recurrence `(k+1)P_{k+1} = (2k+1) x P_k − k P_{k−1}` and
/// `P_n'(x) = n (x P_n − P_{n−1}) / (x² − 1)` (A&S 22.7.10, 22.8.5). Valid for `|x| < 1`.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

impl GaussLegendre {
    /// The `n`-point rule (`n ≥ 1`). Node `i` (descending from the Tricomi initial guess
    /// `cos(π (i + 3/4) / (n + 1/2))`) is polished by Newton's method on `P_n` to full f64
    /// precision; weights `w_i = 2 / ((1 − x_i²) P_n'(x_i)²)` (A&S 25.4.29).
    pub fn new(n: usize) -> Self {
        assert!(n >= 1, "a Gauss–Legendre rule needs at least one node");
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let m = n.div_ceil(2);
        for i in 0..m {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            if d.is_finite() {
                dp = d;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[i] = -x;
            nodes[n - 1 - i] = x;
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        GaussLegendre { nodes, weights }
    }

    /// `∫_a^b f(x) dx ≈ (b−a)/2 Σ w_i f((a+b)/2 + (b−a)/2 x_i)`.
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let s: f64 = self
            .nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(mid + half * x))
            .sum();
        s * half
    }

    /// Tensor-product rule over the rectangle `[x0, x1] × [y0, y1]`:
    /// `∫∫ f ≈ Σ_i Σ_j w_i w_j f(x_i, y_j) · (x1−x0)(y1−y0)/4`. Exact for `x^p y^q`, `p, q ≤ 2n−1`.
    pub fn integrate_2d(
        &self,
        [x0, x1]: [f64; 2],
        [y0, y1]: [f64; 2],
        mut f: impl FnMut(f64, f64) -> f64,
    ) -> f64 {
        self.integrate(x0, x1, |x| self.integrate(y0, y1, |y| f(x, y)))
    }
}

/// Composite rule: `∫_a^b f` with `panels` equal panels, each integrated by `rule`.
pub fn integrate_panels(
    rule: &GaussLegendre,
    a: f64,
    b: f64,
    panels: usize,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|k| {
            let lo = a + h * k as f64;
            let hi = if k + 1 == panels { b } else { lo + h };
            rule.integrate(lo, hi, &mut f)
        })
        .sum()
}

/// `∫ f` over `[breaks[0], breaks[last]]`, integrating each piece between consecutive break
/// points with `rule`. With the kinks of `f` among the breaks, a piecewise polynomial of degree
/// `≤ 2n−1` is integrated exactly. Breaks are sorted internally; non-finite ones are dropped.
pub fn integrate_breaks(
    rule: &GaussLegendre,
    breaks: &[f64],
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    let mut b: Vec<f64> = breaks.iter().copied().filter(|x| x.is_finite()).collect();
    b.sort_by(f64::total_cmp);
    b.dedup();
    b.windows(2)
        .map(|w| rule.integrate(w[0], w[1], &mut f))
        .sum()
}

/// Adaptive bisection. `[a, b]` is first split into `initial_panels` equal panels; a panel is
/// accepted when its `rule` estimate and the sum over its two halves differ by at most its share
/// of `tol`, otherwise both halves are refined, to at most `max_depth` levels. Returns the sum
/// of the accepted two-halves estimates.
///
/// Like every adaptive rule it can be fooled by a feature that falls between the nodes of both
/// levels; choose `initial_panels` finer than the narrowest feature, or use `integrate_breaks`
/// when the kinks are known.
pub fn integrate_adaptive(
    rule: &GaussLegendre,
    a: f64,
    b: f64,
    initial_panels: usize,
    tol: f64,
    max_depth: u32,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    fn rec(
        rule: &GaussLegendre,
        a: f64,
        b: f64,
        whole: f64,
        tol: f64,
        depth: u32,
        f: &mut dyn FnMut(f64) -> f64,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let l = rule.integrate(a, m, &mut *f);
        let r = rule.integrate(m, b, &mut *f);
        if depth == 0 || (l + r - whole).abs() <= tol {
            return l + r;
        }
        rec(rule, a, m, l, 0.5 * tol, depth - 1, f) + rec(rule, m, b, r, 0.5 * tol, depth - 1, f)
    }
    let panels = initial_panels.max(1);
    let h = (b - a) / panels as f64;
    let ptol = tol / panels as f64;
    (0..panels)
        .map(|k| {
            let lo = a + h * k as f64;
            let hi = if k + 1 == panels { b } else { lo + h };
            let whole = rule.integrate(lo, hi, &mut f);
            rec(rule, lo, hi, whole, ptol, max_depth, &mut f)
        })
        .sum()
}

/// Tensor-product composite rule over `[x0, x1] × [y0, y1]` split at the break points
/// `xbreaks` (in x) and `ybreaks` (in y), each cell integrated by the tensor-product `rule`.
/// The range ends are always included. Exact for piecewise bivariate polynomials of degree
/// `≤ 2n−1` in each variable whose pieces are the cells.
pub fn integrate_2d_breaks(
    rule: &GaussLegendre,
    [x0, x1]: [f64; 2],
    [y0, y1]: [f64; 2],
    xbreaks: &[f64],
    ybreaks: &[f64],
    mut f: impl FnMut(f64, f64) -> f64,
) -> f64 {
    let cuts = |lo: f64, hi: f64, br: &[f64]| {
        let mut v: Vec<f64> = br.iter().copied().filter(|t| *t > lo && *t < hi).collect();
        v.push(lo);
        v.push(hi);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let xs = cuts(x0, x1, xbreaks);
    let ys = cuts(y0, y1, ybreaks);
    let mut sum = 0.0;
    for xw in xs.windows(2) {
        for yw in ys.windows(2) {
            sum += rule.integrate_2d([xw[0], xw[1]], [yw[0], yw[1]], &mut f);
        }
    }
    sum
}

/// SplitMix64 (Steele, Lea & Flood 2014) mapped to a uniform f64 in `[0, 1)`: the fixed-seed
/// generator of this crate's own Monte Carlo tests.
#[cfg(test)]
pub(crate) fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_a^b x^k dx
    fn monomial_integral(k: i32, a: f64, b: f64) -> f64 {
        (b.powi(k + 1) - a.powi(k + 1)) / (k + 1) as f64
    }

    #[test]
    fn weights_sum_to_interval_length_for_orders_1_to_64() {
        for n in 1..=64 {
            let g = GaussLegendre::new(n);
            let s: f64 = g.weights.iter().sum();
            assert!((s - 2.0).abs() < 1e-13, "n={n} sum={s}");
            assert!((g.integrate(1.0, 4.5, |_| 1.0) - 3.5).abs() < 1e-13);
        }
    }

    #[test]
    fn nodes_are_roots_of_legendre_sorted_and_symmetric() {
        for n in [2, 5, 16, 32, 33, 48] {
            let g = GaussLegendre::new(n);
            for i in 0..n {
                assert!(legendre(n, g.nodes[i]).0.abs() < 1e-13);
                assert!((g.nodes[i] + g.nodes[n - 1 - i]).abs() < 1e-15);
                if i > 0 {
                    assert!(g.nodes[i] > g.nodes[i - 1]);
                }
            }
        }
    }

    #[test]
    fn hand_computed_three_point_rule() {
        let g = GaussLegendre::new(3);
        let r = (0.6f64).sqrt();
        assert!(
            (g.nodes[0] + r).abs() < 1e-15 && g.nodes[1] == 0.0 && (g.nodes[2] - r).abs() < 1e-15
        );
        assert!(
            (g.weights[0] - 5.0 / 9.0).abs() < 1e-15 && (g.weights[1] - 8.0 / 9.0).abs() < 1e-15
        );
    }

    #[test]
    fn integrates_degree_2n_minus_1_exactly_but_not_degree_2n() {
        // On [0, 1] (shifted so odd monomials are not trivially zero).
        for n in [1usize, 2, 3, 4, 8, 16, 24, 32] {
            let g = GaussLegendre::new(n);
            for k in 0..=(2 * n as i32 - 1) {
                let exact = monomial_integral(k, 0.0, 1.0);
                let got = g.integrate(0.0, 1.0, |x| x.powi(k));
                assert!((got - exact).abs() < 1e-13 * exact.max(1e-3), "n={n} k={k}");
            }
        }
        // Degree 2n is not exact: the remainder for x^{2n} on [−1, 1] is
        // 2^{2n+1} (n!)^4 / ((2n+1) ((2n)!)^2)  (A&S 25.4.29).
        for n in 1usize..=10 {
            let g = GaussLegendre::new(n);
            let k = 2 * n as i32;
            let err = monomial_integral(k, -1.0, 1.0) - g.integrate(-1.0, 1.0, |x| x.powi(k));
            let fact = |m: usize| (1..=m).map(|i| i as f64).product::<f64>();
            let theory =
                2f64.powi(k + 1) * fact(n).powi(4) / ((k + 1) as f64 * fact(2 * n).powi(2));
            assert!(
                (err - theory).abs() < 1e-12 * theory.max(1e-3),
                "n={n}: {err} vs {theory}"
            );
        }
    }

    #[test]
    fn tensor_product_integrates_bivariate_polynomials_exactly() {
        let g = GaussLegendre::new(6);
        for p in 0..12 {
            for q in 0..12 {
                let exact = monomial_integral(p, -0.5, 2.0) * monomial_integral(q, 1.0, 1.5);
                let got = g.integrate_2d([-0.5, 2.0], [1.0, 1.5], |x, y| x.powi(p) * y.powi(q));
                assert!(
                    (got - exact).abs() < 1e-12 * exact.abs().max(1.0),
                    "p={p} q={q}"
                );
            }
        }
    }

    #[test]
    fn smooth_integrand_converges_to_machine_precision() {
        let g = GaussLegendre::new(16);
        let e = g.integrate(0.0, 1.0, f64::exp);
        assert!((e - (std::f64::consts::E - 1.0)).abs() < 1e-15);
    }

    #[test]
    fn breaks_at_kink_make_abs_exact_while_single_rule_is_not() {
        // ∫_0^1 |x − 0.3| dx = 0.3²/2 + 0.7²/2 = 0.29
        let g = GaussLegendre::new(8);
        let f = |x: f64| (x - 0.3).abs();
        let with = integrate_breaks(&g, &[0.0, 1.0, 0.3], f);
        assert!((with - 0.29).abs() < 1e-15);
        assert!((g.integrate(0.0, 1.0, f) - 0.29).abs() > 1e-6);
    }

    #[test]
    fn adaptive_resolves_kink_and_jump_without_knowing_where_they_are() {
        let g = GaussLegendre::new(8);
        let kink = integrate_adaptive(&g, 0.0, 1.0, 1, 1e-12, 40, |x| (x - 1.0 / 3.0).abs());
        let exact = (1.0 / 9.0 + 4.0 / 9.0) / 2.0;
        assert!((kink - exact).abs() < 1e-11, "{kink}");
        let step = integrate_adaptive(
            &g,
            0.0,
            1.0,
            4,
            1e-10,
            40,
            |x| if x < 0.7 { 1.0 } else { 0.0 },
        );
        assert!((step - 0.7).abs() < 1e-9, "{step}");
        let panels = integrate_panels(&g, 0.0, 2.0, 7, |x| x * x);
        assert!((panels - 8.0 / 3.0).abs() < 1e-14);
    }

    #[test]
    fn breaks_2d_integrate_piecewise_polynomial_exactly() {
        // f = max(x − 0.25, 0) · |y − 0.6| on [0, 1]²: ∫ = (0.75²/2) · (0.6²/2 + 0.4²/2)
        let g = GaussLegendre::new(3);
        let f = |x: f64, y: f64| (x - 0.25).max(0.0) * (y - 0.6).abs();
        let got = integrate_2d_breaks(&g, [0.0, 1.0], [0.0, 1.0], &[0.25, 7.0], &[0.6], f);
        let exact = (0.75f64 * 0.75 / 2.0) * (0.36 / 2.0 + 0.16 / 2.0);
        assert!((got - exact).abs() < 1e-15, "{got} {exact}");
        assert!((g.integrate_2d([0.0, 1.0], [0.0, 1.0], f) - exact).abs() > 1e-6);
    }

    #[test]
    fn v3_cross_is_right_handed_and_orthogonal() {
        let x = V3::new(1.0, 0.0, 0.0);
        let y = V3::new(0.0, 1.0, 0.0);
        assert_eq!(x.cross(y), V3::new(0.0, 0.0, 1.0));
        let a = V3::new(0.3, -1.2, 2.0);
        let b = V3::new(-0.7, 0.4, 0.9);
        let c = a.cross(b);
        assert!(c.dot(a).abs() < 1e-15 && c.dot(b).abs() < 1e-15);
        assert!((V3::new(3.0, 4.0, 0.0).normalized().unwrap().length() - 1.0).abs() < 1e-15);
        assert!(V3::default().normalized().is_none());
    }
}
