//! The dimensionless groups of a sphere of diameter $d$ and density $\rho_p$ moving at $U$
//! through a Herschel–Bulkley fluid ($\tau_y$, $K$, $n$; Newtonian: $\tau_y = 0$, $K = \mu$,
//! $n = 1$) of density $\rho_f$ under gravity $g$, against a drag $F$
//! (`../shared/reference/VALIDATION.md` §0):
//!
//! $$\mathrm{Re} = \mathrm{Re}_{PL} = \frac{\rho_f U^{2-n} d^n}{K},\quad
//!   \mathrm{Ga} = \frac{\rho_f u_g^{2-n} d^n}{K},\ u_g = \sqrt{|\rho_p/\rho_f - 1|\,g d},\quad
//!   C_d = \frac{F}{\tfrac12\rho_f U^2\,\pi d^2/4},\quad X = \frac{F}{3\pi\mu_U d U} =
//!   \frac{C_d\,\mathrm{Re}}{24},$$
//!
//! $$Y = \frac{\tau_y}{\Delta\rho\,g d},\quad Y_g = 3Y,\quad
//!   \mathrm{Bi} = \frac{\tau_y}{K (U/d)^n},\quad
//!   \mathrm{Re}^* = \frac{\rho_f U^2}{\tau_y + K (U/d)^n},\quad
//!   \mathrm{St} = \frac{\rho_p}{\rho_f}\frac{\mathrm{Re}}9,$$
//!
//! with $\mu_U = K (U/d)^{n-1}$, the power-law part's viscosity at the shear rate $U/d$, and
//! $\Delta\rho = |\rho_p - \rho_f|$. For $n = 1$ these are the Newtonian (plastic) Reynolds
//! and Galileo numbers $\rho_f U d/\mu_p$ and $u_g d/\nu$ and the Bingham number
//! $\tau_y d/(\mu_p U)$. A steadily settling sphere feels $F = \Delta\rho\,g\,\pi d^3/6$, so
//! $C_d = 4\Delta\rho\,g d/(3\rho_f U^2)$ and, for any $n$, $Y = \mathrm{Bi}/(18X)$.

use serde::Serialize;
use std::f64::consts::PI;

/// The fluid as the groups see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowLaw {
    /// $\tau_y$ [Pa].
    pub yield_stress: f64,
    /// $K$ [Pa sⁿ] ($\mu$ for a Newtonian fluid).
    pub consistency: f64,
    /// $n$ [-].
    pub flow_index: f64,
}

impl FlowLaw {
    /// A Newtonian fluid of viscosity $\mu$.
    pub fn newtonian(viscosity: f64) -> Self {
        FlowLaw {
            yield_stress: 0.0,
            consistency: viscosity,
            flow_index: 1.0,
        }
    }
}

/// A sphere moving through a fluid, and the drag it feels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// $d$ [m].
    pub diameter: f64,
    /// $\rho_p$ [kg/m³].
    pub particle_density: f64,
    /// $\rho_f$ [kg/m³].
    pub fluid_density: f64,
    /// $|\mathbf g|$ [m/s²].
    pub gravity: f64,
    /// $U$ [m/s].
    pub speed: f64,
    /// $F$ [N].
    pub drag: f64,
}

impl Drag {
    /// A sphere settling steadily at `speed`: its drag is its buoyant weight.
    pub fn settling(
        diameter: f64,
        particle_density: f64,
        fluid_density: f64,
        gravity: f64,
        speed: f64,
    ) -> Self {
        let weight =
            (particle_density - fluid_density).abs() * gravity * PI * diameter.powi(3) / 6.0;
        Drag {
            diameter,
            particle_density,
            fluid_density,
            gravity,
            speed,
            drag: weight,
        }
    }
}

/// The groups of §0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Groups {
    pub re: f64,
    pub re_pl: f64,
    pub re_star: f64,
    pub ga: f64,
    pub cd: f64,
    pub x: f64,
    pub y: f64,
    pub y_g: f64,
    pub bi: f64,
    pub st: f64,
}

/// The groups of `motion` through a fluid of `law`.
pub fn groups(motion: &Drag, law: &FlowLaw) -> Groups {
    let Drag {
        diameter: d,
        particle_density: rho_p,
        fluid_density: rho_f,
        gravity: g,
        speed: u,
        drag: f,
    } = *motion;
    let FlowLaw {
        yield_stress: tau_y,
        consistency: k,
        flow_index: n,
    } = *law;
    let rate = u / d;
    let re_pl = rho_f * u.powf(2.0 - n) * d.powf(n) / k;
    let u_g = ((rho_p / rho_f - 1.0).abs() * g * d).sqrt();
    let cd = f / (0.5 * rho_f * u * u * PI * d * d / 4.0);
    let y = tau_y / ((rho_p - rho_f).abs() * g * d);
    Groups {
        re: re_pl,
        re_pl,
        re_star: rho_f * u * u / (tau_y + k * rate.powf(n)),
        ga: rho_f * u_g.powf(2.0 - n) * d.powf(n) / k,
        cd,
        x: f / (3.0 * PI * k * rate.powf(n - 1.0) * d * u),
        y,
        y_g: 3.0 * y,
        bi: tau_y / (k * rate.powf(n)),
        st: rho_p / rho_f * re_pl / 9.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_cate_e1_and_e4_reynolds_and_stokes_numbers() {
        // ten Cate et al. 2002, Phys. Fluids 14, 4012, table 1 (VALIDATION.md §1): Re and St at
        // u_∞, given to two and three significant figures.
        for (rho_f, mu, u, re, st, tolerance) in [
            (970.0, 0.373, 0.038, 1.5, 0.19, 0.05),
            (960.0, 0.058, 0.128, 31.9, 4.13, 0.01),
        ] {
            let m = Drag::settling(0.015, 1120.0, rho_f, 9.81, u);
            let g = groups(&m, &FlowLaw::newtonian(mu));
            assert!(
                (g.re / re - 1.0).abs() < tolerance,
                "Re {} against {re}",
                g.re
            );
            assert!(
                (g.st / st - 1.0).abs() < tolerance,
                "St {} against {st}",
                g.st
            );
            assert_eq!(g.bi, 0.0);
            assert!(
                (g.re_star / g.re - 1.0).abs() < 1e-14,
                "Re* is Re without a yield stress"
            );
        }
    }

    #[test]
    fn a_settling_sphere_obeys_y_equals_bi_over_18_x_and_x_equals_cd_re_over_24() {
        for n in [0.4, 0.7, 1.0, 1.3] {
            let law = FlowLaw {
                yield_stress: 3.0,
                consistency: 0.8,
                flow_index: n,
            };
            let g = groups(&Drag::settling(4e-3, 7800.0, 1200.0, 9.81, 0.02), &law);
            assert!((g.y - g.bi / (18.0 * g.x)).abs() < 1e-13 * g.y, "n = {n}");
            assert!((g.x - g.cd * g.re / 24.0).abs() < 1e-13 * g.x, "n = {n}");
            assert_eq!(g.y_g, 3.0 * g.y);
        }
    }

    #[test]
    fn for_n_1_the_groups_are_the_newtonian_and_bingham_ones() {
        let (d, rho_p, rho_f, gravity, u, mu, tau_y) = (2e-3, 2500.0, 1000.0, 9.81, 0.05, 0.1, 2.0);
        let law = FlowLaw {
            yield_stress: tau_y,
            consistency: mu,
            flow_index: 1.0,
        };
        let g = groups(&Drag::settling(d, rho_p, rho_f, gravity, u), &law);
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-14;
        assert!(close(g.re, rho_f * u * d / mu));
        let u_g = ((rho_p / rho_f - 1.0) * gravity * d).sqrt();
        assert!(close(g.ga, u_g * d / (mu / rho_f)));
        assert!(close(g.bi, tau_y * d / (mu * u)));
        assert!(close(
            g.cd,
            4.0 * (rho_p - rho_f) * gravity * d / (3.0 * rho_f * u * u)
        ));
        assert!(close(g.re_star, rho_f * u * u / (tau_y + mu * u / d)));
    }
}
