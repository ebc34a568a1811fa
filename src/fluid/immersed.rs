//! The hook through which an immersed boundary forces the fluid inside one step.
//!
//! With the predictor $u^*$ from the viscous solve of
//! $\frac{\alpha_0 u^* + \dots}{\Delta t} = \dots + \mathbf f^\text{est}$ and the projection that
//! follows, a direct-forcing method acts twice: it adds an estimate $\mathbf f^\text{est}$ of its
//! force density to the right-hand side before the viscous solve (`predict`), and it corrects
//! the predictor, $u^{**} = u^* + \tau\,\Delta\mathbf f$ with $\tau = \Delta t/\alpha_0$, so that
//! the velocity at its markers is the prescribed one (`correct`). The projection then acts on
//! $u^{**}$.

use crate::grid::{Field, Grid};

/// A body force that depends on the flow it forces (an immersed boundary).
pub trait ImmersedForcing {
    /// Moves the pressure of the last step with the boundary, where it moves: `moved` holds a
    /// copy of `pressure` $p^n$ on entry and the predictor's pressure $p^\sharp$ on exit.
    fn move_pressure(&self, _grid: &Grid, _pressure: &Field, _moved: &mut Field) {}
    /// Adds the force-density estimate [m/s²] to the right-hand side of each component.
    fn predict(&mut self, grid: &Grid, rhs: &mut [Field; 3]);
    /// Corrects the predicted velocity in place (ghosts filled on entry) in a step of `dt`
    /// [s] whose forcing scale is `tau` = Δt/α₀ [s].
    fn correct(&mut self, grid: &Grid, velocity: &mut [Field; 3], dt: f64, tau: f64);
}

/// No immersed boundary.
pub struct NoForcing;

impl ImmersedForcing for NoForcing {
    fn predict(&mut self, _: &Grid, _: &mut [Field; 3]) {}
    fn correct(&mut self, _: &Grid, _: &mut [Field; 3], _: f64, _: f64) {}
}

/// Two forcings in turn: `.0` predicts and corrects before `.1` (a fringe, then the immersed
/// spheres, so that the spheres' no-slip condition is the last word on the predictor).
pub struct Both<'a>(
    pub &'a mut dyn ImmersedForcing,
    pub &'a mut dyn ImmersedForcing,
);

impl ImmersedForcing for Both<'_> {
    fn move_pressure(&self, grid: &Grid, pressure: &Field, moved: &mut Field) {
        self.0.move_pressure(grid, pressure, moved);
        self.1.move_pressure(grid, pressure, moved);
    }

    fn predict(&mut self, grid: &Grid, rhs: &mut [Field; 3]) {
        self.0.predict(grid, rhs);
        self.1.predict(grid, rhs);
    }

    fn correct(&mut self, grid: &Grid, velocity: &mut [Field; 3], dt: f64, tau: f64) {
        self.0.correct(grid, velocity, dt, tau);
        self.1.correct(grid, velocity, dt, tau);
    }
}
