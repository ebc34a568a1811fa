//! The incompressible Navier–Stokes solver on the MAC grid,
//!
//! $$\partial_t \mathbf u + \nabla\cdot(\mathbf u \mathbf u) = -\nabla p/\rho + \nu \nabla^2 \mathbf u
//!   + \mathbf a, \qquad \nabla\cdot\mathbf u = 0,$$
//!
//! advanced by the semi-implicit SBDF2 scheme (BDF2 for the viscous term, second-order
//! extrapolation of the explicit advection) with an incremental, rotational pressure projection.
//! One file per operation, called from `step` in algorithm order.

mod advection;
mod diagnostics;
mod projection;
mod step;
mod timestep;
mod viscous;

pub use advection::advection;
pub use diagnostics::{
    cfl_number, divergence_field, kinetic_energy, max_divergence, max_speed_per_axis,
};
pub use projection::Projection;
pub use step::{
    Bdf2, FluidProperties, FluidSolver, FluidState, PhaseSeconds, SolverSettings, StepStats,
};
pub use timestep::cfl_time_step;
pub use viscous::Viscous;
