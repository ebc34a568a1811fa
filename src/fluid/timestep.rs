//! The time step:
//!
//! $$\Delta t = \min\Big( \Delta t_\text{flow},\ \sqrt{\frac{2 C h_\text{min}}{|\mathbf a|}},\
//!   g\, \Delta t_\text{prev},\ \Delta t_\text{max} \Big),$$
//!
//! with $\mathbf a$ the body acceleration (a fluid starting from rest moves
//! $\tfrac12 |\mathbf a| \Delta t^2 \le C h$ in one step) and the growth factor $g = 1.2$, well
//! inside the zero-stability limit of variable-step BDF2 ($\omega < 1 + \sqrt 2$). The flow's
//! bound $\Delta t_\text{flow}$ is, by [`StepLimit`]:
//!
//! - `Advective`: the CFL step $C / \sum_d U_d / h_d$, with $U_d$ the largest speed along $d$ in
//!   the field or of any wall or free stream, relative to the grid (`Grid::velocity`), and
//!   $h_d$ the narrowest cell along $d$ (on a stretched grid the bound pairs the fastest flow
//!   anywhere with the core's cells, which is where a sphere's fastest flow is). The viscosity
//!   never limits it.
//! - `Stability`: the larger of the CFL step and $\kappa\,\nu / \sum_d U_d^2$, the largest step
//!   at which SBDF2 (central advection extrapolated, viscosity implicit) is linearly stable
//!   whatever the cell widths. For one Fourier mode of frozen-coefficient advection–diffusion,
//!   with $a = \Delta t \sum_d U_d \sin\theta_d / h_d$ and
//!   $\Lambda = 4\nu\Delta t \sum_d \sin^2(\theta_d/2)/h_d^2$, the amplification factors solve
//!   $(\tfrac32 + \Lambda) G^2 - 2(1 + \mathrm i a) G + \tfrac12 + \mathrm i a = 0$, and both lie
//!   in the unit disc wherever $a^2 \le \kappa_\text{max}\Lambda$ with
//!   $\kappa_\text{max} = 1.2266$ (sharp, at $\Lambda = 1.532$; tested below).
//!   Writing $\sin\theta_d = 2\sin(\theta_d/2)\cos(\theta_d/2)$, Cauchy–Schwarz gives
//!   $a^2 \le (\Delta t\,|\mathbf U|^2/\nu)\,\Lambda$, so $\Delta t \le \kappa\nu/|\mathbf U|^2$
//!   with $\kappa = 1 < \kappa_\text{max}$ is stable for every mode on every grid. Where inertia
//!   is weak, at cell Reynolds numbers $U h/\nu < 1/C$, this step is longer than the CFL step by
//!   $\nu/(C U h)$: 320× for a sphere at Re 0.1 and 16 cells per diameter, 32× at Re 1. It is
//!   for runs that want a steady state: the transient is resolved only on the viscous time
//!   scale, and the scheme's steady state is the same at any step (there the projection's
//!   increment vanishes and the forcing's correction with it). How fast it is reached is another
//!   matter: with immersed spheres at $\nu\Delta t/h^2 \gg 1$ the drag creeps to it over hundreds
//!   of steps (docs/VALIDATION.md, "The stability step limit"). $\nu$ is
//!   the fluid's kinematic viscosity.
//! - `LeastLaggedViscosity`: `Stability` for a generalised Newtonian fluid, with $\nu$ the
//!   least kinematic viscosity of the lagged viscosity field of the last step. Where the
//!   viscosity varies, the frozen-coefficient analysis holds place by place, and the least
//!   viscosity anywhere paired with the largest speed anywhere is the bound's worst case; this
//!   is the standard local argument, not a proof for variable coefficients (the health check's
//!   stability number watches the same quantity).
//!
//! Returns `None` when nothing bounds the step (no flow, no forcing, no moving wall, no
//! $\Delta t_\text{max}$).

use super::max_speed_per_axis;
use crate::grid::{Field, Grid};

/// Largest ratio of consecutive time steps.
pub const GROWTH_LIMIT: f64 = 1.2;

/// $\kappa$: the stability step's share of $\nu/|\mathbf U|^2$.
pub const STABILITY_NUMBER: f64 = 1.0;

/// $\kappa_\text{max}$: above $\Delta t\,|\mathbf U|^2/\nu$ of this, some mode of SBDF2 grows.
pub const STABILITY_NUMBER_BOUND: f64 = 1.2266;

/// What bounds the flow's step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepLimit {
    /// The advective CFL number.
    Advective,
    /// The linear stability of the scheme with this kinematic viscosity [m²/s].
    Stability { kinematic_viscosity: f64 },
    /// The linear stability of the scheme at the least kinematic viscosity of the flow's lagged
    /// viscosity field (a generalised Newtonian fluid); the fluid solver resolves it into
    /// `Stability` each step (`FluidSolver::step_limit_now`), and until it has a viscosity field
    /// it is `Advective`.
    LeastLaggedViscosity,
}

/// The largest speed along each axis in `velocity` or given at any face, relative to the
/// grid [m/s].
pub fn largest_speeds(grid: &Grid, velocity: &[Field; 3]) -> [f64; 3] {
    let mut speed = max_speed_per_axis(grid, velocity);
    for sides in &grid.boundaries {
        for boundary in sides {
            let given = boundary.velocity();
            for d in 0..3 {
                speed[d] = speed[d].max((given[d] - grid.velocity[d]).abs());
            }
        }
    }
    speed
}

/// The CFL step (see the module doc).
pub fn cfl_time_step(
    grid: &Grid,
    velocity: &[Field; 3],
    cfl: f64,
    acceleration: [f64; 3],
    previous: Option<f64>,
    dt_max: Option<f64>,
) -> Option<f64> {
    time_step(
        grid,
        velocity,
        cfl,
        StepLimit::Advective,
        acceleration,
        previous,
        dt_max,
    )
}

/// The step under `limit` (see the module doc).
pub fn time_step(
    grid: &Grid,
    velocity: &[Field; 3],
    cfl: f64,
    limit: StepLimit,
    acceleration: [f64; 3],
    previous: Option<f64>,
    dt_max: Option<f64>,
) -> Option<f64> {
    let speed = largest_speeds(grid, velocity);
    let rate: f64 = (0..3).map(|d| speed[d] / grid.axes[d].min_width()).sum();
    let mut dt = f64::INFINITY;
    if rate > 0.0 {
        dt = cfl / rate;
        if let StepLimit::Stability {
            kinematic_viscosity,
        } = limit
        {
            let squared: f64 = speed.iter().map(|u| u * u).sum();
            dt = dt.max(STABILITY_NUMBER * kinematic_viscosity / squared);
        }
    }
    let a = acceleration.iter().map(|x| x * x).sum::<f64>().sqrt();
    if a > 0.0 {
        let h_min = (0..3)
            .map(|d| grid.axes[d].min_width())
            .fold(f64::INFINITY, f64::min);
        dt = dt.min((2.0 * cfl * h_min / a).sqrt());
    }
    if let Some(previous) = previous {
        dt = dt.min(GROWTH_LIMIT * previous);
    }
    if let Some(dt_max) = dt_max {
        dt = dt.min(dt_max);
    }
    dt.is_finite().then_some(dt)
}

/// $\Delta t\,|\mathbf U|^2/\nu$ of a step `dt` (what `StepLimit::Stability` keeps at
/// [`STABILITY_NUMBER`]).
pub fn stability_number(
    grid: &Grid,
    velocity: &[Field; 3],
    dt: f64,
    kinematic_viscosity: f64,
) -> f64 {
    let speed = largest_speeds(grid, velocity);
    dt * speed.iter().map(|u| u * u).sum::<f64>() / kinematic_viscosity
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// The larger modulus of the two amplification factors of SBDF2 for one mode with
    /// advection $a$ and diffusion $\Lambda$ (see the module doc).
    fn amplification(a: f64, diffusion: f64) -> f64 {
        let i = Complex::new(0.0, 1.0);
        let quadratic = Complex::new(1.5 + diffusion, 0.0);
        let linear = -2.0 * (1.0 + i * a);
        let constant = 0.5 + i * a;
        let root = (linear * linear - 4.0 * quadratic * constant).sqrt();
        let g = [
            (-linear + root) / (2.0 * quadratic),
            (-linear - root) / (2.0 * quadratic),
        ];
        g[0].norm().max(g[1].norm())
    }

    #[test]
    fn sbdf2_is_stable_below_the_stability_number_bound_and_not_above_it() {
        let diffusions = (0..=240).map(|m| 10f64.powf(-6.0 + 0.05 * m as f64));
        for diffusion in diffusions {
            for m in 0..=50 {
                let kappa = STABILITY_NUMBER_BOUND * m as f64 / 50.0;
                let g = amplification((kappa * diffusion).sqrt(), diffusion);
                assert!(
                    g <= 1.0 + 1e-12,
                    "|G| = {g} at a² = {kappa} Λ, Λ = {diffusion}"
                );
            }
        }
        // The bound is sharp: 1 % above it, the mode at Λ = 1.532 grows.
        let above = amplification((1.01 * STABILITY_NUMBER_BOUND * 1.532).sqrt(), 1.532);
        assert!(above > 1.0, "|G| = {above} just above the bound");
    }
}
