//! Terminal state: a result $q(t)$ (a settling velocity, a drag) is steady once it has been
//! sampled over a whole window $T$ and its spread over that window is small against it,
//!
//! $$\max_{[t-T,\,t]} q - \min_{[t-T,\,t]} q \;\le\; \varepsilon\,|q(t)|.$$
//!
//! For a settling sphere $T$ is a number of particle relaxation times at the current speed,
//! $\tau_p = (\rho_p + \rho_f/2)\,d^2 / (18\,\mu(U/d))$ (added mass included, $\mu$ the
//! apparent viscosity at the shear rate $U/d$); for a towed sphere it is a number of $d/U$.
//! A steady settling sphere in a yield-stress fluid is *arrested* when it is slower than
//! `arrest_ratio` times $U_0 = \Delta\rho\,g d^2/(18\,\mu(0))$, the Stokes velocity at the
//! regularisation's plateau viscosity: it only creeps through the regularised solid.

use std::collections::VecDeque;

/// Fewest samples a window must hold before it can be steady.
pub const MIN_WINDOW_SAMPLES: usize = 10;

/// How large a result was over a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowMagnitudes {
    pub largest: f64,
    /// The least value (signed).
    pub lowest: f64,
    pub first_half: f64,
    pub second_half: f64,
}

/// The samples of one result over the last window.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SteadyWindow {
    samples: VecDeque<(f64, f64)>,
    /// Whether the samples span the whole window, with enough of them to judge it.
    full: bool,
}

impl SteadyWindow {
    /// Adds `value` at time `t` and says whether the result is steady over the last `window`
    /// [s] to the relative `tolerance`.
    pub fn push(&mut self, t: f64, value: f64, window: f64, tolerance: f64) -> bool {
        self.samples.push_back((t, value));
        // Keep one sample at or before the window's start, to know the window is covered.
        while self.samples.len() > 1 && self.samples[1].0 <= t - window {
            self.samples.pop_front();
        }
        self.full = self.samples[0].0 <= t - window && self.samples.len() >= MIN_WINDOW_SAMPLES;
        if !self.full || !value.is_finite() {
            return false;
        }
        let (low, high) = self
            .samples
            .iter()
            .skip(1)
            .fold((value, value), |(lo, hi), &(_, q)| (lo.min(q), hi.max(q)));
        high - low <= tolerance * value.abs()
    }

    /// Once the samples span the window: the largest magnitude inside it, and the mean
    /// magnitudes over its first and second halves (in time).
    pub fn magnitudes(&self) -> Option<WindowMagnitudes> {
        if !self.full {
            return None;
        }
        let (start, end) = (self.samples[0].0, self.samples[self.samples.len() - 1].0);
        let middle = 0.5 * (start + end);
        let mut halves = [(0.0, 0usize); 2];
        let mut largest: f64 = 0.0;
        let mut lowest = f64::INFINITY;
        for &(t, q) in self.samples.iter().skip(1) {
            largest = largest.max(q.abs());
            lowest = lowest.min(q);
            let half = &mut halves[usize::from(t > middle)];
            half.0 += q.abs();
            half.1 += 1;
        }
        let mean = |(sum, count): (f64, usize)| sum / count.max(1) as f64;
        Some(WindowMagnitudes {
            largest,
            lowest,
            first_half: mean(halves[0]),
            second_half: mean(halves[1]),
        })
    }

    /// The mean over the samples inside the window (the last one included).
    pub fn mean(&self) -> f64 {
        let inside = self.samples.iter().skip(1);
        let count = self.samples.len().saturating_sub(1).max(1) as f64;
        inside.map(|&(_, q)| q).sum::<f64>() / count
    }
}

/// The particle relaxation time $\tau_p$ [s] of a sphere of `diameter` and
/// `particle_density` in fluid of `fluid_density` and apparent `viscosity`.
pub fn relaxation_time(
    diameter: f64,
    particle_density: f64,
    fluid_density: f64,
    viscosity: f64,
) -> f64 {
    (particle_density + 0.5 * fluid_density) * diameter * diameter / (18.0 * viscosity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exponential_approach_is_steady_once_its_change_over_the_window_is_below_tolerance() {
        // q = 1 − e^{−t}: the spread over a window T ending at t is e^{−t}(e^T − 1).
        let (window, tolerance, dt) = (1.0, 1e-3, 1e-3);
        let mut w = SteadyWindow::default();
        let mut steady_at = None;
        for step in 0..20_000 {
            let t = step as f64 * dt;
            if w.push(t, 1.0 - (-t).exp(), window, tolerance) {
                steady_at = Some(t);
                break;
            }
        }
        // e^{−t}(e − 1) = 10⁻³(1 − e^{−t}) at t = ln(1000 (e − 1) + 1) ≈ 7.450.
        let expected = (1000.0 * (std::f64::consts::E - 1.0) + 1.0).ln();
        let t = steady_at.expect("steady");
        assert!(
            (t - expected).abs() < 2.0 * dt,
            "steady at {t}, expected {expected}"
        );
    }

    #[test]
    fn an_oscillation_larger_than_the_tolerance_is_never_steady() {
        let mut w = SteadyWindow::default();
        for step in 0..10_000 {
            let t = step as f64 * 1e-2;
            let q = 1.0 + 2e-3 * (3.0 * t).sin();
            assert!(!w.push(t, q, 5.0, 1e-3), "steady at t = {t}");
        }
    }

    #[test]
    fn a_window_needs_its_whole_length_and_enough_samples() {
        let mut w = SteadyWindow::default();
        for step in 0..5 {
            assert!(!w.push(step as f64, 1.0, 2.0, 1e-3), "too few samples");
        }
        let mut w = SteadyWindow::default();
        for step in 0..100 {
            assert!(
                !w.push(step as f64 * 1e-3, 1.0, 1.0, 1e-3),
                "window not covered"
            );
        }
    }
}
