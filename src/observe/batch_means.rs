//! The mean of a fluctuating result over a statistically steady window and its standard error
//! by batch means: the window of duration $T$ is cut into $B$ batches of duration $T/B$, each
//! averaged in time, $\bar q_b = \frac{1}{T/B}\int_b q\,dt$, and
//!
//! $$\bar q = \frac1B \sum_b \bar q_b,\qquad
//!   s_{\bar q} = \sqrt{\frac{1}{B(B-1)} \sum_b \big(\bar q_b - \bar q\big)^2}.$$
//!
//! Successive samples of a settling suspension are strongly correlated, so the naive
//! $\sigma/\sqrt N$ over the steps would understate the error by the square root of the
//! correlation length in steps; batches much longer than the correlation time are nearly
//! independent, and $s_{\bar q}$ is then the standard error of $\bar q$ (Flyvbjerg & Petersen
//! 1989, J. Chem. Phys. 91, 461). A sample lasting $\Delta t$ counts in the batch holding its
//! midpoint, so unequal steps are weighted by their duration.

/// The mean of a window and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BatchEstimate {
    pub mean: f64,
    pub stderr: f64,
}

/// The batch-means estimate of `samples`, each `(duration, value)`, in `batches` ≥ 2 batches
/// of equal duration; `None` when a batch holds no sample.
pub fn batch_means(samples: &[(f64, f64)], batches: usize) -> Option<BatchEstimate> {
    assert!(batches >= 2, "batch means need at least two batches");
    let total: f64 = samples.iter().map(|&(dt, _)| dt).sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let mut sums = vec![(0.0, 0.0); batches];
    let mut elapsed = 0.0;
    for &(dt, value) in samples {
        let midpoint = elapsed + 0.5 * dt;
        elapsed += dt;
        let b = ((midpoint / total * batches as f64) as usize).min(batches - 1);
        sums[b].0 += dt;
        sums[b].1 += dt * value;
    }
    let means: Vec<f64> = sums
        .iter()
        .map(|&(duration, integral)| (duration > 0.0).then(|| integral / duration))
        .collect::<Option<_>>()?;
    let b = batches as f64;
    let mean = means.iter().sum::<f64>() / b;
    let spread: f64 = means.iter().map(|m| (m - mean).powi(2)).sum();
    Some(BatchEstimate {
        mean,
        stderr: (spread / (b * (b - 1.0))).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};

    #[test]
    fn a_constant_has_its_value_and_no_error() {
        let samples = vec![(0.1, 2.5); 100];
        let e = batch_means(&samples, 10).unwrap();
        // Rounding alone: the sums of ten durations and their values.
        assert!((e.mean - 2.5).abs() < 1e-14, "{}", e.mean);
        assert!(e.stderr < 1e-14, "{}", e.stderr);
    }

    #[test]
    fn unequal_steps_are_weighted_by_their_duration() {
        // 1 for 3 s in short steps, then 4 for 1 s in one step: the time mean is 1.75.
        let mut samples = vec![(0.5, 1.0); 6];
        samples.push((1.0, 4.0));
        let e = batch_means(&samples, 2).unwrap();
        assert!((e.mean - 0.5 * (1.0 + 2.5)).abs() < 1e-15, "{}", e.mean);
        assert!(
            batch_means(&samples, 8).is_none(),
            "a batch without a sample"
        );
    }

    /// For an AR(1) series q_k = a q_{k−1} + ε_k of unit-variance noise, the variance of the
    /// mean of N samples tends to σ²(1 + a)/((1 − a) N) with σ² = 1/(1 − a²): batch means
    /// find that error, where σ/√N is √19 times too small at a = 0.9.
    #[test]
    fn batch_means_find_the_error_of_the_mean_of_a_correlated_series() {
        let a: f64 = 0.9;
        let n = 200_000;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut normal = move || {
            // Box–Muller.
            let u = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
            let v = rng.next_u64() as f64 / u64::MAX as f64;
            (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
        };
        let mut q = 0.0;
        let samples: Vec<(f64, f64)> = (0..n)
            .map(|_| {
                q = a * q + normal();
                (1.0, q)
            })
            .collect();
        let sigma2 = 1.0 / (1.0 - a * a);
        let exact = (sigma2 * (1.0 + a) / ((1.0 - a) * n as f64)).sqrt();
        let e = batch_means(&samples, 20).unwrap();
        // With 20 batches the estimate of an error has a relative spread of 1/√(2·19) ≈ 16 %:
        // allow three of those.
        assert!(
            (e.stderr / exact - 1.0).abs() < 0.5,
            "batch means {} against {exact}",
            e.stderr
        );
        assert!(e.mean.abs() < 4.0 * exact, "mean {} ± {exact}", e.mean);
        let naive = (sigma2 / n as f64).sqrt();
        assert!(
            e.stderr > 3.0 * naive,
            "{} against the naive {naive}",
            e.stderr
        );
    }
}
