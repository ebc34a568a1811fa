//! Pressure projection.
//!
//! Given the predicted velocity $u^*$, solve for the pressure increment $\phi$ [Pa]
//!
//! $$\nabla_h^2 \phi = \frac{\alpha_0 \rho}{\Delta t}\, \nabla_h\cdot u^*,
//!   \qquad u^{n+1} = u^* - \frac{\Delta t}{\alpha_0 \rho} \nabla_h \phi,$$
//!
//! with $\partial\phi/\partial n = 0$ at walls, so that $\nabla_h\cdot u^{n+1} = 0$ to the solver
//! tolerance. Since $\nabla_h\cdot u^{n+1} = (\Delta t/\alpha_0\rho)\, r$ for the Poisson residual
//! $r$, the tolerance is stated physically, $\max|\nabla\cdot u^{n+1}|\,\Delta t \le \epsilon$, and
//! becomes $\max|r| \le \epsilon\, \alpha_0 \rho / \Delta t^2$.

use crate::grid::{wrap_periodic, Boundary, Field, Grid};
use crate::parallel::{for_each_row, SharedMut};
use crate::solvers::{
    dirichlet_wall_slope, AxisBc, Multigrid, MultigridSettings, SolveStats, StencilOperator,
};

use super::divergence_field;

/// The pressure Poisson operator, its multigrid workspace and the last increment.
#[derive(Debug, Clone)]
pub struct Projection {
    operator: StencilOperator,
    multigrid: Multigrid,
    /// The last pressure increment $\phi$ [Pa].
    pub increment: Field,
    /// The divergence of the last predicted velocity, $\nabla\cdot u^*$ [1/s].
    pub predicted_divergence: Field,
    rhs: Field,
    /// $\epsilon$ in $\max|\nabla\cdot u|\,\Delta t \le \epsilon$.
    pub tolerance: f64,
}

impl Projection {
    pub fn new(grid: &Grid, tolerance: f64, max_cycles: usize) -> Self {
        let layout = grid.cell_layout();
        let bc = std::array::from_fn(|a| {
            std::array::from_fn(|side| match grid.boundaries[a][side] {
                Boundary::Periodic => AxisBc::Periodic,
                Boundary::Outflow => AxisBc::Dirichlet,
                _ => AxisBc::Neumann,
            })
        });
        // A = -∇²: σ = 0, κ = 1.
        let operator = StencilOperator::new(layout, &grid.axes, bc, 0.0, 1.0);
        let settings = MultigridSettings {
            max_cycles,
            ..MultigridSettings::default()
        };
        let multigrid = Multigrid::new(&operator, settings);
        Projection {
            operator,
            multigrid,
            increment: Field::zeros(grid.cells),
            predicted_divergence: Field::zeros(grid.cells),
            rhs: Field::zeros(grid.cells),
            tolerance,
        }
    }

    /// Bytes of storage (fields and multigrid workspace).
    pub fn bytes(&self) -> usize {
        self.multigrid.bytes()
            + self.increment.bytes()
            + self.predicted_divergence.bytes()
            + self.rhs.bytes()
    }

    /// Projects `velocity` onto divergence-free fields; `alpha0` is the BDF coefficient of
    /// $u^{n+1}$ and `density` $\rho$. The solve starts from the previous increment, which
    /// changes little from step to step.
    pub fn project(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        dt: f64,
        alpha0: f64,
        density: f64,
    ) -> SolveStats {
        // The divergence reads one face beyond the unknowns along each periodic axis.
        for (c, field) in velocity.iter_mut().enumerate() {
            wrap_periodic(field, &grid.face_layout(c));
        }
        divergence_field(grid, velocity, &mut self.predicted_divergence);
        // -∇²φ = -(α0 ρ / Δt) ∇·u*
        let scale = -alpha0 * density / dt;
        for (r, d) in self
            .rhs
            .data
            .iter_mut()
            .zip(&self.predicted_divergence.data)
        {
            *r = scale * d;
        }
        let residual_tolerance = self.tolerance * alpha0 * density / (dt * dt);
        let stats = self.multigrid.solve(
            &self.operator,
            &mut self.increment,
            &mut self.rhs,
            residual_tolerance,
        );
        wrap_periodic(&mut self.increment, self.operator.layout());
        subtract_gradient(grid, &self.increment, dt / (alpha0 * density), velocity);
        correct_outflow(grid, &self.increment, dt / (alpha0 * density), velocity);
        stats
    }
}

/// $u_c \leftarrow u_c - s\, \partial_c \phi$ on every component's unknown faces.
pub fn subtract_gradient(grid: &Grid, phi: &Field, scale: f64, velocity: &mut [Field; 3]) {
    for (c, field) in velocity.iter_mut().enumerate() {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let stride = phi.stride(c);
        // scale/s_f by padded index along c.
        let factor: Vec<f64> = grid.axes[c].spans().iter().map(|s| scale / s).collect();
        let fs = SharedMut::new(&mut field.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = phi.index(0, j, k);
                for i in lo..=hi {
                    let n = row + i;
                    let f = factor[[i, j, k][c]];
                    // SAFETY: each row task writes only its own row.
                    unsafe { fs.set(n, fs.get(n) - f * (phi.data[n + stride] - phi.data[n])) };
                }
            },
        );
    }
}

/// Subtracts `scale` times the gradient of `phi` from the normal velocity on each outflow face,
/// where $\phi = 0$: the slope there of the parabola through the face and the two centres inside
/// (the flux of the Poisson operator's Dirichlet closure), so that the cells next to the face are
/// divergence-free too.
pub fn correct_outflow(grid: &Grid, phi: &Field, scale: f64, velocity: &mut [Field; 3]) {
    for axis in 0..3 {
        let n = grid.cells[axis];
        for side in 0..2 {
            if grid.boundaries[axis][side] != Boundary::Outflow {
                continue;
            }
            let (b, c) = dirichlet_wall_slope(&grid.axes[axis], side);
            let (face, first, second, sign) = if side == 0 {
                (0, 1, 2, 1.0)
            } else {
                (n, n, n - 1, -1.0)
            };
            let field = &mut velocity[axis];
            let dims = field.dims;
            let mut index = [0usize; 3];
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for q in 1..dims[v] - 1 {
                for p in 1..dims[u] - 1 {
                    index[u] = p;
                    index[v] = q;
                    let at = |m: usize, index: &mut [usize; 3]| {
                        index[axis] = m;
                        phi.index(index[0], index[1], index[2])
                    };
                    let (one, two, target) = (
                        at(first, &mut index),
                        at(second, &mut index),
                        at(face, &mut index),
                    );
                    let gradient = sign * (b * phi.data[one] - c * phi.data[two]);
                    field.data[target] -= scale * gradient;
                }
            }
        }
    }
}
