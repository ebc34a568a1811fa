//! Running one case: the time loop, in algorithm order, with its observers and outputs.
//!
//! ```text
//! write case.toml (resolved) → snapshot t = 0
//! loop: Δt (fixed or CFL) → coupled step (fluid, IBM, spheres) → series rows → health check
//!       → particle gaps → snapshot → stop?
//!       → terminal state (a case of a kind)?
//! final snapshot, timeseries.csv, particles.csv, summary.json
//! ```
//!
//! A failed health check writes the last healthy state to `fields/last_good.vtr`, flushes the
//! time series and returns [`RunError::Diverged`]. Without `[contacts]`, a sphere closer than
//! one cell to another or to a boundary ends the run with a final snapshot and
//! [`RunError::Contact`]; with them, an overlap deeper than [`MAX_OVERLAP`] of a radius ends it
//! with [`RunError::Overlap`].

mod checkpoint;
mod dem_only;
mod snapshot;
mod summary;
mod terminal;

use checkpoint::{read_checkpoint, write_checkpoint, Progress};
pub use checkpoint::{ResumeError, CHECKPOINT_FILE};
pub use dem_only::run_dem_case;
pub use snapshot::{write_fields, Snapshots};
pub use summary::summarise;
pub use terminal::{Monitor, Terminal, TerminalStatus};

use crate::config::{Case, CaseError, StepControl, StopControl};
use crate::dem::Overlap;
use crate::fluid::{cfl_number, kinetic_energy, max_divergence, StepStats, YieldDiagnostics};
use crate::grid::Field;
use crate::io::{write_atomic, ParticleRow, SeriesRow};
use crate::observe::{check_health, check_step, yielded_envelope, HealthFailure, HealthLimits};
use crate::particles::{closest_approach, Approach};
use crate::rheology::ViscosityLaw;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a run ended normally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    EndTime,
    Steps,
    /// The fluid stopped changing (`time.steady_tolerance`).
    Steady,
    /// The kind's result reached its terminal state.
    Terminal,
    /// Checkpointed and paused as asked (`RunOptions`); continue with `--resume`.
    Paused,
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
    #[error("cannot resume: {0}")]
    Resume(#[from] ResumeError),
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
    #[error("stopped at step {step} (t = {time:.6e} s): {approach}, closer than one cell (Δx = {spacing:.3e} m); without a [contacts] table spheres cannot touch, so the run cannot go on (final state written to the fields)")]
    Contact {
        step: u64,
        time: f64,
        approach: Approach,
        spacing: f64,
    },
    #[error("stopped at step {step} (t = {time:.6e} s): {overlap}, beyond the {limit} % where the Hertz law holds; stiffen the material (young_modulus or a shorter collision_time) or raise contacts.impact_velocity (final state written to the fields)", limit = 100.0 * MAX_OVERLAP)]
    Overlap {
        step: u64,
        time: f64,
        overlap: Overlap,
    },
    #[error("diverged at step {step} (t = {time:.6e} s): particle {particle} has a non-finite position or velocity; the step is too long for the contacts (state written to the fields)")]
    DemDiverged {
        step: u64,
        time: f64,
        particle: usize,
    },
}

/// Largest contact overlap, as a fraction of the smaller radius, a run accepts.
pub const MAX_OVERLAP: f64 = 0.1;

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A progress line at least this often [s of wall time], and at every snapshot.
const PROGRESS_SECONDS: f64 = 10.0;

/// The files a run writes in its folder.
const RUN_FILES: [&str; 7] = [
    "case.toml",
    "checkpoint.bin",
    "summary.json",
    "timeseries.csv",
    "particles.csv",
    "fields.pvd",
    "fields",
];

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

/// Creates the run folder `out` and writes the resolved case into it; returns its path.
fn begin(out: &Path, resolved: &str) -> Result<PathBuf, RunError> {
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let case_path = out.join("case.toml");
    write_atomic(&case_path, resolved.as_bytes()).map_err(io_error(&case_path))?;
    Ok(case_path)
}

/// How a run is driven beyond its case; none of it changes the results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Continue the run checkpointed in the output folder (its `case.toml` must be `case`).
    pub resume: bool,
    /// Wall time between checkpoints [s].
    pub checkpoint_interval: f64,
    /// Checkpoint and pause at the first health-checked step from this one on.
    pub pause_at_step: Option<u64>,
    /// Checkpoint and pause at the first health-checked step after this much wall time in
    /// this invocation [s].
    pub wall_limit: Option<f64>,
}

/// Wall time between checkpoints unless told [s].
pub const DEFAULT_CHECKPOINT_INTERVAL: f64 = 600.0;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            resume: false,
            checkpoint_interval: DEFAULT_CHECKPOINT_INTERVAL,
            pause_at_step: None,
            wall_limit: None,
        }
    }
}

/// Runs `case` with its outputs in `out`, or continues it there (`options.resume`).
/// `progress` receives a line now and then.
pub fn run_case(
    case: &Case,
    out: &Path,
    options: &RunOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let case_toml = case.to_toml();
    let case_path = out.join("case.toml");
    let (mut sim, mut run, wall_before) = if options.resume {
        let resumed = read_checkpoint(case, out)?;
        progress(&format!(
            "resumed from {} at step {} (t = {:.6e} s)",
            out.join(CHECKPOINT_FILE).display(),
            resumed.sim.state.step,
            resumed.sim.state.time
        ));
        (resumed.sim, resumed.progress, resumed.wall_seconds)
    } else {
        begin(out, &case_toml)?;
        (Simulation::new(case), Progress::new(case, out), 0.0)
    };
    let wall_time = || wall_before + started.elapsed().as_secs_f64();
    let grid = case.grid.clone();
    let gravity = nalgebra::Vector3::from(case.gravity);
    let series_path = out.join("timeseries.csv");
    let particle_path = out.join("particles.csv");
    let checkpoint_path = out.join(CHECKPOINT_FILE);
    let has_particles = !sim.particles.is_empty();
    let flush = |run: &Progress| {
        run.series.flush().map_err(io_error(&series_path))?;
        if has_particles {
            run.particle_series
                .flush()
                .map_err(io_error(&particle_path))?;
        }
        Ok::<(), RunError>(())
    };
    let fields_dir = out.join("fields");
    let snapshot = |snapshots: &mut Snapshots, sim: &Simulation| {
        snapshots
            .write_state(
                &grid,
                &sim.state,
                &case.fluid.rheology,
                &sim.particles,
                &sim.loads,
            )
            .map_err(io_error(&fields_dir))
    };
    if !options.resume {
        snapshot(&mut run.snapshots, &sim)?;
    }
    let step_limit = case.step_limit();
    let mut limits = HealthLimits {
        max_cfl: case.health.max_cfl,
        max_divergence: case.health.max_divergence,
        step_limit,
    };
    // A checkpoint is taken at a health-checked step, so the resumed state is healthy.
    let mut last_good = LastGood {
        velocity: sim.state.velocity.clone(),
        pressure: sim.state.pressure.clone(),
        step: sim.state.step,
    };
    let interval = case.output.fields_interval;
    let mut observer = Observer {
        yield_fields: YieldDiagnostics::new(&grid),
        gravity,
        started,
        wall_before,
    };
    let mut last_progress = Instant::now();
    let mut last_checkpoint = Instant::now();

    let reason = loop {
        let state = &sim.state;
        match case.time.stop {
            StopControl::Steps(n) if state.step >= n => break StopReason::Steps,
            StopControl::EndTime(t_end) if state.time >= t_end * (1.0 - 1e-12) => {
                break StopReason::EndTime
            }
            _ => {}
        }
        let mut dt = match case.time.step {
            StepControl::Fixed(dt) => dt,
            StepControl::Cfl { cfl, dt_max } | StepControl::Stability { cfl, dt_max } => {
                sim.time_step(cfl, step_limit, dt_max)
                    .ok_or_else(|| CaseError::Invalid {
                        file: case_path.display().to_string(),
                        key: "time.cfl".into(),
                        rule: "have something to bound the step: the fluid is at rest with no body force or moving wall, so set time.dt or time.dt_max".into(),
                        value: format!("{cfl}"),
                    })?
            }
        };
        let chosen_step = dt;
        if let StopControl::EndTime(t_end) = case.time.stop {
            dt = dt.min(t_end - state.time);
        }
        let stats = sim.step(dt).fluid;
        run.last_stats = stats;
        run.longest_step = run.longest_step.max(chosen_step);
        let state = &sim.state;
        let converged = stats.pressure.converged && stats.viscous.converged;
        if !run.warned_unconverged && !converged {
            run.warned_unconverged = true;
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
            limits.step_limit = sim.solver.step_limit_now(step_limit);
            let healthy = check_health(&grid, &state.velocity, dt, &limits)
                .and_then(|()| check_step(chosen_step, run.longest_step));
            if let Err(failure) = healthy {
                let saved = fields_dir.join("last_good.vtr");
                write_fields(
                    &saved,
                    &grid,
                    &last_good.velocity,
                    &last_good.pressure,
                    &case.fluid.rheology,
                )
                .map_err(io_error(&saved))?;
                observer.record(&sim, &stats, &mut run);
                flush(&run)?;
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
        if let Some(overlap) = sim.deepest_overlap() {
            if overlap.fraction > MAX_OVERLAP {
                observer.record(&sim, &stats, &mut run);
                flush(&run)?;
                snapshot(&mut run.snapshots, &sim)?;
                return Err(RunError::Overlap {
                    step: sim.state.step,
                    time: sim.state.time,
                    overlap,
                });
            }
        }
        let approach = (!sim.has_contacts())
            .then(|| closest_approach(&grid, &sim.particles))
            .flatten();
        if let Some(approach) = approach {
            if approach.gap < grid.spacing[0] {
                observer.record(&sim, &stats, &mut run);
                flush(&run)?;
                snapshot(&mut run.snapshots, &sim)?;
                return Err(RunError::Contact {
                    step: sim.state.step,
                    time: sim.state.time,
                    approach,
                    spacing: grid.spacing[0],
                });
            }
        }
        let terminal = run.monitor.as_mut().is_some_and(|m| m.observe(case, &sim));
        let state = &sim.state;
        if series_due || steady || terminal {
            observer.record(&sim, &stats, &mut run);
            if run.series.rows().len() % 200 == 0 {
                flush(&run)?;
            }
        }
        let snapshot_due = state.time >= run.next_snapshot * (1.0 - 1e-12);
        if snapshot_due {
            snapshot(&mut run.snapshots, &sim)?;
            flush(&run)?;
            while run.next_snapshot <= sim.state.time * (1.0 + 1e-12) {
                run.next_snapshot += interval;
            }
        }
        if snapshot_due || last_progress.elapsed().as_secs_f64() >= PROGRESS_SECONDS {
            last_progress = Instant::now();
            progress(&format!(
                "step {:>8}  t = {:.6e} s  dt = {:.3e} s  KE = {:.6e} J",
                sim.state.step,
                sim.state.time,
                dt,
                kinetic_energy(&grid, &sim.state.velocity, case.fluid.density)
            ));
        }
        if terminal {
            break StopReason::Terminal;
        }
        if steady {
            break StopReason::Steady;
        }
        let pause = health_due
            && (options.pause_at_step.is_some_and(|n| sim.state.step >= n)
                || options
                    .wall_limit
                    .is_some_and(|limit| started.elapsed().as_secs_f64() >= limit));
        if pause
            || (health_due
                && last_checkpoint.elapsed().as_secs_f64() >= options.checkpoint_interval)
        {
            flush(&run)?;
            let clock = Instant::now();
            let bytes = write_checkpoint(out, &case_toml, &sim, &run, wall_time())
                .map_err(io_error(&checkpoint_path))?;
            progress(&format!(
                "checkpoint at step {} ({:.1} MB in {:.2} s)",
                sim.state.step,
                bytes as f64 / 1e6,
                clock.elapsed().as_secs_f64()
            ));
            last_checkpoint = Instant::now();
            if pause {
                break StopReason::Paused;
            }
        }
    };
    if reason != StopReason::Paused {
        if run.series.rows().last().map(|r| r.step) != Some(sim.state.step) {
            let last_stats = run.last_stats;
            observer.record(&sim, &last_stats, &mut run);
        }
        snapshot(&mut run.snapshots, &sim)?;
    }
    flush(&run)?;
    let report = RunReport {
        steps: sim.state.step,
        time: sim.state.time,
        wall_time: wall_time(),
        reason,
        last: run.series.rows().last().copied(),
        out: out.to_path_buf(),
    };
    if reason == StopReason::Paused {
        return Ok(report);
    }
    let envelope = report.last.map(|r| (r.envelope_along, r.envelope_across));
    let terminal = run.monitor.map(|m| m.terminal(case));
    let travel = sim.frame().map(|frame| frame.travel.norm());
    write_summary(out, &summarise(case, &report, terminal, envelope, travel))?;
    match std::fs::remove_file(&checkpoint_path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io_error(&checkpoint_path)(e)),
        _ => Ok(report),
    }
}

/// Writes `summary.json` into the run folder `out`.
pub fn write_summary(out: &Path, summary: &crate::observe::Summary) -> Result<(), RunError> {
    let path = out.join("summary.json");
    let text = serde_json::to_string_pretty(summary).expect("a summary always serialises");
    write_atomic(&path, format!("{text}\n").as_bytes()).map_err(io_error(&path))
}

/// Computes the rows of the time series from the simulation.
struct Observer {
    yield_fields: YieldDiagnostics,
    gravity: nalgebra::Vector3<f64>,
    started: Instant,
    /// Wall time of the run before this invocation [s].
    wall_before: f64,
}

impl Observer {
    /// Appends a row to the time series of `run` and one per sphere to its particle series.
    fn record(&mut self, sim: &Simulation, stats: &StepStats, run: &mut Progress) {
        let state = &sim.state;
        let wall_time = self.wall_before + self.started.elapsed().as_secs_f64();
        let mut row = row(sim, stats, wall_time, &mut self.yield_fields);
        if let Some(first) = sim.particles.first() {
            if sim.solver.properties.rheology.yield_stress() > 0.0 {
                let extent =
                    yielded_envelope(sim.grid(), &self.yield_fields.yielded, first, self.gravity);
                (row.envelope_along, row.envelope_across) = extent.unwrap_or((0.0, 0.0));
            }
        }
        run.series.push(row);
        for (i, (p, load)) in sim.particles.iter().zip(&sim.loads).enumerate() {
            run.particle_series
                .push(ParticleRow::of(state.step, state.time, i, p, load));
        }
    }
}

fn row(
    sim: &Simulation,
    stats: &StepStats,
    wall_time: f64,
    yield_fields: &mut YieldDiagnostics,
) -> SeriesRow {
    let (solver, state) = (&sim.solver, &sim.state);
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
        envelope_along: f64::NAN,
        envelope_across: f64::NAN,
        wall_time,
    }
}
