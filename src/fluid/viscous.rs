//! The implicit viscous solve, one Helmholtz problem per velocity component:
//!
//! $$\frac{\alpha_0}{\Delta t} u_c - \nu \nabla_h^2 u_c = b_c,$$
//!
//! solved by the multigrid engine with the stencil closures of `solvers::stencil`: no-slip walls
//! impose $u_c = u_{w,c}$ through a second-order ghost, whose wall source
//! $\nu\,\tfrac83 u_{w,c}/h^2$ is added to $b_c$ here; free-slip walls impose zero shear; the
//! wall-normal component is held at zero on the wall (at the stream's on a free-stream face).
//! On an outflow face the normal component's zero gradient is part of the operator: no flux
//! between the last unknown and the face, whose value is set equal to it after the solve
//! (`grid::extrapolate_outflow`). The time step never depends on $\nu$.

use super::{SolverSettings, ViscousResponse};
use crate::grid::{Boundary, Centring, Field, Grid};
use crate::solvers::{
    dirichlet_wall_source, symmetric_cycles_from_zero, symmetric_cycles_from_zero_near, AxisBc,
    Multigrid, MultigridSettings, SolveStats, StencilOperator, Window,
};

/// The three component operators and their workspaces.
#[derive(Debug, Clone)]
pub struct Viscous {
    operators: [StencilOperator; 3],
    multigrid: [Multigrid; 3],
    /// Relative tolerance: $\max|r| \le \epsilon \max|b|$.
    pub tolerance: f64,
    /// The inexact solve of a path to a steady state: each component's solve also stops once
    /// its residual has fallen to this fraction of its initial one (`SolverSettings`).
    pub reduction: Option<f64>,
}

impl Viscous {
    /// Operators for kinematic viscosity `nu` [m²/s].
    pub fn new(grid: &Grid, nu: f64, settings: &SolverSettings) -> Self {
        let operators: [StencilOperator; 3] = std::array::from_fn(|c| {
            let layout = grid.face_layout(c);
            let bc = std::array::from_fn(|a| {
                std::array::from_fn(
                    |side| match (grid.boundaries[a][side], layout.centring[a]) {
                        (Boundary::Periodic, _) => AxisBc::Periodic,
                        (Boundary::Outflow, Centring::Node) => AxisBc::Neumann,
                        (_, Centring::Node) => AxisBc::Dirichlet,
                        (Boundary::Wall { .. } | Boundary::FreeStream { .. }, Centring::Cell) => {
                            AxisBc::Dirichlet
                        }
                        (Boundary::FreeSlip | Boundary::Outflow, Centring::Cell) => AxisBc::Neumann,
                    },
                )
            });
            StencilOperator::new(layout, &grid.axes, bc, 1.0, nu)
        });
        let multigrid = std::array::from_fn(|c| {
            Multigrid::new(
                &operators[c],
                MultigridSettings {
                    max_cycles: settings.max_cycles,
                    ..MultigridSettings::default()
                },
            )
        });
        Viscous {
            operators,
            multigrid,
            tolerance: settings.viscous_tolerance,
            reduction: settings.viscous_reduction,
        }
    }

    /// Bytes of multigrid workspace.
    pub fn bytes(&self) -> usize {
        self.multigrid.iter().map(Multigrid::bytes).sum()
    }

    /// Solves for each component, from the initial guess in `velocity`, with $\sigma =
    /// \alpha_0/\Delta t$; `rhs` receives the wall sources.
    pub fn solve(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        rhs: &mut [Field; 3],
        sigma: f64,
    ) -> [SolveStats; 3] {
        std::array::from_fn(|c| {
            let operator = &mut self.operators[c];
            operator.set_sigma(sigma);
            add_wall_sources(grid, c, operator.kappa, &mut rhs[c]);
            let scale = rhs[c].data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let tolerance = (self.tolerance * scale).max(f64::MIN_POSITIVE);
            let reduction = self.reduction.unwrap_or(0.0);
            self.multigrid[c].solve_within(
                operator,
                &mut velocity[c],
                &mut rhs[c],
                tolerance,
                reduction,
            )
        })
    }
}

/// One symmetric V-cycle per component with the operators of the last [`Viscous::solve`]
/// (its $\sigma$): within about a tenth of $H^{-1}\mathbf f$.
impl ViscousResponse for Viscous {
    fn respond(&mut self, force: &[Field; 3], response: &mut [Field; 3]) {
        symmetric_cycles_from_zero(&mut self.multigrid, &self.operators, force, response);
    }

    fn respond_near(&mut self, force: &[Field; 3], response: &mut [Field; 3], near: &[Window; 3]) {
        symmetric_cycles_from_zero_near(
            &mut self.multigrid,
            &self.operators,
            force,
            response,
            near,
        );
    }
}

/// Adds $\kappa\,\tfrac83 u_{w,c}/h_a^2$ to the rows next to each moving no-slip wall.
fn add_wall_sources(grid: &Grid, c: usize, kappa: f64, rhs: &mut Field) {
    let layout = grid.face_layout(c);
    for a in (0..3).filter(|&a| a != c) {
        for side in 0..2 {
            let boundary = grid.boundaries[a][side];
            if !boundary.is_dirichlet() {
                continue;
            }
            let velocity = boundary.velocity();
            let source = kappa * dirichlet_wall_source(&grid.axes[a], side) * velocity[c];
            if source == 0.0 {
                continue;
            }
            let row = if side == 0 { 1 } else { grid.cells[a] };
            let mut ranges = layout.range;
            ranges[a] = (row, row);
            for k in ranges[2].0..=ranges[2].1 {
                for j in ranges[1].0..=ranges[1].1 {
                    for i in ranges[0].0..=ranges[0].1 {
                        let n = rhs.index(i, j, k);
                        rhs.data[n] += source;
                    }
                }
            }
        }
    }
}
