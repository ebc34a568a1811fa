//! Taylor–Green vortex, 2-D periodic $[0, 2\pi]^2$ (four periodic cells in z), reference
//! `../shared/reference/VALIDATION.md` §5.3:
//! $u = U \sin x \cos y\, F$, $v = -U \cos x \sin y\, F$,
//! $p = \tfrac14 \rho U^2 (\cos 2x + \cos 2y) F^2$, $F = e^{-2\nu t}$ ($k = 1$).
//!
//! Spatial order: error at $t = 1$ on $16^2, 32^2, 64^2$ with $\Delta t \propto h$ (so the
//! temporal error shrinks at the same rate). Temporal order: on $32^2$, the differences between
//! solutions with $\Delta t$ halved three times, which cancels the spatial error.
//!
//! Stretched: the same refinement on grids stretched along x and y, $n/2$ core cells in the
//! middle of $[0, 2\pi]$ and $n/4$ on each side growing by $r_n = 1.1^{16/n}$ (1.1 on $16^2$: a
//! family that refines the same smooth mapping), $\Delta t$ from the core's spacing $h$. The
//! order is judged on the finer refinement (the asymptotic one); its errors are also compared
//! with the uniform grid's at the same spacing, $E_u(w) = E_u(n) (w\,n/2\pi)^2$ from the uniform
//! run of the same $n$, at the core's $h$ and at the widest cell's $1.46 h$. The largest error
//! sits in the widest cells, at the periodic seam, where the widths peak. The same study in the
//! vortex's Stokes limit (amplitude $10^{-4}$, so advection, $\propto U^2$, drops out) splits the
//! error: on the uniform grid the amplitude changes nothing, since the discrete advection of the
//! single mode is a discrete gradient there and the projection removes it; on a stretched grid
//! it is not, so advection adds an error that the uniform grid's figure never had.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use crate::grid::{AxisCoordinates, Boundary, Field, Grid};
use crate::rheology::{PowerLaw, Rheology};
use std::f64::consts::PI;
use std::time::Instant;

const NU: f64 = 0.1;
/// Cells along the periodic z axis: the flow is 2-D, but z is resolved so that the 3-D code paths
/// (w, z-fluxes, z-ghosts) are exercised and must leave the flow z-uniform.
const DEPTH: usize = 4;
const T_END: f64 = 1.0;

fn grid(n: usize) -> Grid {
    let h = 2.0 * PI / n as f64;
    Grid::uniform(
        [n, n, DEPTH],
        [h, h, h],
        [0.0; 3],
        [[Boundary::Periodic; 2]; 3],
    )
}

/// The ratio of the stretched family at `n` cells.
fn stretched_ratio(n: usize) -> f64 {
    1.1f64.powf(16.0 / n as f64)
}

/// The stretched grid of `n²` cells (module doc).
fn stretched_grid(n: usize) -> Grid {
    let ratio = stretched_ratio(n);
    let (core, side) = (n / 2, n / 4);
    let growth: f64 = (1..=side).map(|m| ratio.powi(m as i32)).sum();
    let h = 2.0 * PI / (core as f64 + 2.0 * growth);
    let axis = AxisCoordinates::stretched(0.0, h, core, [side, side], [ratio; 2], true);
    Grid::from_axes(
        [axis.clone(), axis, AxisCoordinates::uniform(DEPTH, h, 0.0)],
        [[Boundary::Periodic; 2]; 3],
    )
}

/// The vortex's amplitude $U$ of the order studies.
const AMPLITUDE: f64 = 1.0;

/// An amplitude at which advection ($\propto U^2$) is $10^{-4}$ of its share at `AMPLITUDE`
/// against the viscous term ($\propto U$): the Stokes limit of the same vortex.
const STOKES_AMPLITUDE: f64 = 1e-4;

/// Fills `u`, `v` of the vortex of `amplitude` at time `t` on their faces.
fn exact_velocity(grid: &Grid, t: f64, amplitude: f64, velocity: &mut [Field; 3]) {
    let f = amplitude * (-2.0 * NU * t).exp();
    let n = grid.cells[0];
    debug_assert_eq!(grid.cells[1], n);
    for j in 1..=n {
        for i in 1..=n {
            let (x_face, y_centre) = (grid.face(0, i), grid.centre(1, j));
            for k in 1..=DEPTH {
                velocity[0].set(i, j, k, x_face.sin() * y_centre.cos() * f);
            }
            let (x_centre, y_face) = (grid.centre(0, i), grid.face(1, j));
            for k in 1..=DEPTH {
                velocity[1].set(i, j, k, -x_centre.cos() * y_face.sin() * f);
            }
        }
    }
}

/// The Newtonian fluid of the vortex, solved by the constant-viscosity viscous solve.
const NEWTONIAN: Rheology = Rheology::Newtonian { viscosity: NU };

/// The same fluid as a power law of index 1, which takes the coupled variable-viscosity solve.
fn coupled_newtonian() -> Rheology {
    Rheology::PowerLaw(PowerLaw::new(NU, 1.0, 1e-8).expect("valid power law"))
}

/// Runs the vortex of `amplitude` to `T_END` with `steps` steps on `grid` and returns the final
/// velocity.
fn run(grid: Grid, steps: usize, rheology: Rheology, amplitude: f64) -> [Field; 3] {
    let n = grid.cells[0];
    let props = FluidProperties {
        density: 1.0,
        rheology,
        acceleration: [0.0; 3],
    };
    let tolerances = SolverSettings {
        divergence_tolerance: 1e-13,
        viscous_tolerance: 1e-12,
        viscous_reduction: None,
        max_cycles: 50,
        max_iterations: 200,
    };
    let mut state = FluidState::at_rest(&grid);
    exact_velocity(&grid, 0.0, amplitude, &mut state.velocity);
    for j in 1..=n {
        for i in 1..=n {
            let (x, y) = (grid.centre(0, i), grid.centre(1, j));
            for k in 1..=DEPTH {
                let p = 0.25 * amplitude * amplitude * ((2.0 * x).cos() + (2.0 * y).cos());
                state.pressure.set(i, j, k, p);
            }
        }
    }
    let mut solver = FluidSolver::new(grid, props, tolerances);
    let dt = T_END / steps as f64;
    for _ in 0..steps {
        solver.step(&mut state, dt);
    }
    state.velocity
}

/// Max-norm difference of u and v over the unknowns (periodic: padded 1..=n).
fn max_difference(n: usize, a: &[Field; 3], b: &[Field; 3]) -> f64 {
    let mut max = 0.0f64;
    for c in 0..2 {
        for j in 1..=n {
            for i in 1..=n {
                for k in 1..=DEPTH {
                    max = max.max((a[c].at(i, j, k) - b[c].at(i, j, k)).abs());
                }
            }
        }
    }
    max
}

fn order_outcome(
    name: &str,
    quantity: &str,
    orders: &[f64],
    required: f64,
    detail: String,
    start: Instant,
) -> Outcome {
    let measured = orders.iter().cloned().fold(f64::INFINITY, f64::min);
    Outcome {
        name: name.into(),
        quantity: quantity.into(),
        measured,
        reference: 2.0,
        error: (2.0 - measured).abs(),
        criterion: format!("≥ {required}"),
        passed: measured >= required,
        source: "Taylor–Green vortex, exact solution (VALIDATION.md §5.3)".into(),
        detail,
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// The max-norm errors at t = 1 over the amplitude, on the grids `make(n)` for n = 16, 32, 64,
/// with Δt a quarter of the core's spacing (CFL 0.5 in 2-D at `AMPLITUDE`).
fn spatial_errors(make: fn(usize) -> Grid, rheology: Rheology, amplitude: f64) -> [f64; 3] {
    [16usize, 32, 64].map(|n| {
        let grid = make(n);
        let steps = (T_END / (0.25 * grid.spacing[0])).ceil() as usize;
        let mut exact: [Field; 3] = std::array::from_fn(|_| Field::zeros([n, n, DEPTH]));
        exact_velocity(&grid, T_END, amplitude, &mut exact);
        let numerical = run(grid, steps, rheology, amplitude);
        max_difference(n, &numerical, &exact) / amplitude
    })
}

/// Observed spatial order, min over the two refinements 16→32→64.
pub fn taylor_green_spatial_order() -> Outcome {
    let start = Instant::now();
    let errors = spatial_errors(grid, NEWTONIAN, AMPLITUDE);
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    let detail = format!(
        "max-norm errors (16², 32², 64²): {:.3e} {:.3e} {:.3e}; orders {:.3} {:.3}",
        errors[0], errors[1], errors[2], orders[0], orders[1]
    );
    order_outcome(
        "taylor_green_spatial_order",
        "observed spatial order of the velocity error at t = 1 (min of two refinements)",
        &orders,
        1.9,
        detail,
        start,
    )
}

/// Observed spatial order on the stretched family over its finer refinement 32→64 (ratios
/// 1.049 → 1.024), with the coarser one's and the errors against the uniform grid's at the
/// core's spacing and at the widest cell's in the detail, at the vortex's amplitude and in its
/// Stokes limit (module doc).
pub fn taylor_green_stretched_order() -> Outcome {
    let start = Instant::now();
    let errors = spatial_errors(stretched_grid, NEWTONIAN, AMPLITUDE);
    let uniform = spatial_errors(grid, NEWTONIAN, AMPLITUDE);
    let stokes = spatial_errors(stretched_grid, NEWTONIAN, STOKES_AMPLITUDE);
    let uniform_stokes = spatial_errors(grid, NEWTONIAN, STOKES_AMPLITUDE);
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    // The stretched errors over the uniform ones at the spacing `width`, from the uniform h² law.
    let against = |stretched: &[f64; 3], uniform: &[f64; 3], width: fn(&Grid) -> f64| {
        let mut ratios = [0.0; 3];
        for (m, n) in [16usize, 32, 64].into_iter().enumerate() {
            let scale = width(&stretched_grid(n)) * n as f64 / (2.0 * PI);
            ratios[m] = stretched[m] / (uniform[m] * scale * scale);
        }
        ratios
    };
    let core_spacing = |g: &Grid| g.spacing[0];
    let widest_cell = |g: &Grid| {
        (1..=g.cells[0])
            .map(|i| g.axes[0].width(i))
            .fold(0.0, f64::max)
    };
    let core = against(&errors, &uniform, core_spacing);
    let widest = against(&errors, &uniform, widest_cell);
    let stokes_core = against(&stokes, &uniform_stokes, core_spacing);
    let stokes_widest = against(&stokes, &uniform_stokes, widest_cell);
    let uniform_change = uniform
        .iter()
        .zip(&uniform_stokes)
        .map(|(a, b)| (a / b - 1.0).abs())
        .fold(0.0, f64::max);
    let triple = |v: &[f64; 3]| format!("{:.2} {:.2} {:.2}", v[0], v[1], v[2]);
    let detail = format!(
        "max-norm errors (16², 32², 64², ratios {:.3} {:.3} {:.3}): {:.3e} {:.3e} {:.3e}; orders {:.3} {:.3}; over the uniform grid's at the core's spacing {}, at the widest cell's (1.46 h) {}; in the Stokes limit (amplitude {STOKES_AMPLITUDE:e}) {:.3e} {:.3e} {:.3e}, over the uniform grid's at the core's spacing {}, at the widest cell's {}; the uniform grid's errors change by {uniform_change:.1e} from the Stokes limit (its advection of the single mode is a discrete gradient)",
        stretched_ratio(16),
        stretched_ratio(32),
        stretched_ratio(64),
        errors[0],
        errors[1],
        errors[2],
        orders[0],
        orders[1],
        triple(&core),
        triple(&widest),
        stokes[0],
        stokes[1],
        stokes[2],
        triple(&stokes_core),
        triple(&stokes_widest),
    );
    order_outcome(
        "taylor_green_stretched_order",
        "observed spatial order of the velocity error at t = 1 on grids stretched along x and y, refinement 32² → 64²",
        &orders[1..],
        1.9,
        detail,
        start,
    )
}

/// The stretched family through the coupled variable-viscosity solve (a power law of index 1):
/// observed order on 32² → 64², and the errors against the constant-viscosity solve's on the
/// same grids, which discretise the same operator (on a divergence-free MAC field
/// $\nabla_h\cdot\nabla_h\mathbf u^{\mathsf T} = \nabla_h(\nabla_h\cdot\mathbf u)$, stretched or not,
/// because every difference acts along one axis with that axis's own metric).
pub fn taylor_green_stretched_coupled() -> Outcome {
    let start = Instant::now();
    let errors = spatial_errors(stretched_grid, coupled_newtonian(), AMPLITUDE);
    let newtonian = spatial_errors(stretched_grid, NEWTONIAN, AMPLITUDE);
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    let deviation = errors
        .iter()
        .zip(&newtonian)
        .map(|(c, n)| (c / n - 1.0).abs())
        .fold(0.0, f64::max);
    let detail = format!(
        "coupled solve, max-norm errors (16², 32², 64²): {:.4e} {:.4e} {:.4e}; orders {:.3} {:.3}; constant-viscosity solve {:.4e} {:.4e} {:.4e}, largest relative difference {deviation:.2e}",
        errors[0], errors[1], errors[2], orders[0], orders[1], newtonian[0], newtonian[1], newtonian[2]
    );
    let mut outcome = order_outcome(
        "taylor_green_stretched_coupled",
        "observed spatial order through the coupled variable-viscosity solve on grids stretched along x and y, refinement 32² → 64², errors within 1 % of the constant-viscosity solve's",
        &orders[1..],
        1.9,
        detail,
        start,
    );
    outcome.passed &= deviation <= 0.01;
    outcome
}

/// Observed temporal order on 32², Δt = 1/20, 1/40, 1/80, 1/160.
pub fn taylor_green_temporal_order() -> Outcome {
    let start = Instant::now();
    let n = 32;
    let solutions: Vec<[Field; 3]> = [20usize, 40, 80, 160]
        .iter()
        .map(|&s| run(grid(n), s, NEWTONIAN, AMPLITUDE))
        .collect();
    let differences: Vec<f64> = solutions
        .windows(2)
        .map(|w| max_difference(n, &w[0], &w[1]))
        .collect();
    let orders: Vec<f64> = differences
        .windows(2)
        .map(|d| (d[0] / d[1]).log2())
        .collect();
    let detail = format!(
        "successive differences (Δt = 1/20…1/160): {:.3e} {:.3e} {:.3e}; orders {:.3} {:.3}",
        differences[0], differences[1], differences[2], orders[0], orders[1]
    );
    order_outcome(
        "taylor_green_temporal_order",
        "observed temporal order of the velocity at t = 1 (min of two refinements)",
        &orders,
        1.8,
        detail,
        start,
    )
}
