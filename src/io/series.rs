//! The run's time series: one CSV row every `output.series_every` steps, rewritten atomically
//! (the whole file) each time it is flushed, so the file on disk is always complete. The same
//! mechanism writes any row type with a header ([`CsvRow`]), such as the per-particle series.

use super::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// One row of `timeseries.csv`. Units: SI; residuals in the solver's max-norm units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeriesRow {
    pub step: u64,
    /// Simulated time [s].
    pub time: f64,
    /// Time step [s].
    pub dt: f64,
    /// $\tfrac12\rho\int|u|^2\,dV$ [J].
    pub kinetic_energy: f64,
    /// $\max|\nabla\cdot u|$ [1/s].
    pub max_divergence: f64,
    /// $\max|\nabla\cdot u|\,\Delta t$ [-].
    pub max_divergence_dt: f64,
    /// $\Delta t \sum_d \max|u_d|/h_d$ [-].
    pub cfl: f64,
    /// V-cycles of the pressure solve.
    pub pressure_cycles: usize,
    /// Final max-norm residual of the pressure solve [Pa/m²].
    pub pressure_residual: f64,
    /// Whether the pressure solve reached its tolerance (1) or not (0).
    #[serde(serialize_with = "as_flag", deserialize_with = "from_flag")]
    pub pressure_converged: bool,
    /// The viscous solve: V-cycles of the three component solves together (Newtonian), or
    /// conjugate-gradient iterations of the coupled solve (each one V-cycle per component).
    pub viscous_iterations: usize,
    /// Its final residual: the largest max-norm residual of the component solves [m/s²]
    /// (Newtonian), or the Jacobi-scaled max-norm residual of the coupled solve [m/s].
    pub viscous_residual: f64,
    /// Whether the viscous solve reached its tolerance (1) or not (0).
    #[serde(serialize_with = "as_flag", deserialize_with = "from_flag")]
    pub viscous_converged: bool,
    /// Volume where $|\tau| > \tau_y$ [m³].
    pub yielded_volume: f64,
    /// Smallest and largest apparent viscosity at the cell centres [Pa s].
    pub min_viscosity: f64,
    pub max_viscosity: f64,
    /// Extent of the yielded region around the first particle [m], from its centre: along
    /// gravity (the largest $|\mathbf r\cdot\hat{\mathbf g}|$) and across it (the largest
    /// distance from the gravity axis through the centre), over the yielded cells connected to
    /// its surface. NaN without particles or without a yield stress.
    pub envelope_along: f64,
    pub envelope_across: f64,
    /// Wall time since the run started [s].
    pub wall_time: f64,
}

/// A row type with its CSV header (the header is written alone when there are no rows).
pub trait CsvRow: Serialize {
    const HEADER: &'static [&'static str];
}

impl CsvRow for SeriesRow {
    const HEADER: &'static [&'static str] = &HEADER;
}

/// The rows so far and where they go. A checkpoint keeps the rows; the file is the run
/// folder's, set again when the run continues ([`TimeSeries::relocate`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TimeSeries<R = SeriesRow> {
    #[serde(skip)]
    path: PathBuf,
    rows: Vec<R>,
}

impl<R: CsvRow> TimeSeries<R> {
    pub fn new(path: PathBuf) -> Self {
        TimeSeries {
            path,
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: R) {
        self.rows.push(row);
    }

    pub fn rows(&self) -> &[R] {
        &self.rows
    }

    /// Writes to `path` from now on.
    pub fn relocate(&mut self, path: PathBuf) {
        self.path = path;
    }

    /// Writes every row to the CSV file atomically.
    pub fn flush(&self) -> std::io::Result<()> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        if self.rows.is_empty() {
            writer.write_record(R::HEADER)?;
        }
        for row in &self.rows {
            writer.serialize(row)?;
        }
        let bytes = writer
            .into_inner()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        write_atomic(&self.path, &bytes)
    }
}

const HEADER: [&str; 19] = [
    "step",
    "time",
    "dt",
    "kinetic_energy",
    "max_divergence",
    "max_divergence_dt",
    "cfl",
    "pressure_cycles",
    "pressure_residual",
    "pressure_converged",
    "viscous_iterations",
    "viscous_residual",
    "viscous_converged",
    "yielded_volume",
    "min_viscosity",
    "max_viscosity",
    "envelope_along",
    "envelope_across",
    "wall_time",
];

fn as_flag<S: serde::Serializer>(value: &bool, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_u8(u8::from(*value))
}

fn from_flag<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<bool, D::Error> {
    match u8::deserialize(deserializer)? {
        0 => Ok(false),
        1 => Ok(true),
        other => Err(serde::de::Error::custom(format!(
            "a flag is 0 or 1, not {other}"
        ))),
    }
}
