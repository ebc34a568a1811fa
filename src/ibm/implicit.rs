//! A free sphere's end-of-step velocity, solved with the forcing that holds the fluid to it.
//!
//! The rigid-body equations of `particles::rigid_body` over a step,
//!
//! $$m\frac{\mathbf U^{n+1} - \mathbf U^n}{\Delta t} = \mathbf F_h + m\mathbf g + \mathbf F_c,
//!   \qquad J\frac{\boldsymbol\Omega^{n+1} - \boldsymbol\Omega^n}{\Delta t} = \mathbf T_h +
//!   \mathbf T_c,$$
//!
//! take the load of the marker forces and of the change of the inner momenta $\mathbf I$,
//! $\mathbf L$ (`forcing`). A correction $\mathbf y = \tau\,\Delta\mathbf F$ of the marker forces
//! that changes the predictor by $\mathbf w$ changes that load by
//!
//! $$\Delta\mathbf F_h = -\frac{\rho_f\Delta V}{\tau}\sum_l\mathbf y_l +
//!   \frac{\rho_f}{\Delta t}\,\mathbf I(\mathbf w), \qquad
//!   \Delta\mathbf T_h = -\frac{\rho_f\Delta V}{\tau}\sum_l\mathbf r_l\times\mathbf y_l +
//!   \frac{\rho_f}{\Delta t}\,\mathbf L(\mathbf w),$$
//!
//! so the end-of-step velocity is affine in the correction: $(\mathbf U, \boldsymbol\Omega)^{n+1}
//! = (\mathbf U_b, \boldsymbol\Omega_b) - Q\mathbf y$, with the ballistic velocity
//! $\mathbf U_b = \mathbf U^n + \Delta t\,(\mathbf F_h^0 + m\mathbf g + \mathbf F_c)/m$ of the
//! load before the correction and $Q\mathbf y = (\Delta t\,\Delta\mathbf F_h/m,
//! \Delta t\,\Delta\mathbf T_h/J)$ with the sign reversed. `forcing::consistent` solves for the
//! correction that makes the markers move with that velocity; the load that results then gives
//! back the same $\mathbf U^{n+1}$, $\boldsymbol\Omega^{n+1}$ through the explicit update of
//! `rigid_body`. With contacts, $\mathbf F_c$, $\mathbf T_c$ are the mean load of the contacts
//! and lubrication over the last step, expected again (the DEM sub-steps the sphere with the
//! true ones): the fluid is driven to the velocity the sphere will have, not to the one it
//! would have in free flight, so that a sphere braked by its lubrication film does not also drag
//! the fluid towards the wall at its free-flight speed.
//!
//! Why this removes the relaxation-time bound. The viscous drag reaches the sphere only through
//! the forcing, solved after the implicit viscous solve and with the sphere's own velocity in
//! it: a marker correction and the velocity it implies are one linear system. The mass it
//! carries is the sphere's plus the fluid its markers hold, never small and never negative
//! whatever $\Delta t/\tau_p$ or $\rho_p/\rho_f$ (Tschisgale, Kempe & Fröhlich 2017 reach the same
//! bound with a shell mass). An explicit update, with the markers driven to $\mathbf U^n$,
//! instead feeds the load of one step into the next velocity whole. At a steady state
//! $\mathbf U^{n+1} = \mathbf U^n$ and the two schemes force the same field: the terminal
//! velocity does not depend on the coupling, only on how it is approached.

use nalgebra::Vector3;

/// The sphere's inertia and state at the start of the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// $m$ [kg].
    pub mass: f64,
    /// $J$ [kg m²].
    pub moment_of_inertia: f64,
    /// $\mathbf U^n$ [m/s].
    pub velocity: Vector3<f64>,
    /// $\boldsymbol\Omega^n$ [1/s].
    pub angular_velocity: Vector3<f64>,
}

impl RigidBody {
    /// $(\mathbf U_b, \boldsymbol\Omega_b)$ under the load `force`, `torque` (hydrodynamic, with
    /// the contacts' expected) and gravity `g` over a step `dt`.
    pub fn ballistic(
        &self,
        force: Vector3<f64>,
        torque: Vector3<f64>,
        g: Vector3<f64>,
        dt: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        (
            self.velocity + dt * (g + force / self.mass),
            self.angular_velocity + dt * torque / self.moment_of_inertia,
        )
    }

    /// The change of the end-of-step velocity, $-Q\mathbf y$, for a change `load` of the
    /// hydrodynamic force and torque over a step `dt`.
    pub fn response(
        &self,
        load: (Vector3<f64>, Vector3<f64>),
        dt: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        (
            dt * load.0 / self.mass,
            dt * load.1 / self.moment_of_inertia,
        )
    }
}
