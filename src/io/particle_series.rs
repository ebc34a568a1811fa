//! `particles.csv`: one row per sphere per time-series step, in tidy (long) form.

use super::series::CsvRow;
use serde::Serialize;

/// The state of one sphere and the fluid's load on it. SI units; the force is the whole
/// traction of the fluid on the surface, buoyancy included; the torque is about the centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

impl CsvRow for ParticleRow {
    const HEADER: &'static [&'static str] = &[
        "step", "time", "particle", "x", "y", "z", "u", "v", "w", "omega_x", "omega_y", "omega_z",
        "fx", "fy", "fz", "tx", "ty", "tz",
    ];
}
