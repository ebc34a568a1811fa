//! Benchmarks (figures to report, never asserted in tests).

mod fluid;
mod ibm;

pub use fluid::{bench_fluid, bench_yield_stress, FluidBench};
pub use ibm::{bench_ibm, IbmBench};
