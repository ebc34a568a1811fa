//! One time step of the fluid (SBDF2 with incremental rotational projection):
//!
//! $$\frac{\alpha_0 u^* + \alpha_1 u^n + \alpha_2 u^{n-1}}{\Delta t}
//!   = -(\beta_0 N^n + \beta_1 N^{n-1}) - \frac{\nabla p^\sharp}{\rho} +
//!     \frac1\rho\nabla\cdot\big(2\mu\,\mathbf D(u^*)\big) + \mathbf a,$$
//!
//! then the projection $u^{n+1} = u^* - \frac{\Delta t}{\alpha_0\rho}\nabla\phi$ (on an outflow
//! face too, after its normal velocity is extrapolated from inside) and
//! $p^{n+1} = p^\sharp + \phi - \mu \nabla\cdot u^*$, with $p^\sharp = p^n$ but where an
//! immersed boundary moves it (`ImmersedForcing::move_pressure`). A Newtonian fluid's viscous term is
//! $\nu\nabla^2 u^*$, three decoupled Helmholtz solves (`viscous`); any other rheology is solved
//! coupled with the viscosity lagged at $\tfrac12(u^n + u^{n-1})$ (`coupled_viscous`), so the
//! step is never limited by the viscosity or its contrast; the rotational correction then uses
//! the local lagged viscosity. With $\omega = \Delta t_n / \Delta t_{n-1}$,
//! $\alpha_0 = \frac{1+2\omega}{1+\omega}$, $\alpha_1 = -(1+\omega)$,
//! $\alpha_2 = \frac{\omega^2}{1+\omega}$, $\beta_0 = 1+\omega$, $\beta_1 = -\omega$; the first step
//! is backward/forward Euler ($\alpha = (1, -1, 0)$, $\beta = (1, 0)$). The scheme is second-order
//! in time. Central advection with this extrapolation is weakly unstable without viscosity
//! (growth $1 + O(C^4)$ per step), so high cell-Reynolds flows want $C \lesssim 0.5$.

use super::{
    advection, time_step, CoupledViscous, ImmersedForcing, NoForcing, Projection, StepLimit,
    Viscous, ViscousResponse,
};
use crate::grid::{extrapolate_outflow, fill_velocity_ghosts, wrap_periodic, Field, Grid};
use crate::parallel::{for_each_row, SharedMut};
use crate::rheology::Rheology;
use crate::solvers::SolveStats;
use std::time::Instant;

/// Fluid properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidProperties {
    /// $\rho$ [kg/m³].
    pub density: f64,
    /// The constitutive law $\mu(\dot\gamma)$.
    pub rheology: Rheology,
    /// Body acceleration on the fluid, gravity plus any driving force [m/s²].
    pub acceleration: [f64; 3],
}

/// Solver tolerances, physically stated, and the cycle limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// $\max|\nabla\cdot u|\,\Delta t$ after each projection.
    pub divergence_tolerance: f64,
    /// Relative max-norm residual of the viscous solve.
    pub viscous_tolerance: f64,
    /// An inexact viscous solve, for a path to a steady state only: each step's solve also
    /// stops once its residual has fallen to this fraction of its initial one. The initial
    /// residual is that of the extrapolated guess, which vanishes at a steady state, so the
    /// steady state is the exact solve's; on the way the solve's error is this fraction of the
    /// step's change (`None`: every step solved to `viscous_tolerance`, as a time-accurate
    /// run needs).
    pub viscous_reduction: Option<f64>,
    /// Most V-cycles per multigrid solve; a solve that needs more is reported as not converged.
    pub max_cycles: usize,
    /// Most conjugate-gradient iterations of the coupled viscous solve.
    pub max_iterations: usize,
}

/// The evolving state.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FluidState {
    /// $u^n$ on the faces [m/s].
    pub velocity: [Field; 3],
    /// $p^n$ at cell centres [Pa].
    pub pressure: Field,
    /// $u^{n-1}$.
    pub previous_velocity: [Field; 3],
    /// $N^{n-1}$.
    pub previous_advection: [Field; 3],
    /// $t^n$ [s].
    pub time: f64,
    /// $n$.
    pub step: u64,
    /// $\Delta t_{n-1}$ (absent before the first step).
    pub previous_dt: Option<f64>,
}

impl FluidState {
    /// A fluid at rest.
    pub fn at_rest(grid: &Grid) -> Self {
        let zero = || std::array::from_fn(|_| Field::zeros(grid.cells));
        FluidState {
            velocity: zero(),
            pressure: Field::zeros(grid.cells),
            previous_velocity: zero(),
            previous_advection: zero(),
            time: 0.0,
            step: 0,
            previous_dt: None,
        }
    }
}

impl FluidState {
    /// A fluid at rest in hydrostatic balance, $p = \rho\,\mathbf a\cdot(\mathbf x - \mathbf x_c)$
    /// along the bounded axes ($\mathbf x_c$ the domain centre). Along a periodic axis no periodic
    /// pressure balances a body force, and $p$ is left uniform there.
    pub fn hydrostatic(grid: &Grid, properties: &FluidProperties) -> Self {
        let mut state = FluidState::at_rest(grid);
        let centre: [f64; 3] = std::array::from_fn(|a| grid.lower(a) + 0.5 * grid.length(a));
        let p = &mut state.pressure;
        for k in 0..p.dims[2] {
            for j in 0..p.dims[1] {
                for i in 0..p.dims[0] {
                    let x = [grid.centre(0, i), grid.centre(1, j), grid.centre(2, k)];
                    let value: f64 = (0..3)
                        .filter(|&a| !grid.is_periodic(a))
                        .map(|a| properties.acceleration[a] * (x[a] - centre[a]))
                        .sum();
                    p.set(i, j, k, properties.density * value);
                }
            }
        }
        state
    }

    /// $\max_c \max |u_c^{n+1} - u_c^n|$ over the last step [m/s] (zero before the first).
    pub fn max_change(&self) -> f64 {
        self.velocity
            .iter()
            .zip(&self.previous_velocity)
            .map(|(now, before)| {
                now.data
                    .iter()
                    .zip(&before.data)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            })
            .fold(0.0, f64::max)
    }
}

/// The BDF2 / extrapolation coefficients of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bdf2 {
    pub alpha: [f64; 3],
    pub beta: [f64; 2],
}

impl Bdf2 {
    pub fn new(dt: f64, previous_dt: Option<f64>) -> Self {
        match previous_dt {
            None => Bdf2 {
                alpha: [1.0, -1.0, 0.0],
                beta: [1.0, 0.0],
            },
            Some(previous) => {
                let w = dt / previous;
                Bdf2 {
                    alpha: [(1.0 + 2.0 * w) / (1.0 + w), -(1.0 + w), w * w / (1.0 + w)],
                    beta: [1.0 + w, -w],
                }
            }
        }
    }
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    pub dt: f64,
    pub pressure: SolveStats,
    /// The viscous solve: V-cycles summed over the three components (Newtonian), or
    /// conjugate-gradient iterations (coupled solve) in `cycles`; the largest residuals.
    pub viscous: SolveStats,
    /// Wall time of the phases [s]: advection and right-hand side, viscous solve, immersed
    /// forcing, projection.
    pub seconds: PhaseSeconds,
}

/// Wall time of the phases of one step [s].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PhaseSeconds {
    pub explicit: f64,
    pub viscous: f64,
    /// The immersed forcing's estimate and correction (zero without one).
    pub forcing: f64,
    pub projection: f64,
}

/// Operators and work arrays of the fluid solver, allocated once.
#[derive(Debug, Clone)]
pub struct FluidSolver {
    pub grid: Grid,
    pub properties: FluidProperties,
    viscous: ViscousSolve,
    pub projection: Projection,
    advection: [Field; 3],
    rhs: [Field; 3],
    /// The predictor's pressure $p^\sharp$: $p^n$, moved with the immersed boundaries.
    pressure_guess: Field,
}

/// The viscous solve of a Newtonian fluid (three decoupled Helmholtz problems) or of any other
/// (one coupled variable-viscosity problem).
#[derive(Debug, Clone)]
enum ViscousSolve {
    Newtonian(Box<Viscous>),
    Coupled(Box<CoupledViscous>),
}

impl FluidSolver {
    pub fn new(grid: Grid, properties: FluidProperties, settings: SolverSettings) -> Self {
        let viscous = match properties.rheology.constant_viscosity() {
            Some(mu) => ViscousSolve::Newtonian(Box::new(Viscous::new(
                &grid,
                mu / properties.density,
                &settings,
            ))),
            None => ViscousSolve::Coupled(Box::new(CoupledViscous::new(
                &grid,
                properties.rheology,
                properties.density,
                &settings,
            ))),
        };
        let projection = Projection::new(&grid, settings.divergence_tolerance, settings.max_cycles);
        let zero = || std::array::from_fn(|_| Field::zeros(grid.cells));
        FluidSolver {
            viscous,
            projection,
            advection: zero(),
            rhs: zero(),
            pressure_guess: Field::zeros(grid.cells),
            grid,
            properties,
        }
    }

    /// Bytes of solver storage (work arrays and multigrid workspaces), without the state.
    pub fn bytes(&self) -> usize {
        let fields: usize = self
            .advection
            .iter()
            .chain(&self.rhs)
            .map(Field::bytes)
            .sum();
        let viscous = match &self.viscous {
            ViscousSolve::Newtonian(v) => v.bytes(),
            ViscousSolve::Coupled(v) => v.bytes(),
        };
        fields + viscous + self.projection.bytes()
    }

    /// The apparent viscosity [Pa s] at `point`: the constant one of a Newtonian fluid, else
    /// the lagged cell-centre value of the last step in the cell holding `point` (wrapped along
    /// periodic axes, clamped to the domain along the others).
    pub fn viscosity_at(&self, point: &[f64; 3]) -> f64 {
        match &self.viscous {
            ViscousSolve::Newtonian(_) => self
                .properties
                .rheology
                .constant_viscosity()
                .expect("a Newtonian fluid"),
            ViscousSolve::Coupled(v) => {
                let grid = &self.grid;
                let cell: [usize; 3] = std::array::from_fn(|a| grid.cell_holding(a, point[a]));
                let dims = [grid.cells[0] + 2, grid.cells[1] + 2, grid.cells[2] + 2];
                v.centre_viscosity(cell[0] + dims[0] * (cell[1] + dims[1] * cell[2]))
            }
        }
    }

    /// The CFL-limited step for `state` (see [`cfl_time_step`]), with this solver's body force;
    /// `None` when nothing bounds it.
    pub fn cfl_time_step(&self, state: &FluidState, cfl: f64, dt_max: Option<f64>) -> Option<f64> {
        self.time_step(state, cfl, StepLimit::Advective, dt_max)
    }

    /// The step for `state` under `limit` (see [`time_step`]), with this solver's body force.
    pub fn time_step(
        &self,
        state: &FluidState,
        cfl: f64,
        limit: StepLimit,
        dt_max: Option<f64>,
    ) -> Option<f64> {
        time_step(
            &self.grid,
            &state.velocity,
            cfl,
            self.step_limit_now(limit),
            self.properties.acceleration,
            state.previous_dt,
            dt_max,
        )
    }

    /// `limit` as it stands now: [`StepLimit::LeastLaggedViscosity`] becomes the stability limit
    /// at the least kinematic viscosity of the last step's lagged field (the CFL limit before
    /// the first step); every other limit is itself.
    pub fn step_limit_now(&self, limit: StepLimit) -> StepLimit {
        match (limit, &self.viscous) {
            (StepLimit::LeastLaggedViscosity, ViscousSolve::Coupled(v)) => {
                match v.least_kinematic_viscosity(&self.grid) {
                    Some(kinematic_viscosity) => StepLimit::Stability {
                        kinematic_viscosity,
                    },
                    None => StepLimit::Advective,
                }
            }
            (StepLimit::LeastLaggedViscosity, ViscousSolve::Newtonian(_)) => StepLimit::Stability {
                kinematic_viscosity: self
                    .properties
                    .rheology
                    .constant_viscosity()
                    .expect("a Newtonian fluid")
                    / self.properties.density,
            },
            (other, _) => other,
        }
    }

    /// The velocity the first step lags a generalised Newtonian fluid's viscosity from, in
    /// place of the initial one (`None`: the initial one); a Newtonian fluid ignores it.
    pub fn set_first_lag(&mut self, lag: Option<[Field; 3]>) {
        if let ViscousSolve::Coupled(v) = &mut self.viscous {
            v.first_lag = lag;
        }
    }

    /// Advances `state` by `dt`.
    pub fn step(&mut self, state: &mut FluidState, dt: f64) -> StepStats {
        self.step_forced(state, dt, &mut NoForcing)
    }

    /// Advances `state` by `dt` with an immersed boundary forcing the predictor before the
    /// projection (see [`ImmersedForcing`]).
    pub fn step_forced(
        &mut self,
        state: &mut FluidState,
        dt: f64,
        forcing: &mut dyn ImmersedForcing,
    ) -> StepStats {
        let grid = &self.grid;
        let props = self.properties;
        let coefficients = Bdf2::new(dt, state.previous_dt);
        let clock = Instant::now();

        fill_velocity_ghosts(grid, &mut state.velocity);
        advection(grid, &state.velocity, &mut self.advection);
        wrap_periodic(&mut state.pressure, &grid.cell_layout());
        self.pressure_guess
            .data
            .copy_from_slice(&state.pressure.data);
        forcing.move_pressure(grid, &state.pressure, &mut self.pressure_guess);
        wrap_periodic(&mut self.pressure_guess, &grid.cell_layout());
        assemble_rhs(
            grid,
            &props,
            &self.pressure_guess,
            state,
            &self.advection,
            &coefficients,
            dt,
            &mut self.rhs,
        );
        let predict_start = clock.elapsed().as_secs_f64();
        forcing.predict(grid, &mut self.rhs);
        let predict_seconds = clock.elapsed().as_secs_f64() - predict_start;

        if let ViscousSolve::Coupled(v) = &mut self.viscous {
            let previous = state.previous_dt.map(|_| &state.previous_velocity);
            v.lag_viscosity(grid, &state.velocity, previous);
        }
        // u^{n-1} <- u^n; the initial guess for u* is the extrapolation β0 u^n + β1 u^{n-1}.
        std::mem::swap(&mut state.previous_velocity, &mut state.velocity);
        let [b0, b1] = coefficients.beta;
        for (guess, current) in state.velocity.iter_mut().zip(&state.previous_velocity) {
            for (g, u) in guess.data.iter_mut().zip(&current.data) {
                *g = b0 * u + b1 * *g;
            }
        }
        let explicit_done = clock.elapsed().as_secs_f64();
        let sigma = coefficients.alpha[0] / dt;
        let viscous = match &mut self.viscous {
            ViscousSolve::Newtonian(v) => {
                let stats = v.solve(grid, &mut state.velocity, &mut self.rhs, sigma);
                SolveStats {
                    cycles: stats.iter().map(|s| s.cycles).sum(),
                    initial_residual: stats.iter().map(|s| s.initial_residual).fold(0.0, f64::max),
                    final_residual: stats.iter().map(|s| s.final_residual).fold(0.0, f64::max),
                    converged: stats.iter().all(|s| s.converged),
                }
            }
            ViscousSolve::Coupled(v) => v.solve(grid, &mut state.velocity, &self.rhs, sigma),
        };

        let viscous_done = clock.elapsed().as_secs_f64();
        extrapolate_outflow(grid, &mut state.velocity);
        fill_velocity_ghosts(grid, &mut state.velocity);
        let response: &mut dyn ViscousResponse = match &mut self.viscous {
            ViscousSolve::Newtonian(v) => v.as_mut(),
            ViscousSolve::Coupled(v) => v.as_mut(),
        };
        let tau = dt / coefficients.alpha[0];
        forcing.correct(grid, &mut state.velocity, dt, tau, response);
        let forcing_done = clock.elapsed().as_secs_f64();
        let pressure = self.projection.project(
            grid,
            &mut state.velocity,
            dt,
            coefficients.alpha[0],
            props.density,
        );
        // The rotational correction −μ ∇·u*, with the local (lagged) viscosity.
        let viscous_solve = &self.viscous;
        let mu = |n: usize| match viscous_solve {
            ViscousSolve::Newtonian(_) => props.rheology.constant_viscosity().unwrap_or(0.0),
            ViscousSolve::Coupled(v) => v.centre_viscosity(n),
        };
        std::mem::swap(&mut state.pressure, &mut self.pressure_guess);
        for (n, ((p, phi), div)) in state
            .pressure
            .data
            .iter_mut()
            .zip(&self.projection.increment.data)
            .zip(&self.projection.predicted_divergence.data)
            .enumerate()
        {
            *p += phi - mu(n) * div;
        }

        let projection_done = clock.elapsed().as_secs_f64();
        std::mem::swap(&mut state.previous_advection, &mut self.advection);
        state.time += dt;
        state.step += 1;
        state.previous_dt = Some(dt);
        fill_velocity_ghosts(grid, &mut state.velocity);
        StepStats {
            dt,
            pressure,
            viscous,
            seconds: PhaseSeconds {
                explicit: explicit_done - predict_seconds,
                viscous: viscous_done - explicit_done,
                forcing: forcing_done - viscous_done + predict_seconds,
                projection: projection_done - forcing_done,
            },
        }
    }
}

/// $b_c = -(\alpha_1 u^n + \alpha_2 u^{n-1})/\Delta t - (\beta_0 N^n + \beta_1 N^{n-1})
/// - \partial_c p^\sharp/\rho + a_c$ on each component's unknowns.
#[allow(clippy::too_many_arguments)] // the state, the step's terms and the output, one each
fn assemble_rhs(
    grid: &Grid,
    props: &FluidProperties,
    pressure: &Field,
    state: &FluidState,
    advection: &[Field; 3],
    coefficients: &Bdf2,
    dt: f64,
    rhs: &mut [Field; 3],
) {
    let [_, a1, a2] = coefficients.alpha;
    let [b0, b1] = coefficients.beta;
    for (c, out) in rhs.iter_mut().enumerate() {
        out.fill(0.0);
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let stride = pressure.stride(c);
        // 1/(ρ s_f) by padded index along c.
        let grad_scale: Vec<f64> = grid.axes[c]
            .spans()
            .iter()
            .map(|s| 1.0 / (props.density * s))
            .collect();
        let accel = props.acceleration[c];
        let (u, u_old) = (&state.velocity[c].data, &state.previous_velocity[c].data);
        let (n_now, n_old) = (&advection[c].data, &state.previous_advection[c].data);
        let os = SharedMut::new(&mut out.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = pressure.index(0, j, k);
                for i in lo..=hi {
                    let n = row + i;
                    let value = -(a1 * u[n] + a2 * u_old[n]) / dt
                        - (b0 * n_now[n] + b1 * n_old[n])
                        - grad_scale[[i, j, k][c]] * (pressure.data[n + stride] - pressure.data[n])
                        + accel;
                    // SAFETY: each row task writes only its own row.
                    unsafe { os.set(n, value) };
                }
            },
        );
    }
}
