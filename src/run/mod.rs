//! Running one case: the time loop, in algorithm order, with its observers and outputs.
//!
//! ```text
//! write case.toml (resolved) → snapshot t = 0
//! loop: Δt (fixed or CFL) → fluid step → series row → health check → snapshot → stop?
//! final snapshot, timeseries.csv
//! ```
//!
//! A failed health check writes the last healthy state to `fields/last_good.vtr`, flushes the
//! time series and returns [`RunError::Diverged`].

mod snapshot;

pub use snapshot::{write_fields, Snapshots};

use crate::config::{Case, CaseError, StepControl, StopControl};
use crate::fluid::{
    cfl_number, kinetic_energy, max_divergence, FluidSolver, FluidState, StepStats,
    YieldDiagnostics,
};
use crate::grid::Field;
use crate::io::{write_atomic, SeriesRow, TimeSeries};
use crate::observe::{check_health, HealthFailure, HealthLimits};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a run ended normally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    EndTime,
    Steps,
    Steady,
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub steps: u64,
    pub time: f64,
    pub wall_time: f64,
    pub reason: StopReason,
    pub last: Option<SeriesRow>,
    pub out: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error("{0} already holds a run (case.toml); choose another --out, or pass --overwrite to replace it")]
    Exists(PathBuf),
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("diverged at step {step} (t = {time:.6e} s): {failure}; last healthy state (step {saved_step}) written to {saved}")]
    Diverged {
        step: u64,
        time: f64,
        failure: HealthFailure,
        saved_step: u64,
        saved: PathBuf,
    },
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A progress line at least this often [s of wall time], and at every snapshot.
const PROGRESS_SECONDS: f64 = 10.0;

/// The files a run writes in its folder.
const RUN_FILES: [&str; 4] = ["case.toml", "timeseries.csv", "fields.pvd", "fields"];

/// Makes `out` ready for a new run. A folder that already holds a run is an error, unless
/// `overwrite`, in which case that run's files (and only those) are removed first.
pub fn prepare_output(out: &Path, overwrite: bool) -> Result<(), RunError> {
    if !out.join("case.toml").exists() {
        return Ok(());
    }
    if !overwrite {
        return Err(RunError::Exists(out.to_path_buf()));
    }
    for name in RUN_FILES {
        let path = out.join(name);
        let removed = if path.is_dir() {
            std::fs::remove_dir_all(&path)
        } else if path.exists() {
            std::fs::remove_file(&path)
        } else {
            Ok(())
        };
        removed.map_err(io_error(&path))?;
    }
    Ok(())
}

/// The last healthy state, kept in memory for the divergence report.
struct LastGood {
    velocity: [Field; 3],
    pressure: Field,
    step: u64,
}

/// Runs `case` with its outputs in `out`. `progress` receives a line now and then.
pub fn run_case(
    case: &Case,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let case_path = out.join("case.toml");
    write_atomic(&case_path, case.to_toml().as_bytes()).map_err(io_error(&case_path))?;

    let grid = case.grid.clone();
    let mut solver = FluidSolver::new(grid.clone(), case.fluid, case.solver);
    let mut state = FluidState::at_rest(&grid);
    let mut snapshots = Snapshots::new(out);
    let series_path = out.join("timeseries.csv");
    let mut series = TimeSeries::new(series_path.clone());
    let fields_dir = out.join("fields");
    snapshots
        .write_state(&grid, &state, &case.fluid.rheology)
        .map_err(io_error(&fields_dir))?;
    let limits = HealthLimits {
        max_cfl: case.health.max_cfl,
        max_divergence: case.health.max_divergence,
    };
    let mut last_good = LastGood {
        velocity: state.velocity.clone(),
        pressure: state.pressure.clone(),
        step: 0,
    };
    let interval = case.output.fields_interval;
    let mut next_snapshot = if interval > 0.0 {
        interval
    } else {
        f64::INFINITY
    };
    let mut yield_fields = YieldDiagnostics::new(&grid);
    let mut warned_unconverged = false;
    let mut last_progress = Instant::now();

    let reason = loop {
        match case.time.stop {
            StopControl::Steps(n) if state.step >= n => break StopReason::Steps,
            StopControl::EndTime(t_end) if state.time >= t_end * (1.0 - 1e-12) => {
                break StopReason::EndTime
            }
            _ => {}
        }
        let mut dt = match case.time.step {
            StepControl::Fixed(dt) => dt,
            StepControl::Cfl { cfl, dt_max } => {
                solver.cfl_time_step(&state, cfl, dt_max)
                    .ok_or_else(|| CaseError::Invalid {
                        file: case_path.display().to_string(),
                        key: "time.cfl".into(),
                        rule: "have something to bound the step: the fluid is at rest with no body force or moving wall, so set time.dt or time.dt_max".into(),
                        value: format!("{cfl}"),
                    })?
            }
        };
        if let StopControl::EndTime(t_end) = case.time.stop {
            dt = dt.min(t_end - state.time);
        }
        let stats = solver.step(&mut state, dt);
        let converged = stats.pressure.converged && stats.viscous.converged;
        if !warned_unconverged && !converged {
            warned_unconverged = true;
            progress(&format!(
                "warning: a solve did not converge at step {} (pressure: {} V-cycles, residual {:.3e}; viscous: {} iterations, residual {:.3e}); see the *_converged columns of timeseries.csv",
                state.step, stats.pressure.cycles, stats.pressure.final_residual, stats.viscous.cycles, stats.viscous.final_residual
            ));
        }

        let steady = case
            .time
            .steady_tolerance
            .map(|tol| state.max_change() / dt <= tol)
            .unwrap_or(false);
        let health_due = state.step % case.health.every == 0;
        let series_due = state.step % case.output.series_every == 0;
        if health_due {
            if let Err(failure) = check_health(&grid, &state.velocity, dt, &limits) {
                let saved = fields_dir.join("last_good.vtr");
                write_fields(
                    &saved,
                    &grid,
                    &last_good.velocity,
                    &last_good.pressure,
                    &case.fluid.rheology,
                )
                .map_err(io_error(&saved))?;
                series.push(row(&solver, &state, &stats, started, &mut yield_fields));
                series.flush().map_err(io_error(&series_path))?;
                return Err(RunError::Diverged {
                    step: state.step,
                    time: state.time,
                    failure,
                    saved_step: last_good.step,
                    saved,
                });
            }
            last_good.velocity.clone_from(&state.velocity);
            last_good.pressure.clone_from(&state.pressure);
            last_good.step = state.step;
        }
        if series_due || steady {
            series.push(row(&solver, &state, &stats, started, &mut yield_fields));
            if series.rows().len() % 200 == 0 {
                series.flush().map_err(io_error(&series_path))?;
            }
        }
        let snapshot_due = state.time >= next_snapshot * (1.0 - 1e-12);
        if snapshot_due {
            snapshots
                .write_state(&grid, &state, &case.fluid.rheology)
                .map_err(io_error(&fields_dir))?;
            series.flush().map_err(io_error(&series_path))?;
            while next_snapshot <= state.time * (1.0 + 1e-12) {
                next_snapshot += interval;
            }
        }
        if snapshot_due || last_progress.elapsed().as_secs_f64() >= PROGRESS_SECONDS {
            last_progress = Instant::now();
            progress(&format!(
                "step {:>8}  t = {:.6e} s  dt = {:.3e} s  KE = {:.6e} J",
                state.step,
                state.time,
                dt,
                kinetic_energy(&grid, &state.velocity, case.fluid.density)
            ));
        }
        if steady {
            break StopReason::Steady;
        }
    };
    snapshots
        .write_state(&grid, &state, &case.fluid.rheology)
        .map_err(io_error(&fields_dir))?;
    series.flush().map_err(io_error(&series_path))?;
    Ok(RunReport {
        steps: state.step,
        time: state.time,
        wall_time: started.elapsed().as_secs_f64(),
        reason,
        last: series.rows().last().copied(),
        out: out.to_path_buf(),
    })
}

fn row(
    solver: &FluidSolver,
    state: &FluidState,
    stats: &StepStats,
    started: Instant,
    yield_fields: &mut YieldDiagnostics,
) -> SeriesRow {
    let grid = &solver.grid;
    let divergence = max_divergence(grid, &state.velocity);
    let summary = yield_fields.compute(grid, &state.velocity, &solver.properties.rheology);
    SeriesRow {
        step: state.step,
        time: state.time,
        dt: stats.dt,
        kinetic_energy: kinetic_energy(grid, &state.velocity, solver.properties.density),
        max_divergence: divergence,
        max_divergence_dt: divergence * stats.dt,
        cfl: cfl_number(grid, &state.velocity, stats.dt),
        pressure_cycles: stats.pressure.cycles,
        pressure_residual: stats.pressure.final_residual,
        pressure_converged: stats.pressure.converged,
        viscous_iterations: stats.viscous.cycles,
        viscous_residual: stats.viscous.final_residual,
        viscous_converged: stats.viscous.converged,
        yielded_volume: summary.yielded_volume,
        min_viscosity: summary.min_viscosity,
        max_viscosity: summary.max_viscosity,
        wall_time: started.elapsed().as_secs_f64(),
    }
}
