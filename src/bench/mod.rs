//! Benchmarks (figures to report, never asserted in tests).

mod fluid;

pub use fluid::{bench_fluid, bench_yield_stress, FluidBench};
