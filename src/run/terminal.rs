//! The terminal state of a run of a kind (`observe::terminal` gives the criterion):
//!
//! - `settling-column`: the settling velocity is the sphere's velocity along its buoyant weight
//!   ($\hat{\mathbf g}$ for a heavy sphere, $-\hat{\mathbf g}$ for a light one)
//!   relative to the mean velocity of the fluid outside it,
//!   $U = U_p - \bar u_f$, $\bar u_f = (L^3\,\bar u - V_p U_p)/(L^3 - V_p)$ with $\bar u$ the
//!   mean over the grid (on a grid that follows the sphere, `[frame]`, relative to the far
//!   field's free stream, $U = U_p - u_\infty$); the run stops when $U$ is steady over `window`
//!   relaxation times (and at least `observe::MIN_WINDOW_SAMPLES` steps), or arrested as a
//!   suspension is (below).
//! - `settling-box`: the sphere lands on the bottom, so it has no steady state; the run goes to
//!   its end time and reports the peak settling velocity.
//! - `towed`: the drag $F = \mathbf F_h\cdot\hat{\mathbf U} - \rho_f V_p a$ (the hydrodynamic
//!   force less the buoyancy of the mean pressure gradient $\rho_f a$ that drives the flow); the
//!   run stops when $F$ is steady over `window` times $d/U$ (and at least
//!   `observe::MIN_WINDOW_SAMPLES` steps). The stream is the `[flow]` mean velocity through a
//!   periodic box, or the free stream of an unbounded domain (no pressure gradient drives it).
//! - `suspension`: the hindered settling velocity, the spheres' volume-weighted mean velocity
//!   in the zero-volume-flux frame (Richardson & Zaki's $U$), $U = \sum_p V_p U_p/\sum_p V_p -
//!   \bar u = (1 - \phi)(\langle U_p\rangle - \bar u_f)$ along $\hat{\mathbf g}$, with $\bar u$ the
//!   mean over the grid, the mixture's volume flux. It fluctuates, so it is not waited on to be steady: once the
//!   suspension has settled `transient` diameters $d$ (the largest spheres') relative to the
//!   fluid, $\int|U|\,dt \ge$ `transient` $d$, its samples are collected over `window` more
//!   diameters settled, and the run stops with their mean and batch-means standard error
//!   (`observe::batch_means`). A suspension slower than the arrest threshold throughout 20
//!   relaxation times (of $d$, at the current speed), and no more than 10 % faster over their
//!   second half than over their first, is `arrested`: its creeping spheres jostle, so it need
//!   not be steady, but it must not be speeding up.

use crate::cases::Kind;
use crate::config::{Case, DEFAULT_SETTLING_WINDOW};
use crate::fluid::mean_velocity;
use crate::observe::{
    batch_means, relaxation_time, BatchEstimate, SteadyWindow, MIN_WINDOW_SAMPLES,
};
use crate::rheology::ViscosityLaw;
use crate::simulation::Simulation;
use nalgebra::Vector3;

/// How much faster a suspension may creep over the second half of its arrest window than over
/// the first and still be arrested: its spheres jostle by a few per cent (1.3 % in kinetic
/// energy at Y = 0.1, φ = 0.1), where one starting from rest is several times faster.
const ARREST_SPEED_UP: f64 = 0.1;

/// The state a run of a kind ended in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TerminalStatus {
    /// The result was steady.
    Steady,
    /// Steady, and slower than the creep through the regularised solid.
    Arrested,
    /// The end time came first: the last value is reported, but it is not terminal.
    Unsteady,
    /// A settling box ran to its end time (its result is the peak velocity).
    Peak,
}

/// What the monitor measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terminal {
    pub status: TerminalStatus,
    /// The settling velocity (or, towed, the stream speed) [m/s]: the window mean once steady,
    /// else the last value; the peak for a settling box.
    pub velocity: f64,
    /// The drag [N] (towed: measured; settling: the buoyant weight that balances it).
    pub drag: f64,
    /// A suspension's batch-means standard error of `velocity` [m/s].
    pub stderr: Option<f64>,
}

/// Watches the result of a run of a kind, step by step.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Monitor {
    kind: Kind,
    window: SteadyWindow,
    /// $\hat{\mathbf g}$, or the stream direction for a towed sphere.
    direction: Vector3<f64>,
    last: f64,
    peak: f64,
    steady: Option<f64>,
    /// The sphere whose velocity (one sphere) or diameter (a suspension: the largest) counts.
    reference: usize,
    /// A suspension's statistics.
    hindered: Hindered,
    /// The time of the last sample [s].
    last_time: f64,
}

/// A suspension's window of statistics.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct Hindered {
    /// $\int |U|\,dt$ so far [m].
    settled: f64,
    /// `(Δt, U)` after the transient.
    samples: Vec<(f64, f64)>,
    /// The window's estimate, once it is complete.
    estimate: Option<BatchEstimate>,
}

impl Monitor {
    pub fn new(case: &Case, kind: Kind) -> Self {
        // The direction of the motion: the flow past a towed sphere, else that of the buoyant
        // weight (down for a heavy sphere, up for a light one).
        let direction = match (case.stream_velocity(), kind) {
            (Some(stream), Kind::Towed) => Vector3::from(stream).normalize(),
            _ => {
                let heavy = case.particles[0].density > case.fluid.density;
                let down = Vector3::from(case.gravity).normalize();
                if heavy {
                    down
                } else {
                    -down
                }
            }
        };
        let reference = (0..case.particles.len())
            .rev()
            .max_by(|&a, &b| {
                let diameter = |k: usize| case.particles[k].diameter;
                diameter(a).total_cmp(&diameter(b))
            })
            .unwrap_or(0);
        Monitor {
            kind,
            window: SteadyWindow::default(),
            direction,
            last: f64::NAN,
            peak: 0.0,
            steady: None,
            reference,
            hindered: Hindered::default(),
            last_time: 0.0,
        }
    }

    /// The settling velocity of the spheres along the motion [m/s]: one sphere's relative to
    /// the mean velocity of the fluid outside it (on a grid that follows it, relative to the
    /// far field's free stream), a suspension's (volume-weighted) in the zero-volume-flux
    /// frame, the grid's mean velocity.
    fn settling_velocity(&self, case: &Case, sim: &Simulation) -> f64 {
        if let (Some(frame), Some(stream)) = (sim.frame(), case.grid.free_stream()) {
            let p = &sim.particles[frame.sphere];
            return p.velocity.dot(&self.direction) - Vector3::from(stream).dot(&self.direction);
        }
        let solid: f64 = sim.particles.iter().map(|p| p.volume()).sum();
        let motion: f64 = sim
            .particles
            .iter()
            .map(|p| p.volume() * p.velocity.dot(&self.direction))
            .sum();
        let mean = Vector3::from(mean_velocity(sim.grid(), &sim.state.velocity));
        let flux = mean.dot(&self.direction);
        match sim.particles.as_slice() {
            [one] => {
                let volume: f64 = case.size.iter().product();
                let fluid = (volume * flux - motion) / (volume - solid);
                one.velocity.dot(&self.direction) - fluid
            }
            _ => motion / solid - flux,
        }
    }

    /// Whether a steady settling velocity `u` of `case` is only the creep of its reference
    /// sphere through a regularised solid (see `observe::terminal`).
    fn creeps(&self, case: &Case, u: f64) -> bool {
        let rheology = &case.fluid.rheology;
        rheology.yield_stress() > 0.0
            && u.abs() < case.terminal.arrest_ratio * creep(case, self.reference)
    }

    /// Samples the state after a step; true once the run has reached its terminal state.
    pub fn observe(&mut self, case: &Case, sim: &Simulation) -> bool {
        let p = &sim.particles[self.reference];
        let time = sim.state.time;
        let dt = time - self.last_time;
        self.last_time = time;
        let (value, window) = match self.kind {
            Kind::Towed => {
                let stream = case.stream_velocity().expect("a towed case has a stream");
                let speed = Vector3::from(stream).norm();
                let pressure_gradient = case.fluid.density * p.volume() * sim.driving_acceleration;
                let drag = sim.loads[0].force.dot(&self.direction) - pressure_gradient;
                // A step the stability limit sets may be long against d/U (creeping flow), so
                // the window also spans the fewest samples that judge it.
                let window = case.terminal.window * p.diameter / speed;
                (drag, window.max(MIN_WINDOW_SAMPLES as f64 * dt))
            }
            Kind::SettlingBox | Kind::SettlingColumn | Kind::Suspension => {
                let u = match self.kind {
                    Kind::SettlingBox => p.velocity.dot(&self.direction),
                    _ => self.settling_velocity(case, sim),
                };
                let rheology = &case.fluid.rheology;
                let mu = rheology.apparent_viscosity(u.abs() / p.diameter);
                let tau = relaxation_time(p.diameter, p.density, case.fluid.density, mu);
                let arrest_window = match self.kind {
                    Kind::Suspension => DEFAULT_SETTLING_WINDOW,
                    _ => case.terminal.window,
                };
                // The step is not bound by τ_p (a creeping sphere's is tiny at the plateau
                // viscosity), so the window also spans the fewest samples that judge it.
                (u, (arrest_window * tau).max(MIN_WINDOW_SAMPLES as f64 * dt))
            }
        };
        self.last = value;
        self.peak = self.peak.max(value);
        if self.kind == Kind::SettlingBox {
            return false;
        }
        let steady = self
            .window
            .push(time, value, window, case.terminal.tolerance);
        // A crowd of creeping spheres jostles, and one sphere creeping through the regularised
        // solid slows down over many steps, so neither need be steady to be arrested: slower
        // than the threshold throughout the window and not speeding up (a start from rest, or
        // a sphere yielding its way out, speeds up); one sphere also moving along its weight
        // throughout (its start in a nearly rigid fluid rings for some steps).
        let held = self.kind != Kind::Towed
            && self.window.magnitudes().is_some_and(|m| {
                self.creeps(case, m.largest)
                    && m.second_half <= (1.0 + ARREST_SPEED_UP) * m.first_half
                    && (self.kind == Kind::Suspension || m.lowest > 0.0)
            });
        if held {
            self.steady = Some(self.window.mean());
            return true;
        }
        if self.kind == Kind::Suspension {
            return self.collect(case, p.diameter, dt, value);
        }
        if steady {
            self.steady = Some(self.window.mean());
        }
        self.steady.is_some()
    }

    /// Adds a suspension's sample `u` lasting `dt`; true once its window is complete.
    fn collect(&mut self, case: &Case, diameter: f64, dt: f64, u: f64) -> bool {
        let h = &mut self.hindered;
        if h.settled >= case.terminal.transient * diameter {
            h.samples.push((dt, u));
        }
        h.settled += u.abs() * dt;
        if h.settled >= (case.terminal.transient + case.terminal.window) * diameter {
            h.estimate = batch_means(&h.samples, case.terminal.batches);
        }
        h.estimate.is_some()
    }

    /// The terminal state, at the end of the run.
    pub fn terminal(&self, case: &Case) -> Terminal {
        let p = &case.particles[self.reference];
        let g = Vector3::from(case.gravity).norm();
        let buoyant_weight =
            |fluid_density: f64| (p.density - fluid_density).abs() * g * p.volume();
        match self.kind {
            Kind::Towed => {
                let stream = case.stream_velocity().expect("a towed case has a stream");
                Terminal {
                    status: if self.steady.is_some() {
                        TerminalStatus::Steady
                    } else {
                        TerminalStatus::Unsteady
                    },
                    velocity: Vector3::from(stream).norm(),
                    drag: self.steady.unwrap_or(self.last),
                    stderr: None,
                }
            }
            Kind::SettlingBox => Terminal {
                status: TerminalStatus::Peak,
                velocity: self.peak,
                drag: buoyant_weight(case.fluid.density),
                stderr: None,
            },
            Kind::SettlingColumn | Kind::Suspension => {
                // The spheres' weight is balanced by buoyancy in the mixture.
                let volume: f64 = case.size.iter().product();
                let excess_mass: f64 = case
                    .particles
                    .iter()
                    .map(|q| q.volume() * (q.density - case.fluid.density))
                    .sum();
                let mixture = case.fluid.density + excess_mass / volume;
                let arrested = self.steady.filter(|&u| self.creeps(case, u));
                let (status, velocity, stderr) = match (self.kind, arrested, self.steady) {
                    (_, Some(u), _) => (TerminalStatus::Arrested, u, None),
                    (Kind::SettlingColumn, None, Some(u)) => (TerminalStatus::Steady, u, None),
                    (Kind::SettlingColumn, None, None) => {
                        (TerminalStatus::Unsteady, self.last, None)
                    }
                    _ => match self.hindered.estimate {
                        Some(e) => (TerminalStatus::Steady, e.mean, Some(e.stderr)),
                        None => {
                            // The end time came first: what was collected, if it can be batched.
                            let partial =
                                batch_means(&self.hindered.samples, case.terminal.batches);
                            (
                                TerminalStatus::Unsteady,
                                partial.map_or(self.last, |e| e.mean),
                                partial.map(|e| e.stderr),
                            )
                        }
                    },
                };
                Terminal {
                    status,
                    velocity,
                    drag: buoyant_weight(mixture),
                    stderr,
                }
            }
        }
    }
}

/// $U_0 = \Delta\rho\,g d^2/(18\,\mu(0))$ of sphere `reference` of `case` [m/s]: its Stokes
/// velocity at the regularisation's plateau viscosity.
fn creep(case: &Case, reference: usize) -> f64 {
    let p = &case.particles[reference];
    let g = Vector3::from(case.gravity).norm();
    let plateau = case.fluid.rheology.apparent_viscosity(0.0);
    (p.density - case.fluid.density).abs() * g * p.diameter.powi(2) / (18.0 * plateau)
}
