//! `particles.csv`: one row per sphere per time-series step, in tidy (long) form.

use super::series::CsvRow;
use crate::particles::{HydrodynamicLoad, Particle};
use serde::{Deserialize, Serialize};

/// The state of one sphere and the load on it. SI units; in a fluid run the load is the whole
/// traction of the fluid on the surface, buoyancy included, in a DEM-only run the contact load;
/// the torque is about the centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParticleRow {
    pub step: u64,
    /// [s].
    pub time: f64,
    /// Index of the sphere in the resolved case.
    pub particle: usize,
    /// Centre [m].
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// Velocity [m/s].
    pub u: f64,
    pub v: f64,
    pub w: f64,
    /// Angular velocity [rad/s].
    pub omega_x: f64,
    pub omega_y: f64,
    pub omega_z: f64,
    /// Hydrodynamic force [N].
    pub fx: f64,
    pub fy: f64,
    pub fz: f64,
    /// Hydrodynamic torque [N m].
    pub tx: f64,
    pub ty: f64,
    pub tz: f64,
}

impl ParticleRow {
    /// Sphere `index` at `step` and `time`, with `load` on it.
    pub fn of(step: u64, time: f64, index: usize, p: &Particle, load: &HydrodynamicLoad) -> Self {
        ParticleRow {
            step,
            time,
            particle: index,
            x: p.position.x,
            y: p.position.y,
            z: p.position.z,
            u: p.velocity.x,
            v: p.velocity.y,
            w: p.velocity.z,
            omega_x: p.angular_velocity.x,
            omega_y: p.angular_velocity.y,
            omega_z: p.angular_velocity.z,
            fx: load.force.x,
            fy: load.force.y,
            fz: load.force.z,
            tx: load.torque.x,
            ty: load.torque.y,
            tz: load.torque.z,
        }
    }
}

impl CsvRow for ParticleRow {
    const HEADER: &'static [&'static str] = &[
        "step", "time", "particle", "x", "y", "z", "u", "v", "w", "omega_x", "omega_y", "omega_z",
        "fx", "fy", "fz", "tx", "ty", "tz",
    ];
}
