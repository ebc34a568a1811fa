//! `settle verify`: named validation cases, measured against published values.

use super::{with_threads, Failure};
use crate::io::write_atomic;
use crate::verify::{registry, Outcome};
use clap::Args;
use std::path::{Path, PathBuf};

/// Run validation cases and compare with published values.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle verify --list\n  settle verify --quick\n  settle verify ghia_re100_centreline --json\n  settle verify ten_cate_e1_peak_velocity --curves docs/data\n\nExit status 1 if any case fails."
)]
pub struct VerifyArgs {
    /// Cases to run [default: all, or the quick ones with --quick].
    pub names: Vec<String>,
    /// List the cases and exit.
    #[arg(long)]
    pub list: bool,
    /// Only the quick cases (together well under a minute).
    #[arg(long)]
    pub quick: bool,
    /// Print the results as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the measured curves (settling histories) to DIR/<case>.csv.
    #[arg(long, value_name = "DIR")]
    pub curves: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

pub fn run(args: VerifyArgs) -> Result<(), Failure> {
    let cases = registry();
    if args.list {
        for case in &cases {
            println!(
                "{:<28} {:<6} {}",
                case.name,
                if case.quick { "quick" } else { "long" },
                case.summary
            );
        }
        return Ok(());
    }
    if let Some(unknown) = args
        .names
        .iter()
        .find(|n| !cases.iter().any(|c| c.name == n.as_str()))
    {
        let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
        return Err(Failure::bad_input(format!(
            "unknown verification case `{unknown}` (known: {})",
            names.join(", ")
        )));
    }
    let selected: Vec<_> = cases
        .into_iter()
        .filter(|c| {
            if args.names.is_empty() {
                !args.quick || c.quick
            } else {
                args.names.iter().any(|n| n == c.name)
            }
        })
        .collect();
    let json = args.json;
    let outcomes: Vec<Outcome> = with_threads(args.threads.map(usize::from), || {
        selected
            .iter()
            .map(|case| {
                let outcome = (case.run)();
                if !json {
                    print_outcome(&outcome);
                }
                if let Some(folder) = &args.curves {
                    write_curve(folder, &outcome)?;
                }
                Ok(outcome)
            })
            .collect::<Result<_, Failure>>()
    })??;
    let failed: Vec<&str> = outcomes
        .iter()
        .filter(|o| !o.passed)
        .map(|o| o.name.as_str())
        .collect();
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&outcomes).expect("outcomes serialise")
        );
    } else {
        println!(
            "{} passed, {} failed",
            outcomes.len() - failed.len(),
            failed.len()
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::failed(format!(
            "verification failed: {}",
            failed.join(", ")
        )))
    }
}

/// Writes the outcome's curve, if it has one, to `folder/<name>.csv` as soon as the case ends.
fn write_curve(folder: &Path, outcome: &Outcome) -> Result<(), Failure> {
    let Some(curve) = &outcome.curve else {
        return Ok(());
    };
    let path = folder.join(format!("{}.csv", outcome.name));
    write_atomic(&path, curve.to_csv().as_bytes())
        .map_err(|e| Failure::failed(format!("cannot write {}: {e}", path.display())))
}

fn print_outcome(o: &Outcome) {
    println!(
        "{:<28} {:>4}  measured {:<11.4e} reference {:<11.4e} error {:<10.3e} criterion {:<9} {:>6.1} s",
        o.name,
        if o.passed { "pass" } else { "FAIL" },
        o.measured,
        o.reference,
        o.error,
        o.criterion,
        o.seconds
    );
    println!("    {} — {}", o.quantity, o.source);
    println!("    {}", o.detail);
}
