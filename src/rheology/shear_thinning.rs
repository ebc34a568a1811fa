//! Generalised Newtonian laws without a yield stress:
//!
//! * power law $\mu = K \max(\dot\gamma, \dot\gamma_\text{min})^{n-1}$, which is the
//!   Ostwald–de Waele law wherever $\dot\gamma \ge \dot\gamma_\text{min}$;
//! * Carreau $\mu = \mu_\infty + (\mu_0 - \mu_\infty)\,(1 + (\lambda\dot\gamma)^2)^{(n-1)/2}$.

use super::yield_stress::RheologyError;
use super::ViscosityLaw;

/// $\mu = K \max(\dot\gamma, \dot\gamma_\text{min})^{n-1}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    /// $K$ [Pa sⁿ].
    pub consistency: f64,
    /// $n$ [-].
    pub flow_index: f64,
    /// $\dot\gamma_\text{min}$ [1/s]: below it the viscosity stays at $K\dot\gamma_\text{min}^{n-1}$.
    pub minimum_shear_rate: f64,
}

impl PowerLaw {
    pub fn new(
        consistency: f64,
        flow_index: f64,
        minimum_shear_rate: f64,
    ) -> Result<Self, RheologyError> {
        RheologyError::require_positive("consistency", consistency)?;
        RheologyError::require_positive("flow_index", flow_index)?;
        RheologyError::require_positive("minimum_shear_rate", minimum_shear_rate)?;
        Ok(PowerLaw {
            consistency,
            flow_index,
            minimum_shear_rate,
        })
    }
}

impl ViscosityLaw for PowerLaw {
    #[inline]
    fn apparent_viscosity(&self, shear_rate: f64) -> f64 {
        self.consistency
            * shear_rate
                .max(self.minimum_shear_rate)
                .powf(self.flow_index - 1.0)
    }
}

/// $\mu = \mu_\infty + (\mu_0 - \mu_\infty)\,(1 + (\lambda\dot\gamma)^2)^{(n-1)/2}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Carreau {
    /// $\mu_0$ [Pa s].
    pub zero_shear_viscosity: f64,
    /// $\mu_\infty$ [Pa s].
    pub infinite_shear_viscosity: f64,
    /// $\lambda$ [s].
    pub relaxation_time: f64,
    /// $n$ [-].
    pub flow_index: f64,
}

impl Carreau {
    pub fn new(
        zero_shear_viscosity: f64,
        infinite_shear_viscosity: f64,
        relaxation_time: f64,
        flow_index: f64,
    ) -> Result<Self, RheologyError> {
        RheologyError::require_positive("zero_shear_viscosity", zero_shear_viscosity)?;
        RheologyError::require_positive("flow_index", flow_index)?;
        if !(infinite_shear_viscosity.is_finite() && infinite_shear_viscosity >= 0.0) {
            return Err(RheologyError::new(
                "infinite_shear_viscosity",
                "be ≥ 0 (Pa s)",
                infinite_shear_viscosity,
            ));
        }
        if !(relaxation_time.is_finite() && relaxation_time >= 0.0) {
            return Err(RheologyError::new(
                "relaxation_time",
                "be ≥ 0 (s)",
                relaxation_time,
            ));
        }
        Ok(Carreau {
            zero_shear_viscosity,
            infinite_shear_viscosity,
            relaxation_time,
            flow_index,
        })
    }
}

impl ViscosityLaw for Carreau {
    #[inline]
    fn apparent_viscosity(&self, shear_rate: f64) -> f64 {
        let x = self.relaxation_time * shear_rate;
        self.infinite_shear_viscosity
            + (self.zero_shear_viscosity - self.infinite_shear_viscosity)
                * (1.0 + x * x).powf(0.5 * (self.flow_index - 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_follows_ostwald_de_waele_above_the_floor() {
        let law = PowerLaw::new(2.0, 0.5, 1e-3).unwrap();
        assert!((law.apparent_viscosity(4.0) - 1.0).abs() < 1e-15);
        assert_eq!(law.apparent_viscosity(0.0), law.apparent_viscosity(1e-3));
    }

    #[test]
    fn carreau_spans_its_two_plateaus() {
        let law = Carreau::new(10.0, 0.1, 1.0, 0.4).unwrap();
        assert_eq!(law.apparent_viscosity(0.0), 10.0);
        assert!((law.apparent_viscosity(1e9) - 0.1).abs() < 1e-3);
    }

    #[test]
    fn power_law_rejects_a_zero_floor() {
        let error = PowerLaw::new(1.0, 0.5, 0.0).unwrap_err();
        assert_eq!(error.key, "minimum_shear_rate");
    }
}
