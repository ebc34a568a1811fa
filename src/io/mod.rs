//! Files: atomic writes, the time series CSVs (fluid runs and DEM-only runs), VTK XML snapshots (fields and particles) and their
//! `.pvd` index.

mod atomic;
mod dem_series;
mod particle_series;
mod series;
mod vtk;

pub use atomic::write_atomic;
pub use dem_series::DemRow;
pub use particle_series::ParticleRow;
pub use series::{CsvRow, SeriesRow, TimeSeries};
pub use vtk::{write_points, write_pvd, write_rectilinear, PvdEntry, VtkArray};
