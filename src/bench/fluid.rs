//! `settle bench fluid` and `settle bench yield-stress`: the whole fluid step (advection,
//! viscous solve, projection) on a 3-D lid-driven cavity, $n^3$ cells, $Re = U L \rho/\mu = 100$,
//! CFL 0.5, default solver tolerances; optionally on a grid stretched outside a central core
//! (`--stretched`: $n/2$ core cells per axis, $n/4$ on each side growing by 1.09).
//!
//! The yield-stress case is the same cavity filled with a Bingham fluid, $\mu_p = 0.01$ Pa s and
//! $Bi = \tau_y L/(\mu_p U) = 10$, regularised by bi-viscosity with $\mu_0 = C \mu_p$: the
//! fluid far from the lid is unyielded at $\mu_0$, the sheared layer under the lid is at
//! $\approx \mu_p$, so the viscosity spans the contrast $C$ (the measured range is reported).
//! It is timed after the flow has developed for a few steps, and compared with the Newtonian
//! step ($\mu = \mu_p$) on the same grid.
//!
//! Reports ns per cell per step, pressure V-cycles and viscous iterations per step, the mean
//! multigrid convergence factor $\exp\big(\sum \ln(r_\text{final}/r_\text{initial}) / \sum
//! \text{cycles}\big)$ over the timed pressure solves, and bytes of storage per cell.

use crate::config::Case;
use crate::fluid::{FluidSolver, FluidState, YieldDiagnostics};
use crate::grid::Field;
use serde::Serialize;
use std::time::Instant;

/// What one benchmark run measured.
#[derive(Debug, Clone, Serialize)]
pub struct FluidBench {
    pub n: usize,
    pub threads: usize,
    pub steps: usize,
    pub ns_per_cell_step: f64,
    pub pressure_cycles_per_step: f64,
    /// V-cycles of the three component solves (Newtonian) or CG iterations (coupled solve).
    pub viscous_iterations_per_step: f64,
    /// Largest over smallest apparent viscosity at the end of the timed steps.
    pub viscosity_contrast: f64,
    pub multigrid_factor: f64,
    pub bytes_per_cell: f64,
    /// Share of the step time in advection + right-hand side, viscous solve, projection.
    pub phase_shares: [f64; 3],
    pub divergence_tolerance: f64,
    pub seconds: f64,
}

/// The benchmark case as a case file, so it is validated like any other; `fluid` is the
/// viscosity key or the rheology table, `core` a `[domain.core]` table or nothing.
fn cavity_case(n: usize, divergence_tolerance: f64, fluid: &str, core: &str) -> String {
    let h = 1.0 / n as f64;
    format!(
        r#"
[domain]
size = [1.0, 1.0, 1.0]
cells = [{n}, {n}, {n}]
{core}
[boundary]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = {{ type = "wall", velocity = [1.0, 0.0, 0.0] }}
z_min = "wall"
z_max = "wall"
[fluid]
density = 1.0
{fluid}
[time]
steps = 1
cfl = 0.5
dt_max = {h}
[solver]
divergence_tolerance = {divergence_tolerance:e}
"#
    )
}

/// The `[domain.core]` of the stretched cavity: $n/2$ cells in a centred core of width $L$ and
/// $n/4$ on each side growing by 1.09, $L = 1/(1 + 4S/n)$ with $S = \sum_{m=1}^{n/4} 1.09^m$.
fn stretched_core(n: usize) -> String {
    let growth: f64 = (1..=n / 4).map(|m| 1.09f64.powi(m as i32)).sum();
    let width = 1.0 / (1.0 + 4.0 * growth / n as f64);
    let lower = 0.5 * (1.0 - width);
    let half = n / 2;
    format!(
        "[domain.core]\nlower = [{lower:e}, {lower:e}, {lower:e}]\nsize = [{width:e}, {width:e}, {width:e}]\ncells = [{half}, {half}, {half}]"
    )
}

/// The Newtonian cavity: `warmup` untimed steps, then `steps` timed ones, on the current pool;
/// on a grid stretched outside a core of half the cells per axis when `stretched`.
pub fn bench_fluid(
    n: usize,
    steps: usize,
    warmup: usize,
    divergence_tolerance: f64,
    stretched: bool,
) -> Result<FluidBench, crate::config::CaseError> {
    let core = if stretched {
        stretched_core(n)
    } else {
        String::new()
    };
    let text = cavity_case(n, divergence_tolerance, "viscosity = 0.01", &core);
    bench_case(&Case::from_toml(&text, "bench cavity")?, steps, warmup)
}

/// The Bingham cavity with viscosity contrast `contrast` (bi-viscosity plateau
/// $\mu_0 = C\mu_p$).
pub fn bench_yield_stress(
    n: usize,
    steps: usize,
    warmup: usize,
    contrast: f64,
) -> Result<FluidBench, crate::config::CaseError> {
    let table = format!(
        "[fluid.rheology]\nmodel = \"bingham\"\nyield_stress = 0.1\nplastic_viscosity = 0.01\nregularisation = \"bi-viscosity\"\nplateau_viscosity = {:e}",
        0.01 * contrast
    );
    let text = cavity_case(n, 1e-9, &table, "");
    bench_case(
        &Case::from_toml(&text, "bench Bingham cavity")?,
        steps,
        warmup,
    )
}

fn bench_case(
    case: &Case,
    steps: usize,
    warmup: usize,
) -> Result<FluidBench, crate::config::CaseError> {
    let n = case.grid.cells[0];
    let grid = case.grid.clone();
    let mut solver = FluidSolver::new(grid.clone(), case.fluid, case.solver);
    let mut state = FluidState::at_rest(&grid);
    let mut advance = |state: &mut FluidState| {
        let dt = solver
            .cfl_time_step(state, 0.5, None)
            .expect("the lid bounds the step");
        solver.step(state, dt)
    };
    for _ in 0..warmup {
        advance(&mut state);
    }
    let (mut pressure_cycles, mut viscous_cycles, mut log_reduction) = (0usize, 0usize, 0.0f64);
    let mut phases = [0.0f64; 3];
    let start = Instant::now();
    for _ in 0..steps {
        let stats = advance(&mut state);
        pressure_cycles += stats.pressure.cycles;
        phases[0] += stats.seconds.explicit;
        phases[1] += stats.seconds.viscous;
        phases[2] += stats.seconds.projection;
        viscous_cycles += stats.viscous.cycles;
        if stats.pressure.cycles > 0 && stats.pressure.initial_residual > 0.0 {
            log_reduction += (stats.pressure.final_residual / stats.pressure.initial_residual).ln();
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let cells = grid.cell_count() as f64;
    let state_bytes: usize = state
        .velocity
        .iter()
        .chain(&state.previous_velocity)
        .chain(&state.previous_advection)
        .chain(std::iter::once(&state.pressure))
        .map(Field::bytes)
        .sum();
    Ok(FluidBench {
        n,
        threads: rayon::current_num_threads(),
        steps,
        ns_per_cell_step: seconds * 1e9 / (cells * steps as f64),
        pressure_cycles_per_step: pressure_cycles as f64 / steps as f64,
        viscous_iterations_per_step: viscous_cycles as f64 / steps as f64,
        viscosity_contrast: {
            let mut diagnostics = YieldDiagnostics::new(&grid);
            let summary = diagnostics.compute(&grid, &state.velocity, &case.fluid.rheology);
            summary.max_viscosity / summary.min_viscosity
        },
        multigrid_factor: if pressure_cycles > 0 {
            (log_reduction / pressure_cycles as f64).exp()
        } else {
            0.0
        },
        bytes_per_cell: (state_bytes + solver.bytes()) as f64 / cells,
        phase_shares: phases.map(|p| p / seconds),
        divergence_tolerance: case.solver.divergence_tolerance,
        seconds,
    })
}
