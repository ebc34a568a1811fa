//! The coupled time step of fluid and resolved spheres, in algorithm order:
//!
//! ```text
//! IBM takes Uⁿ, Ωⁿ and puts the markers at Xⁿ + ΔtUⁿ → fluid step (pressure moved with the
//! spheres, advection, viscous solve with the force estimate, the forcing solved through the
//! viscous solve's response, with the free spheres' Uⁿ⁺¹, Ωⁿ⁺¹, projection) → hydrodynamic
//! loads from the marker forces
//! and the inner momenta → rigid-body update to Xⁿ⁺¹, Uⁿ⁺¹, Ωⁿ⁺¹ (positions wrapped into
//! periodic axes)
//! ```
//!
//! A case without particles is the fluid step alone. A `[stream]` starts the fluid at the free
//! stream and relaxes it in its fringe before the spheres force it. A `[flow]` starts it at its
//! mean velocity and holds it by the mean pressure gradient (`fluid::MeanFlow`): the last
//! step's driving acceleration acts on the next as a body force, and the uniform shift after
//! the step supplies only what changed.
//!
//! The first step of a generalised Newtonian fluid is iterated on its viscosity. Lagged from the
//! initial field alone, its viscosity is that of the initial shear rates: for a stream started
//! past a held sphere, none anywhere, and so the regularised law's plateau everywhere (10⁵ Pa s
//! for a Bingham fluid of Bi 10 at m = 100 s); that step's pressure and marker forces (a
//! thousand times the drag) then meet the next step's viscosity, a thousand times lower at the
//! sphere, and blow the flow up (40 U in two steps; `tests/unbounded_sphere.rs`). So the first
//! step is taken again from the saved start with the viscosity lagged from the midpoint
//! $\tfrac12(u^0 + u^1)$ of the last try, until two tries end within 1 % of the largest speed
//! of each other or after 10 tries. It converges in 3–4 tries to a drag that then wanders by
//! ±1 % (the regularised plug's own sensitivity); a fluid that starts at rest takes two.
//!
//! With a `[frame]` the grid follows one free sphere (`particles::frame`): each step it
//! translates at the velocity that keeps the sphere's markers at the sphere's starting place on
//! the grid, the fluid is advected relative to it, and after the rigid-body update the spheres'
//! positions are moved back by the grid's travel.
//!
//! With `[contacts]` the rigid-body update is the discrete element method's (`dem`): the
//! hydrodynamic loads of the fluid step are frozen while the spheres take as many equal
//! sub-steps as the Hertz contact time and the lubrication correction need (velocity Verlet,
//! which without contacts gives the same update as below). The lubrication correction acts
//! below $g_c = 2\Delta x$ with the fluid's apparent viscosity from the last step.
//!
//! The time step: the fluid's CFL step, the spheres' own CFL bound $C h / \sum_d |U_d|$, and,
//! for free spheres, the bound of their buoyant weight's acceleration
//! $\sqrt{2 C h / a}$, $a = |1 - \rho_f/\rho_p|\,|\mathbf g|$ (a sphere released from rest
//! moves at most $C h$ in its first step), like the fluid's gravity bound. Nothing bounds it by
//! a sphere's relaxation time: the coupling of a free sphere's velocity to the forcing is
//! implicit (`ibm::implicit`), and the pressure moves with the sphere (`ibm::moving_pressure`).

use crate::config::Case;
use crate::dem::{ContactState, Dem, Lubricant, Lubrication, Overlap, DEFAULT_ROUGHNESS};
use crate::fluid::{Both, FluidSolver, FluidState, MeanFlow, StepLimit, StepStats, UniformStream};
use crate::grid::{Field, Grid};
use crate::ibm::{ForcingState, ForcingStats, ImmersedSpheres};
use crate::particles::{advance, HydrodynamicLoad, Motion, Particle, SphereFrame};
use nalgebra::Vector3;
use std::time::Instant;

/// The most tries of the first step of a generalised Newtonian fluid.
pub const FIRST_STEP_ITERATIONS: usize = 10;
/// How close two tries of the first step must end, relative to the largest speed.
pub const FIRST_STEP_TOLERANCE: f64 = 1e-2;

/// The largest magnitude of any value of three fields (ghosts included).
fn largest_value(fields: &[Field; 3]) -> f64 {
    fields
        .iter()
        .flat_map(|f| f.data.iter())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// The largest difference between two sets of three fields.
fn largest_difference(a: &[Field; 3], b: &[Field; 3]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| a.data.iter().zip(&b.data))
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Fluid, spheres and their coupling.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub solver: FluidSolver,
    pub state: FluidState,
    pub particles: Vec<Particle>,
    /// The load of the last step on each sphere (zero before the first).
    pub loads: Vec<HydrodynamicLoad>,
    ibm: Option<ImmersedSpheres>,
    /// The free stream and its fringe, if the case has one.
    stream: Option<UniformStream>,
    /// The mean flow through the periodic box, if the case has one.
    flow: Option<MeanFlow>,
    /// The driving acceleration $a$ of the last step's mean flow [m/s²] (0 without one).
    pub driving_acceleration: f64,
    /// The case's own body acceleration of the fluid (gravity and any given force) [m/s²].
    body_acceleration: [f64; 3],
    /// The contacts and their lubrication, if the case has them.
    dem: Option<(Dem, Lubrication)>,
    gravity: Vector3<f64>,
    /// The grid's frame, if it follows a sphere (`particles::frame`).
    frame: Option<SphereFrame>,
}

/// Everything a [`Simulation`] carries from one step to the next, and nothing it rebuilds from
/// its case: what a checkpoint holds, so that a run continued from it takes the same steps,
/// bit for bit, as one never stopped.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SimulationState {
    pub fluid: FluidState,
    /// The last pressure increment, the initial guess of the next projection.
    pub pressure_increment: Field,
    pub particles: Vec<Particle>,
    pub loads: Vec<HydrodynamicLoad>,
    pub forcing: Option<ForcingState>,
    pub contacts: Option<ContactState>,
    pub driving_acceleration: f64,
    pub frame: Option<SphereFrame>,
}

/// What a coupled step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoupledStats {
    pub fluid: StepStats,
    /// Wall time of moving the markers with the spheres, the loads and the rigid-body update [s].
    pub particle_seconds: f64,
    /// Contact sub-steps of the rigid-body update (0 without contacts).
    pub substeps: usize,
    /// The immersed boundary's forcing solve (GMRES iterations and slip; zero without spheres).
    pub forcing: ForcingStats,
}

impl Simulation {
    /// The case's fluid at rest (in hydrostatic balance), or moving as its `[stream]`, its
    /// `[flow]` or its free stream, with its spheres.
    pub fn new(case: &Case) -> Self {
        let solver = FluidSolver::new(case.grid.clone(), case.fluid, case.solver);
        let mut state = FluidState::hydrostatic(&case.grid, &case.fluid);
        if let Some(stream) = &case.stream {
            stream.fill(&mut state.velocity);
            stream.fill(&mut state.previous_velocity);
        }
        if let Some(flow) = &case.flow {
            flow.fill(&mut state.velocity);
            flow.fill(&mut state.previous_velocity);
        }
        // An external flow starts as its free stream: the sphere is started impulsively.
        if let Some(stream) = case.grid.free_stream() {
            for (c, &u) in stream.iter().enumerate() {
                state.velocity[c].fill(u);
                state.previous_velocity[c].fill(u);
            }
        }
        let particles = case.particles.clone();
        let ibm = (!particles.is_empty()).then(|| {
            ImmersedSpheres::new(
                &case.grid,
                &particles,
                &state.velocity,
                case.fluid.density,
                Vector3::from(case.gravity),
                case.ibm,
            )
        });
        let dem = case.contacts.as_ref().map(|c| {
            let dem = c.dem(&case.grid);
            let lubrication = Lubrication {
                cutoff: 2.0 * case.grid.spacing[0],
                roughness: DEFAULT_ROUGHNESS,
            };
            (dem, lubrication)
        });
        Simulation {
            loads: vec![HydrodynamicLoad::default(); particles.len()],
            dem,
            solver,
            state,
            particles,
            ibm,
            stream: case.stream,
            flow: case.flow,
            driving_acceleration: 0.0,
            body_acceleration: case.fluid.acceleration,
            gravity: Vector3::from(case.gravity),
            frame: case
                .frame
                .map(|sphere| SphereFrame::new(sphere, &case.particles)),
        }
    }

    /// The state to checkpoint.
    pub fn save(&self) -> SimulationState {
        SimulationState {
            fluid: self.state.clone(),
            pressure_increment: self.solver.projection.increment.clone(),
            particles: self.particles.clone(),
            loads: self.loads.clone(),
            forcing: self.ibm.as_ref().map(ImmersedSpheres::save),
            contacts: self.dem.as_ref().map(|(dem, _)| dem.save()),
            driving_acceleration: self.driving_acceleration,
            frame: self.frame,
        }
    }

    /// The simulation of `case` continued from `saved`; refused (with why) when `saved` is not
    /// a state of this case's grid, spheres and contacts.
    pub fn resume(case: &Case, saved: SimulationState) -> Result<Self, String> {
        let mut sim = Simulation::new(case);
        let fields_fit = saved
            .fluid
            .velocity
            .iter()
            .chain(&saved.fluid.previous_velocity)
            .chain(&saved.fluid.previous_advection)
            .chain([&saved.fluid.pressure, &saved.pressure_increment])
            .all(|f| {
                f.dims == sim.state.pressure.dims && f.data.len() == sim.state.pressure.data.len()
            });
        if !fields_fit {
            return Err(format!(
                "the checkpoint's fields are not on the case's grid of {:?} cells",
                case.grid.cells
            ));
        }
        if saved.particles.len() != sim.particles.len() || saved.loads.len() != sim.loads.len() {
            return Err(format!(
                "the checkpoint holds {} spheres, the case {}",
                saved.particles.len(),
                sim.particles.len()
            ));
        }
        sim.restore(saved)?;
        Ok(sim)
    }

    /// Puts the simulation back to `saved`, a state of its own case.
    fn restore(&mut self, saved: SimulationState) -> Result<(), String> {
        if saved.frame.is_some() != self.frame.is_some() {
            return Err("the checkpoint and the case differ in following a sphere".into());
        }
        match (self.ibm.as_mut(), saved.forcing) {
            (Some(ibm), Some(forcing)) => ibm.restore(forcing)?,
            (None, None) => {}
            _ => return Err("the checkpoint and the case differ in having spheres".into()),
        }
        match (self.dem.as_mut(), saved.contacts) {
            (Some((dem, _)), Some(contacts)) => dem.restore(contacts)?,
            (None, None) => {}
            _ => return Err("the checkpoint and the case differ in having contacts".into()),
        }
        self.state = saved.fluid;
        self.solver.projection.increment = saved.pressure_increment;
        self.particles = saved.particles;
        self.loads = saved.loads;
        self.driving_acceleration = saved.driving_acceleration;
        self.frame = saved.frame;
        if let Some(frame) = &self.frame {
            self.solver.grid.velocity = frame.velocity.into();
        }
        Ok(())
    }

    pub fn grid(&self) -> &Grid {
        &self.solver.grid
    }

    /// The grid's frame, if it follows a sphere.
    pub fn frame(&self) -> Option<&SphereFrame> {
        self.frame.as_ref()
    }

    /// Markers over all spheres.
    pub fn marker_count(&self) -> usize {
        self.ibm.as_ref().map_or(0, ImmersedSpheres::marker_count)
    }

    /// The CFL-limited step of the fluid, also bounded by the spheres' speeds and, for free
    /// spheres, by the acceleration of their buoyant weight (see the module doc).
    pub fn cfl_time_step(&self, cfl: f64, dt_max: Option<f64>) -> Option<f64> {
        self.time_step(cfl, StepLimit::Advective, dt_max)
    }

    /// The step of the fluid under `limit` (`fluid::time_step`), bounded as
    /// [`Self::cfl_time_step`] is by the spheres: their markers cross at most `cfl` cells a
    /// step whatever the limit (at their speed relative to the grid).
    pub fn time_step(&self, cfl: f64, limit: StepLimit, dt_max: Option<f64>) -> Option<f64> {
        let fluid = self.solver.time_step(&self.state, cfl, limit, dt_max);
        let grid = self.grid();
        let h_min = grid.spacing.iter().cloned().fold(f64::INFINITY, f64::min);
        let fluid_density = self.solver.properties.density;
        let bounds = self.particles.iter().filter_map(|p| {
            let rate: f64 = (0..3)
                .map(|a| (p.velocity[a] - grid.velocity[a]).abs() / grid.spacing[a])
                .sum();
            let moving = (rate > 0.0).then(|| cfl / rate);
            let acceleration = match p.motion {
                Motion::Free => (1.0 - fluid_density / p.density).abs() * self.gravity.norm(),
                _ => 0.0,
            };
            let falling = (acceleration > 0.0).then(|| (2.0 * cfl * h_min / acceleration).sqrt());
            match (moving, falling) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            }
        });
        bounds.chain(fluid).reduce(f64::min)
    }

    /// Whether the spheres have a contact model.
    pub fn has_contacts(&self) -> bool {
        self.dem.is_some()
    }

    /// The deepest contact overlap, with contacts.
    pub fn deepest_overlap(&self) -> Option<Overlap> {
        self.dem
            .as_ref()
            .and_then(|(dem, _)| dem.deepest_overlap(&self.particles))
    }

    /// Advances fluid and spheres by `dt`.
    pub fn step(&mut self, dt: f64) -> CoupledStats {
        if self.state.step == 0
            && self
                .solver
                .properties
                .rheology
                .constant_viscosity()
                .is_none()
        {
            return self.first_step_iterated(dt);
        }
        self.advance(dt)
    }

    /// The first step of a generalised Newtonian fluid, iterated on its lagged viscosity (module
    /// doc): at most [`FIRST_STEP_ITERATIONS`] tries, until two in a row end within
    /// [`FIRST_STEP_TOLERANCE`] of the largest speed of each other.
    fn first_step_iterated(&mut self, dt: f64) -> CoupledStats {
        let start = self.save();
        let scale = largest_value(&start.fluid.velocity);
        let mut stats = self.advance(dt);
        for _ in 1..FIRST_STEP_ITERATIONS {
            let end = self.state.velocity.clone();
            let lag: [Field; 3] = std::array::from_fn(|c| {
                let mut mid = end[c].clone();
                for (m, u0) in mid.data.iter_mut().zip(&start.fluid.velocity[c].data) {
                    *m = 0.5 * (*m + u0);
                }
                mid
            });
            self.restore(start.clone())
                .expect("the state saved at this step fits");
            self.solver.set_first_lag(Some(lag));
            stats = self.advance(dt);
            let change = largest_difference(&self.state.velocity, &end);
            if change <= FIRST_STEP_TOLERANCE * scale.max(largest_value(&end)) {
                break;
            }
        }
        self.solver.set_first_lag(None);
        stats
    }

    /// One coupled step (module doc).
    fn advance(&mut self, dt: f64) -> CoupledStats {
        self.drive_mean_flow();
        let Some(ibm) = self.ibm.as_mut() else {
            let fluid = match self.stream.as_mut() {
                Some(stream) => self.solver.step_forced(&mut self.state, dt, stream),
                None => self.solver.step(&mut self.state, dt),
            };
            self.hold_mean_flow(dt);
            return CoupledStats {
                fluid,
                particle_seconds: 0.0,
                substeps: 0,
                forcing: ForcingStats::default(),
            };
        };
        let clock = Instant::now();
        for p in &mut self.particles {
            p.release_if_due(self.state.time);
        }
        let frame_velocity = self.frame.map(|f| f.velocity_over(&self.particles, dt));
        if let Some(v) = frame_velocity {
            self.solver.grid.velocity = v.into();
        }
        ibm.follow(&self.solver.grid, &self.particles, dt);
        let following = clock.elapsed().as_secs_f64();
        let fluid = match self.stream.as_mut() {
            Some(stream) => self
                .solver
                .step_forced(&mut self.state, dt, &mut Both(stream, ibm)),
            None => self.solver.step_forced(&mut self.state, dt, ibm),
        };
        let forcing = ibm.last_consistent;
        let clock = Instant::now();
        self.loads = ibm.loads(dt, self.gravity);
        let grid = &self.solver.grid;
        let mut substeps = 0;
        match self.dem.as_mut() {
            Some((dem, lubrication)) => {
                let solver = &self.solver;
                let viscosity = |x: &Vector3<f64>| solver.viscosity_at(&[x.x, x.y, x.z]);
                let lubricant = Lubricant {
                    settings: *lubrication,
                    viscosity: &viscosity,
                };
                let before: Vec<Particle> = self.particles.clone();
                substeps = dem.advance(
                    &mut self.particles,
                    &self.loads,
                    self.gravity,
                    dt,
                    Some(&lubricant),
                );
                ibm.take_contact_loads(&before, &self.particles, &self.loads, self.gravity, dt);
            }
            None => {
                for (p, load) in self.particles.iter_mut().zip(&self.loads) {
                    advance(p, load, self.gravity, dt);
                    for a in (0..3).filter(|&a| grid.is_periodic(a)) {
                        let length = grid.length(a);
                        let offset = p.position[a] - grid.lower(a);
                        p.position[a] = grid.lower(a) + offset.rem_euclid(length);
                    }
                }
            }
        }
        if let (Some(frame), Some(v)) = (self.frame.as_mut(), frame_velocity) {
            frame.carry(&mut self.particles, v, dt);
        }
        self.hold_mean_flow(dt);
        CoupledStats {
            fluid,
            particle_seconds: following + clock.elapsed().as_secs_f64(),
            substeps,
            forcing,
        }
    }

    /// The fluid's body acceleration for the next step: the case's own, plus the last step's
    /// driving acceleration along the mean flow. Driven inside the step, a steady flow needs no
    /// shift after it; a shift would move the fluid at the spheres' markers by $a\,\Delta t$ a
    /// step, and the drag would be that of a flow slower by as much (0.4 % for a towed sphere at
    /// Re 1 in steps of νΔt/h² = 2.4, with the shift alone).
    fn drive_mean_flow(&mut self) {
        if let Some(flow) = self.flow {
            let mut acceleration = self.body_acceleration;
            acceleration[flow.axis] += self.driving_acceleration;
            self.solver.properties.acceleration = acceleration;
        }
    }

    /// Restores the mean flow after a step of `dt`, if the case has one; the driving
    /// acceleration of the step is the one it was driven with plus the shift's.
    fn hold_mean_flow(&mut self, dt: f64) {
        let Some(flow) = self.flow else {
            return;
        };
        let solid: f64 = self.particles.iter().map(|p| p.volume()).sum();
        let solid_motion: f64 = self
            .particles
            .iter()
            .map(|p| p.volume() * p.velocity[flow.axis])
            .sum();
        let grid = &self.solver.grid;
        self.driving_acceleration +=
            flow.hold(grid, &mut self.state.velocity, solid, solid_motion, dt);
    }
}
