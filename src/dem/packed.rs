//! The spheres as the contact steps hold them, packed densely: a call of the steps reads the
//! `Particle`s once and writes them back once, and in between a listed pair that is apart
//! reads two 32-byte [`Sphere`]s, a touching one also their [`Body`]s.

use crate::particles::{Motion, Particle};
use nalgebra::Vector3;

/// A sphere's centre and radius: all that the neighbour list and the distance check of a pair
/// read.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sphere {
    pub centre: Vector3<f64>,
    pub radius: f64,
}

impl Sphere {
    pub fn of(p: &Particle) -> Self {
        Sphere {
            centre: p.position,
            radius: p.radius(),
        }
    }
}

/// A sphere's velocity and spin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Velocities {
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

impl Velocities {
    pub fn of(p: &Particle) -> Self {
        Velocities {
            linear: p.velocity,
            angular: p.angular_velocity,
        }
    }

    /// The velocity of the surface point at `lever` from the centre.
    pub fn at(&self, lever: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(lever)
    }
}

/// How a packed sphere moves (the kind of its `Motion`; a prescribed sphere's velocities are
/// its packed ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mobility {
    #[default]
    Free,
    Fixed,
    Prescribed,
}

impl Mobility {
    pub fn of(motion: &Motion) -> Self {
        match motion {
            Motion::Free => Mobility::Free,
            Motion::Fixed => Mobility::Fixed,
            Motion::Prescribed { .. } => Mobility::Prescribed,
        }
    }
}

/// A sphere's motion as the steps advance it, and what the contact law reads of it besides its
/// geometry.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Body {
    /// The sphere's velocities. Between a step's drift and its closing half kick these are the
    /// half-step ones it drifted with, which load the tangential springs.
    pub velocities: Velocities,
    /// The velocities the dampers see (`system`).
    pub damping: Velocities,
    /// $m$ [kg].
    pub mass: f64,
    /// $J = md^2/10$ [kg m²].
    pub inertia: f64,
    /// Index of its material.
    pub material: u32,
    pub mobility: Mobility,
}

impl Body {
    /// `p` between steps: it drifts and damps with its current velocities (each step's drift
    /// then refreshes the dampers').
    pub fn of(p: &Particle) -> Self {
        Body {
            velocities: Velocities::of(p),
            damping: Velocities::of(p),
            mass: p.mass(),
            inertia: p.moment_of_inertia(),
            material: p.material as u32,
            mobility: Mobility::of(&p.motion),
        }
    }

    /// The change of its velocities over `tau` under the force and torque `load` and gravity
    /// `g`: $\tau(\mathbf F/m + \mathbf g)$ and $\tau\mathbf T/J$.
    #[inline(always)]
    pub fn increment(
        &self,
        load: (Vector3<f64>, Vector3<f64>),
        g: Vector3<f64>,
        tau: f64,
    ) -> Velocities {
        Velocities {
            linear: tau * (load.0 / self.mass + g),
            angular: tau * load.1 / self.inertia,
        }
    }
}
