//! Sweeps: the cases of a spec (`spec`: a base case, axes over its keys, a design, a cap),
//! each resolved and named by a hash of its resolved file (`design`), run `jobs` at a time by
//! a back-end (`solver`, or a mock in the tests) and recorded case by case so that a killed sweep loses nothing (`manifest`,
//! `runner`).

mod design;
mod manifest;
mod runner;
mod solver;
mod spec;

pub use design::{case_id, cases, points, SweepCase};
pub use manifest::{case_folder, read_status, Entry, Manifest, State, Status};
pub use runner::{run_sweep, Backend, Counts, Options, Report, Shard, SweepError};
pub use solver::Solver;
pub use spec::{Axis, AxisValues, Design, KeyPath, Segment, Spec, SpecError, DEFAULT_CAP};
