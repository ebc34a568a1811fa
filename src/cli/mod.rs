//! The command line: one file per subcommand. `run` maps every outcome to an exit status:
//! 0 success, 1 a failed run or verification, 2 bad input, 3 a run paused at its checkpoint.

mod aggregate;
mod bench;
mod fit;
mod plot;
mod run;
mod sweep;
mod verify;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Exit status of a failed run or verification.
pub const EXIT_FAILED: u8 = 1;
/// Exit status of bad input (case file, arguments).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status of a run paused at its checkpoint (`settle run --pause-at-step`, `--wall-limit`).
pub const EXIT_PAUSED: u8 = 3;

#[derive(Debug, Parser)]
#[command(
    name = "settle",
    version,
    about = "Fully-resolved simulations of particles settling in yield-stress fluids",
    after_help = "Examples:\n  settle run sweeps/examples/cavity.toml --out runs/cavity\n  settle verify --quick\n  settle bench fluid --n 64 --steps 20\n  settle sweep run sweeps/examples/cavity_reynolds.toml\n  settle aggregate runs/cavity_reynolds -o data/cavity_reynolds.csv\n  settle fit --data data/hb_single.csv --model inertial-hb --compare\n  settle plot yield runs/towed\n\nExit status: 0 success, 1 failed run or verification, 2 bad input, 3 run paused."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    Run(run::RunArgs),
    Verify(verify::VerifyArgs),
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    #[command(subcommand)]
    Sweep(sweep::SweepCommand),
    Aggregate(aggregate::AggregateArgs),
    Fit(fit::FitArgs),
    #[command(subcommand)]
    Plot(plot::PlotCommand),
}

/// A failure with the exit status it maps to.
#[derive(Debug)]
pub struct Failure {
    pub status: u8,
    pub message: String,
}

impl Failure {
    pub fn bad_input(message: impl Into<String>) -> Self {
        Failure {
            status: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }

    pub fn failed(message: impl Into<String>) -> Self {
        Failure {
            status: EXIT_FAILED,
            message: message.into(),
        }
    }

    /// Not a failure: the run stopped at a checkpoint as asked, and says how to go on.
    pub fn paused(message: impl Into<String>) -> Self {
        Failure {
            status: EXIT_PAUSED,
            message: message.into(),
        }
    }
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Verify(args) => verify::run(args),
        Command::Bench(command) => bench::run(command),
        Command::Sweep(command) => sweep::run(command),
        Command::Aggregate(args) => aggregate::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Plot(command) => plot::run(command),
    }
}

/// Runs `work` on a rayon pool of `threads` threads (the default pool when `None`).
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, Failure> {
    match threads {
        None => Ok(work()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Failure::failed(format!("cannot start {n} threads: {e}")))?;
            Ok(pool.install(work))
        }
    }
}

/// Entry point used by `main`.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) if failure.status == EXIT_PAUSED => {
            eprintln!("{}", failure.message);
            ExitCode::from(failure.status)
        }
        Err(failure) => {
            eprintln!("error: {}", failure.message);
            ExitCode::from(failure.status)
        }
    }
}
