//! `timeseries.csv` of a DEM-only run: energies and contact statistics, one row every
//! `output.series_every` steps.

use super::series::CsvRow;
use serde::Serialize;

/// One row of a DEM-only run's time series. SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemRow {
    pub step: u64,
    /// [s].
    pub time: f64,
    /// [s].
    pub dt: f64,
    /// Translational and rotational kinetic energy [J].
    pub kinetic_energy: f64,
    /// Energy in the normal Hertz springs [J].
    pub elastic_energy: f64,
    /// $-\sum m\,\mathbf g\cdot\mathbf X$ [J].
    pub gravitational_energy: f64,
    /// Pairs of spheres in contact.
    pub contacts: usize,
    /// Deepest overlap as a fraction of the smaller radius (0 without contact).
    pub max_overlap: f64,
    /// Largest sphere speed [m/s].
    pub max_speed: f64,
    /// Neighbour-list builds so far.
    pub neighbour_builds: u64,
    /// Wall time since the run started [s].
    pub wall_time: f64,
}

impl CsvRow for DemRow {
    const HEADER: &'static [&'static str] = &[
        "step",
        "time",
        "dt",
        "kinetic_energy",
        "elastic_energy",
        "gravitational_energy",
        "contacts",
        "max_overlap",
        "max_speed",
        "neighbour_builds",
        "wall_time",
    ];
}
