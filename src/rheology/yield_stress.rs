//! The Herschel–Bulkley law and its regularisations.
//!
//! The ideal law $|\tau| = \tau_y + K\dot\gamma^n$ (yielded), $\dot\gamma = 0$ (unyielded) has
//! $\mu = \tau_y/\dot\gamma + K\dot\gamma^{n-1} \to \infty$ as $\dot\gamma \to 0$. Each
//! regularisation replaces it by a bounded law that converges to it as its parameter is refined:
//!
//! * **Papanastasiou** (exponent $m$ [s]): $\mu = \tau_y/g + K g^{n-1}$ evaluated at the
//!   regularised rate $g = \dot\gamma/(1 - e^{-m\dot\gamma})$, which tends to $1/m$ at rest and to
//!   $\dot\gamma$ exponentially fast above $1/m$. For Bingham ($n = 1$) this is exactly
//!   Papanastasiou's $\mu = \mu_p + \tau_y (1 - e^{-m\dot\gamma})/\dot\gamma$, bounded by
//!   $\mu_p + m\tau_y$; for $n < 1$ it also bounds the power-law part, by $K m^{1-n}$.
//! * **Bercovier–Engelman** ($\varepsilon$ [1/s]): the same with $g = \sqrt{\dot\gamma^2 +
//!   \varepsilon^2}$, for Bingham $\mu = \mu_p + \tau_y/\sqrt{\dot\gamma^2 + \varepsilon^2}$.
//! * **Bi-viscosity** (plateau $\mu_0$ [Pa s]): $\mu = \mu_0$ for $\dot\gamma < \dot\gamma_c$ and
//!   the ideal law above, where $\dot\gamma_c$ is the rate at which the ideal viscosity, falling
//!   from infinity, first reaches $\mu_0$ (so $\mu$ is continuous): for Bingham
//!   $\dot\gamma_c = \tau_y/(\mu_0 - \mu_p)$.
//!
//! The regularisation error in a plane Bingham Poiseuille flow scales as $1/(m U/h)$ and
//! $\mu_p/\mu_0$ (`../shared/reference/VALIDATION.md` §5.4).

use super::ViscosityLaw;
use std::fmt;

/// A rheology parameter that breaks a rule: the key (relative to `[fluid.rheology]`), the rule,
/// and the value.
#[derive(Debug, Clone, PartialEq)]
pub struct RheologyError {
    pub key: &'static str,
    pub rule: String,
    pub value: f64,
}

impl RheologyError {
    pub fn new(key: &'static str, rule: &str, value: f64) -> Self {
        RheologyError {
            key,
            rule: rule.into(),
            value,
        }
    }

    pub(super) fn require_positive(key: &'static str, value: f64) -> Result<(), Self> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(RheologyError::new(key, "be > 0", value))
        }
    }
}

impl fmt::Display for RheologyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} must {}, got {}", self.key, self.rule, self.value)
    }
}

impl std::error::Error for RheologyError {}

/// How the unyielded limit is made finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Regularisation {
    /// Exponent $m$ [s].
    Papanastasiou { exponent: f64 },
    /// Plateau viscosity $\mu_0$ [Pa s].
    BiViscosity { plateau_viscosity: f64 },
    /// $\varepsilon$ [1/s].
    BercovierEngelman { epsilon: f64 },
}

impl Regularisation {
    /// The name used in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Regularisation::Papanastasiou { .. } => "papanastasiou",
            Regularisation::BiViscosity { .. } => "bi-viscosity",
            Regularisation::BercovierEngelman { .. } => "bercovier-engelman",
        }
    }

    /// The parameter's value.
    pub fn parameter(&self) -> f64 {
        match *self {
            Regularisation::Papanastasiou { exponent } => exponent,
            Regularisation::BiViscosity { plateau_viscosity } => plateau_viscosity,
            Regularisation::BercovierEngelman { epsilon } => epsilon,
        }
    }
}

/// A regularised Herschel–Bulkley fluid (Bingham when $n = 1$).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerschelBulkley {
    /// $\tau_y$ [Pa].
    pub yield_stress: f64,
    /// $K$ [Pa sⁿ] ($\mu_p$ for Bingham).
    pub consistency: f64,
    /// $n$ [-].
    pub flow_index: f64,
    pub regularisation: Regularisation,
    /// Bi-viscosity only: $\dot\gamma_c$ [1/s], where the plateau meets the ideal law.
    plateau_end: f64,
}

impl HerschelBulkley {
    /// Checks the parameters: $\tau_y \ge 0$, $K > 0$, $n > 0$, a positive regularisation
    /// parameter, and a bounded, positive viscosity at rest.
    pub fn new(
        yield_stress: f64,
        consistency: f64,
        flow_index: f64,
        regularisation: Regularisation,
    ) -> Result<Self, RheologyError> {
        if !(yield_stress.is_finite() && yield_stress >= 0.0) {
            return Err(RheologyError::new(
                "yield_stress",
                "be ≥ 0 (Pa)",
                yield_stress,
            ));
        }
        RheologyError::require_positive("consistency", consistency)?;
        RheologyError::require_positive("flow_index", flow_index)?;
        let mut law = HerschelBulkley {
            yield_stress,
            consistency,
            flow_index,
            regularisation,
            plateau_end: 0.0,
        };
        match regularisation {
            Regularisation::Papanastasiou { exponent } => {
                RheologyError::require_positive("exponent", exponent)?
            }
            Regularisation::BercovierEngelman { epsilon } => {
                RheologyError::require_positive("epsilon", epsilon)?
            }
            Regularisation::BiViscosity { plateau_viscosity } => {
                RheologyError::require_positive("plateau_viscosity", plateau_viscosity)?;
                law.plateau_end = law.plateau_end(plateau_viscosity)?;
            }
        }
        Ok(law)
    }

    /// Whether this is a Bingham fluid ($n = 1$).
    pub fn is_bingham(&self) -> bool {
        self.flow_index == 1.0
    }

    /// The ideal law's viscosity $\tau_y/\dot\gamma + K\dot\gamma^{n-1}$.
    #[inline]
    fn ideal(&self, shear_rate: f64) -> f64 {
        self.yield_stress / shear_rate + self.consistency * shear_rate.powf(self.flow_index - 1.0)
    }

    /// $\dot\gamma_c$: the first rate at which the ideal viscosity, decreasing from infinity at
    /// rest, equals $\mu_0$; an error when it never does (the plateau would not be the low-rate
    /// limit, so the law would not be a regularisation).
    fn plateau_end(&self, plateau: f64) -> Result<f64, RheologyError> {
        let (tau_y, k, n) = (self.yield_stress, self.consistency, self.flow_index);
        let rule = "exceed the smallest viscosity of the ideal law on its decreasing branch";
        if tau_y == 0.0 {
            if n >= 1.0 {
                return Err(RheologyError::new(
                    "plateau_viscosity",
                    "come with yield_stress > 0 or flow_index < 1 (otherwise there is no unyielded limit to regularise)",
                    plateau,
                ));
            }
            return Ok((k / plateau).powf(1.0 / (1.0 - n)));
        }
        // The ideal viscosity decreases up to its minimum at γ̇_m (infinite for n ≤ 1).
        let decreasing_until = if n > 1.0 {
            (tau_y / ((n - 1.0) * k)).powf(1.0 / n)
        } else {
            f64::INFINITY
        };
        let lowest = if n > 1.0 {
            self.ideal(decreasing_until)
        } else if n == 1.0 {
            k
        } else {
            0.0
        };
        if plateau <= lowest {
            return Err(RheologyError::new("plateau_viscosity", rule, plateau));
        }
        // Bisection in log space on ideal(γ̇) = μ0 over the decreasing branch.
        let (mut lo, mut hi) = (tau_y / plateau * 1e-3, tau_y / plateau);
        while self.ideal(hi) > plateau && hi < decreasing_until {
            hi *= 2.0;
        }
        hi = hi.min(decreasing_until);
        while self.ideal(lo) < plateau {
            lo *= 0.5;
        }
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if self.ideal(mid) > plateau {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(hi)
    }
}

impl ViscosityLaw for HerschelBulkley {
    #[inline]
    fn apparent_viscosity(&self, shear_rate: f64) -> f64 {
        let g = match self.regularisation {
            Regularisation::Papanastasiou { exponent } => {
                let x = exponent * shear_rate;
                // g = γ̇ / (1 − e^{−mγ̇}); the series 1/m (1 + x/2) where it would cancel.
                if x < 1e-8 {
                    (1.0 + 0.5 * x) / exponent
                } else {
                    shear_rate / -(-x).exp_m1()
                }
            }
            Regularisation::BercovierEngelman { epsilon } => shear_rate.hypot(epsilon),
            Regularisation::BiViscosity { plateau_viscosity } => {
                if shear_rate < self.plateau_end {
                    return plateau_viscosity;
                }
                shear_rate
            }
        };
        self.ideal(g)
    }

    fn yield_stress(&self) -> f64 {
        self.yield_stress
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bingham(regularisation: Regularisation) -> HerschelBulkley {
        HerschelBulkley::new(2.0, 0.5, 1.0, regularisation).unwrap()
    }

    #[test]
    fn papanastasiou_bingham_is_the_classical_formula() {
        let m = 100.0;
        let law = bingham(Regularisation::Papanastasiou { exponent: m });
        for rate in [1e-12, 1e-3, 0.05, 1.0, 30.0] {
            let classical = 0.5 + 2.0 * -(-m * rate).exp_m1() / rate;
            let mu = law.apparent_viscosity(rate);
            assert!(
                (mu - classical).abs() <= 1e-9 * classical,
                "{rate}: {mu} {classical}"
            );
        }
        assert!((law.apparent_viscosity(0.0) - (0.5 + m * 2.0)).abs() < 1e-9);
    }

    #[test]
    fn bi_viscosity_bingham_is_continuous_at_the_classical_rate() {
        let law = bingham(Regularisation::BiViscosity {
            plateau_viscosity: 1000.0,
        });
        let rate = 2.0 / (1000.0 - 0.5);
        assert!((law.plateau_end - rate).abs() < 1e-12 * rate);
        assert_eq!(law.apparent_viscosity(0.0), 1000.0);
        assert!((law.apparent_viscosity(rate * (1.0 + 1e-9)) - 1000.0).abs() < 1e-4);
    }

    #[test]
    fn every_regularisation_tends_to_the_ideal_law_when_yielded() {
        let rate: f64 = 3.0;
        let ideal = 2.0 / rate + 1.5 * rate.powf(-0.6);
        for regularisation in [
            Regularisation::Papanastasiou { exponent: 1e4 },
            Regularisation::BercovierEngelman { epsilon: 1e-4 },
            Regularisation::BiViscosity {
                plateau_viscosity: 1e4,
            },
        ] {
            let law = HerschelBulkley::new(2.0, 1.5, 0.4, regularisation).unwrap();
            let mu = law.apparent_viscosity(rate);
            assert!((mu - ideal).abs() < 1e-6 * ideal, "{regularisation:?}");
            assert!(law.apparent_viscosity(0.0).is_finite());
        }
    }

    #[test]
    fn shear_thickening_bi_viscosity_keeps_the_high_rate_branch() {
        let law = HerschelBulkley::new(
            1.0,
            1.0,
            1.5,
            Regularisation::BiViscosity {
                plateau_viscosity: 100.0,
            },
        )
        .unwrap();
        let high = 1e4;
        assert!((law.apparent_viscosity(high) - law.ideal(high)).abs() < 1e-12 * law.ideal(high));
        assert_eq!(law.apparent_viscosity(1e-6), 100.0);
    }

    #[test]
    fn meaningless_parameters_are_rejected_with_their_key() {
        let papanastasiou = Regularisation::Papanastasiou { exponent: 10.0 };
        let cases = [
            (
                HerschelBulkley::new(-1.0, 1.0, 1.0, papanastasiou),
                "yield_stress",
            ),
            (
                HerschelBulkley::new(1.0, 1.0, 0.0, papanastasiou),
                "flow_index",
            ),
            (
                HerschelBulkley::new(1.0, 0.0, 1.0, papanastasiou),
                "consistency",
            ),
            (
                HerschelBulkley::new(
                    1.0,
                    1.0,
                    1.0,
                    Regularisation::Papanastasiou { exponent: 0.0 },
                ),
                "exponent",
            ),
            (
                HerschelBulkley::new(
                    1.0,
                    1.0,
                    1.0,
                    Regularisation::BiViscosity {
                        plateau_viscosity: 0.5,
                    },
                ),
                "plateau_viscosity",
            ),
            (
                HerschelBulkley::new(
                    1.0,
                    1.0,
                    1.0,
                    Regularisation::BercovierEngelman { epsilon: -1.0 },
                ),
                "epsilon",
            ),
        ];
        for (result, key) in cases {
            assert_eq!(result.unwrap_err().key, key);
        }
    }
}
