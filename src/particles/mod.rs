//! Rigid spheres: their state, their motion under the hydrodynamic load and gravity, their
//! random placement, the gaps between them and the walls, and a grid that follows one.
//!
//! A sphere of diameter $d$ and density $\rho_p$ has volume $V_p = \pi d^3/6$, mass
//! $m = \rho_p V_p$ and moment of inertia $J = m d^2/10$ about any axis through its centre.

mod frame;
mod gaps;
mod placement;
mod rigid_body;

pub use frame::SphereFrame;
pub use gaps::{closest_approach, minimum_image, Approach, Between};
pub use placement::{place_random, species_counts, PlacementError, Species};
pub use rigid_body::{advance, HydrodynamicLoad};

use nalgebra::Vector3;

/// How a sphere moves.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Under the hydrodynamic force and torque and gravity.
    Free,
    /// Held at rest.
    Fixed,
    /// At a given velocity [m/s] and angular velocity [rad/s], whatever the load; from
    /// `until` [s] on (if given) free, starting at that velocity (a sphere towed to develop its
    /// wake, then released).
    Prescribed {
        velocity: Vector3<f64>,
        angular_velocity: Vector3<f64>,
        until: Option<f64>,
    },
}

impl Motion {
    /// The name used in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Motion::Free => "free",
            Motion::Fixed => "fixed",
            Motion::Prescribed { .. } => "prescribed",
        }
    }
}

/// One rigid sphere.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Particle {
    /// $d$ [m].
    pub diameter: f64,
    /// $\rho_p$ [kg/m³].
    pub density: f64,
    /// Centre [m].
    pub position: Vector3<f64>,
    /// [m/s].
    pub velocity: Vector3<f64>,
    /// [rad/s].
    pub angular_velocity: Vector3<f64>,
    pub motion: Motion,
    /// Index of its contact material (`dem`; 0 when the case has no contacts).
    pub material: usize,
}

impl Particle {
    /// A sphere at rest (or at its prescribed velocity) at `position`.
    pub fn new(diameter: f64, density: f64, position: Vector3<f64>, motion: Motion) -> Self {
        let (velocity, angular_velocity) = match motion {
            Motion::Prescribed {
                velocity,
                angular_velocity,
                ..
            } => (velocity, angular_velocity),
            _ => (Vector3::zeros(), Vector3::zeros()),
        };
        Particle {
            diameter,
            density,
            position,
            velocity,
            angular_velocity,
            motion,
            material: 0,
        }
    }

    /// Turns a prescribed sphere free once `time` reaches its release time.
    pub fn release_if_due(&mut self, time: f64) {
        if let Motion::Prescribed { until: Some(t), .. } = self.motion {
            if time >= t * (1.0 - 1e-12) {
                self.motion = Motion::Free;
            }
        }
    }

    pub fn radius(&self) -> f64 {
        0.5 * self.diameter
    }

    /// $V_p = \pi d^3/6$ [m³].
    pub fn volume(&self) -> f64 {
        std::f64::consts::PI * self.diameter.powi(3) / 6.0
    }

    /// $m = \rho_p V_p$ [kg].
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }

    /// $J = m d^2/10$ [kg m²].
    pub fn moment_of_inertia(&self) -> f64 {
        self.mass() * self.diameter * self.diameter / 10.0
    }
}
