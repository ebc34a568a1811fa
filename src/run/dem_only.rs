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

use super::{
    begin, io_error, summary::run_facts, write_summary, RunError, RunReport, Snapshots, StopReason,
    MAX_OVERLAP, PROGRESS_SECONDS,
};
use crate::config::{DemCase, StopControl};
use crate::dem::{ContactLoad, Dem, Overlap};
use crate::io::{DemRow, ParticleRow, TimeSeries};
use crate::observe::{Inputs, Outputs, Summary, SummaryGroups, VERSION};
use crate::particles::{HydrodynamicLoad, Particle};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Runs `case` with its outputs in `out`. `progress` receives a line now and then.
pub fn run_dem_case(
    case: &DemCase,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    begin(out, &case.to_toml())?;
    let mut particles = case.particles.clone();
    let mut dem = case.contacts.dem(&case.grid);
    let g = Vector3::from(case.gravity);
    let mut recorder = Recorder::new(out, g, started);
    let (mut step, mut time) = (0u64, 0.0f64);
    recorder.snapshot(&mut dem, &particles, step, time)?;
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
            recorder.record(&mut dem, &particles, Clock { step, time, dt }, overlap);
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
            recorder.flush()?;
            recorder.snapshot(&mut dem, &particles, step, time)?;
            return Err(failure);
        }
        if series_due && recorder.series.rows().len() % 200 == 0 {
            recorder.flush()?;
        }
        let snapshot_due = time >= next_snapshot * (1.0 - 1e-12);
        if snapshot_due {
            recorder.snapshot(&mut dem, &particles, step, time)?;
            recorder.flush()?;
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
    recorder.snapshot(&mut dem, &particles, step, time)?;
    if recorder.series.rows().last().map(|r| r.step) != Some(step) {
        let dt = recorder.series.rows().last().map_or(0.0, |r| r.dt);
        let overlap = dem.deepest_overlap(&particles);
        recorder.record(&mut dem, &particles, Clock { step, time, dt }, overlap);
    }
    recorder.flush()?;
    let report = RunReport {
        steps: step,
        time,
        wall_time: started.elapsed().as_secs_f64(),
        reason,
        last: None,
        out: out.to_path_buf(),
    };
    let summary = Summary {
        settle_version: VERSION,
        kind: None,
        status: "completed",
        inputs: Inputs {
            gravity: Some(g.norm()),
            diameter: particles.first().map(|p| p.diameter),
            particle_density: particles.first().map(|p| p.density),
            ..Inputs::default()
        },
        groups: SummaryGroups::default(),
        outputs: Outputs::default(),
        run: run_facts(&report),
    };
    write_summary(out, &summary)?;
    Ok(report)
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

/// The outputs of a DEM-only run: the two series and the sphere snapshots.
struct Recorder {
    series: TimeSeries<DemRow>,
    particles: TimeSeries<ParticleRow>,
    snapshots: Snapshots,
    paths: [PathBuf; 3],
    g: Vector3<f64>,
    started: Instant,
}

impl Recorder {
    fn new(out: &Path, g: Vector3<f64>, started: Instant) -> Self {
        let paths = [
            out.join("timeseries.csv"),
            out.join("particles.csv"),
            out.join("fields"),
        ];
        Recorder {
            series: TimeSeries::new(paths[0].clone()),
            particles: TimeSeries::new(paths[1].clone()),
            snapshots: Snapshots::new(out),
            paths,
            g,
            started,
        }
    }

    fn flush(&self) -> Result<(), RunError> {
        self.series.flush().map_err(io_error(&self.paths[0]))?;
        self.particles.flush().map_err(io_error(&self.paths[1]))
    }

    /// Writes the spheres with their contact loads.
    fn snapshot(
        &mut self,
        dem: &mut Dem,
        particles: &[Particle],
        step: u64,
        time: f64,
    ) -> Result<(), RunError> {
        let loads = as_loads(dem.contact_loads(particles));
        self.snapshots
            .write_spheres(step, time, particles, &loads)
            .map_err(io_error(&self.paths[2]))
    }

    /// Appends the energies and contact statistics (with the deepest `overlap`), and a row per
    /// sphere with its contact load.
    fn record(
        &mut self,
        dem: &mut Dem,
        particles: &[Particle],
        at: Clock,
        overlap: Option<Overlap>,
    ) {
        let energy = dem.energy(particles, self.g);
        self.series.push(DemRow {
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
            wall_time: self.started.elapsed().as_secs_f64(),
        });
        let loads = as_loads(dem.contact_loads(particles));
        for (i, (p, load)) in particles.iter().zip(&loads).enumerate() {
            self.particles
                .push(ParticleRow::of(at.step, at.time, i, p, load));
        }
    }
}
