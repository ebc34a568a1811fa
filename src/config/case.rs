//! The validated case: SI units, every default filled in, ready to build a simulation.

use super::contacts::ContactSetup;
use super::raw::*;
use super::validate::{STEP_LIMIT_CFL, STEP_LIMIT_STABILITY};
use crate::cases::Kind;
use crate::fluid::{FluidProperties, MeanFlow, SolverSettings, StepLimit, UniformStream};
use crate::grid::{Boundary, Grid};
use crate::ibm::IbmSettings;
use crate::particles::{Motion, Particle};

/// A validated simulation case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The scenario, if the case names one (`kind`): it decides the terminal state and the
    /// summary's outputs.
    pub kind: Option<Kind>,
    /// When a run of a kind has reached its terminal state.
    pub terminal: TerminalControl,
    /// Domain extent [m] as given; `grid.spacing` is derived from it.
    pub size: [f64; 3],
    /// The stretched grid's core as given (`[domain.core]`), absent on a uniform grid.
    pub core: Option<super::raw::RawCore>,
    pub grid: Grid,
    /// Fluid density [kg/m³], rheology and total body acceleration [m/s²].
    pub fluid: FluidProperties,
    /// Gravitational acceleration [m/s²] (part of `fluid.acceleration`).
    pub gravity: [f64; 3],
    /// Any other body force per unit mass on the fluid, e.g. a driving pressure gradient
    /// $-\nabla p/\rho$ [m/s²] (part of `fluid.acceleration`).
    pub body_force: [f64; 3],
    pub time: TimeControl,
    pub solver: SolverSettings,
    pub output: OutputControl,
    pub health: HealthControl,
    /// The resolved spheres (explicit or placed by a `[packing]`), in their initial state.
    pub particles: Vec<Particle>,
    pub ibm: IbmSettings,
    /// A uniform stream kept by a fringe region (a body held in a free stream).
    pub stream: Option<UniformStream>,
    /// A mean flow through a triply periodic box, held by the mean pressure gradient.
    pub flow: Option<MeanFlow>,
    /// The contact model (spheres do not touch without one).
    pub contacts: Option<ContactSetup>,
    /// The index of the sphere the grid follows (`[frame]`, `particles::frame`), if it does.
    pub frame: Option<usize>,
}

/// The `[terminal]` table: a run of a kind stops once its result is steady (see
/// `observe::terminal`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalControl {
    /// Largest relative change of the result over the window [-].
    pub tolerance: f64,
    /// The window, in the kind's time scale (particle relaxation times for settling, $d/U$
    /// for a towed sphere) [-].
    pub window: f64,
    /// A steady settling sphere slower than this many times the Stokes velocity at the
    /// regularisation's plateau viscosity is reported arrested [-].
    pub arrest_ratio: f64,
    /// A suspension: the diameters settled relative to the fluid before its statistics start
    /// [-] (its `window` is the diameters settled over which they are taken).
    pub transient: f64,
    /// A suspension: the batches of its batch-means standard error.
    pub batches: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopControl {
    /// Run until this simulated time [s].
    EndTime(f64),
    /// Run this many steps.
    Steps(u64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepControl {
    /// A fixed step [s].
    Fixed(f64),
    /// From the advective CFL number, optionally capped [s].
    Cfl { cfl: f64, dt_max: Option<f64> },
    /// The largest step the scheme's linear stability allows (`fluid::time_step`): the CFL step
    /// or, where the viscosity allows a longer one, that; optionally capped [s].
    Stability { cfl: f64, dt_max: Option<f64> },
}

impl StepControl {
    /// The CFL number and cap of a step that the flow bounds.
    pub fn cfl(&self) -> Option<(f64, Option<f64>)> {
        match *self {
            StepControl::Fixed(_) => None,
            StepControl::Cfl { cfl, dt_max } | StepControl::Stability { cfl, dt_max } => {
                Some((cfl, dt_max))
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeControl {
    pub stop: StopControl,
    pub step: StepControl,
    /// Stop early once $\max|u^{n+1} - u^n|/\Delta t$ falls below this [m/s²].
    pub steady_tolerance: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputControl {
    /// A time-series row every this many steps.
    pub series_every: u64,
    /// Simulated time between field snapshots [s]; 0 writes only the initial and final states.
    pub fields_interval: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthControl {
    /// Check the state every this many steps.
    pub every: u64,
    /// Largest admissible CFL number $\Delta t \sum_d \max|u_d|/h_d$.
    pub max_cfl: f64,
    /// Largest admissible $\max|\nabla\cdot u|\,\Delta t$.
    pub max_divergence: f64,
}

/// The `[boundary]` table of `grid`'s faces.
pub(super) fn raw_boundaries(grid: &crate::grid::Grid) -> RawBoundaries {
    let face = |a: usize, s: usize| Some(boundary_value(&grid.boundaries[a][s]));
    RawBoundaries {
        x_min: face(0, 0),
        x_max: face(0, 1),
        y_min: face(1, 0),
        y_max: face(1, 1),
        z_min: face(2, 0),
        z_max: face(2, 1),
    }
}

fn boundary_value(boundary: &Boundary) -> toml::Value {
    match boundary {
        Boundary::Wall { velocity } | Boundary::FreeStream { velocity }
            if velocity.iter().any(|&v| v != 0.0)
                || matches!(boundary, Boundary::FreeStream { .. }) =>
        {
            let mut table = toml::Table::new();
            table.insert("type".into(), toml::Value::String(boundary.name().into()));
            table.insert(
                "velocity".into(),
                toml::Value::Array(velocity.iter().map(|&v| toml::Value::Float(v)).collect()),
            );
            toml::Value::Table(table)
        }
        other => toml::Value::String(other.name().into()),
    }
}

impl Case {
    /// The stream past a held sphere [m/s]: the `[flow]` mean velocity through a periodic box, or
    /// the free stream of an unbounded domain.
    pub fn stream_velocity(&self) -> Option<[f64; 3]> {
        self.flow
            .map(|flow| flow.velocity)
            .or_else(|| self.grid.free_stream())
    }

    /// What bounds a step the flow sets (`fluid::time_step`): the CFL number, or the scheme's
    /// stability at the fluid's kinematic viscosity (at the least of its lagged field for a
    /// generalised Newtonian fluid).
    pub fn step_limit(&self) -> StepLimit {
        match (self.time.step, self.fluid.rheology.constant_viscosity()) {
            (StepControl::Stability { .. }, Some(mu)) => StepLimit::Stability {
                kinematic_viscosity: mu / self.fluid.density,
            },
            (StepControl::Stability { .. }, None) => StepLimit::LeastLaggedViscosity,
            _ => StepLimit::Advective,
        }
    }

    /// The raw form with every key present (for writing the resolved case).
    pub(super) fn to_raw(&self) -> RawCase {
        let g = &self.grid;
        let (end_time, steps) = match self.time.stop {
            StopControl::EndTime(t) => (Some(t), None),
            StopControl::Steps(n) => (None, Some(n as i64)),
        };
        let (dt, cfl, dt_max, step_limit) = match self.time.step {
            StepControl::Fixed(dt) => (Some(dt), None, None, None),
            StepControl::Cfl { cfl, dt_max } => (None, Some(cfl), dt_max, Some(STEP_LIMIT_CFL)),
            StepControl::Stability { cfl, dt_max } => {
                (None, Some(cfl), dt_max, Some(STEP_LIMIT_STABILITY))
            }
        };
        RawCase {
            kind: self.kind.map(|k| k.name().to_string()),
            terminal: self.kind.map(|kind| {
                let suspension = kind == Kind::Suspension;
                RawTerminal {
                    tolerance: Some(self.terminal.tolerance),
                    window: Some(self.terminal.window),
                    arrest_ratio: Some(self.terminal.arrest_ratio),
                    transient: suspension.then_some(self.terminal.transient),
                    batches: suspension.then_some(self.terminal.batches as i64),
                }
            }),
            domain: Some(RawDomain {
                size: Some(self.size),
                cells: Some(g.cells.map(|n| n as i64)),
                origin: Some(std::array::from_fn(|a| g.lower(a))),
                core: self.core.clone(),
            }),
            boundary: Some(raw_boundaries(g)),
            fluid: Some(RawFluid {
                density: Some(self.fluid.density),
                viscosity: self.fluid.rheology.constant_viscosity(),
                gravity: Some(self.gravity),
                body_force: Some(self.body_force),
                rheology: super::rheology::raw_rheology(&self.fluid.rheology),
            }),
            time: Some(RawTime {
                end_time,
                steps,
                dt,
                cfl,
                dt_max,
                step_limit: step_limit.map(String::from),
                steady_tolerance: self.time.steady_tolerance,
            }),
            solver: Some(RawSolver {
                divergence_tolerance: Some(self.solver.divergence_tolerance),
                viscous_tolerance: Some(self.solver.viscous_tolerance),
                viscous_reduction: self.solver.viscous_reduction,
                max_cycles: Some(self.solver.max_cycles as i64),
                max_iterations: Some(self.solver.max_iterations as i64),
            }),
            output: Some(RawOutput {
                series_every: Some(self.output.series_every as i64),
                fields_interval: Some(self.output.fields_interval),
            }),
            health: Some(RawHealth {
                every: Some(self.health.every as i64),
                max_cfl: Some(self.health.max_cfl),
                max_divergence: Some(self.health.max_divergence),
            }),
            ibm: Some(RawIbm {
                forcing_iterations: None,
                retraction: Some(self.ibm.retraction),
            }),
            stream: self.stream.map(|s| RawStream {
                velocity: Some(s.velocity),
                fringe: Some(s.fringe),
                rate: Some(s.rate),
            }),
            flow: self.flow.map(|f| RawFlow {
                mean_velocity: Some(f.velocity),
            }),
            frame: self.frame.map(|sphere| RawFrame {
                follow: Some(sphere as i64),
            }),
            packing: None,
            particles: (!self.particles.is_empty()).then(|| {
                self.particles
                    .iter()
                    .map(|p| raw_particle(p, self.contacts.as_ref()))
                    .collect()
            }),
            contacts: self.contacts.as_ref().map(|c| raw_contacts(c, None)),
            materials: self.contacts.as_ref().map(raw_materials),
        }
    }
}

/// The `[[materials]]` of a contact model, stiffness as Young's modulus.
pub(super) fn raw_materials(c: &ContactSetup) -> Vec<RawMaterial> {
    c.materials
        .iter()
        .map(|(name, m)| RawMaterial {
            name: Some(name.clone()),
            young_modulus: Some(m.young_modulus),
            collision_time: None,
            poisson_ratio: Some(m.poisson_ratio),
            restitution: Some(m.restitution),
            friction: Some(m.friction),
            rolling_friction: Some(m.rolling_friction),
        })
        .collect()
}

/// The `[contacts]` table (with `gravity` for a DEM-only case).
pub(super) fn raw_contacts(c: &ContactSetup, gravity: Option<[f64; 3]>) -> RawContacts {
    let name = |i: usize| Some(c.materials[i].0.clone());
    RawContacts {
        gravity,
        steps_per_collision: Some(c.settings.steps_per_collision),
        impact_velocity: Some(c.settings.impact_velocity),
        skin: Some(c.settings.skin),
        wall_material: name(c.wall_material),
        pipe: c.pipe.map(|p| RawPipe {
            axis: Some(crate::grid::AXIS_NAMES[p.axis].to_string()),
            centre: Some(p.centre),
            radius: Some(p.radius),
            material: name(p.material),
        }),
    }
}

/// A sphere as an explicit `[[particles]]` entry.
pub(super) fn raw_particle(p: &Particle, contacts: Option<&ContactSetup>) -> RawParticle {
    let array = |v: &nalgebra::Vector3<f64>| Some([v.x, v.y, v.z]);
    RawParticle {
        diameter: Some(p.diameter),
        density: Some(p.density),
        position: array(&p.position),
        velocity: (p.motion != Motion::Fixed).then(|| [p.velocity.x, p.velocity.y, p.velocity.z]),
        angular_velocity: (p.motion != Motion::Fixed).then(|| {
            [
                p.angular_velocity.x,
                p.angular_velocity.y,
                p.angular_velocity.z,
            ]
        }),
        motion: Some(p.motion.name().into()),
        release_time: match p.motion {
            Motion::Prescribed { until, .. } => until,
            _ => None,
        },
        material: contacts.map(|c| c.materials[p.material].0.clone()),
    }
}
