//! Files: atomic writes, the time series CSVs (fluid runs and DEM-only runs), VTK XML snapshots
//! (fields and particles), their `.pvd` index and their reading back, and figures (SVG and PNG).

mod atomic;
mod dem_series;
mod figure;
mod particle_series;
mod series;
mod vtk;
mod vtk_read;

pub use atomic::write_atomic;
pub use dem_series::DemRow;
pub use figure::{register_font, write_figure, DrawResult, FigureError};
pub use particle_series::ParticleRow;
pub use series::{CsvRow, SeriesRow, TimeSeries};
pub use vtk::{write_points, write_pvd, write_rectilinear, PvdEntry, VtkArray};
pub use vtk_read::{read_vtk_arrays, ReadArray, VtkArrays};
