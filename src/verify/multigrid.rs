//! Multigrid health: residual reduction per V-cycle on a 64³ Poisson problem with a random
//! right-hand side (uniform, periodic or all-Neumann, and stretched along every axis), and the
//! divergence left after a projection.
//!
//! The guide's figure: a healthy cell-centred V(2,2) cycle reduces the residual by 0.1–0.15 per
//! cycle in 3-D; worse than 0.3 on a constant-coefficient problem is a bug.

use super::{uniform, Outcome};
use crate::grid::{uniform_axes, AxisCoordinates, Boundary, Field, Grid};
use crate::solvers::{AxisBc, Multigrid, MultigridOperator, MultigridSettings, StencilOperator};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// The required mean residual reduction per V-cycle.
pub const MAX_FACTOR: f64 = 0.15;
const CYCLES: usize = 10;

/// The axes of the stretched problem: a core of 24 cells and 20 cells on each side growing by
/// 1.1 (the widest 6.7 times the core's), 64 in all.
fn stretched_axes(periodic: bool) -> [AxisCoordinates; 3] {
    let h = 1.0 / 64.0;
    std::array::from_fn(|_| AxisCoordinates::stretched(0.0, h, 24, [20, 20], [1.1; 2], periodic))
}

fn reduction_per_cycle(periodic: bool, stretched: bool) -> (f64, Vec<f64>) {
    let n = 64;
    let layout = crate::grid::Layout::new([n; 3], [crate::grid::Centring::Cell; 3], [periodic; 3]);
    let bc = if periodic {
        AxisBc::Periodic
    } else {
        AxisBc::Neumann
    };
    let axes = if stretched {
        stretched_axes(periodic)
    } else {
        uniform_axes(layout.cells, [1.0 / n as f64; 3])
    };
    let op = StencilOperator::new(layout, &axes, [[bc; 2]; 3], 0.0, 1.0);
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let mut b = Field::zeros([n; 3]);
    for k in 1..=n {
        for j in 1..=n {
            for i in 1..=n {
                b.set(i, j, k, uniform(&mut rng));
            }
        }
    }
    op.remove_mean(0, &mut b);
    let mut x = Field::zeros([n; 3]);
    let mut mg = Multigrid::new(&op, MultigridSettings::default());
    let mut r = Field::zeros([n; 3]);
    let mut history = vec![op.residual(0, &mut x, &b, &mut r)];
    for _ in 0..CYCLES {
        mg.cycle(&op, &mut x, &b);
        history.push(op.residual(0, &mut x, &b, &mut r));
    }
    let factor = (history[CYCLES] / history[0]).powf(1.0 / CYCLES as f64);
    (factor, history)
}

fn factor_outcome(name: &str, periodic: bool, stretched: bool) -> Outcome {
    let start = Instant::now();
    let (factor, history) = reduction_per_cycle(periodic, stretched);
    let per_cycle: Vec<String> = history
        .windows(2)
        .map(|w| format!("{:.3}", w[1] / w[0]))
        .collect();
    Outcome {
        name: name.into(),
        quantity: "mean max-norm residual reduction per V(2,2)-cycle over 10 cycles".into(),
        measured: factor,
        reference: MAX_FACTOR,
        error: (factor - MAX_FACTOR).max(0.0),
        criterion: format!("≤ {MAX_FACTOR}"),
        passed: factor <= MAX_FACTOR,
        source: "design guide §3 (healthy cell-centred V-cycle: 0.1–0.15 in 3-D)".into(),
        detail: format!("per-cycle reductions: {}", per_cycle.join(" ")),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// 64³ periodic Poisson problem.
pub fn multigrid_periodic_64() -> Outcome {
    factor_outcome("multigrid_periodic_64", true, false)
}

/// 64³ all-Neumann Poisson problem.
pub fn multigrid_neumann_64() -> Outcome {
    factor_outcome("multigrid_neumann_64", false, false)
}

/// 64³ all-Neumann Poisson problem on a grid stretched along every axis (ratio 1.1, widths up to
/// 6.7 times the core's).
pub fn multigrid_stretched_64() -> Outcome {
    factor_outcome("multigrid_stretched_64", false, true)
}

/// A random velocity field in a closed 64³ box, projected once: $\max|\nabla\cdot u|\,\Delta t$.
pub fn projection_divergence() -> Outcome {
    let start = Instant::now();
    let n = 64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let grid = Grid::uniform([n; 3], [1.0 / n as f64; 3], [0.0; 3], [[wall; 2]; 3]);
    let dt = 0.5 / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut velocity: [Field; 3] = std::array::from_fn(|_| Field::zeros(grid.cells));
    for (c, field) in velocity.iter_mut().enumerate() {
        let layout = grid.face_layout(c);
        for k in layout.range[2].0..=layout.range[2].1 {
            for j in layout.range[1].0..=layout.range[1].1 {
                for i in layout.range[0].0..=layout.range[0].1 {
                    field.set(i, j, k, uniform(&mut rng));
                }
            }
        }
    }
    let tolerance = 1e-10;
    let mut projection = crate::fluid::Projection::new(&grid, tolerance, 50);
    let before = crate::fluid::max_divergence(&grid, &velocity) * dt;
    let stats = projection.project(&grid, &mut velocity, dt, 1.0, 1.0);
    let after = crate::fluid::max_divergence(&grid, &velocity) * dt;
    Outcome {
        name: "projection_divergence".into(),
        quantity: "max|∇·u|Δt after projection (random u of unit scale, closed box)".into(),
        measured: after,
        reference: tolerance,
        error: (after - tolerance).max(0.0),
        criterion: format!("≤ {tolerance:e}"),
        passed: after <= tolerance && stats.converged,
        source: "issue 2 (multigrid validation)".into(),
        detail: format!(
            "before: {before:.3e}; {} V-cycles, factor {:.3}",
            stats.cycles,
            stats.convergence_factor()
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}
