//! Steady plane channel flows of yield-stress and power-law fluids with exact solutions
//! (`../shared/reference/VALIDATION.md` §5.1, §5.2, §5.4).
//!
//! **Herschel–Bulkley Poiseuille**: walls at $y = \pm h$ (here $0 \le y \le 2h$), body force
//! $G = -\partial_x p$, $|\tau| = \tau_y + K\dot\gamma^n$. The plug half-width is
//! $y_0 = \tau_y/G$; with $C = \frac{n}{n+1}(G/K)^{1/n}$ and $a = (n+1)/n$,
//! $u = C[(h - y_0)^a - (|y| - y_0)^a]$ for $|y| \ge y_0$, $u = C (h - y_0)^a$ in the plug, and
//! $Q = 2C(h - y_0)^a [y_0 + (h - y_0)(n+1)/(2n+1)]$.
//!
//! Cases (each a `settle verify` name):
//!
//! * `hb_poiseuille_profile`, `hb_poiseuille_plug_width`, `hb_poiseuille_flow_rate`:
//!   $n = 0.5, 1, 1.5$ and plug fractions $y_0/h = 0.2, 0.5$ at 32 cells across, Papanastasiou
//!   $m = 10^4$ s ($M = mGh/\mu = 10^4$): profile within 1 % of $u_\text{plug}$, plug half-width
//!   within one cell, flow rate within 1 %.
//! * `hb_regularisation_error`: Bingham, the error of the centre velocity for Papanastasiou
//!   $M = 100, 1000$ and bi-viscosity $\mu_0/\mu_p = 100, 1000$ against §5.4, at 256 cells
//!   (where the discretisation error is below $10^{-5}$).
//! * `power_law_poiseuille_order`: $\tau_y = 0$, $n = 0.5$, observed order of the profile
//!   error on 16, 32, 64 cells.
//! * `bingham_couette_linear` (§5.2): the stress is uniform, the profile linear, no plug.
//! * `bingham_contrast_1e6`: a 3-D channel 80 % unyielded with a viscosity contrast above
//!   $10^6$ runs to a steady state with bounded CG iterations per step.
//! * `bingham_arrest_and_startup`: a Bingham fluid at rest whose wall stress $Gh$ is below
//!   $\tau_y$ stays unyielded everywhere and only creeps, as the regularised law must (below the
//!   Newtonian profile at $\mu(\dot\gamma_\text{max})$, under $10^{-3}$ of the flowing case);
//!   above $\tau_y$ it flows at the exact plug velocity.

use super::Outcome;
use crate::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings, YieldDiagnostics};
use crate::grid::{Boundary, Grid};
use crate::rheology::{HerschelBulkley, PowerLaw, Regularisation, Rheology, ViscosityLaw};
use std::sync::OnceLock;
use std::time::Instant;

/// A steady channel run: the grid, the final state and what it cost.
pub struct ChannelRun {
    pub grid: Grid,
    pub state: FluidState,
    /// Largest number of CG iterations in one step.
    pub most_iterations: usize,
    /// Whether every viscous solve converged to its tolerance (a solve stalled by round-off
    /// just above it counts as not converged).
    pub converged: bool,
}

/// Runs a channel of `cells` across `0 ≤ y ≤ height` (periodic in x and z, lower wall at rest),
/// driven by `force` [m/s²] along x, with ρ = 1, from rest, with steps of `dt`, until the
/// largest change per step is below `steady` or `max_steps`.
#[allow(clippy::too_many_arguments)]
pub fn steady_channel(
    rheology: Rheology,
    cells: [usize; 3],
    height: f64,
    top: Boundary,
    force: f64,
    dt: f64,
    steady: f64,
    max_steps: u64,
) -> ChannelRun {
    let h = height / cells[1] as f64;
    let grid = Grid::uniform(
        cells,
        [h; 3],
        [0.0; 3],
        [
            [Boundary::Periodic; 2],
            [Boundary::Wall { velocity: [0.0; 3] }, top],
            [Boundary::Periodic; 2],
        ],
    );
    steady_channel_on(grid, rheology, force, dt, steady, max_steps)
}

/// [`steady_channel`] on a given channel grid (walls across y, periodic in x and z).
pub fn steady_channel_on(
    grid: Grid,
    rheology: Rheology,
    force: f64,
    dt: f64,
    steady: f64,
    max_steps: u64,
) -> ChannelRun {
    let props = FluidProperties {
        density: 1.0,
        rheology,
        acceleration: [force, 0.0, 0.0],
    };
    let settings = SolverSettings {
        divergence_tolerance: 1e-13,
        viscous_tolerance: 1e-10,
        viscous_reduction: None,
        max_cycles: 50,
        max_iterations: 200,
    };
    let mut solver = FluidSolver::new(grid.clone(), props, settings);
    let mut state = FluidState::at_rest(&grid);
    let (mut most_iterations, mut converged) = (0, true);
    loop {
        let stats = solver.step(&mut state, dt);
        most_iterations = most_iterations.max(stats.viscous.cycles);
        converged &= stats.viscous.converged;
        if state.max_change() < steady || state.step >= max_steps {
            break;
        }
    }
    ChannelRun {
        grid,
        state,
        most_iterations,
        converged,
    }
}

/// The exact Herschel–Bulkley Poiseuille solution for $G = h = 1$.
#[derive(Debug, Clone, Copy)]
pub struct HbPoiseuille {
    pub yield_stress: f64,
    pub consistency: f64,
    pub flow_index: f64,
}

impl HbPoiseuille {
    fn c(&self) -> f64 {
        let n = self.flow_index;
        n / (n + 1.0) * (1.0 / self.consistency).powf(1.0 / n)
    }

    /// $u$ at distance `eta` from the centre plane.
    pub fn velocity(&self, eta: f64) -> f64 {
        let (y0, a) = (self.yield_stress, (self.flow_index + 1.0) / self.flow_index);
        let sheared = (eta.abs() - y0).max(0.0);
        self.c() * ((1.0 - y0).powf(a) - sheared.powf(a))
    }

    /// $Q$ per unit width.
    pub fn flow_rate(&self) -> f64 {
        let (y0, n) = (self.yield_stress, self.flow_index);
        let a = (n + 1.0) / n;
        2.0 * self.c() * (1.0 - y0).powf(a) * (y0 + (1.0 - y0) * (n + 1.0) / (2.0 * n + 1.0))
    }
}

/// The errors of one steady HB Poiseuille run against the exact solution.
#[derive(Debug, Clone, Copy)]
pub struct HbErrors {
    /// max |u − u_exact| / u_plug.
    pub profile: f64,
    /// |Q − Q_exact| / Q_exact.
    pub flow_rate: f64,
    /// Relative error of the centre (plug) velocity, signed.
    pub centre: f64,
    /// Measured plug half-width (unyielded cells × h / 2) and its error, in cells.
    pub plug_half_width: f64,
    pub plug_error_cells: f64,
    pub steps: u64,
    pub most_iterations: usize,
    pub converged: bool,
}

/// Runs HB Poiseuille ($G = h = 1$, channel $0 \le y \le 2$) at `cells` across.
pub fn hb_poiseuille(
    exact: HbPoiseuille,
    regularisation: Regularisation,
    cells: usize,
) -> HbErrors {
    hb_poiseuille_on(exact, regularisation, uniform_channel(cells))
}

/// The uniform channel of `cells` across $0 \le y \le 2$ between walls at rest, 4 cells along
/// x and 1 along z, both periodic.
fn uniform_channel(cells: usize) -> Grid {
    let h = 2.0 / cells as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    Grid::uniform(
        [4, cells, 1],
        [h; 3],
        [0.0; 3],
        [[Boundary::Periodic; 2], [wall; 2], [Boundary::Periodic; 2]],
    )
}

/// Runs HB Poiseuille on a channel grid across $0 \le y \le 2$, uniform or stretched.
pub fn hb_poiseuille_on(
    exact: HbPoiseuille,
    regularisation: Regularisation,
    grid: Grid,
) -> HbErrors {
    let law = HerschelBulkley::new(
        exact.yield_stress,
        exact.consistency,
        exact.flow_index,
        regularisation,
    )
    .expect("valid HB parameters");
    let u_plug = exact.velocity(0.0);
    let run = steady_channel_on(
        grid,
        Rheology::HerschelBulkley(law),
        1.0,
        HB_DT,
        1e-9 * u_plug,
        20_000,
    );
    let grid = &run.grid;
    let cells = grid.cells[1];
    let (mut profile, mut flow) = (0.0f64, 0.0);
    let (mut plug_width, mut plug_cell) = (0.0, 0.0f64);
    let (_, stress) = column_shear_stress(&run, &Rheology::HerschelBulkley(law));
    for j in 1..=cells {
        let eta = grid.centre(1, j) - 1.0;
        let u = run.state.velocity[0].at(1, j, 1);
        let width = grid.axes[1].width(j);
        profile = profile.max((u - exact.velocity(eta)).abs() / u_plug);
        flow += u * width;
        if stress[j - 1] <= exact.yield_stress {
            plug_width += width;
            plug_cell = plug_cell.max(width);
        }
    }
    let mid = cells / 2;
    let u_centre =
        0.5 * (run.state.velocity[0].at(1, mid, 1) + run.state.velocity[0].at(1, mid + 1, 1));
    let centre = (u_centre - u_plug) / u_plug;
    let plug_half_width = 0.5 * plug_width;
    HbErrors {
        profile,
        flow_rate: (flow - exact.flow_rate()).abs() / exact.flow_rate(),
        centre,
        plug_half_width,
        // In the plug's widest cells (its edge's, on a grid stretched towards the walls).
        plug_error_cells: (plug_half_width - exact.yield_stress).abs()
            / plug_cell.max(grid.spacing[1]),
        steps: run.state.step,
        most_iterations: run.most_iterations,
        converged: run.converged,
    }
}

/// The shipped yield diagnostics (`fluid::YieldDiagnostics`) down the column `i = 1, k = 1`:
/// strain-rate magnitude and stress invariant at the cell centres.
fn column_shear_stress(run: &ChannelRun, law: &Rheology) -> (Vec<f64>, Vec<f64>) {
    let grid = &run.grid;
    let mut diagnostics = YieldDiagnostics::new(grid);
    diagnostics.compute(grid, &run.state.velocity, law);
    (1..=grid.cells[1])
        .map(|j| {
            (
                diagnostics.shear_rate.at(1, j, 1),
                diagnostics.stress.at(1, j, 1),
            )
        })
        .unzip()
}

/// The six Herschel–Bulkley Poiseuille runs of §5.1, computed once per process.
fn hb_poiseuille_runs() -> &'static [(f64, f64, HbErrors, f64)] {
    static RUNS: OnceLock<Vec<(f64, f64, HbErrors, f64)>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut runs = Vec::new();
        for n in [0.5, 1.0, 1.5] {
            for plug in [0.2, 0.5] {
                let start = Instant::now();
                let exact = HbPoiseuille {
                    yield_stress: plug,
                    consistency: 1.0,
                    flow_index: n,
                };
                let errors = hb_poiseuille(exact, HB_REGULARISATION, HB_CELLS);
                runs.push((n, plug, errors, start.elapsed().as_secs_f64()));
            }
        }
        runs
    })
}

const HB_CELLS: usize = 32;
/// The step of the HB Poiseuille runs, in units of $\rho h^2/K$: a resolved transient. Larger
/// steps are stable too, but the lagged viscosity then needs more steps to settle (Δt = 1:
/// 2000–12000 steps instead of 330–12000).
const HB_DT: f64 = 0.1;
const HB_REGULARISATION: Regularisation = Regularisation::Papanastasiou { exponent: 1e4 };

/// One outcome over the six runs: the worst of `measure`, against `limit`.
fn hb_outcome(name: &str, quantity: &str, limit: f64, measure: fn(&HbErrors) -> f64) -> Outcome {
    let start = Instant::now();
    let runs = hb_poiseuille_runs();
    let mut worst = 0.0f64;
    let mut detail = String::new();
    let mut converged = true;
    for (n, plug, errors, _) in runs {
        worst = worst.max(measure(errors));
        converged &= errors.converged;
        detail.push_str(&format!(
            "n={n} y0/h={plug}: {:.3e} ({} steps, ≤{} CG); ",
            measure(errors),
            errors.steps,
            errors.most_iterations
        ));
    }
    detail.push_str("Papanastasiou m = 1e4 s, 32 cells across 2h");
    let seconds = runs.iter().map(|r| r.3).sum::<f64>() + start.elapsed().as_secs_f64();
    Outcome {
        name: name.into(),
        quantity: quantity.into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: format!("≤ {limit}"),
        passed: worst <= limit && converged,
        source: "VALIDATION.md §5.1, Herschel–Bulkley plane Poiseuille flow".into(),
        detail,
        seconds,
        curve: None,
    }
}

pub fn hb_poiseuille_profile() -> Outcome {
    hb_outcome(
        "hb_poiseuille_profile",
        "max |u − u_exact| / u_plug, worst of n = 0.5, 1, 1.5 × y0/h = 0.2, 0.5",
        0.01,
        |e| e.profile,
    )
}

pub fn hb_poiseuille_plug_width() -> Outcome {
    hb_outcome(
        "hb_poiseuille_plug_width",
        "|plug half-width − τ_y/G| in cells (unyielded cells where |τ| ≤ τ_y), worst case",
        1.0,
        |e| e.plug_error_cells,
    )
}

pub fn hb_poiseuille_flow_rate() -> Outcome {
    hb_outcome(
        "hb_poiseuille_flow_rate",
        "|Q − Q_exact| / Q_exact, worst of the six cases",
        0.01,
        |e| e.flow_rate,
    )
}

/// The stretched channel of `cells` across $0 \le y \le 2$ between walls at rest
/// (`channel::stretched_channel`: half the cells in the core, growing by $1.1^{16/n}$ towards the
/// walls).
fn stretched_channel(cells: usize) -> Grid {
    super::channel::stretched_channel(cells, 2.0, Boundary::Wall { velocity: [0.0; 3] })
}

/// HB Poiseuille (§5.1, the six cases of `hb_poiseuille_profile`) on the stretched channel of
/// 32 cells across (ratio 1.049; the widest cell 1.46 times the core's): the profile within 1 %
/// of $u_\text{plug}$ and the plug half-width within one of its cells, as on the uniform grid;
/// the errors against the uniform grid's at the core's spacing, $E_u (h\,n/2)^2$ from the
/// uniform run of the same $n$, in the detail.
pub fn hb_poiseuille_stretched() -> Outcome {
    let start = Instant::now();
    let cells = 32;
    let mut detail = String::new();
    let (mut worst_profile, mut worst_plug, mut converged) = (0.0f64, 0.0f64, true);
    for (n, plug, uniform, _) in hb_poiseuille_runs() {
        let exact = HbPoiseuille {
            yield_stress: *plug,
            consistency: 1.0,
            flow_index: *n,
        };
        let grid = stretched_channel(cells);
        let scale = grid.spacing[1] * cells as f64 / 2.0;
        let e = hb_poiseuille_on(exact, HB_REGULARISATION, grid);
        converged &= e.converged;
        worst_profile = worst_profile.max(e.profile);
        worst_plug = worst_plug.max(e.plug_error_cells);
        detail.push_str(&format!(
            "n={n} y0/h={plug}: {:.3e}, plug {:.2} cells (uniform {:.3e}, ratio at the core's spacing {:.2}); ",
            e.profile,
            e.plug_error_cells,
            uniform.profile,
            e.profile / (uniform.profile * scale * scale)
        ));
    }
    detail.push_str("Papanastasiou m = 1e4 s");
    Outcome {
        name: "hb_poiseuille_stretched".into(),
        quantity: "max |u − u_exact| / u_plug at 32 cells across stretched towards the walls, worst of n = 0.5, 1, 1.5 × y0/h = 0.2, 0.5".into(),
        measured: worst_profile,
        reference: 0.0,
        error: worst_profile,
        criterion: "≤ 0.01, plug half-width within one cell".into(),
        passed: worst_profile <= 0.01 && worst_plug <= 1.0 && converged,
        source: "VALIDATION.md §5.1, Herschel–Bulkley plane Poiseuille flow".into(),
        detail,
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// Power-law Poiseuille ($\tau_y = 0$, $n = 0.5$) on the stretched channels of 16, 32 and 64
/// cells across (ratios 1.1, 1.049, 1.024): observed order of the profile error on the finer
/// refinement (the asymptotic one, as for the stretched Taylor–Green vortex), the coarser's in
/// the detail.
pub fn power_law_poiseuille_stretched_order() -> Outcome {
    let start = Instant::now();
    let errors = [16usize, 32, 64].map(|cells| power_law_profile_error(stretched_channel(cells)));
    let orders = [0, 1].map(|r| (errors[r] / errors[r + 1]).log2());
    power_law_order_outcome(
        "power_law_poiseuille_stretched_order",
        "observed order of max |u − u_exact| / u_max, n = 0.5, on channels stretched towards the walls, refinement 32 → 64 cells across (ratios 1.049 → 1.024)",
        errors,
        orders,
        (orders[1], 1.9),
        start,
    )
}

/// The outcome of a power-law Poiseuille order study: three errors, the two orders, the order
/// judged and the least it may be.
fn power_law_order_outcome(
    name: &str,
    quantity: &str,
    errors: [f64; 3],
    orders: [f64; 2],
    (order, required): (f64, f64),
    start: Instant,
) -> Outcome {
    Outcome {
        name: name.into(),
        quantity: quantity.into(),
        measured: order,
        reference: 2.0,
        error: (order - 2.0).abs(),
        criterion: format!("≥ {required}"),
        passed: order >= required,
        source: "VALIDATION.md §5.1 with τ_y = 0 (power law, γ̇_min = 1e-8 1/s)".into(),
        detail: format!(
            "errors {:.3e}, {:.3e}, {:.3e}; orders {:.3}, {:.3}",
            errors[0], errors[1], errors[2], orders[0], orders[1]
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// §5.4: the signed error of the centre velocity for each regularisation.
pub fn hb_regularisation_error() -> Outcome {
    let start = Instant::now();
    let table = [
        (
            Regularisation::Papanastasiou { exponent: 100.0 },
            [0.0063, 0.040],
        ),
        (
            Regularisation::Papanastasiou { exponent: 1000.0 },
            [0.0006, 0.0040],
        ),
        (
            Regularisation::BiViscosity {
                plateau_viscosity: 100.0,
            },
            [0.0006, 0.010],
        ),
        (
            Regularisation::BiViscosity {
                plateau_viscosity: 1000.0,
            },
            [0.00006, 0.0010],
        ),
    ];
    let mut worst = 0.0f64;
    let mut detail = String::new();
    for (regularisation, references) in table {
        for (plug, reference) in [0.2, 0.5].into_iter().zip(references) {
            let exact = HbPoiseuille {
                yield_stress: plug,
                consistency: 1.0,
                flow_index: 1.0,
            };
            let e = hb_poiseuille(exact, regularisation, 256);
            // The table gives one or two significant figures: compare within 20 %.
            let relative = (e.centre - reference).abs() / reference;
            worst = worst.max(relative);
            detail.push_str(&format!(
                "{} {} y0/h={plug}: {:+.3e} (§5.4 {:+.1e}); ",
                regularisation.name(),
                regularisation.parameter(),
                e.centre,
                reference
            ));
        }
    }
    Outcome {
        name: "hb_regularisation_error".into(),
        quantity: "centre-velocity error of the regularised Bingham law, worst |measured/§5.4 − 1|"
            .into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: "≤ 0.2".into(),
        passed: worst <= 0.2,
        source: "VALIDATION.md §5.4 (G = h = μ_p = 1, so M = m), 256 cells across 2h".into(),
        detail,
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// Power-law Poiseuille ($\tau_y = 0$, $n = 0.5$): profile error on 16, 32, 64 cells.
/// The steady power-law Poiseuille profile's max error over $u_\text{max}$ ($n = 0.5$, §5.1
/// with $\tau_y = 0$) on a channel grid across $0 \le y \le 2$.
fn power_law_profile_error(grid: Grid) -> f64 {
    let exact = HbPoiseuille {
        yield_stress: 0.0,
        consistency: 1.0,
        flow_index: 0.5,
    };
    let law = PowerLaw::new(1.0, 0.5, 1e-8).expect("valid power law");
    let u_max = exact.velocity(0.0);
    let run = steady_channel_on(
        grid,
        Rheology::PowerLaw(law),
        1.0,
        HB_DT,
        1e-9 * u_max,
        20_000,
    );
    (1..=run.grid.cells[1])
        .map(|j| {
            let eta = run.grid.centre(1, j) - 1.0;
            (run.state.velocity[0].at(1, j, 1) - exact.velocity(eta)).abs() / u_max
        })
        .fold(0.0, f64::max)
}

pub fn power_law_poiseuille_order() -> Outcome {
    let start = Instant::now();
    let errors = [32usize, 64, 128].map(|cells| power_law_profile_error(uniform_channel(cells)));
    let orders = [0, 1].map(|r| (errors[r] / errors[r + 1]).log2());
    power_law_order_outcome(
        "power_law_poiseuille_order",
        "observed order of max |u − u_exact| / u_max, n = 0.5, 32 → 64 → 128 cells",
        errors,
        orders,
        (orders[0].min(orders[1]), 1.8),
        start,
    )
}

/// Bingham Couette flow (§5.2): upper wall at U = 1, τ_y = 1, μ_p = 1: linear, all yielded.
pub fn bingham_couette_linear() -> Outcome {
    let start = Instant::now();
    let law = HerschelBulkley::new(1.0, 1.0, 1.0, HB_REGULARISATION).expect("valid Bingham");
    let cells = 32;
    let run = steady_channel(
        Rheology::HerschelBulkley(law),
        [4, cells, 1],
        1.0,
        Boundary::Wall {
            velocity: [1.0, 0.0, 0.0],
        },
        0.0,
        HB_DT,
        1e-9,
        20_000,
    );
    let (_, stress) = column_shear_stress(&run, &Rheology::HerschelBulkley(law));
    let yielded = stress.iter().filter(|&&t| t > law.yield_stress).count();
    let error = (1..=cells)
        .map(|j| (run.state.velocity[0].at(1, j, 1) - run.grid.centre(1, j)).abs())
        .fold(0.0, f64::max);
    Outcome {
        name: "bingham_couette_linear".into(),
        quantity: "max |u − U y/H| / U, and the share of yielded cells".into(),
        measured: error,
        reference: 0.0,
        error,
        criterion: "≤ 1e-6 and every cell yielded".into(),
        passed: error <= 1e-6 && yielded == cells,
        source: "VALIDATION.md §5.2 (uniform stress: a plug here would be wrong)".into(),
        detail: format!(
            "{yielded}/{cells} cells yielded, |τ| = {:.6} (exact τ_y + μ_p U/H = 2); {} steps",
            stress[cells / 2],
            run.state.step
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// A mostly unyielded Bingham channel in 3-D ($y_0/h = 0.8$, $m = 10^7$ s): the viscosity spans
/// more than $10^6$, and the run must reach a steady state with bounded CG iterations.
pub fn bingham_contrast_1e6() -> Outcome {
    let start = Instant::now();
    let plug = 0.8;
    let law = HerschelBulkley::new(
        plug,
        1.0,
        1.0,
        Regularisation::Papanastasiou { exponent: 1e7 },
    )
    .expect("valid Bingham");
    let exact = HbPoiseuille {
        yield_stress: plug,
        consistency: 1.0,
        flow_index: 1.0,
    };
    let u_plug = exact.velocity(0.0);
    let run = steady_channel(
        Rheology::HerschelBulkley(law),
        [16, 32, 16],
        2.0,
        Boundary::Wall { velocity: [0.0; 3] },
        1.0,
        0.1,
        1e-8 * u_plug,
        5_000,
    );
    let (rates, _) = column_shear_stress(&run, &Rheology::HerschelBulkley(law));
    let viscosities: Vec<f64> = rates.iter().map(|&g| law.apparent_viscosity(g)).collect();
    let contrast = viscosities.iter().cloned().fold(0.0, f64::max)
        / viscosities.iter().cloned().fold(f64::INFINITY, f64::min);
    let steady = run.state.max_change() < 1e-8 * u_plug;
    let finite = run
        .state
        .velocity
        .iter()
        .all(|f| f.data.iter().all(|v| v.is_finite()));
    let centre = 0.5 * (run.state.velocity[0].at(1, 16, 1) + run.state.velocity[0].at(1, 17, 1));
    let centre_error = (centre - u_plug).abs() / u_plug;
    Outcome {
        name: "bingham_contrast_1e6".into(),
        quantity: "most CG iterations in one step, viscosity contrast > 1e6, 16×32×16".into(),
        measured: run.most_iterations as f64,
        reference: 0.0,
        error: run.most_iterations as f64,
        criterion: "steady, finite, ≤ 100 CG per step".into(),
        passed: steady && finite && run.most_iterations <= 100 && contrast > 1e6,
        source: "robustness requirement of issue 3 (no published value)".into(),
        detail: format!(
            "contrast {contrast:.2e}, steady after {} steps of Δt = 0.1, every solve converged: {}, plug velocity error {centre_error:.2e} (3 cells across the sheared layer)",
            run.state.step, run.converged
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// Arrest ($Gh = 0.5\,\tau_y$) against start-up ($Gh = 2\,\tau_y$) of a Bingham fluid at rest,
/// 400 steps of $\Delta t = 1$ (the creeping flow at $\mu \approx m\tau_y$ settles in
/// $\rho h^2/(m\tau_y) = 10^{-4}$).
pub fn bingham_arrest_and_startup() -> Outcome {
    let start = Instant::now();
    let law = HerschelBulkley::new(1.0, 1.0, 1.0, HB_REGULARISATION).expect("valid Bingham");
    let run_with = |force: f64| {
        steady_channel(
            Rheology::HerschelBulkley(law),
            [4, 32, 1],
            2.0,
            Boundary::Wall { velocity: [0.0; 3] },
            force,
            1.0,
            1e-16,
            400,
        )
    };
    let max_speed = |run: &ChannelRun| {
        run.state.velocity[0]
            .data
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let arrested = run_with(0.5);
    let arrested_speed = max_speed(&arrested);
    let (rates, stress) = column_shear_stress(&arrested, &Rheology::HerschelBulkley(law));
    let yielded = stress.iter().filter(|&&t| t > law.yield_stress).count();
    // The regularised law creeps: with μ decreasing in γ̇, μ ≥ μ(γ̇_max) everywhere, so the
    // creeping profile is bounded by the Newtonian one at that viscosity, G h²/(2 μ(γ̇_max)).
    let rate_max = rates.iter().cloned().fold(0.0, f64::max);
    let creeping = 0.5 * 1.0 / (2.0 * law.apparent_viscosity(rate_max));
    let flowing = run_with(2.0);
    // y0 = τ_y/G = 0.5: u_plug = G/(2μ_p) (h − y0)² = 0.25.
    let flowing_speed = max_speed(&flowing);
    let plug_error = (flowing_speed - 0.25).abs() / 0.25;
    let ratio = arrested_speed / flowing_speed;
    Outcome {
        name: "bingham_arrest_and_startup".into(),
        quantity: "max|u| at G h = τ_y/2 over max|u| at G h = 2 τ_y (fluid at rest initially)".into(),
        measured: ratio,
        reference: 0.0,
        error: ratio,
        criterion: "≤ 1e-3, no cell yielded and max|u| ≤ G h²/(2μ(γ̇_max)) below τ_y; plug velocity within 1 % above".into(),
        passed: ratio <= 1e-3 && yielded == 0 && arrested_speed <= creeping && plug_error <= 0.01,
        source: "yield criterion: no flow while |τ_w| = G h < τ_y (Papanastasiou m = 1e4 s)".into(),
        detail: format!(
            "arrested: max|u| = {arrested_speed:.3e} (creeping bound {creeping:.3e}), {yielded} of {} cells yielded; flowing: u_plug = {flowing_speed:.5} (exact 0.25, error {plug_error:.2e})",
            rates.len()
        ),
        seconds: start.elapsed().as_secs_f64(),
        curve: None,
    }
}
