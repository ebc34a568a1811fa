//! The terminal state of a run of a kind (`observe::terminal` gives the criterion):
//!
//! - `settling-column`: the settling velocity is the sphere's velocity along its buoyant weight
//!   ($\hat{\mathbf g}$ for a heavy sphere, $-\hat{\mathbf g}$ for a light one)
//!   relative to the mean velocity of the fluid outside it,
//!   $U = U_p - \bar u_f$, $\bar u_f = (L^3\,\bar u - V_p U_p)/(L^3 - V_p)$ with $\bar u$ the
//!   mean over the grid; the run stops when $U$ is steady over `window` relaxation times.
//! - `settling-box`: the sphere lands on the bottom, so it has no steady state; the run goes to
//!   its end time and reports the peak settling velocity.
//! - `towed`: the drag $F = \mathbf F_h\cdot\hat{\mathbf U} - \rho_f V_p a$ (the hydrodynamic
//!   force less the buoyancy of the mean pressure gradient $\rho_f a$ that drives the flow); the
//!   run stops when $F$ is steady over `window` times $d/U$.

use crate::cases::Kind;
use crate::config::Case;
use crate::fluid::mean_velocity;
use crate::observe::{relaxation_time, SteadyWindow};
use crate::rheology::ViscosityLaw;
use crate::simulation::Simulation;
use nalgebra::Vector3;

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
}

impl Monitor {
    pub fn new(case: &Case, kind: Kind) -> Self {
        // The direction of the motion: the flow past a towed sphere, else that of the buoyant
        // weight (down for a heavy sphere, up for a light one).
        let direction = match (&case.flow, kind) {
            (Some(flow), Kind::Towed) => Vector3::from(flow.velocity).normalize(),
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
        Monitor {
            kind,
            window: SteadyWindow::default(),
            direction,
            last: f64::NAN,
            peak: 0.0,
            steady: None,
        }
    }

    /// Samples the state after a step; true once the run has reached its terminal state.
    pub fn observe(&mut self, case: &Case, sim: &Simulation) -> bool {
        let p = &sim.particles[0];
        let (value, window) = match self.kind {
            Kind::Towed => {
                let flow = case.flow.expect("a towed case has a mean flow");
                let speed = Vector3::from(flow.velocity).norm();
                let pressure_gradient = case.fluid.density * p.volume() * sim.driving_acceleration;
                let drag = sim.loads[0].force.dot(&self.direction) - pressure_gradient;
                (drag, case.terminal.window * p.diameter / speed)
            }
            Kind::SettlingBox | Kind::SettlingColumn => {
                let mut u = p.velocity.dot(&self.direction);
                if self.kind == Kind::SettlingColumn {
                    let volume: f64 = case.size.iter().product();
                    let mean = Vector3::from(mean_velocity(sim.grid(), &sim.state.velocity));
                    let grid_mean = mean.dot(&self.direction);
                    u -= (volume * grid_mean - p.volume() * u) / (volume - p.volume());
                }
                let rheology = &case.fluid.rheology;
                let mu = rheology.apparent_viscosity(u.abs() / p.diameter);
                let tau = relaxation_time(p.diameter, p.density, case.fluid.density, mu);
                (u, case.terminal.window * tau)
            }
        };
        self.last = value;
        self.peak = self.peak.max(value);
        if self.kind == Kind::SettlingBox {
            return false;
        }
        let time = sim.state.time;
        if self
            .window
            .push(time, value, window, case.terminal.tolerance)
        {
            self.steady = Some(self.window.mean());
        }
        self.steady.is_some()
    }

    /// The terminal state, at the end of the run.
    pub fn terminal(&self, case: &Case) -> Terminal {
        let p = &case.particles[0];
        let g = Vector3::from(case.gravity).norm();
        let buoyant_weight =
            |fluid_density: f64| (p.density - fluid_density).abs() * g * p.volume();
        match self.kind {
            Kind::Towed => {
                let flow = case.flow.expect("a towed case has a mean flow");
                Terminal {
                    status: if self.steady.is_some() {
                        TerminalStatus::Steady
                    } else {
                        TerminalStatus::Unsteady
                    },
                    velocity: Vector3::from(flow.velocity).norm(),
                    drag: self.steady.unwrap_or(self.last),
                }
            }
            Kind::SettlingBox => Terminal {
                status: TerminalStatus::Peak,
                velocity: self.peak,
                drag: buoyant_weight(case.fluid.density),
            },
            Kind::SettlingColumn => {
                // In the column the sphere's weight is balanced by buoyancy in the mixture.
                let volume: f64 = case.size.iter().product();
                let mixture =
                    case.fluid.density + p.volume() / volume * (p.density - case.fluid.density);
                let velocity = self.steady.unwrap_or(self.last);
                let rheology = &case.fluid.rheology;
                let plateau = rheology.apparent_viscosity(0.0);
                let creep = (p.density - case.fluid.density).abs() * g * p.diameter.powi(2)
                    / (18.0 * plateau);
                let status = match self.steady {
                    None => TerminalStatus::Unsteady,
                    Some(u)
                        if rheology.yield_stress() > 0.0
                            && u.abs() < case.terminal.arrest_ratio * creep =>
                    {
                        TerminalStatus::Arrested
                    }
                    Some(_) => TerminalStatus::Steady,
                };
                Terminal {
                    status,
                    velocity,
                    drag: buoyant_weight(mixture),
                }
            }
        }
    }
}
