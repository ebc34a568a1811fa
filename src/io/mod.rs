//! Files: atomic writes, the time series CSV, VTK XML snapshots and their `.pvd` index.

mod atomic;
mod series;
mod vtk;

pub use atomic::write_atomic;
pub use series::{SeriesRow, TimeSeries};
pub use vtk::{write_pvd, write_rectilinear, CellArray};
