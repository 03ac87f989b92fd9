//! Running mean and variance in f64: Welford's update, mergeable across threads or tiles.
//!
//! For samples `x_1..x_n` the accumulator keeps `n`, the mean `m_n` and `M2_n = Σ (x_i − m_n)²`:
//!
//! ```text
//! push x:   n ← n + 1;  δ = x − m;  m ← m + δ/n;  M2 ← M2 + δ·(x − m)          (Welford 1962)
//! merge B:  n = n_A + n_B;  δ = m_B − m_A;  m = m_A + δ·n_B/n;
//!           M2 = M2_A + M2_B + δ²·n_A·n_B/n                         (Chan, Golub, LeVeque 1979)
//! ```
//!
//! Sample variance `s² = M2/(n − 1)`, variance of the mean `s²/n`, standard error `√(s²/n)`.
//! These updates avoid the catastrophic cancellation of `Σx² − (Σx)²/n` (Knuth, TAOCP vol. 2,
//! §4.2.2; Press et al., *Numerical Recipes*, 3rd ed., §14.1), which matters for radiance
//! estimates whose mean is large compared with their spread.

/// Running count, mean and sum of squared deviations of a stream of f64 samples.
///
/// `merge` is exact up to rounding, so per-thread accumulators can be combined in any grouping;
/// the result is then independent of the grouping up to rounding only (combine in a fixed order
/// if bit-identical output is needed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunningMoments {
    count: u64,
    mean: f64,
    m2: f64,
}

impl RunningMoments {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Accumulates every sample of `samples`.
    pub fn from_slice(samples: &[f64]) -> Self {
        let mut m = Self::new();
        m.extend(samples.iter().copied());
        m
    }

    /// Adds one sample (Welford's update).
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// Adds every sample of an iterator.
    pub fn extend(&mut self, samples: impl IntoIterator<Item = f64>) {
        for x in samples {
            self.push(x);
        }
    }

    /// Combines another accumulator into this one (Chan–Golub–LeVeque pairwise update), as if
    /// all of `other`'s samples had been pushed here.
    pub fn merge(&mut self, other: &RunningMoments) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let na = self.count as f64;
        let nb = other.count as f64;
        let n = na + nb;
        let delta = other.mean - self.mean;
        self.mean += delta * (nb / n);
        self.m2 += other.m2 + delta * delta * (na * nb / n);
        self.count += other.count;
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Sample mean (0 when empty).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sum of squared deviations from the mean, `M2 = Σ (x_i − mean)²`.
    pub fn sum_sq_dev(&self) -> f64 {
        self.m2
    }

    /// Unbiased sample variance `s² = M2/(n − 1)`; `None` for fewer than two samples.
    pub fn sample_variance(&self) -> Option<f64> {
        (self.count >= 2).then(|| self.m2.max(0.0) / (self.count - 1) as f64)
    }

    /// Population (maximum-likelihood) variance `M2/n`; `None` when empty.
    pub fn population_variance(&self) -> Option<f64> {
        (self.count >= 1).then(|| self.m2.max(0.0) / self.count as f64)
    }

    /// Estimated variance of the sample mean, `s²/n`; `None` for fewer than two samples.
    pub fn variance_of_mean(&self) -> Option<f64> {
        self.sample_variance().map(|v| v / self.count as f64)
    }

    /// Estimated standard error of the mean, `√(s²/n)`; `None` for fewer than two samples.
    pub fn std_error(&self) -> Option<f64> {
        self.variance_of_mean().map(f64::sqrt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two-pass reference: mean first, then Σ(x − mean)² (the textbook definition).
    fn two_pass(xs: &[f64]) -> (f64, f64) {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        (mean, var)
    }

    #[test]
    fn hand_computed_mean_and_variance() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, Σ(x−5)² = 32, s² = 32/7, s²/n = 4/7.
        let m = RunningMoments::from_slice(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m.count(), 8);
        assert!((m.mean() - 5.0).abs() < 1e-15);
        assert!((m.sum_sq_dev() - 32.0).abs() < 1e-12);
        assert!((m.sample_variance().unwrap() - 32.0 / 7.0).abs() < 1e-13);
        assert!((m.population_variance().unwrap() - 4.0).abs() < 1e-13);
        assert!((m.variance_of_mean().unwrap() - 4.0 / 7.0).abs() < 1e-13);
        assert!((m.std_error().unwrap() - (4.0f64 / 7.0).sqrt()).abs() < 1e-13);
    }

    #[test]
    fn too_few_samples_give_no_variance() {
        assert_eq!(RunningMoments::new().sample_variance(), None);
        assert_eq!(RunningMoments::new().population_variance(), None);
        let one = RunningMoments::from_slice(&[3.0]);
        assert_eq!(one.mean(), 3.0);
        assert_eq!(one.sample_variance(), None);
        assert_eq!(one.population_variance(), Some(0.0));
        assert_eq!(one.std_error(), None);
    }

    #[test]
    fn large_offset_does_not_cancel() {
        // Values 1e9 + (0..9 repeated 100 times): exact s² = 100·82.5/999 = 8250/999.
        // Σx² − (Σx)²/n loses every digit here (Σx² ≈ 1e21 ≫ 2^53); Welford keeps ~8, as its
        // error bound (≈ condition number mean/sd ≈ 3.5e8, times ε) predicts.
        let xs: Vec<f64> = (0..1000).map(|i| 1e9 + (i % 10) as f64).collect();
        let exact = 8250.0 / 999.0;
        let m = RunningMoments::from_slice(&xs);
        assert!((m.mean() - (1e9 + 4.5)).abs() < 1e-6);
        assert!((m.sample_variance().unwrap() - exact).abs() / exact < 1e-7);
        let (s, s2) = xs.iter().fold((0.0, 0.0), |(s, s2), x| (s + x, s2 + x * x));
        let naive = (s2 - s * s / 1000.0) / 999.0;
        assert!(
            (naive - exact).abs() / exact > 1e-3,
            "naive formula should have cancelled"
        );
    }

    #[test]
    fn merge_equals_pushing_everything_in_one_accumulator() {
        let xs: Vec<f64> = (0..257)
            .map(|i| ((i * 37) % 101) as f64 * 0.1 - 3.0)
            .collect();
        let whole = RunningMoments::from_slice(&xs);
        for split in [0, 1, 100, 256, 257] {
            let mut a = RunningMoments::from_slice(&xs[..split]);
            let b = RunningMoments::from_slice(&xs[split..]);
            a.merge(&b);
            assert_eq!(a.count(), whole.count());
            assert!((a.mean() - whole.mean()).abs() < 1e-13, "split {split}");
            let (va, vw) = (
                a.sample_variance().unwrap(),
                whole.sample_variance().unwrap(),
            );
            assert!((va - vw).abs() / vw < 1e-12, "split {split}");
        }
        let (mean, var) = two_pass(&xs);
        assert!((whole.mean() - mean).abs() < 1e-13);
        assert!((whole.sample_variance().unwrap() - var).abs() / var < 1e-12);
    }
}
