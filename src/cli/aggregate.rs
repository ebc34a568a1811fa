//! `settle aggregate SWEEP_DIR -o data/NAME.csv [--parquet]`: a sweep's cases as one table.

use super::Failure;
use crate::dataset::{aggregate, write_csv, write_parquet};
use clap::Args;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Gather every case of a sweep folder into one tidy table (one row per case).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle aggregate runs/smoke -o data/smoke.csv\n  settle aggregate runs/hb_single -o data/hb_single.csv --parquet\n\nColumns: data/README.md. A done case whose summary.json is missing or malformed gets a row\nwith status unreadable-summary and the reason in `error`, and the exit status is 1."
)]
pub struct AggregateArgs {
    /// The sweep folder (`settle sweep run --out`).
    pub sweep: PathBuf,
    /// The CSV file to write.
    #[arg(short, long)]
    pub out: PathBuf,
    /// Also write the table as Parquet, next to the CSV (same name, .parquet).
    #[arg(long)]
    pub parquet: bool,
}

pub fn run(args: AggregateArgs) -> Result<(), Failure> {
    let dataset = aggregate(&args.sweep).map_err(|e| Failure::bad_input(e.to_string()))?;
    if let Some(parent) = args.out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| Failure::failed(format!("cannot create {}: {e}", parent.display())))?;
    }
    write_csv(&dataset, &args.out).map_err(|e| Failure::failed(e.to_string()))?;
    let mut written = vec![args.out.display().to_string()];
    if args.parquet {
        let parquet = args.out.with_extension("parquet");
        write_parquet(&dataset, &parquet).map_err(|e| Failure::failed(e.to_string()))?;
        written.push(parquet.display().to_string());
    }
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for status in dataset.column("status").unwrap_or_default() {
        *counts
            .entry(status.as_str().unwrap_or("?").into())
            .or_default() += 1;
    }
    let counts: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
    println!(
        "{} rows ({}) → {}",
        dataset.rows(),
        counts.join(", "),
        written.join(", ")
    );
    if dataset.problems.is_empty() {
        return Ok(());
    }
    for problem in &dataset.problems {
        eprintln!("case {}: {}", problem.case_id, problem.message);
    }
    Err(Failure::failed(format!(
        "{} done case(s) have no readable summary; their rows say unreadable-summary",
        dataset.problems.len()
    )))
}
