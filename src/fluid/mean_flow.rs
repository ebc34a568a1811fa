//! A mean flow through a periodic box, held by the mean pressure gradient. A step is driven by
//! the uniform body acceleration $a^{n}$ of the step before; after it the velocity along the
//! flow axis is shifted uniformly so that the mean velocity of the fluid outside the spheres is
//! $U$,
//!
//! $$\delta = \Big[(1-\phi)\,U + \tfrac{1}{L^3}\sum_p V_p U_{p}\Big] - \bar u, \qquad
//!   u \leftarrow u + \delta, \qquad a^{n+1} = a^n + \delta/\Delta t,$$
//!
//! with $\bar u$ the mean over the grid (fictitious fluid inside the spheres included, moving
//! with them) and $\phi$ the solid volume fraction. A uniform shift is divergence-free and
//! untouched by the viscous operator on a periodic axis, so it is exactly the impulse of a uniform
//! body force $\delta/\Delta t$ over the step, and $a^{n+1}$ is the mean pressure gradient
//! $-\nabla\bar p = \rho_f a$ that the step needed. At a steady state $\delta = 0$: the
//! shift, which the spheres' forcing does not see, vanishes. A sphere held in the box feels
//! the gradient as a buoyancy-like force $\rho_f V_p a$ besides its drag.

use crate::grid::{Field, Grid};

/// The mean flow to hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanFlow {
    /// $U$ [m/s], along one periodic axis.
    pub velocity: [f64; 3],
    pub axis: usize,
}

impl MeanFlow {
    /// Shifts `velocity` so that the fluid outside spheres of total volume `solid` [m³] and
    /// momentum-weighted volume `solid_motion` $= \sum_p V_p U_p$ along the axis [m⁴/s] moves at
    /// $U$ on average; returns the shift's acceleration $\delta/\Delta t$ [m/s²] over a step of
    /// `dt`.
    pub fn hold(
        &self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        solid: f64,
        solid_motion: f64,
        dt: f64,
    ) -> f64 {
        let volume = grid.domain_volume();
        let target = (1.0 - solid / volume) * self.velocity[self.axis] + solid_motion / volume;
        let mean = super::mean_velocity(grid, velocity)[self.axis];
        let shift = target - mean;
        velocity[self.axis]
            .data
            .iter_mut()
            .for_each(|u| *u += shift);
        shift / dt
    }

    /// Fills `velocity` with the uniform flow $U$.
    pub fn fill(&self, velocity: &mut [Field; 3]) {
        velocity[self.axis].fill(self.velocity[self.axis]);
    }
}
