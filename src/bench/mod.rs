//! Benchmarks (figures to report, never asserted in tests).

mod fluid;

pub use fluid::{bench_fluid, FluidBench};
