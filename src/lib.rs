//! `settle`: fully-resolved simulations of spheres settling in Newtonian and yield-stress
//! fluids, and the drag correlations fitted to them. See `README.md` and `docs/`.

pub mod grid;
pub mod parallel;
pub mod solvers;
pub mod fluid;
pub mod verify;
