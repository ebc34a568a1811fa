//! Running a DEM-only case, in algorithm order:
//!
//! ```text
//! write case.toml (resolved) → contact loads and snapshot at t = 0
//! loop: Δt (fixed, or the contact step) → velocity-Verlet step → overlap guard → series rows
//!       → snapshot → stop (steps, end time, or at rest)?
//! final snapshot, timeseries.csv (energies, contacts), particles.csv (contact loads)
//! ```
//!
//! The loads in `particles.csv` and the `.vtp` snapshots are the contact force and torque. A
//! non-finite sphere state or an overlap deeper than [`MAX_OVERLAP`] of a radius ends the run
//! with the state written.

use super::{io_error, RunError, RunReport, Snapshots, StopReason, MAX_OVERLAP, PROGRESS_SECONDS};
use crate::config::{contact_domain, DemCase, StopControl};
use crate::dem::{ContactLoad, Dem, Overlap};
use crate::io::{write_atomic, DemRow, ParticleRow, TimeSeries};
use crate::particles::{HydrodynamicLoad, Particle};
use nalgebra::Vector3;
use std::path::Path;
use std::time::Instant;

/// Runs `case` with its outputs in `out`. `progress` receives a line now and then.
pub fn run_dem_case(
    case: &DemCase,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(io_error(out))?;
    let case_path = out.join("case.toml");
    write_atomic(&case_path, case.to_toml().as_bytes()).map_err(io_error(&case_path))?;

    let mut particles = case.particles.clone();
    let c = &case.contacts;
    let mut dem = Dem::new(
        c.settings,
        c.materials.iter().map(|(_, m)| *m).collect(),
        c.walls(&case.grid),
        contact_domain(&case.grid),
        particles.len(),
    );
    let g = Vector3::from(case.gravity);
    let mut snapshots = Snapshots::new(out);
    let fields_dir = out.join("fields");
    let series_path = out.join("timeseries.csv");
    let mut series: TimeSeries<DemRow> = TimeSeries::new(series_path.clone());
    let particle_path = out.join("particles.csv");
    let mut particle_series: TimeSeries<ParticleRow> = TimeSeries::new(particle_path.clone());
    let flush = |series: &TimeSeries<DemRow>, particle_series: &TimeSeries<ParticleRow>| {
        series.flush().map_err(io_error(&series_path))?;
        particle_series.flush().map_err(io_error(&particle_path))
    };
    let (mut step, mut time) = (0u64, 0.0f64);
    let loads = as_loads(dem.contact_loads(&particles));
    snapshots
        .write_spheres(step, time, &particles, &loads)
        .map_err(io_error(&fields_dir))?;
    let interval = case.output.fields_interval;
    let mut next_snapshot = if interval > 0.0 {
        interval
    } else {
        f64::INFINITY
    };
    let mut last_progress = Instant::now();
    let reason = loop {
        match case.stop {
            StopControl::Steps(n) if step >= n => break StopReason::Steps,
            StopControl::EndTime(t_end) if time >= t_end * (1.0 - 1e-12) => {
                break StopReason::EndTime
            }
            _ => {}
        }
        let mut dt = case.dt.unwrap_or_else(|| dem.time_step(&particles));
        if let StopControl::EndTime(t_end) = case.stop {
            dt = dt.min(t_end - time);
        }
        for p in &mut particles {
            p.release_if_due(time);
        }
        let before: Vec<Vector3<f64>> = particles.iter().map(|p| p.velocity).collect();
        dem.step(&mut particles, &[], g, dt, None);
        step += 1;
        time += dt;
        let change = particles
            .iter()
            .zip(&before)
            .map(|(p, u)| (p.velocity - u).norm())
            .fold(0.0, f64::max);
        let steady = case.steady_tolerance.is_some_and(|tol| change / dt <= tol);
        let series_due = step % case.output.series_every == 0 || steady;
        let broken = particles.iter().position(|p| !finite(p));
        let overlap = if series_due || broken.is_some() {
            dem.deepest_overlap(&particles)
        } else {
            None
        };
        if series_due || broken.is_some() {
            let at = Clock { step, time, dt };
            record(
                &mut dem,
                &particles,
                g,
                at,
                overlap,
                started,
                &mut series,
                &mut particle_series,
            );
        }
        let failure = match (broken, overlap) {
            (Some(particle), _) => Some(RunError::DemDiverged {
                step,
                time,
                particle,
            }),
            (None, Some(o)) if o.fraction > MAX_OVERLAP => Some(RunError::Overlap {
                step,
                time,
                overlap: o,
            }),
            _ => None,
        };
        if let Some(failure) = failure {
            flush(&series, &particle_series)?;
            let loads = as_loads(dem.contact_loads(&particles));
            snapshots
                .write_spheres(step, time, &particles, &loads)
                .map_err(io_error(&fields_dir))?;
            return Err(failure);
        }
        if series_due && series.rows().len() % 200 == 0 {
            flush(&series, &particle_series)?;
        }
        let snapshot_due = time >= next_snapshot * (1.0 - 1e-12);
        if snapshot_due {
            let loads = as_loads(dem.contact_loads(&particles));
            snapshots
                .write_spheres(step, time, &particles, &loads)
                .map_err(io_error(&fields_dir))?;
            flush(&series, &particle_series)?;
            while next_snapshot <= time * (1.0 + 1e-12) {
                next_snapshot += interval;
            }
        }
        if snapshot_due || last_progress.elapsed().as_secs_f64() >= PROGRESS_SECONDS {
            last_progress = Instant::now();
            progress(&format!(
                "step {step:>9}  t = {time:.6e} s  dt = {dt:.3e} s  KE = {:.6e} J  contacts {}",
                dem.energy(&particles, g).kinetic,
                dem.contact_count()
            ));
        }
        if steady {
            break StopReason::Steady;
        }
    };
    let loads = as_loads(dem.contact_loads(&particles));
    snapshots
        .write_spheres(step, time, &particles, &loads)
        .map_err(io_error(&fields_dir))?;
    if series.rows().last().map(|r| r.step) != Some(step) {
        let dt = series.rows().last().map_or(0.0, |r| r.dt);
        let overlap = dem.deepest_overlap(&particles);
        let at = Clock { step, time, dt };
        record(
            &mut dem,
            &particles,
            g,
            at,
            overlap,
            started,
            &mut series,
            &mut particle_series,
        );
    }
    flush(&series, &particle_series)?;
    Ok(RunReport {
        steps: step,
        time,
        wall_time: started.elapsed().as_secs_f64(),
        reason,
        last: None,
        out: out.to_path_buf(),
    })
}

fn finite(p: &Particle) -> bool {
    p.position
        .iter()
        .chain(&p.velocity)
        .chain(&p.angular_velocity)
        .all(|v| v.is_finite())
}

fn as_loads(contact: &[ContactLoad]) -> Vec<HydrodynamicLoad> {
    contact
        .iter()
        .map(|c| HydrodynamicLoad {
            force: c.force,
            torque: c.torque,
        })
        .collect()
}

/// Where a row is taken.
#[derive(Clone, Copy)]
struct Clock {
    step: u64,
    time: f64,
    dt: f64,
}

/// Appends the energies and contact statistics (with the deepest `overlap`), and a row per
/// sphere with its contact load.
#[allow(clippy::too_many_arguments)]
fn record(
    dem: &mut Dem,
    particles: &[Particle],
    g: Vector3<f64>,
    at: Clock,
    overlap: Option<Overlap>,
    started: Instant,
    series: &mut TimeSeries<DemRow>,
    particle_series: &mut TimeSeries<ParticleRow>,
) {
    let energy = dem.energy(particles, g);
    series.push(DemRow {
        step: at.step,
        time: at.time,
        dt: at.dt,
        kinetic_energy: energy.kinetic,
        elastic_energy: energy.elastic,
        gravitational_energy: energy.gravitational,
        contacts: dem.contact_count(),
        max_overlap: overlap.map_or(0.0, |o| o.fraction),
        max_speed: particles
            .iter()
            .map(|p| p.velocity.norm())
            .fold(0.0, f64::max),
        neighbour_builds: dem.neighbour_builds(),
        wall_time: started.elapsed().as_secs_f64(),
    });
    let loads = as_loads(dem.contact_loads(particles));
    for (i, (p, load)) in particles.iter().zip(&loads).enumerate() {
        particle_series.push(ParticleRow::of(at.step, at.time, i, p, load));
    }
}
