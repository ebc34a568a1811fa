//! Linear solvers: one geometric multigrid engine, generic over its operator.
//!
//! The engine (`multigrid`) knows only the V-cycle; an operator supplies, per level, its
//! residual, smoother, coarsest-level solve and inter-grid transfers. `stencil` provides the
//! constant-coefficient operator $\sigma x - \kappa \nabla_h^2 x$ used for the pressure Poisson
//! equation ($\sigma = 0$) and the Newtonian implicit viscous (Helmholtz) solve; `diffusion` the
//! variable-coefficient operator $\sigma x - \nabla\cdot(k\nabla x)$ whose V-cycles
//! precondition the conjugate-gradient solve (`conjugate_gradient`) of the coupled
//! variable-viscosity problem, or its BiCGStab solve (`bicgstab`) where an outflow face makes it
//! nonsymmetric; `krylov` holds what the two share. `gmres` solves the small nonsymmetric systems on the immersed
//! boundary's markers.

mod bicgstab;
mod conjugate_gradient;
mod diffusion;
mod gmres;
mod hierarchy;
mod krylov;
mod multigrid;
mod stencil;
mod transfer;

pub use bicgstab::{bicgstab, BiCgStabWork};
pub use conjugate_gradient::{conjugate_gradient, KrylovWork};
pub use diffusion::DiffusionOperator;
pub use gmres::{gmres, GmresSettings, GmresStats};
pub use hierarchy::{coarsening_sequence, AxisMerge, LevelGeometry};
pub use krylov::{max_abs, weighted_dot, KrylovSystem};
pub use multigrid::{
    symmetric_cycles_from_zero, symmetric_cycles_from_zero_near, Multigrid, MultigridOperator,
    MultigridSettings, SolveStats, SweepOrder, Window,
};
pub use stencil::{dirichlet_wall_slope, dirichlet_wall_source, AxisBc, StencilOperator};
pub use transfer::AxisTransfer;
