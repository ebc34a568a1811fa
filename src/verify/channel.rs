//! Steady plane channel flows with exact profiles, 16 cells across $0 \le y \le H$, periodic in
//! x and z; each steady profile must be within 0.1 % of its scale everywhere.
//!
//! * **Poiseuille** (the $n = 1$, $\tau_y = 0$ case of `../shared/reference/VALIDATION.md` §5.1):
//!   walls at rest, body force $f$: $u = \frac{f}{2\nu} y (H - y)$, scale $f H^2 / (8\nu)$.
//! * **Couette**: lower wall at rest, upper wall moving at $U$, no force: $u = U y / H$.
//! * **Free-slip half channel**: wall at $y = 0$, free-slip at $y = H$ (the symmetry plane of a
//!   channel $2H$ wide), body force $f$: $u = \frac{f}{\nu}(H y - y^2/2)$, scale $f H^2/(2\nu)$.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use crate::grid::{Boundary, Grid};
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

/// Runs `channel` (H = 1, ν = 1) to steady state; returns the max error over the scale and the
/// number of steps.
fn steady_error(channel: &Channel) -> (f64, u64) {
    let (height, nu) = (1.0, 1.0);
    let h = height / CELLS_ACROSS as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let grid = Grid::uniform(
        [4, CELLS_ACROSS, 1],
        [h; 3],
        [0.0; 3],
        [
            [Boundary::Periodic; 2],
            [wall, channel.top],
            [Boundary::Periodic; 2],
        ],
    );
    let props = FluidProperties {
        density: 1.0,
        rheology: Rheology::Newtonian { viscosity: nu },
        acceleration: [channel.force, 0.0, 0.0],
    };
    let settings = SolverSettings {
        divergence_tolerance: 1e-13,
        viscous_tolerance: 1e-13,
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
    for j in 1..=CELLS_ACROSS {
        let exact = (channel.exact)(grid.centre(1, j));
        for i in 1..=4 {
            error = error.max((state.velocity[0].at(i, j, 1) - exact).abs() / channel.scale);
        }
    }
    (error, state.step)
}

fn outcome(name: &str, quantity: &str, source: &str, channel: Channel) -> Outcome {
    let start = Instant::now();
    let (error, steps) = steady_error(&channel);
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
        Channel {
            top: Boundary::Wall { velocity: [0.0; 3] },
            force: 1.0,
            exact: |y| 0.5 * y * (1.0 - y),
            scale: 1.0 / 8.0,
        },
    )
}

pub fn couette_profile() -> Outcome {
    outcome(
        "couette_profile",
        "max |u − u_exact| / U at 16 cells across, upper wall moving at U",
        "plane Couette flow, exact linear profile",
        Channel {
            top: Boundary::Wall {
                velocity: [1.0, 0.0, 0.0],
            },
            force: 0.0,
            exact: |y| y,
            scale: 1.0,
        },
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
