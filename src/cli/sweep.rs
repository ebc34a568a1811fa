//! `settle sweep run SPEC.toml` runs a sweep; `settle sweep slurm SPEC.toml` writes the Slurm
//! array job that runs its shards on a cluster.

use super::Failure;
use crate::io::write_atomic;
use crate::run::DEFAULT_CHECKPOINT_INTERVAL;
use crate::sweep::{cases, run_sweep, Counts, Options, Shard, Solver, Spec, SweepCase};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// Run a sweep of cases, or write the cluster job that runs it.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    Run(SweepRunArgs),
    Slurm(SlurmArgs),
}

/// Run the cases of a sweep spec (skipping those already done).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle sweep run sweeps/examples/cavity_reynolds.toml\n  settle sweep run spec.toml --jobs 2 --threads-per-job 1\n  settle sweep run spec.toml --shard 0/4   (one of four processes)\n\nEach case runs in SWEEP_DIR/cases/<id>/ (id: a hash of its resolved case file); SWEEP_DIR/manifest.json lists\nevery case and its state. Started again, a sweep skips the done cases and continues the interrupted ones from their checkpoints.\nExit status: 0 every case done, 1 some case failed (the others still ran), 2 bad spec."
)]
pub struct SweepRunArgs {
    /// The sweep spec (TOML); see docs/SWEEP.md.
    pub spec: PathBuf,
    /// Sweep folder [default: runs/<spec file stem>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run at once.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Threads of each case [default: the cores shared out between the jobs].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads_per_job: Option<u16>,
    /// Run only shard i of N (the cases whose index is i modulo N), as `i/N`.
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Run the cases that failed before again.
    #[arg(long)]
    pub retry_failed: bool,
    /// Wall time between each running case's checkpoints [s].
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_INTERVAL)]
    pub checkpoint_interval: f64,
}

/// Write a Slurm array job script whose tasks run the shards of a sweep.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle sweep slurm spec.toml --shards 16 --cpus-per-task 4 --time 12:00:00\n  sbatch runs/spec/sweep.slurm\n\nTask i of the array runs `settle sweep run SPEC --shard i/N`; submitting it again resumes the sweep."
)]
pub struct SlurmArgs {
    /// The sweep spec (TOML).
    pub spec: PathBuf,
    /// Sweep folder [default: runs/<spec file stem>]; the script is written there as sweep.slurm.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Array tasks [default: one per case].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub shards: Option<u32>,
    /// Cores of each task (its case's threads).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub cpus_per_task: u16,
    /// Wall-time limit of each task, as Slurm takes it.
    #[arg(long, default_value = "24:00:00")]
    pub time: String,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Slurm account.
    #[arg(long)]
    pub account: Option<String>,
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    Shard::parse(text).ok_or_else(|| format!("a shard is i/N with 0 ≤ i < N, got \"{text}\""))
}

pub fn run(command: SweepCommand) -> Result<(), Failure> {
    match command {
        SweepCommand::Run(args) => run_command(args),
        SweepCommand::Slurm(args) => slurm_command(args),
    }
}

/// The validated spec, its cases and the sweep folder.
fn load(spec: &Path, out: Option<&Path>) -> Result<(Spec, Vec<SweepCase>, PathBuf), Failure> {
    let spec = Spec::load(spec).map_err(|e| Failure::bad_input(e.to_string()))?;
    let cases = cases(&spec).map_err(|e| Failure::bad_input(e.to_string()))?;
    let out = out.map(Path::to_path_buf).unwrap_or_else(|| {
        let stem = Path::new(&spec.file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned());
        PathBuf::from("runs").join(stem.unwrap_or_else(|| "sweep".into()))
    });
    Ok((spec, cases, out))
}

fn run_command(args: SweepRunArgs) -> Result<(), Failure> {
    let (spec, cases, out) = load(&args.spec, args.out.as_deref())?;
    let interval = args.checkpoint_interval;
    if !(interval.is_finite() && interval > 0.0) {
        return Err(Failure::bad_input(format!(
            "--checkpoint-interval must be a positive number of seconds, not {interval}"
        )));
    }
    let jobs = usize::from(args.jobs);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads_per_job = args
        .threads_per_job
        .map_or((cores / jobs).max(1), usize::from);
    let options = Options {
        jobs,
        threads_per_job,
        shard: args.shard.unwrap_or(Shard::ALL),
        retry_failed: args.retry_failed,
    };
    eprintln!(
        "settle sweep run {}: {} cases → {} ({jobs} job(s) × {threads_per_job} thread(s))",
        spec.file,
        cases.len(),
        out.display()
    );
    // Hidden when stderr is not a terminal.
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} finished, {msg}, {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template"),
    );
    let show = |c: &Counts| {
        bar.set_length(c.total as u64);
        bar.set_position((c.done + c.failed) as u64);
        bar.set_message(format!(
            "{} done, {} running, {} failed",
            c.done, c.running, c.failed
        ));
    };
    let solver = Solver {
        checkpoint_interval: args.checkpoint_interval,
    };
    let report = run_sweep(&spec.file, &cases, &out, &solver, &options, &show)
        .map_err(|e| Failure::failed(e.to_string()))?;
    bar.finish_and_clear();
    let c = report.counts;
    println!(
        "sweep {}: {} of {} cases done ({} before this start), {} failed; manifest {}",
        spec.file,
        c.done,
        c.total,
        c.skipped,
        c.failed,
        report.manifest.display()
    );
    if report.failures.is_empty() {
        return Ok(());
    }
    for (id, error) in &report.failures {
        eprintln!("case {id} failed: {error}");
    }
    Err(Failure::failed(format!(
        "{} case(s) failed; their errors are in their status.json (rerun them with --retry-failed)",
        report.failures.len()
    )))
}

fn slurm_command(args: SlurmArgs) -> Result<(), Failure> {
    let (spec, cases, out) = load(&args.spec, args.out.as_deref())?;
    let shards = args.shards.map_or(cases.len(), |n| n as usize);
    let absolute = |p: &Path| -> Result<PathBuf, Failure> {
        std::path::absolute(p)
            .map_err(|e| Failure::failed(format!("cannot resolve {}: {e}", p.display())))
    };
    let settle = std::env::current_exe()
        .map_err(|e| Failure::failed(format!("cannot find the settle executable: {e}")))?;
    let (spec_path, out_path) = (absolute(&args.spec)?, absolute(&out)?);
    let mut options = String::new();
    if let Some(partition) = &args.partition {
        options += &format!("#SBATCH --partition={partition}\n");
    }
    if let Some(account) = &args.account {
        options += &format!("#SBATCH --account={account}\n");
    }
    let script = format!(
        r#"#!/bin/bash
# Written by `settle sweep slurm {spec_file}`: {count} cases in {shards} array tasks; task i runs
# the cases whose index is i modulo {shards}. Submit with `sbatch {script}`; submitting again
# resumes the sweep (done cases are skipped, interrupted ones continue from their checkpoints).
#SBATCH --job-name=settle-sweep
#SBATCH --array=0-{last}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task={cpus}
#SBATCH --time={time}
#SBATCH --output={out}/slurm-%A_%a.log
{options}
exec "{settle}" sweep run "{spec}" --out "{out}" --jobs 1 --threads-per-job "${{SLURM_CPUS_PER_TASK:-{cpus}}}" --shard "$SLURM_ARRAY_TASK_ID/{shards}"
"#,
        spec_file = spec.file,
        count = cases.len(),
        script = out_path.join("sweep.slurm").display(),
        last = shards - 1,
        cpus = args.cpus_per_task,
        time = args.time,
        out = out_path.display(),
        settle = settle.display(),
        spec = spec_path.display(),
    );
    let path = out.join("sweep.slurm");
    write_atomic(&path, script.as_bytes())
        .map_err(|e| Failure::failed(format!("cannot write {}: {e}", path.display())))?;
    println!(
        "Slurm array job for {} cases in {shards} tasks written to {} (submit: sbatch {})",
        cases.len(),
        path.display(),
        path.display()
    );
    Ok(())
}
