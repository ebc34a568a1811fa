//! `settle`: parse the command line, run, map the outcome to an exit status.

fn main() -> std::process::ExitCode {
    settle::cli::main()
}
