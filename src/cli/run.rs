//! `settle run CASE.toml`: one simulation.

use super::{with_threads, Failure};
use crate::config::Input;
use crate::run::{prepare_output, run_case, run_dem_case, RunError, StopReason};
use clap::Args;
use std::path::PathBuf;

/// Run one simulation from a case file.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle run sweeps/examples/cavity.toml\n  settle run case.toml --out runs/case1 --threads 2\n  settle run case.toml --out runs/case1 --overwrite\n\nThe run folder gets case.toml (resolved, every default filled in), timeseries.csv,\nfields/*.vtr and fields.pvd (open it in ParaView)."
)]
pub struct RunArgs {
    /// The case file (TOML); see docs/CASE.md.
    pub case: PathBuf,
    /// Output folder [default: runs/<case file stem>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a run already in the output folder (its files only).
    #[arg(long)]
    pub overwrite: bool,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let input = Input::load(&args.case).map_err(|e| Failure::bad_input(e.to_string()))?;
    let out = args.out.unwrap_or_else(|| {
        let stem = args
            .case
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned());
        PathBuf::from("runs").join(stem.unwrap_or_else(|| "case".into()))
    });
    prepare_output(&out, args.overwrite).map_err(|e| match e {
        RunError::Exists(_) => Failure::bad_input(e.to_string()),
        other => Failure::failed(other.to_string()),
    })?;
    let size = match &input {
        Input::Coupled(case) => format!("{} cells", case.grid.cell_count()),
        Input::DemOnly(case) => format!("{} spheres, contacts only", case.particles.len()),
    };
    eprintln!(
        "settle run {}: {size} → {}",
        args.case.display(),
        out.display()
    );
    let mut progress = |line: &str| eprintln!("{line}");
    let result = with_threads(args.threads.map(usize::from), || match &input {
        Input::Coupled(case) => run_case(case, &out, &mut progress),
        Input::DemOnly(case) => run_dem_case(case, &out, &mut progress),
    })?;
    match result {
        Ok(report) => {
            let why = match report.reason {
                StopReason::EndTime => "end time reached",
                StopReason::Steps => "step count reached",
                StopReason::Steady => "steady state reached",
                StopReason::Terminal => "terminal state reached (summary.json)",
            };
            println!(
                "finished: {why} after {} steps, t = {:.6e} s, wall time {:.2} s; outputs in {}",
                report.steps,
                report.time,
                report.wall_time,
                report.out.display()
            );
            Ok(())
        }
        Err(RunError::Case(e)) => Err(Failure::bad_input(e.to_string())),
        Err(e) => Err(Failure::failed(e.to_string())),
    }
}
