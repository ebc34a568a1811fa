//! Lid-driven cavity, 2-D (one periodic cell in z), unit square, lid $u = 1$ at $y = 1$,
//! $Re = U L / \nu$, against Ghia, Ghia & Shin 1982 (J. Comput. Phys. 48, 387), Table I:
//! $u$ on the vertical centreline $x = 0.5$. Run from rest to a steady state
//! ($\max|u^{n+1} - u^n| / \Delta t \le 10^{-5}\, U^2/L$) at CFL 0.5.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use crate::grid::{Boundary, Grid};
use crate::rheology::Rheology;
use std::time::Instant;

/// Ghia et al. 1982, Table I, Re = 100: (y, u) on x = 0.5.
pub const GHIA_RE100_U: [(f64, f64); 17] = [
    (1.0000, 1.00000),
    (0.9766, 0.84123),
    (0.9688, 0.78871),
    (0.9609, 0.73722),
    (0.9531, 0.68717),
    (0.8516, 0.23151),
    (0.7344, 0.00332),
    (0.6172, -0.13641),
    (0.5000, -0.20581),
    (0.4531, -0.21090),
    (0.2813, -0.15662),
    (0.1719, -0.10150),
    (0.1016, -0.06434),
    (0.0703, -0.04775),
    (0.0625, -0.04192),
    (0.0547, -0.03717),
    (0.0000, 0.00000),
];

/// Ghia et al. 1982, Table I, Re = 1000: (y, u) on x = 0.5.
pub const GHIA_RE1000_U: [(f64, f64); 17] = [
    (1.0000, 1.00000),
    (0.9766, 0.65928),
    (0.9688, 0.57492),
    (0.9609, 0.51117),
    (0.9531, 0.46604),
    (0.8516, 0.33304),
    (0.7344, 0.18719),
    (0.6172, 0.05702),
    (0.5000, -0.06080),
    (0.4531, -0.10648),
    (0.2813, -0.27805),
    (0.1719, -0.38289),
    (0.1016, -0.29730),
    (0.0703, -0.22220),
    (0.0625, -0.20196),
    (0.0547, -0.18109),
    (0.0000, 0.00000),
];

/// The steady centreline profile: returns (max deviation, time, steps).
pub fn cavity_deviation(
    n: usize,
    reynolds: f64,
    reference: &[(f64, f64)],
    t_max: f64,
) -> (f64, f64, u64) {
    assert!(n % 2 == 0, "the centreline x = 0.5 must be a face");
    let h = 1.0 / n as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let lid = Boundary::Wall {
        velocity: [1.0, 0.0, 0.0],
    };
    let grid = Grid::uniform(
        [n, n, 1],
        [h; 3],
        [0.0; 3],
        [[wall; 2], [wall, lid], [Boundary::Periodic; 2]],
    );
    let props = FluidProperties {
        density: 1.0,
        rheology: Rheology::Newtonian {
            viscosity: 1.0 / reynolds,
        },
        acceleration: [0.0; 3],
    };
    let tolerances = SolverSettings {
        divergence_tolerance: 1e-10,
        viscous_tolerance: 1e-10,
        viscous_reduction: None,
        max_cycles: 50,
        max_iterations: 200,
    };
    let mut solver = FluidSolver::new(grid.clone(), props, tolerances);
    let mut state = FluidState::at_rest(&grid);
    while state.time < t_max {
        let dt = solver
            .cfl_time_step(&state, 0.5, None)
            .expect("the lid bounds the step");
        solver.step(&mut state, dt);
        if state.max_change() / dt <= 1e-5 {
            break;
        }
    }
    // u on x = 0.5 (face n/2) at the cell centres y_j, with the wall values at y = 0 and 1.
    let mut ys = vec![0.0];
    let mut us = vec![0.0];
    for j in 1..=n {
        ys.push(grid.centre(1, j));
        us.push(state.velocity[0].at(n / 2, j, 1));
    }
    ys.push(1.0);
    us.push(1.0);
    let deviation = reference
        .iter()
        .map(|&(y, u_ref)| {
            let s = ys.partition_point(|&v| v < y).clamp(1, ys.len() - 1);
            let w = (y - ys[s - 1]) / (ys[s] - ys[s - 1]);
            let u = us[s - 1] + w * (us[s] - us[s - 1]);
            (u - u_ref).abs()
        })
        .fold(0.0, f64::max);
    (deviation, state.time, state.step)
}

fn outcome(name: &str, reynolds: f64, reference: &[(f64, f64)], t_max: f64) -> Outcome {
    let start = Instant::now();
    let (deviation, time, steps) = cavity_deviation(128, reynolds, reference, t_max);
    let tolerance = 0.02;
    Outcome {
        name: name.into(),
        quantity: format!("max |u − u_Ghia| on x = 0.5, Re = {reynolds}, 128² [lid velocity]"),
        measured: deviation,
        reference: 0.0,
        error: deviation,
        criterion: format!("≤ {tolerance}"),
        passed: deviation <= tolerance,
        source: "Ghia, Ghia & Shin 1982, J. Comput. Phys. 48, 387, Table I".into(),
        detail: format!("steady at t = {time:.2} L/U after {steps} steps"),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

pub fn ghia_re100_centreline() -> Outcome {
    outcome("ghia_re100_centreline", 100.0, &GHIA_RE100_U, 100.0)
}

pub fn ghia_re1000_centreline() -> Outcome {
    outcome("ghia_re1000_centreline", 1000.0, &GHIA_RE1000_U, 300.0)
}
