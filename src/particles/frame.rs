//! The sphere's frame: a grid that translates with one free sphere, so that however far the
//! sphere falls it stays in the grid's fine core.
//!
//! With $\mathbf V(t)$ the grid's velocity through the lab and $\mathbf x' = \mathbf x -
//! \int_0^t \mathbf V\,dt$ the position on the grid, the lab velocity $\mathbf u$ obeys, at a
//! fixed grid point,
//!
//! $$\rho\Big(\frac{\partial\mathbf u}{\partial t}\Big|_{\mathbf x'} +
//!   [(\mathbf u - \mathbf V)\cdot\nabla]\mathbf u\Big) = -\nabla p + \nabla\cdot\boldsymbol\tau
//!   + \rho\mathbf g,\qquad \nabla\cdot\mathbf u = 0,$$
//!
//! since $\partial_t|_{\mathbf x'} = \partial_t|_{\mathbf x} + \mathbf V\cdot\nabla$. This is
//! the accelerating frame's momentum equation written for $\mathbf u$ instead of the relative
//! velocity $\mathbf w = \mathbf u - \mathbf V$: substituting, $\rho(\partial_t\mathbf w +
//! \mathbf w\cdot\nabla\mathbf w) = -\nabla p + \nabla\cdot\boldsymbol\tau(\mathbf w) + \rho\mathbf
//! g - \rho\,d\mathbf V/dt$, the uniform acceleration $-\rho\,d\mathbf V/dt$ of the frame, with
//! the far field at $\mathbf w = -\mathbf V(t)$. Carried as $\mathbf u$, the far field is the
//! lab's fluid at rest ($\mathbf u = 0$ on the free-stream faces, whatever $\mathbf V$ does),
//! the sphere's load is the lab's
//!
//! $$\mathbf F_h = \mathbf F_r + \rho_f V_p\,\frac{d\mathbf V}{dt},$$
//!
//! ($\mathbf F_r$ the traction of the relative flow; $\oint (\mathbf a\cdot\mathbf x)\,\mathbf n\,
//! dS = V_p\mathbf a$ is the part of the pressure that the frame's acceleration adds), and its
//! equation of motion is the lab's, $m_p\,d\mathbf U/dt = \mathbf F_h + m_p\mathbf g$, or in the
//! frame, $(m_p - m_f)\,d\mathbf U/dt = \mathbf F_r + (m_p - m_f)\,\mathbf g$ at $\mathbf V =
//! \mathbf U$. So the sphere is the free sphere of a grid at rest: its load from the markers
//! and the fluid inside it (`particles::rigid_body`), its velocity solved with the forcing
//! (`ibm::implicit`), and no frame force to lag: the frame's acceleration, which an explicit
//! $-\rho\,d\mathbf V/dt$ would take from the last step (an added-mass lag, unstable for
//! light spheres), is the sphere's own acceleration inside the implicit solve. What changes is the advection's carrier, $\mathbf u - \mathbf V$
//! (`fluid::advection`), the CFL speeds, which are relative to the grid, and where the spheres
//! are: positions are the grid's, $\mathbf X' = \mathbf X - \int\mathbf V\,dt$.
//!
//! The grid's velocity over a step from $t^n$ is
//!
//! $$\mathbf V^{n+1/2} = \mathbf U^n + \frac{\mathbf X'^n - \mathbf X'_0}{\Delta t},$$
//!
//! which puts the sphere's markers, $\mathbf X'^n + \Delta t(\mathbf U^n - \mathbf V^{n+1/2})$,
//! at its home $\mathbf X'_0$ every step (the immersed boundary never moves on the grid, so
//! nothing is carried across cells). The rigid-body update $\mathbf X'^{n+1} = \mathbf X'^n +
//! \tfrac12\Delta t(\mathbf U^n + \mathbf U^{n+1}) - \Delta t\,\mathbf V^{n+1/2}$ leaves the
//! sphere $\tfrac12\Delta t(\mathbf U^{n+1} - \mathbf U^n)$ from home, which the next step's
//! $\mathbf V$ takes back: it never accumulates, and $\mathbf V^{n+1/2} \approx \mathbf
//! U^n + \tfrac12(\mathbf U^n - \mathbf U^{n-1})$ is the midpoint velocity. The grid's travel
//! $\sum\Delta t\,\mathbf V$ gives the lab position, $\mathbf X = \mathbf X' + \sum\Delta t\,
//! \mathbf V$.

use super::Particle;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A grid that follows one sphere (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphereFrame {
    /// The index of the sphere the grid follows.
    pub sphere: usize,
    /// Where that sphere's centre is held on the grid [m]: its initial position.
    pub home: Vector3<f64>,
    /// How far the grid has moved through the lab since the start [m].
    pub travel: Vector3<f64>,
    /// The grid's velocity over the last step [m/s] (zero before the first): what the next
    /// step's CFL bound measures speeds against.
    pub velocity: Vector3<f64>,
}

impl SphereFrame {
    /// A grid following sphere `sphere` of `particles` from where it starts.
    pub fn new(sphere: usize, particles: &[Particle]) -> Self {
        SphereFrame {
            sphere,
            home: particles[sphere].position,
            travel: Vector3::zeros(),
            velocity: Vector3::zeros(),
        }
    }

    /// The grid's velocity over the next step of `dt` [m/s]: $\mathbf V^{n+1/2}$.
    pub fn velocity_over(&self, particles: &[Particle], dt: f64) -> Vector3<f64> {
        let p = &particles[self.sphere];
        p.velocity + (p.position - self.home) / dt
    }

    /// After a step of `dt` at the grid velocity `velocity`: the spheres' lab displacement
    /// becomes their displacement on the grid, and the grid's travel grows by as much.
    pub fn carry(&mut self, particles: &mut [Particle], velocity: Vector3<f64>, dt: f64) {
        let moved = dt * velocity;
        self.travel += moved;
        self.velocity = velocity;
        for p in particles {
            p.position -= moved;
        }
    }

    /// The lab position [m] of a sphere at `position` on the grid.
    pub fn lab_position(&self, position: Vector3<f64>) -> Vector3<f64> {
        position + self.travel
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::{advance, HydrodynamicLoad, Motion};

    #[test]
    fn a_sphere_falling_under_its_weight_stays_home_and_the_grid_travels_its_lab_path() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let home = Vector3::new(0.1, 0.2, 0.3);
        let mut particles = vec![Particle::new(1e-3, 2500.0, home, Motion::Free)];
        let mut lab = particles[0].clone();
        let mut frame = SphereFrame::new(0, &particles);
        let load = HydrodynamicLoad::default();
        let dts = [1e-3, 1.2e-3, 1.44e-3, 1e-3, 0.5e-3];
        for &dt in &dts {
            let velocity = frame.velocity_over(&particles, dt);
            // The markers' place for the step is home.
            let markers = particles[0].position + dt * (particles[0].velocity - velocity);
            assert!((markers - home).norm() < 1e-15, "markers at {markers}");
            advance(&mut particles[0], &load, g, dt);
            frame.carry(&mut particles, velocity, dt);
            advance(&mut lab, &load, g, dt);
            let off_home = (particles[0].position - home).norm();
            assert!(
                off_home <= 0.5 * dt * 9.81 * dt * (1.0 + 1e-9),
                "{off_home} from home"
            );
        }
        let lab_position = frame.lab_position(particles[0].position);
        assert!((lab_position - lab.position).norm() < 1e-15);
        assert_eq!(particles[0].velocity, lab.velocity);
    }
}
