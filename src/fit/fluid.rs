//! The groups of a sphere of diameter $d$ moving at speed $U$ through a Herschel–Bulkley fluid
//! $\tau = \tau_y + K\dot\gamma^n$ of density $\rho_f$, at the shear-rate scale $U/d$
//! (`../shared/reference/VALIDATION.md` §0, data/README.md):
//!
//! $$
//! \mathrm{Re}_{PL} = \frac{\rho_f U^{2-n} d^n}{K}, \qquad
//! \mathrm{Bi} = \frac{\tau_y}{K (U/d)^n}, \qquad
//! \mathrm{Re}^* = \frac{\rho_f U^2}{\tau_y + K (U/d)^n} = \frac{\mathrm{Re}_{PL}}{1 + \mathrm{Bi}},
//! $$
//!
//! and the drag $F = C_d\,\tfrac12 \rho_f U^2\,\pi d^2/4$ that a drag coefficient gives.

use std::f64::consts::PI;

/// A Herschel–Bulkley fluid (Newtonian: $\tau_y = 0$, $K = \mu$, $n = 1$).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    /// $\rho_f$ [kg/m³].
    pub density: f64,
    /// $\tau_y$ [Pa].
    pub yield_stress: f64,
    /// $K$ [Pa sⁿ].
    pub consistency: f64,
    /// $n$ [-].
    pub flow_index: f64,
}

/// The groups of one sphere at one speed, with the inputs a law may also use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups {
    /// $\mathrm{Re}_{PL}$ (= Re for a Newtonian fluid).
    pub re: f64,
    /// $\mathrm{Re}^*$.
    pub re_star: f64,
    /// Bi.
    pub bi: f64,
    /// $n$.
    pub n: f64,
    /// The yield number $Y = \tau_y/(\Delta\rho g d)$ of a settling sphere (0 when not known).
    pub y: f64,
    /// The solid volume fraction $\varphi$.
    pub phi: f64,
}

impl Fluid {
    /// Whether the fluid is Newtonian ($\tau_y = 0$, $n = 1$).
    pub fn is_newtonian(&self) -> bool {
        self.yield_stress == 0.0 && self.flow_index == 1.0
    }

    /// The groups of a sphere of diameter `d` [m] at speed `u` [m/s]; `y` and `phi` are carried.
    pub fn groups(&self, u: f64, d: f64, y: f64, phi: f64) -> Groups {
        let viscous = self.consistency * (u / d).powf(self.flow_index);
        let re = self.density * u.powf(2.0 - self.flow_index) * d.powf(self.flow_index)
            / self.consistency;
        let bi = self.yield_stress / viscous;
        Groups {
            re,
            re_star: re / (1.0 + bi),
            bi,
            n: self.flow_index,
            y,
            phi,
        }
    }
}

/// The drag [N] on a sphere of diameter `d` [m] at speed `u` [m/s] for the drag coefficient
/// `cd` in a fluid of density `rho` [kg/m³].
pub fn drag(cd: f64, rho: f64, u: f64, d: f64) -> f64 {
    cd * 0.5 * rho * u * u * PI * d * d / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_groups_of_a_bingham_fluid_satisfy_re_star_equal_re_over_one_plus_bi() {
        let fluid = Fluid {
            density: 1000.0,
            yield_stress: 2.0,
            consistency: 0.1,
            flow_index: 1.0,
        };
        let g = fluid.groups(0.05, 0.01, 0.0, 0.0);
        assert!((g.re - 1000.0 * 0.05 * 0.01 / 0.1).abs() < 1e-12);
        assert!((g.bi - 2.0 * 0.01 / (0.1 * 0.05)).abs() < 1e-12);
        let direct = 1000.0 * 0.05 * 0.05 / (2.0 + 0.1 * 0.05 / 0.01);
        assert!((g.re_star - direct).abs() < 1e-12 * direct);
    }

    #[test]
    fn stokes_drag_is_three_pi_mu_d_u() {
        let (mu, d, u, rho) = (0.5, 0.01, 0.002, 1000.0);
        let re = rho * u * d / mu;
        assert!((drag(24.0 / re, rho, u, d) - 3.0 * PI * mu * d * u).abs() < 1e-15);
    }
}
