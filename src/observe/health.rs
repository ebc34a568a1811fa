//! The health check, run every `health.every` steps: a state is healthy when every velocity is
//! finite, $\Delta t \sum_d \max|u_d|/h_d \le C_\text{max}$ (or, under the stability step
//! limit, $\Delta t\,|\mathbf U|^2/\nu \le \kappa_\text{max}$, `fluid::time_step`),
//! $\max|\nabla\cdot u|\,\Delta t \le \epsilon_\text{max}$, and the step has not collapsed to
//! below [`MIN_STEP_RATIO`] of the longest so far (a CFL step shrinking without end is a blow-up
//! that the CFL number itself never shows). A failure names the first rule broken.

use crate::fluid::{
    cfl_number, max_divergence, stability_number, StepLimit, STABILITY_NUMBER_BOUND,
};
use crate::grid::{Field, Grid};

/// A step shorter than this share of the longest step so far has collapsed.
pub const MIN_STEP_RATIO: f64 = 1e-6;

/// The limits of a healthy state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthLimits {
    pub max_cfl: f64,
    pub max_divergence: f64,
    /// What bounds the step: under `Stability`, a CFL number above `max_cfl` is healthy while
    /// the stability number is within its bound.
    pub step_limit: StepLimit,
}

/// Why a state is not healthy.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HealthFailure {
    #[error("the velocity is not finite (NaN or infinity)")]
    NotFinite,
    #[error("CFL number {cfl:.3} exceeds health.max_cfl = {limit}")]
    Cfl { cfl: f64, limit: f64 },
    #[error("CFL number {cfl:.3} and stability number Δt|U|²/ν = {number:.3} exceed health.max_cfl and the stability bound {STABILITY_NUMBER_BOUND}")]
    Stability { cfl: f64, number: f64 },
    #[error("max|div u| dt = {value:.3e} exceeds health.max_divergence = {limit:e}")]
    Divergence { value: f64, limit: f64 },
    #[error("the time step collapsed to {dt:.3e} s, below {MIN_STEP_RATIO:e} of the longest so far ({longest:.3e} s): the velocity is growing without bound")]
    StepCollapse { dt: f64, longest: f64 },
}

/// Checks `velocity` after a step of `dt`.
pub fn check_health(
    grid: &Grid,
    velocity: &[Field; 3],
    dt: f64,
    limits: &HealthLimits,
) -> Result<(), HealthFailure> {
    let cfl = cfl_number(grid, velocity, dt);
    if !cfl.is_finite() {
        return Err(HealthFailure::NotFinite);
    }
    if cfl > limits.max_cfl {
        match limits.step_limit {
            // Unresolved, the lagged-viscosity limit is the CFL step (before the first step).
            StepLimit::Advective | StepLimit::LeastLaggedViscosity => {
                return Err(HealthFailure::Cfl {
                    cfl,
                    limit: limits.max_cfl,
                })
            }
            StepLimit::Stability {
                kinematic_viscosity,
            } => {
                let number = stability_number(grid, velocity, dt, kinematic_viscosity);
                if number > STABILITY_NUMBER_BOUND {
                    return Err(HealthFailure::Stability { cfl, number });
                }
            }
        }
    }
    let divergence = max_divergence(grid, velocity) * dt;
    if !divergence.is_finite() {
        return Err(HealthFailure::NotFinite);
    }
    if divergence > limits.max_divergence {
        return Err(HealthFailure::Divergence {
            value: divergence,
            limit: limits.max_divergence,
        });
    }
    Ok(())
}

/// Checks that the step the time-step control chose, `dt` (before any shortening to land on
/// the end time), has not collapsed against the longest so far, `longest`.
pub fn check_step(dt: f64, longest: f64) -> Result<(), HealthFailure> {
    if dt < MIN_STEP_RATIO * longest {
        return Err(HealthFailure::StepCollapse { dt, longest });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_below_a_millionth_of_the_longest_has_collapsed() {
        assert_eq!(check_step(2e-6, 1.0), Ok(()));
        assert_eq!(
            check_step(5e-7, 1.0),
            Err(HealthFailure::StepCollapse {
                dt: 5e-7,
                longest: 1.0
            })
        );
    }
}
