//! `settle aggregate`: every case of a sweep folder becomes one row, in case order; a done case
//! whose summary is missing or malformed is reported and kept as a row, never dropped; the
//! columns are the documented ones (data/README.md).

mod common;

use common::settle;
use settle::dataset::{aggregate, CASE_COLUMNS, SUMMARY_COLUMNS};
use settle::observe::{Inputs, Outputs, RunFacts, Summary, SummaryGroups, VERSION};
use std::path::Path;

fn summary(velocity: f64) -> Summary {
    Summary {
        settle_version: VERSION,
        kind: Some("settling-column"),
        status: "steady",
        inputs: Inputs {
            rheology: Some("bingham"),
            fluid_density: Some(1000.0),
            diameter: Some(0.01),
            ..Inputs::default()
        },
        groups: SummaryGroups {
            ga: Some(10.0),
            re: Some(3.3),
            ..SummaryGroups::default()
        },
        outputs: Outputs {
            velocity: Some(velocity),
            ..Outputs::default()
        },
        run: RunFacts {
            steps: 500,
            time: 2.0,
            stop_reason: "terminal",
            wall_time: 20.0,
        },
    }
}

/// A sweep folder of five cases over `settling.galileo`: done, failed, done with a malformed
/// summary, done without one, and pending.
fn write_sweep(dir: &Path) {
    let states = ["done", "failed", "done", "done", "pending"];
    let mut cases = Vec::new();
    for (index, state) in states.iter().enumerate() {
        let id = format!("{index:016x}");
        let folder = dir.join("cases").join(&id);
        std::fs::create_dir_all(&folder).unwrap();
        let error = (*state == "failed").then_some("diverged at step 12");
        if *state != "pending" {
            let status = serde_json::json!({ "state": state, "error": error });
            std::fs::write(folder.join("status.json"), status.to_string()).unwrap();
        }
        match index {
            0 => std::fs::write(
                folder.join("summary.json"),
                serde_json::to_string(&summary(0.1)).unwrap(),
            )
            .unwrap(),
            2 => std::fs::write(folder.join("summary.json"), "{ \"status\": ").unwrap(),
            _ => {}
        }
        cases.push(serde_json::json!({
            "index": index, "id": id, "state": state, "error": error,
            "inputs": { "settling.galileo": 10.0 * (index + 1) as f64 },
        }));
    }
    let manifest = serde_json::json!({ "spec": "spec.toml", "version": VERSION, "cases": cases });
    std::fs::write(dir.join("manifest.json"), manifest.to_string()).unwrap();
}

#[test]
fn every_case_is_a_row_and_unreadable_summaries_are_reported_not_dropped() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path());
    let data = aggregate(dir.path()).unwrap();
    assert_eq!(data.rows(), 5);
    let text = |name: &str| -> Vec<String> {
        data.column(name)
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap_or("").to_string())
            .collect()
    };
    assert_eq!(
        text("status"),
        [
            "steady",
            "failed",
            "unreadable-summary",
            "unreadable-summary",
            "pending"
        ]
    );
    assert_eq!(text("error")[1], "diverged at step 12");
    assert!(
        text("error")[2].contains("not valid JSON"),
        "{:?}",
        text("error")
    );
    assert!(
        text("error")[3].contains("cannot read"),
        "{:?}",
        text("error")
    );
    assert_eq!(data.problems.len(), 2);
    assert_eq!(data.column("velocity").unwrap()[0].as_f64(), Some(0.1));
    assert!(data.column("velocity").unwrap()[1].is_null());
    let galileo: Vec<f64> = data
        .column("axis.settling.galileo")
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(galileo, [10.0, 20.0, 30.0, 40.0, 50.0]);

    // The command writes the table and exits 1 for the two problems.
    let out = settle(
        &["aggregate", ".", "-o", "data/sweep.csv", "--parquet"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("0000000000000002") && stderr.contains("0000000000000003"),
        "{stderr}"
    );
    let mut reader = csv::Reader::from_path(dir.path().join("data/sweep.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let expected: Vec<String> = CASE_COLUMNS
        .iter()
        .map(|c| c.name.to_string())
        .chain(["axis.settling.galileo".to_string()])
        .chain(SUMMARY_COLUMNS.iter().map(|c| c.name.to_string()))
        .collect();
    assert_eq!(header, expected);
    assert_eq!(reader.records().count(), 5);
    let parquet = std::fs::read(dir.path().join("data/sweep.parquet")).unwrap();
    assert!(parquet.starts_with(b"PAR1") && parquet.ends_with(b"PAR1"));
}

#[test]
fn a_folder_without_a_manifest_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = settle(&["aggregate", ".", "-o", "x.csv"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("manifest.json"), "{stderr}");
    assert!(!dir.path().join("x.csv").exists());
}

#[test]
fn data_readme_documents_every_column() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/README.md")).unwrap();
    for column in CASE_COLUMNS.iter().chain(&SUMMARY_COLUMNS) {
        let row = format!("| `{}` | {} |", column.name, column.unit);
        assert!(readme.contains(&row), "data/README.md has no row `{row}`");
    }
}
