//! `settle bench`: performance figures (never asserted in tests).

use super::{with_threads, Failure};
use crate::bench::{
    bench_dem, bench_fluid, bench_ibm, bench_yield_stress, liggghts_case, DemBench, FluidBench,
    IbmBench,
};
use crate::io::write_atomic;
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time the fluid step on a 3-D lid-driven cavity (Re 100, CFL 0.5).
    #[command(
        after_help = "Examples:\n  settle bench fluid --n 64\n  settle bench fluid --n 128 --steps 10 --threads 2 --json\n\nWithout --threads it runs with 1 thread and with all cores."
    )]
    Fluid(FluidArgs),
    /// Time the step of a Bingham fluid (Bi 10) in the same cavity at several viscosity
    /// contrasts, against the Newtonian step.
    #[command(
        after_help = "Examples:\n  settle bench yield-stress --n 64\n  settle bench yield-stress --n 32 --contrast 1e4 --threads 1 --json"
    )]
    YieldStress(YieldStressArgs),
    /// Time the coupled step of settling resolved spheres (16 cells per diameter), split into
    /// fluid, immersed boundary and particles.
    #[command(
        after_help = "Examples:\n  settle bench ibm\n  settle bench ibm --particles 64 --steps 3 --threads 2 --json\n\nWithout --threads it runs with 1 thread and with all cores."
    )]
    Ibm(IbmArgs),
    /// Time the contact model (Hertz–Mindlin, velocity Verlet) on a poured packing, in
    /// particle-steps per second; optionally write the same case for LIGGGHTS.
    #[command(
        after_help = "Examples:\n  settle bench dem\n  settle bench dem --particles 2000 --steps 1000 --threads 2 --json\n  settle bench dem --liggghts bench/liggghts   (then: cd bench/liggghts && liggghts -in in.bench)\n\nWithout --threads it runs with 1 thread and with all cores."
    )]
    Dem(DemArgs),
}

#[derive(Debug, Args)]
pub struct DemArgs {
    /// Spheres in the pour.
    #[arg(long, default_value_t = 10_000)]
    pub particles: usize,
    /// Timed steps.
    #[arg(long, default_value_t = 5_000, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Untimed steps before them (20 000 steps, 0.1 s: the pour has landed and packs).
    #[arg(long, default_value_t = 20_000)]
    pub warmup: u32,
    /// Worker threads [default: 1 and all cores].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Also write the same case for LIGGGHTS 3.8 into this folder (in.bench, bench.data).
    #[arg(long)]
    pub liggghts: Option<PathBuf>,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct IbmArgs {
    /// Sphere counts to time (cubes: the box side is 2 d N^(1/3)).
    #[arg(long, num_args = 1.., default_values_t = [1, 64, 512])]
    pub particles: Vec<usize>,
    /// Timed steps (after 3 untimed warm-up steps).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Worker threads [default: 1 and all cores].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct YieldStressArgs {
    /// Cells per side (n³).
    #[arg(long, default_value_t = 64)]
    pub n: usize,
    /// Timed steps (after 10 untimed steps that let the flow develop).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Viscosity contrasts μ0/μp to time.
    #[arg(long, num_args = 1.., default_values_t = [1e2, 1e4, 1e6])]
    pub contrast: Vec<f64>,
    /// Worker threads [default: all cores].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct FluidArgs {
    /// Cells per side (the grid is n³; n must suit the multigrid, e.g. 32, 48, 64, 96, 128).
    #[arg(long, default_value_t = 64)]
    pub n: usize,
    /// Timed steps (after 5 untimed warm-up steps).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Worker threads [default: 1 and all cores].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Pressure tolerance, max|div u| dt after each projection.
    #[arg(long, default_value_t = 1e-9)]
    pub divergence_tolerance: f64,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
    /// Stretch the grid outside a central core of n/2 cells per axis (n/4 on each side growing
    /// by 1.09); n must be a multiple of 4.
    #[arg(long)]
    pub stretched: bool,
}

pub fn run(command: BenchCommand) -> Result<(), Failure> {
    let args = match command {
        BenchCommand::Fluid(args) => args,
        BenchCommand::YieldStress(args) => return run_yield_stress(args),
        BenchCommand::Ibm(args) => return run_ibm(args),
        BenchCommand::Dem(args) => return run_dem(args),
    };
    let mut results: Vec<FluidBench> = Vec::new();
    for threads in thread_counts(args.threads) {
        let result = with_threads(Some(threads), || {
            bench_fluid(
                args.n,
                args.steps as usize,
                5,
                args.divergence_tolerance,
                args.stretched,
            )
        })?
        .map_err(|e| Failure::bad_input(e.to_string()))?;
        if !args.json {
            println!(
                "fluid {n}³ cavity, {t} thread(s): {ns:.1} ns/cell/step, {pc:.2} pressure V-cycles/step (factor {f:.3}), {vc:.2} viscous V-cycles/step, {b:.0} B/cell, max|div u|dt ≤ {tol:e}, {s:.2} s for {steps} steps (advection+rhs {p0:.0} %, viscous {p1:.0} %, projection {p2:.0} %)",
                p0 = 100.0 * result.phase_shares[0],
                p1 = 100.0 * result.phase_shares[1],
                p2 = 100.0 * result.phase_shares[2],
                n = result.n,
                t = result.threads,
                ns = result.ns_per_cell_step,
                pc = result.pressure_cycles_per_step,
                f = result.multigrid_factor,
                vc = result.viscous_iterations_per_step,
                b = result.bytes_per_cell,
                tol = result.divergence_tolerance,
                s = result.seconds,
                steps = result.steps
            );
        }
        results.push(result);
    }
    if args.json {
        print_json(&results);
    }
    Ok(())
}

fn run_yield_stress(args: YieldStressArgs) -> Result<(), Failure> {
    if let Some(bad) = args.contrast.iter().find(|&&c| !(c.is_finite() && c > 1.0)) {
        return Err(Failure::bad_input(format!(
            "--contrast must be > 1 (the plateau viscosity over the plastic viscosity), got {bad}"
        )));
    }
    let steps = args.steps as usize;
    let warmup = 10;
    let threads = args.threads.map(usize::from);
    let newtonian = with_threads(threads, || bench_fluid(args.n, steps, warmup, 1e-9, false))?
        .map_err(|e| Failure::bad_input(e.to_string()))?;
    let mut results = vec![newtonian.clone()];
    if !args.json {
        println!(
            "Newtonian {n}³ cavity, {t} thread(s): {ns:.1} ns/cell/step, {vc:.2} viscous V-cycles/step, {pc:.2} pressure V-cycles/step, {b:.0} B/cell",
            n = newtonian.n,
            t = newtonian.threads,
            ns = newtonian.ns_per_cell_step,
            vc = newtonian.viscous_iterations_per_step,
            pc = newtonian.pressure_cycles_per_step,
            b = newtonian.bytes_per_cell,
        );
    }
    for &contrast in &args.contrast {
        let result = with_threads(threads, || {
            bench_yield_stress(args.n, steps, warmup, contrast)
        })?
        .map_err(|e| Failure::bad_input(e.to_string()))?;
        if !args.json {
            println!(
                "Bingham cavity, μ0/μp = {contrast:.0e} (measured μ range {mc:.2e}): {ns:.1} ns/cell/step = {ratio:.2} × Newtonian, {cg:.2} CG iterations/step, {pc:.2} pressure V-cycles/step, {b:.0} B/cell (viscous {p1:.0} % of the step)",
                mc = result.viscosity_contrast,
                ns = result.ns_per_cell_step,
                ratio = result.ns_per_cell_step / newtonian.ns_per_cell_step,
                cg = result.viscous_iterations_per_step,
                pc = result.pressure_cycles_per_step,
                b = result.bytes_per_cell,
                p1 = 100.0 * result.phase_shares[1],
            );
        }
        results.push(result);
    }
    if args.json {
        print_json(&results);
    }
    Ok(())
}

/// The given thread count, or 1 and all cores.
fn thread_counts(given: Option<u16>) -> Vec<usize> {
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut counts = match given {
        Some(t) => vec![usize::from(t)],
        None => vec![1, all],
    };
    counts.dedup();
    counts
}

fn run_ibm(args: IbmArgs) -> Result<(), Failure> {
    let mut results: Vec<IbmBench> = Vec::new();
    for &particles in &args.particles {
        for threads in thread_counts(args.threads) {
            let result = with_threads(Some(threads), || {
                bench_ibm(particles, args.steps as usize, 3)
            })?
            .map_err(Failure::bad_input)?;
            if !args.json {
                println!(
                    "ibm {n} sphere(s), {m} markers, {c0}×{c1}×{c2} cells, {t} thread(s): {s:.3} s/step, {ns:.1} ns/cell/step, {pc:.1} pressure and {vc:.1} viscous V-cycles/step, {fi:.1} forcing iterations/step; fluid {p0:.1} %, IBM {p1:.1} % ({nm:.0} ns/marker/step), particles {p2:.2} %",
                    n = result.particles,
                    m = result.markers,
                    c0 = result.cells[0],
                    c1 = result.cells[1],
                    c2 = result.cells[2],
                    t = result.threads,
                    s = result.seconds_per_step,
                    ns = result.ns_per_cell_step,
                    p0 = 100.0 * result.shares[0],
                    p1 = 100.0 * result.shares[1],
                    p2 = 100.0 * result.shares[2],
                    nm = result.ns_per_marker_step,
                    fi = result.forcing_iterations_per_step,
                    pc = result.pressure_cycles_per_step,
                    vc = result.viscous_cycles_per_step,
                );
            }
            results.push(result);
        }
    }
    if args.json {
        print_json(&results);
    }
    Ok(())
}

fn run_dem(args: DemArgs) -> Result<(), Failure> {
    let (steps, warmup) = (args.steps as usize, args.warmup as usize);
    if let Some(folder) = &args.liggghts {
        let (input, data) =
            liggghts_case(args.particles, steps, warmup).map_err(Failure::bad_input)?;
        std::fs::create_dir_all(folder)
            .map_err(|e| Failure::failed(format!("cannot create {}: {e}", folder.display())))?;
        for (name, text) in [("in.bench", input), ("bench.data", data)] {
            let path = folder.join(name);
            write_atomic(&path, text.as_bytes())
                .map_err(|e| Failure::failed(format!("cannot write {}: {e}", path.display())))?;
        }
        if !args.json {
            println!(
                "LIGGGHTS case written to {} (run: liggghts -in in.bench there)",
                folder.display()
            );
        }
    }
    let mut results: Vec<DemBench> = Vec::new();
    for threads in thread_counts(args.threads) {
        let result = with_threads(Some(threads), || bench_dem(args.particles, steps, warmup))?
            .map_err(Failure::bad_input)?;
        if !args.json {
            println!(
                "dem pour of {n} spheres, {t} thread(s): {rate:.3e} particle-steps/s ({ns:.0} ns per particle-step), {s:.2} s for {steps} steps of {dt:.3e} s after {warmup} warm-up steps, {c:.2} contacts per sphere at the end, {b} neighbour builds",
                n = result.particles,
                t = result.threads,
                rate = result.particle_steps_per_second,
                ns = 1e9 / result.particle_steps_per_second,
                s = result.seconds,
                steps = result.steps,
                dt = result.dt,
                c = result.contacts_per_particle,
                b = result.neighbour_builds,
            );
        }
        results.push(result);
    }
    if args.json {
        print_json(&results);
    }
    Ok(())
}

fn print_json<T: serde::Serialize>(results: &[T]) {
    println!(
        "{}",
        serde_json::to_string_pretty(results).expect("results serialise")
    );
}
