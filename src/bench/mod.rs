//! Benchmarks (figures to report, never asserted in tests).

mod dem;
mod fluid;
mod ibm;

pub use dem::{bench_dem, liggghts_case, DemBench};
pub use fluid::{bench_fluid, bench_yield_stress, FluidBench};
pub use ibm::{bench_ibm, IbmBench};
