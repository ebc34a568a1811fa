//! Steady plane channel flows with exact profiles, 16 cells across $0 \le y \le H$, periodic in
//! x and z; each steady profile must be within 0.1 % of its scale everywhere.
//!
//! * **Poiseuille** (the $n = 1$, $\tau_y = 0$ case of `../shared/reference/VALIDATION.md` §5.1):
//!   walls at rest, body force $f$: $u = \frac{f}{2\nu} y (H - y)$, scale $f H^2 / (8\nu)$.
//! * **Couette**: lower wall at rest, upper wall moving at $U$, no force: $u = U y / H$.
//! * **Free-slip half channel**: wall at $y = 0$, free-slip at $y = H$ (the symmetry plane of a
//!   channel $2H$ wide), body force $f$: $u = \frac{f}{\nu}(H y - y^2/2)$, scale $f H^2/(2\nu)$.
//!
//! Stretched: Poiseuille and Couette on 16, 32 and 64 cells across, $n/2$ core cells in the
//! middle and $n/4$ on each side growing towards the walls by $1.1^{16/n}$: the observed order
//! of Poiseuille's error (the uniform grid's parabolic closure is exact there, a stretched grid's
//! interior differences are second order) and Couette's profile to round-off.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use crate::grid::{AxisCoordinates, Boundary, Grid};
use crate::rheology::Rheology;
use std::time::Instant;

const CELLS_ACROSS: usize = 16;
const TOLERANCE: f64 = 1e-3;

/// A channel: the upper boundary, the body force, the exact profile and its scale.
struct Channel {
    top: Boundary,
    force: f64,
    exact: fn(f64) -> f64,
    scale: f64,
}

/// The uniform channel grid: 16 cells across $H = 1$, 4 along x, 1 along z.
fn uniform_channel(channel: &Channel) -> Grid {
    let h = 1.0 / CELLS_ACROSS as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    Grid::uniform(
        [4, CELLS_ACROSS, 1],
        [h; 3],
        [0.0; 3],
        [
            [Boundary::Periodic; 2],
            [wall, channel.top],
            [Boundary::Periodic; 2],
        ],
    )
}

/// The channel grid of `n` cells across `height`, stretched towards both walls: $n/2$ core
/// cells in the middle and $n/4$ on each side growing by $1.1^{16/n}$ (the refinement of one
/// smooth mapping); a wall at rest below, `top` above, periodic in x (4 cells) and z (1).
pub(super) fn stretched_channel(n: usize, height: f64, top: Boundary) -> Grid {
    let ratio = 1.1f64.powf(16.0 / n as f64);
    let (core, side) = (n / 2, n / 4);
    let growth: f64 = (1..=side).map(|m| ratio.powi(m as i32)).sum();
    let h = height / (core as f64 + 2.0 * growth);
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    Grid::from_axes(
        [
            AxisCoordinates::uniform(4, h, 0.0),
            AxisCoordinates::stretched(0.0, h, core, [side, side], [ratio; 2], false),
            AxisCoordinates::uniform(1, h, 0.0),
        ],
        [
            [Boundary::Periodic; 2],
            [wall, top],
            [Boundary::Periodic; 2],
        ],
    )
}

/// Runs `channel` (H = 1, ν = 1) on `grid` to steady state; returns the max error over the
/// scale and the number of steps.
fn steady_error(channel: &Channel, grid: Grid) -> (f64, u64) {
    let (height, nu) = (1.0, 1.0);
    let props = FluidProperties {
        density: 1.0,
        rheology: Rheology::Newtonian { viscosity: nu },
        acceleration: [channel.force, 0.0, 0.0],
    };
    let settings = SolverSettings {
        divergence_tolerance: 1e-13,
        viscous_tolerance: 1e-13,
        viscous_reduction: None,
        max_cycles: 50,
        max_iterations: 200,
    };
    let mut solver = FluidSolver::new(grid.clone(), props, settings);
    let mut state = FluidState::at_rest(&grid);
    let dt = 0.05 * height * height / nu;
    loop {
        solver.step(&mut state, dt);
        if state.max_change() < 1e-14 * channel.scale || state.step > 5000 {
            break;
        }
    }
    let mut error = 0.0f64;
    for j in 1..=grid.cells[1] {
        let exact = (channel.exact)(grid.centre(1, j));
        for i in 1..=4 {
            error = error.max((state.velocity[0].at(i, j, 1) - exact).abs() / channel.scale);
        }
    }
    (error, state.step)
}

fn outcome(name: &str, quantity: &str, source: &str, channel: Channel) -> Outcome {
    let start = Instant::now();
    let (error, steps) = steady_error(&channel, uniform_channel(&channel));
    Outcome {
        name: name.into(),
        quantity: quantity.into(),
        measured: error,
        reference: 0.0,
        error,
        criterion: format!("≤ {TOLERANCE}"),
        passed: error <= TOLERANCE,
        source: source.into(),
        detail: format!("steady after {steps} steps of Δt = 0.05 H²/ν"),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

pub fn poiseuille_profile() -> Outcome {
    outcome(
        "poiseuille_profile",
        "max |u − u_exact| / u_max at 16 cells across",
        "plane Poiseuille flow, exact parabola (VALIDATION.md §5.1 with τ_y = 0, n = 1)",
        poiseuille(),
    )
}

pub fn couette_profile() -> Outcome {
    outcome(
        "couette_profile",
        "max |u − u_exact| / U at 16 cells across, upper wall moving at U",
        "plane Couette flow, exact linear profile",
        couette(),
    )
}

pub fn free_slip_half_channel() -> Outcome {
    outcome(
        "free_slip_half_channel",
        "max |u − u_exact| / u_max at 16 cells across, free-slip upper boundary",
        "half of plane Poiseuille flow, exact parabola with zero shear on the symmetry plane",
        Channel {
            top: Boundary::FreeSlip,
            force: 1.0,
            exact: |y| y - 0.5 * y * y,
            scale: 0.5,
        },
    )
}

fn poiseuille() -> Channel {
    Channel {
        top: Boundary::Wall { velocity: [0.0; 3] },
        force: 1.0,
        exact: |y| 0.5 * y * (1.0 - y),
        scale: 1.0 / 8.0,
    }
}

fn couette() -> Channel {
    Channel {
        top: Boundary::Wall {
            velocity: [1.0, 0.0, 0.0],
        },
        force: 0.0,
        exact: |y| y,
        scale: 1.0,
    }
}

/// The steady errors of `channel` on the stretched grids of 16, 32 and 64 cells across.
fn stretched_errors(channel: &Channel) -> [f64; 3] {
    [16usize, 32, 64].map(|n| steady_error(channel, stretched_channel(n, 1.0, channel.top)).0)
}

/// Plane Poiseuille flow on channel grids stretched towards the walls (ratio 1.1 at 16 cells):
/// observed order of the max error, min over 16 → 32 → 64. (On a uniform grid the parabolic
/// wall closure makes the profile exact; on a stretched one the interior differences are second
/// order only.)
pub fn poiseuille_stretched_order() -> Outcome {
    let start = Instant::now();
    let errors = stretched_errors(&poiseuille());
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    let order = orders.iter().cloned().fold(f64::INFINITY, f64::min);
    Outcome {
        name: "poiseuille_stretched_order".into(),
        quantity: "observed order of max |u − u_exact| / u_max, 16 → 32 → 64 cells across, stretched by 1.1 → 1.049 → 1.024 towards the walls (min of two refinements)".into(),
        measured: order,
        reference: 2.0,
        error: (2.0 - order).abs(),
        criterion: "≥ 1.9".into(),
        passed: order >= 1.9,
        source: "plane Poiseuille flow, exact parabola (VALIDATION.md §5.1 with τ_y = 0, n = 1)".into(),
        detail: format!(
            "errors {:.3e} {:.3e} {:.3e}; orders {:.3} {:.3}",
            errors[0], errors[1], errors[2], orders[0], orders[1]
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// Plane Couette flow on the same stretched grids: the linear profile is reproduced to round-off
/// (every difference of the scheme is exact for linear functions).
pub fn couette_stretched_profile() -> Outcome {
    let start = Instant::now();
    let errors = stretched_errors(&couette());
    let worst = errors.iter().cloned().fold(0.0, f64::max);
    const ROUND_OFF: f64 = 1e-10;
    Outcome {
        name: "couette_stretched_profile".into(),
        quantity: "max |u − u_exact| / U at 16, 32, 64 cells across, stretched towards the walls"
            .into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: format!("≤ {ROUND_OFF:e}"),
        passed: worst <= ROUND_OFF,
        source: "plane Couette flow, exact linear profile".into(),
        detail: format!(
            "errors {:.3e} {:.3e} {:.3e}",
            errors[0], errors[1], errors[2]
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}
