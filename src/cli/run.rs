//! `settle run CASE.toml`: one simulation; `settle run --resume DIR` continues one from its
//! checkpoint.

use super::{with_threads, Failure};
use crate::config::Input;
use crate::run::{
    prepare_output, run_case, run_dem_case, RunError, RunOptions, StopReason,
    DEFAULT_CHECKPOINT_INTERVAL,
};
use clap::Args;
use std::path::PathBuf;

/// Run one simulation from a case file, or continue one from its checkpoint.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle run sweeps/examples/cavity.toml\n  settle run case.toml --out runs/case1 --threads 2\n  settle run case.toml --out runs/case1 --overwrite\n  settle run case.toml --out runs/case1 --wall-limit 86000   (pauses before a 24 h job limit)\n  settle run --resume runs/case1\n\nThe run folder gets case.toml (resolved, every default filled in), timeseries.csv,\nfields/*.vtr and fields.pvd (open it in ParaView), summary.json at the end, and\ncheckpoint.bin while it runs (removed when it finishes).\nExit status: 0 finished, 1 failed, 2 bad input, 3 paused (continue with --resume)."
)]
pub struct RunArgs {
    /// The case file (TOML); see docs/CASE.md.
    #[arg(required_unless_present = "resume", conflicts_with = "resume")]
    pub case: Option<PathBuf>,
    /// Output folder [default: runs/<case file stem>].
    #[arg(long, conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Replace a run already in the output folder (its files only).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// Continue the run in this folder from its checkpoint (after a kill or a pause); the case
    /// is the folder's case.toml. Results are bit for bit those of an uninterrupted run.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Wall time between checkpoints [s].
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_INTERVAL)]
    pub checkpoint_interval: f64,
    /// Checkpoint and pause (exit status 3) at the first health-checked step from this one on.
    #[arg(long, value_name = "STEP")]
    pub pause_at_step: Option<u64>,
    /// Checkpoint and pause (exit status 3) at the first health-checked step after this much
    /// wall time [s], such as a cluster job's time limit less a margin.
    #[arg(long, value_name = "SECONDS")]
    pub wall_limit: Option<f64>,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let options = options(&args)?;
    let (case_file, out) = match (&args.resume, &args.case) {
        (Some(folder), _) => (folder.join("case.toml"), folder.clone()),
        (None, Some(case)) => {
            let out = args.out.clone().unwrap_or_else(|| {
                let stem = case.file_stem().map(|s| s.to_string_lossy().into_owned());
                PathBuf::from("runs").join(stem.unwrap_or_else(|| "case".into()))
            });
            (case.clone(), out)
        }
        (None, None) => unreachable!("clap requires a case file or --resume"),
    };
    let input = Input::load(&case_file).map_err(|e| Failure::bad_input(e.to_string()))?;
    if options.resume {
        if let Input::DemOnly(_) = input {
            return Err(Failure::bad_input(format!(
                "{}: a DEM-only run keeps no checkpoint, so it cannot be resumed; run it again with --overwrite",
                case_file.display()
            )));
        }
    } else {
        prepare_output(&out, args.overwrite).map_err(|e| match e {
            RunError::Exists(_) => Failure::bad_input(e.to_string()),
            other => Failure::failed(other.to_string()),
        })?;
    }
    let size = match &input {
        Input::Coupled(case) => format!("{} cells", case.grid.cell_count()),
        Input::DemOnly(case) => format!("{} spheres, contacts only", case.particles.len()),
    };
    eprintln!(
        "settle run {}: {size} → {}",
        case_file.display(),
        out.display()
    );
    let mut progress = |line: &str| eprintln!("{line}");
    let result = with_threads(args.threads.map(usize::from), || match &input {
        Input::Coupled(case) => run_case(case, &out, &options, &mut progress),
        Input::DemOnly(case) => run_dem_case(case, &out, &mut progress),
    })?;
    match result {
        Ok(report) if report.reason == StopReason::Paused => Err(Failure::paused(format!(
            "paused after {} steps, t = {:.6e} s, wall time {:.2} s; checkpoint in {}; continue with: settle run --resume {}",
            report.steps,
            report.time,
            report.wall_time,
            report.out.display(),
            report.out.display()
        ))),
        Ok(report) => {
            let why = match report.reason {
                StopReason::EndTime => "end time reached",
                StopReason::Steps => "step count reached",
                StopReason::Steady => "steady state reached",
                StopReason::Terminal => "terminal state reached (summary.json)",
                StopReason::Paused => unreachable!("handled above"),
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
        Err(e @ (RunError::Case(_) | RunError::Resume(_))) => Err(Failure::bad_input(e.to_string())),
        Err(e) => Err(Failure::failed(e.to_string())),
    }
}

/// The run options of the command line, checked.
fn options(args: &RunArgs) -> Result<RunOptions, Failure> {
    let positive = |name: &str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Failure::bad_input(format!(
                "--{name} must be a positive number of seconds, not {value}"
            )))
        }
    };
    Ok(RunOptions {
        resume: args.resume.is_some(),
        checkpoint_interval: positive("checkpoint-interval", args.checkpoint_interval)?,
        pause_at_step: args.pause_at_step,
        wall_limit: args
            .wall_limit
            .map(|limit| positive("wall-limit", limit))
            .transpose()?,
    })
}
