//! Linear solvers: one geometric multigrid engine, generic over its operator.
//!
//! The engine (`multigrid`) knows only the V-cycle; an operator supplies, per level, its
//! residual, smoother, coarsest-level solve and inter-grid transfers. `stencil` provides the
//! constant-coefficient operator $\sigma x - \kappa \nabla_h^2 x$ used for the pressure Poisson
//! equation ($\sigma = 0$) and the implicit viscous (Helmholtz) solve.

mod hierarchy;
mod multigrid;
mod stencil;
mod transfer;

pub use hierarchy::coarsening_sequence;
pub use multigrid::{Multigrid, MultigridOperator, MultigridSettings, SolveStats};
pub use stencil::{AxisBc, StencilOperator, WALL_SOURCE_FACTOR};
pub use transfer::AxisTransfer;
