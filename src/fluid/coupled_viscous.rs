//! The implicit viscous solve of a generalised Newtonian fluid, all three components coupled:
//!
//! $$\frac{\alpha_0}{\Delta t}\,\mathbf u - \nabla_h\cdot\big(2\nu\,\mathbf D_h(\mathbf u)\big)
//!   = \mathbf b, \qquad \nu = \mu(\dot\gamma)/\rho,$$
//!
//! with $\mathbf D_h$ the discrete strain rate of `strain_rate` and $\nu$ at the centres (normal
//! stresses) and edges (shear stresses). The row of $u_c$ is
//! $\sigma u_c - \delta_c(2\nu D_{cc})/s_c - \sum_{a\ne c} \delta_a(2\nu D_{ca})/w_a$, with $s_c$
//! the span between the centres on either side of the node and $w_a$ the cell's width ($h$ on
//! a uniform axis): the stresses' net flux through the control volume, divided by it. On a
//! stretched grid the operator is therefore symmetric in the control-volume inner product
//! (`grid::ControlVolumes`), not in the plain one, and conjugate gradients uses that product.
//! The viscosity is lagged: it is evaluated once per step from $\tfrac12(u^n + u^{n-1})$, which
//! makes the problem linear, symmetric and positive definite; a steady state satisfies the
//! nonlinear law exactly. The average matters: the lagged-viscosity (Picard) map of a
//! regularised yield-stress law can have a period-two cycle, which the average removes. Lagging
//! at $u^n$ locks into that cycle (HB Poiseuille, $n = 1.5$, $y_0/h = 0.2$, $\Delta t = 0.1$),
//! and at the extrapolation $2u^n - u^{n-1}$ amplifies it until it diverges ($\Delta t = 1$).
//! The lag is first order in $\Delta t$, in the viscosity only.
//!
//! Walls: the residual $\mathbf b - A\mathbf u_0$ is formed with the quadratic no-slip ghost
//! (wall shear rate $(9u_1 - u_2 - 8u_w)/(3h)$, exact for parabolas, as in the Newtonian solve),
//! but the correction is solved with the linear ghost $-e_1$ (wall shear $2e_1/h$), because the
//! quadratic closure is not symmetric once $\mu$ varies along the wall. This is one step of
//! defect correction per time step: the iteration matrix $A_\text{lin}^{-1}(A_\text{lin} -
//! A_\text{quad})$ lives on the wall rows only and has a spectral radius well below one, and a
//! steady state satisfies the second-order closure exactly. (With the linear closure alone the
//! wall half-cell integrates the shear rate to first order, an error of $h^2\dot\gamma'_w/8$
//! in every velocity: 1.2 % of the plug velocity for $n = 0.5$, plug fraction 0.5, 32 cells.)
//!
//! An outflow face's normal component is not an unknown: it is tied to the last unknown inside
//! the operator (its zero gradient $\partial u_n/\partial n = 0$, the residual and every
//! correction alike), and set equal to it after the solve (`grid::extrapolate_outflow`). So no
//! normal stress passes between the two, and the shear stress on the face,
//! $\nu\,\partial_t u_n$ with the zero-gradient tangential ghosts, takes the iterate's own
//! normal velocity. Taking it from the step before is an explicit viscous coupling at
//! $\nu\Delta t/h^2$: a developing Herschel–Bulkley channel never settled at its outflow face
//! that way. The tie costs the symmetry: a tangential component's last row takes the face shear
//! of the last normal unknowns, whose rows do not take it back.
//!
//! The solve is conjugate gradients, or BiCGStab where an outflow face makes the operator
//! nonsymmetric, preconditioned component by component by one V-cycle of the diagonal block
//! $\sigma u_c - \partial_c(2\nu\,\partial_c u_c) - \sum_{a\ne c} \partial_a(\nu\,\partial_a u_c)$
//! (`solvers::DiffusionOperator`, with the outflow face's zero gradient), which by Korn's
//! inequality is spectrally equivalent to the symmetric coupled operator with a constant
//! independent of the contrast.
//!
//! The immersed forcing takes the solve's response to a marker force from one V-cycle of these
//! blocks too (`fluid::ViscousResponse`), scaled by [`RESPONSE_SCALE`] $= 3$. At constant
//! $\nu$ the coupled operator is $\sigma - \nu\nabla^2$ on the divergence-free fields that the
//! projection leaves, while the block of $u_c$ has the symbol $\sigma + \nu(|\mathbf k|^2 +
//! k_c^2)$: it answers a force with between ½ and 1 of the velocity. The marker forces, corrected
//! through that answer and carried from step to step, then converge by factors $1 - \lambda$
//! with $\lambda \in [1, 2]$ at large $\nu\Delta t/h^2$: down to $-1$, where a towed
//! Herschel–Bulkley sphere's drag alternated by ±5 % at the stability step limit and settled into
//! a cycle of ±0.4 % (docs/VALIDATION.md). The scale maps $\lambda$ into $[1/3, 2/3]$, factors
//! in $[1/3, 2/3]$: the corrected forces never overshoot at constant $\nu$, and where one V-cycle
//! answers with less than its block's inverse would (a viscosity contrast of $10^4$–$10^6$ across
//! the yield surface), $\lambda$ may reach 6 before a factor reaches $-1$. Each scale was raised
//! where the one before let a mode through: at 3/2 (factors within ±1/3 at constant $\nu$) a
//! Bingham sphere at 16 cells per diameter alternated by ±0.25 % between steps for 200 steps (at
//! 2 it was steady in 58); at 2 a Bingham sphere at Bi 1000 and 32 cells per diameter burst
//! from step 37 (the largest speed, inside the sphere, from 2.3 to 7 times the stream's) and
//! diverged at step 60; at 3 it was steady in 67. The Laplacian
//! form $\sigma u_c - \sum_a \partial_a(\nu\,\partial_a u_c)$,
//! exact there at constant $\nu$, removed the cycle too but let a velocity grow by 1.6 a step in
//! the unbounded case at 16 cells per diameter; as the solve's preconditioner it took 196 CG
//! iterations in a step of `bingham_contrast_1e6` (76 with the diagonal block).

use super::strain_rate::{centre_box, edge_box, StaggeredScalar, StrainRate};
use super::{SolverSettings, ViscousResponse};
use crate::grid::{
    extrapolate_outflow, fill_velocity_ghosts, fill_velocity_ghosts_with, wrap_periodic, Boundary,
    Centring, ControlVolumes, Field, Grid, Layout, WallGhost,
};
use crate::parallel::{for_each_indexed_point, SharedMut};
use crate::rheology::{Rheology, ViscosityLaw};
use crate::solvers::{
    bicgstab, conjugate_gradient, max_abs, symmetric_cycles_from_zero,
    symmetric_cycles_from_zero_near, weighted_dot, AxisBc, BiCgStabWork, DiffusionOperator,
    KrylovSystem, KrylovWork, Multigrid, MultigridSettings, SolveStats, Window,
};

/// The factor on the diagonal blocks' V-cycle as the forcing's response (module doc).
pub const RESPONSE_SCALE: f64 = 3.0;

/// Operators, preconditioners and work arrays of the coupled solve.
#[derive(Debug, Clone)]
pub struct CoupledViscous {
    rheology: Rheology,
    density: f64,
    /// The grid with every wall at rest: the ghosts of a correction.
    homogeneous: Grid,
    layouts: [Layout; 3],
    /// The unknowns' control volumes on a stretched grid: CG's inner product.
    volumes: Option<ControlVolumes>,
    strain: StrainRate,
    /// $2\nu = 2\mu/\rho$ at centres and edges [m²/s].
    twice_nu: StaggeredScalar,
    preconditioners: [DiffusionOperator; 3],
    multigrid: [Multigrid; 3],
    residual: [Field; 3],
    krylov: Krylov,
    /// Relative tolerance: $\max|r/A_{pp}| \le \epsilon \max(|u_0|, |b/A_{pp}|)$.
    pub tolerance: f64,
    /// The inexact solve of a path to a steady state: the solve also stops once
    /// $\max|r/A_{pp}|$ has fallen to this fraction of its initial value (`SolverSettings`).
    pub reduction: Option<f64>,
    pub max_iterations: usize,
    /// What the first step lags the viscosity from instead of the initial velocity (the
    /// midpoint of a previous try of it, `Simulation::step`).
    pub first_lag: Option<[Field; 3]>,
}

/// The Krylov method of the solve and its work vectors: CG while the operator is symmetric,
/// BiCGStab once an outflow face ties a normal velocity to its last unknown.
#[derive(Debug, Clone)]
enum Krylov {
    ConjugateGradient(Box<KrylovWork>),
    BiCgStab(Box<BiCgStabWork>),
}

impl Krylov {
    fn for_grid(grid: &Grid) -> Self {
        let outflow = grid
            .boundaries
            .iter()
            .flatten()
            .any(|b| *b == Boundary::Outflow);
        if outflow {
            Krylov::BiCgStab(Box::new(BiCgStabWork::new(grid.cells)))
        } else {
            Krylov::ConjugateGradient(Box::new(KrylovWork::new(grid.cells)))
        }
    }

    fn bytes(&self) -> usize {
        match self {
            Krylov::ConjugateGradient(work) => work.bytes(),
            Krylov::BiCgStab(work) => work.bytes(),
        }
    }
}

impl CoupledViscous {
    pub fn new(grid: &Grid, rheology: Rheology, density: f64, settings: &SolverSettings) -> Self {
        let mut homogeneous = grid.clone();
        for side in homogeneous.boundaries.iter_mut().flatten() {
            if let Boundary::Wall { velocity } | Boundary::FreeStream { velocity } = side {
                *velocity = [0.0; 3];
            }
        }
        let layouts = std::array::from_fn(|c| grid.face_layout(c));
        let preconditioners: [DiffusionOperator; 3] = std::array::from_fn(|c| {
            let layout: Layout = layouts[c];
            let bc = std::array::from_fn(|a| {
                std::array::from_fn(
                    |side| match (grid.boundaries[a][side], layout.centring[a]) {
                        (Boundary::Periodic, _) => AxisBc::Periodic,
                        (Boundary::Outflow, Centring::Node) => AxisBc::Neumann,
                        (_, Centring::Node)
                        | (Boundary::Wall { .. } | Boundary::FreeStream { .. }, Centring::Cell) => {
                            AxisBc::Dirichlet
                        }
                        (Boundary::FreeSlip | Boundary::Outflow, Centring::Cell) => AxisBc::Neumann,
                    },
                )
            });
            DiffusionOperator::new(layout, &grid.axes, bc)
        });
        let multigrid = std::array::from_fn(|c| {
            Multigrid::new(
                &preconditioners[c],
                MultigridSettings {
                    symmetric: true,
                    ..MultigridSettings::default()
                },
            )
        });
        let zero = || std::array::from_fn(|_| Field::zeros(grid.cells));
        CoupledViscous {
            rheology,
            density,
            homogeneous,
            layouts,
            volumes: ControlVolumes::of_velocity(grid),
            strain: StrainRate::new(grid),
            twice_nu: StaggeredScalar::new(grid),
            preconditioners,
            multigrid,
            residual: zero(),
            krylov: Krylov::for_grid(grid),
            tolerance: settings.viscous_tolerance,
            reduction: settings.viscous_reduction,
            max_iterations: settings.max_iterations,
            first_lag: None,
        }
    }

    pub fn bytes(&self) -> usize {
        self.strain.bytes()
            + self.volumes.as_ref().map_or(0, ControlVolumes::bytes)
            + self.twice_nu.bytes()
            + self
                .preconditioners
                .iter()
                .map(|p| p.bytes())
                .sum::<usize>()
            + self.multigrid.iter().map(Multigrid::bytes).sum::<usize>()
            + self.residual.iter().map(Field::bytes).sum::<usize>()
            + self.krylov.bytes()
    }

    /// The lagged dynamic viscosity at the cell centres [Pa s] of the last solve.
    pub fn centre_viscosity(&self, n: usize) -> f64 {
        0.5 * self.density * self.twice_nu.centre.data[n]
    }

    /// The least lagged kinematic viscosity $\nu = \mu/\rho$ [m²/s] over the cell centres and
    /// edges of the last [`CoupledViscous::lag_viscosity`]; `None` before the first.
    pub fn least_kinematic_viscosity(&self, grid: &Grid) -> Option<f64> {
        let mut least = f64::INFINITY;
        let boxes = std::iter::once((&self.twice_nu.centre, centre_box(grid)))
            .chain((0..3).map(|t| (&self.twice_nu.edges[t], edge_box(grid, t))));
        for (field, range) in boxes {
            for k in range[2].0..=range[2].1 {
                for j in range[1].0..=range[1].1 {
                    let row = field.index(0, j, k);
                    least = field.data[row + range[0].0..=row + range[0].1]
                        .iter()
                        .fold(least, |m, &v| m.min(v));
                }
            }
        }
        (least > 0.0 && least.is_finite()).then_some(0.5 * least)
    }

    /// Evaluates the lagged viscosity from $\tfrac12(u^n + u^{n-1})$, or on the first step
    /// (`previous` absent) from [`CoupledViscous::first_lag`] where set and $u^n$ alone
    /// otherwise; ghosts must be filled.
    pub fn lag_viscosity(
        &mut self,
        grid: &Grid,
        current: &[Field; 3],
        previous: Option<&[Field; 3]>,
    ) {
        // The residual array is free between solves: it holds the lagged velocity.
        let lagged = &mut self.residual;
        for c in 0..3 {
            match previous {
                Some(previous) => {
                    for ((l, a), b) in lagged[c]
                        .data
                        .iter_mut()
                        .zip(&current[c].data)
                        .zip(&previous[c].data)
                    {
                        *l = 0.5 * (a + b);
                    }
                }
                None => {
                    let first = self.first_lag.as_ref().map_or(&current[c], |lag| &lag[c]);
                    lagged[c].data.copy_from_slice(&first.data);
                }
            }
        }
        self.strain.compute(grid, &self.residual);
        self.strain.magnitude(grid, &mut self.twice_nu);
        let (law, factor) = (self.rheology, 2.0 / self.density);
        self.twice_nu
            .map_in_place(|rate| factor * law.apparent_viscosity(rate));
        wrap_periodic(&mut self.twice_nu.centre, &grid.cell_layout());
    }

    /// Solves for `velocity` from the initial guess it holds, with $\sigma = \alpha_0/\Delta t$
    /// and the viscosity of the last [`CoupledViscous::lag_viscosity`].
    pub fn solve(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        rhs: &[Field; 3],
        sigma: f64,
    ) -> SolveStats {
        for (c, preconditioner) in self.preconditioners.iter_mut().enumerate() {
            for a in 0..3 {
                let source = if a == c {
                    &self.twice_nu.centre
                } else {
                    &self.twice_nu.edges[3 - a - c]
                };
                let scale = if a == c { 1.0 } else { 0.5 };
                let target = preconditioner.coefficients_mut(a);
                target
                    .data
                    .iter_mut()
                    .zip(&source.data)
                    .for_each(|(t, s)| *t = scale * s);
            }
            preconditioner.assemble(sigma);
        }

        // r = b - A u0 with the second-order wall closure and the walls' own velocities.
        apply_operator(
            grid,
            WallGhost::Quadratic,
            &self.layouts,
            &mut self.strain,
            &self.twice_nu,
            sigma,
            velocity,
            &mut self.residual,
        );
        for (r, b) in self.residual.iter_mut().zip(rhs) {
            for (r, b) in r.data.iter_mut().zip(&b.data) {
                *r = b - *r;
            }
        }
        // Convergence is judged on the Jacobi-scaled residual max|r/A_pp| [m/s], relative to
        // the velocity scale max(|u0|, |b/A_pp|). An unscaled max|r| cannot reach 1e-8 at a
        // contrast of 10⁶: round-off in the stiff region alone is ε max|A_pp u|.
        let scale = self
            .preconditioners
            .iter()
            .zip(rhs)
            .map(|(p, b)| p.max_scaled(b))
            .fold(max_abs(&self.layouts, velocity), f64::max);
        let mut tolerance = (self.tolerance * scale).max(f64::MIN_POSITIVE);
        if let Some(reduction) = self.reduction {
            let initial = self
                .preconditioners
                .iter()
                .zip(&self.residual)
                .map(|(p, r)| p.max_scaled(r))
                .fold(0.0, f64::max);
            tolerance = tolerance.max(reduction * initial);
        }
        let mut system = CoupledSystem {
            grid: &self.homogeneous,
            layouts: &self.layouts,
            volumes: self.volumes.as_ref(),
            strain: &mut self.strain,
            twice_nu: &self.twice_nu,
            sigma,
            preconditioners: &self.preconditioners,
            multigrid: &mut self.multigrid,
        };
        let (residual, limit) = (&mut self.residual, self.max_iterations);
        let stats = match &mut self.krylov {
            Krylov::ConjugateGradient(work) => {
                conjugate_gradient(&mut system, velocity, residual, work, tolerance, limit)
            }
            Krylov::BiCgStab(work) => {
                bicgstab(&mut system, velocity, residual, work, tolerance, limit)
            }
        };
        fill_velocity_ghosts(grid, velocity);
        stats
    }
}

/// One symmetric V-cycle per component of the diagonal blocks of the last
/// [`CoupledViscous::solve`] (its preconditioner, with its $\sigma$ and viscosity), times
/// [`RESPONSE_SCALE`]: spectrally equivalent to the coupled $H^{-1}$ at any viscosity contrast.
impl ViscousResponse for CoupledViscous {
    fn respond(&mut self, force: &[Field; 3], response: &mut [Field; 3]) {
        symmetric_cycles_from_zero(&mut self.multigrid, &self.preconditioners, force, response);
        for field in response.iter_mut() {
            field.data.iter_mut().for_each(|v| *v *= RESPONSE_SCALE);
        }
    }

    fn respond_near(&mut self, force: &[Field; 3], response: &mut [Field; 3], near: &[Window; 3]) {
        symmetric_cycles_from_zero_near(
            &mut self.multigrid,
            &self.preconditioners,
            force,
            response,
            near,
        );
        for (field, window) in response.iter_mut().zip(near) {
            for k in window[2].0..=window[2].1 {
                for j in window[1].0..=window[1].1 {
                    let row = field.index(0, j, k);
                    field.data[row + window[0].0..=row + window[0].1]
                        .iter_mut()
                        .for_each(|v| *v *= RESPONSE_SCALE);
                }
            }
        }
    }
}

/// `out = σ v − ∇·(2ν D(v))` on the unknowns, with `v`'s outflow faces tied to their last
/// unknowns and its ghosts filled for `grid`'s walls by the given closure.
#[allow(clippy::too_many_arguments)]
fn apply_operator(
    grid: &Grid,
    closure: WallGhost,
    layouts: &[Layout; 3],
    strain: &mut StrainRate,
    twice_nu: &StaggeredScalar,
    sigma: f64,
    v: &mut [Field; 3],
    out: &mut [Field; 3],
) {
    extrapolate_outflow(grid, v);
    fill_velocity_ghosts_with(grid, v, closure);
    strain.compute_components(grid, v, Some(twice_nu));
    let cell_layout = grid.cell_layout();
    for normal in &mut strain.normal {
        wrap_periodic(normal, &cell_layout);
    }
    let dims = v[0].dims;
    let s = [1, dims[0], dims[0] * dims[1]];
    let axes = &grid.axes;
    for c in 0..3 {
        let (u, normal) = (&v[c].data, &strain.normal[c].data);
        let shears: [(usize, &[f64]); 2] = {
            let others = [(c + 1) % 3, (c + 2) % 3];
            others.map(|a| (a, strain.shear[3 - a - c].data.as_slice()))
        };
        let os = SharedMut::new(&mut out[c].data);
        // Divided by the control lengths: the span across the node along c, the widths of the
        // cell along the others.
        for_each_indexed_point(dims, layouts[c].range, |n, index| {
            let mut divergence = (normal[n + s[c]] - normal[n]) * axes[c].inverse_span(index[c]);
            for (a, shear) in shears {
                divergence += (shear[n] - shear[n - s[a]]) * axes[a].inverse_width(index[a]);
            }
            // SAFETY: every point is written by exactly one task.
            unsafe { os.set(n, sigma * u[n] - divergence) };
        });
    }
}

/// The coupled operator with homogeneous walls and its block preconditioner, for CG.
struct CoupledSystem<'a> {
    grid: &'a Grid,
    layouts: &'a [Layout; 3],
    volumes: Option<&'a ControlVolumes>,
    strain: &'a mut StrainRate,
    twice_nu: &'a StaggeredScalar,
    sigma: f64,
    preconditioners: &'a [DiffusionOperator; 3],
    multigrid: &'a mut [Multigrid; 3],
}

impl KrylovSystem for CoupledSystem<'_> {
    fn layouts(&self) -> &[Layout; 3] {
        self.layouts
    }

    fn apply(&mut self, p: &mut [Field; 3], q: &mut [Field; 3]) {
        apply_operator(
            self.grid,
            WallGhost::Linear,
            self.layouts,
            self.strain,
            self.twice_nu,
            self.sigma,
            p,
            q,
        );
    }

    fn norm(&self, r: &[Field; 3]) -> f64 {
        self.preconditioners
            .iter()
            .zip(r)
            .map(|(p, r)| p.max_scaled(r))
            .fold(0.0, f64::max)
    }

    fn inner(&self, a: &[Field; 3], b: &[Field; 3]) -> f64 {
        weighted_dot(self.layouts, self.volumes, a, b)
    }

    fn precondition(&mut self, r: &[Field; 3], z: &mut [Field; 3]) {
        for c in 0..3 {
            z[c].fill(0.0);
            self.multigrid[c].cycle(&self.preconditioners[c], &mut z[c], &r[c]);
        }
    }
}
