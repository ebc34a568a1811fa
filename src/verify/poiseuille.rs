//! Plane Poiseuille flow between walls at $y = 0, H$, driven by a body force $f$:
//! $u(y) = \frac{f}{2\nu} y (H - y)$, $u_\text{max} = f H^2 / (8\nu)$
//! (the $n = 1$, $\tau_y = 0$ case of `../shared/reference/VALIDATION.md` §5.1).
//! 16 cells across; the steady profile must be within 0.1 % of $u_\text{max}$ everywhere.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use crate::grid::{Boundary, Grid};
use std::time::Instant;

/// Runs to steady state and returns the max error relative to $u_\text{max}$ and the steps.
pub fn poiseuille_error(cells_across: usize) -> (f64, u64) {
    let (height, force, nu) = (1.0, 1.0, 1.0);
    let h = height / cells_across as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let grid = Grid {
        cells: [4, cells_across, 1],
        spacing: [h; 3],
        origin: [0.0; 3],
        boundaries: [[Boundary::Periodic; 2], [wall; 2], [Boundary::Periodic; 2]],
    };
    let props = FluidProperties {
        density: 1.0,
        viscosity: nu,
        acceleration: [force, 0.0, 0.0],
    };
    let tolerances = SolverSettings {
        divergence_tolerance: 1e-13,
        viscous_tolerance: 1e-13,
        max_cycles: 50,
    };
    let mut solver = FluidSolver::new(grid.clone(), props, tolerances);
    let mut state = FluidState::at_rest(&grid);
    let dt = 0.05 * height * height / nu;
    let u_max = force * height * height / (8.0 * nu);
    loop {
        solver.step(&mut state, dt);
        if state.max_change() < 1e-14 * u_max || state.step > 5000 {
            break;
        }
    }
    let mut error = 0.0f64;
    for j in 1..=cells_across {
        let y = (j as f64 - 0.5) * h;
        let exact = force / (2.0 * nu) * y * (height - y);
        for i in 1..=4 {
            error = error.max((state.velocity[0].at(i, j, 1) - exact).abs() / u_max);
        }
    }
    (error, state.step)
}

pub fn poiseuille_profile() -> Outcome {
    let start = Instant::now();
    let (error, steps) = poiseuille_error(16);
    let tolerance = 1e-3;
    Outcome {
        name: "poiseuille_profile".into(),
        quantity: "max |u − u_exact| / u_max at 16 cells across".into(),
        measured: error,
        reference: 0.0,
        error,
        criterion: format!("≤ {tolerance}"),
        passed: error <= tolerance,
        source: "plane Poiseuille flow, exact parabola (VALIDATION.md §5.1 with τ_y = 0, n = 1)"
            .into(),
        detail: format!("steady after {steps} steps of Δt = 0.05 H²/ν"),
        seconds: start.elapsed().as_secs_f64(),
    }
}
