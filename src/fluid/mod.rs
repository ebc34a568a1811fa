//! The incompressible Navier–Stokes solver on the MAC grid,
//!
//! $$\partial_t \mathbf u + \nabla\cdot(\mathbf u \mathbf u) = -\nabla p/\rho +
//!   \frac1\rho\nabla\cdot\big(2\mu(\dot\gamma)\,\mathbf D\big) + \mathbf a, \qquad
//!   \nabla\cdot\mathbf u = 0,$$
//!
//! advanced by the semi-implicit SBDF2 scheme (BDF2 for the viscous term, second-order
//! extrapolation of the explicit advection) with an incremental, rotational pressure projection.
//! One file per operation, called from `step` in algorithm order.

mod advection;
mod coupled_viscous;
mod diagnostics;
mod fringe;
mod immersed;
mod mean_flow;
mod projection;
mod step;
mod strain_rate;
mod timestep;
mod viscous;
mod yield_diagnostics;

pub use advection::advection;
pub use coupled_viscous::CoupledViscous;
pub use diagnostics::{
    cfl_number, divergence_field, kinetic_energy, max_divergence, max_speed_per_axis, mean_velocity,
};
pub use fringe::UniformStream;
pub use immersed::{Both, ImmersedForcing, NoForcing, ViscousResponse};
pub use mean_flow::MeanFlow;
pub use projection::Projection;
pub use step::{
    Bdf2, FluidProperties, FluidSolver, FluidState, PhaseSeconds, SolverSettings, StepStats,
};
pub use strain_rate::{centre_box, edge_axes, edge_box, edge_layout, StaggeredScalar, StrainRate};
pub use timestep::{
    cfl_time_step, stability_number, time_step, StepLimit, STABILITY_NUMBER, STABILITY_NUMBER_BOUND,
};
pub use viscous::Viscous;
pub use yield_diagnostics::{YieldDiagnostics, YieldSummary};
