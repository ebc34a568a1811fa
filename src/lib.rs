//! `settle`: fully-resolved simulations of spheres settling in Newtonian and yield-stress
//! fluids, and the drag correlations fitted to them. See `README.md` and `docs/`.

pub mod bench;
pub mod cases;
pub mod cli;
pub mod config;
pub mod dataset;
pub mod dem;
pub mod fit;
pub mod fluid;
pub mod grid;
pub mod ibm;
pub mod io;
pub mod observe;
pub mod parallel;
pub mod particles;
pub mod plot;
pub mod rheology;
pub mod run;
pub mod simulation;
pub mod solvers;
pub mod sweep;
pub mod verify;
