//! Aggregation: every case of a sweep folder into one tidy table, one row per case, the columns
//! of `columns` (the case's id, index and status, the sweep's axis values, then the inputs,
//! groups, outputs and cost from its `summary.json`), ordered by case index, written as CSV and
//! optionally Parquet with polars.
//!
//! The case list is the sweep's `manifest.json`; each case's state is its own `status.json`
//! (the authority, as for the runner). A done case whose summary is missing, malformed or lacks
//! a column is never dropped: it gets a row with status `unreadable-summary` and the reason in
//! `error`, and is reported as a problem. Failed cases keep their error; cases not yet run are
//! `pending` or `running`.

mod columns;
mod table;

pub use columns::{ColumnSpec, ColumnType, AXIS_PREFIX, CASE_COLUMNS, SUMMARY_COLUMNS};
pub use table::{write_csv, write_parquet};

use crate::sweep::{case_folder, read_status, Manifest, State};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    #[error("{path}: cannot read the sweep's manifest: {reason} (is this a folder written by `settle sweep run`?)")]
    Manifest { path: PathBuf, reason: String },
    #[error("cannot write {path}: {reason}")]
    Write { path: PathBuf, reason: String },
}

/// A case whose row could not be filled from its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub case_id: String,
    pub message: String,
}

/// The table of a sweep: its columns in order, each a value per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Name, type and values (`Value::Null` where missing), in column order.
    pub columns: Vec<(String, ColumnType, Vec<Value>)>,
    pub problems: Vec<Problem>,
}

impl Dataset {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.2.len())
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<&[Value]> {
        self.columns
            .iter()
            .find(|c| c.0 == name)
            .map(|c| c.2.as_slice())
    }
}

/// Reads every case of the sweep in `sweep`.
pub fn aggregate(sweep: &Path) -> Result<Dataset, DatasetError> {
    let path = sweep.join("manifest.json");
    let manifest: Manifest = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|text| serde_json::from_str(&text).map_err(|e| e.to_string()))
        .map_err(|reason| DatasetError::Manifest {
            path: path.clone(),
            reason,
        })?;
    let mut entries = manifest.cases.clone();
    entries.sort_by_key(|e| e.index);
    let mut axes: Vec<String> = Vec::new();
    for entry in &entries {
        for key in entry.inputs.keys() {
            if !axes.contains(key) {
                axes.push(key.clone());
            }
        }
    }
    let mut rows: Vec<BTreeMap<String, Value>> = Vec::new();
    let mut problems = Vec::new();
    for entry in &entries {
        let folder = case_folder(sweep, &entry.id);
        let status = read_status(&folder);
        let mut row = BTreeMap::new();
        row.insert("case_id".into(), Value::from(entry.id.clone()));
        row.insert("case_index".into(), Value::from(entry.index as u64));
        for (key, value) in &entry.inputs {
            row.insert(format!("{AXIS_PREFIX}{key}"), value.clone());
        }
        let state = match status.state {
            State::Pending => "pending",
            State::Running => "running",
            State::Failed => "failed",
            State::Done => "done",
        };
        row.insert("status".into(), Value::from(state));
        row.insert(
            "error".into(),
            status.error.clone().map_or(Value::Null, Value::from),
        );
        if status.state == State::Done {
            match read_summary(&folder.join("summary.json")) {
                Ok(summary) => row.extend(summary),
                Err(message) => {
                    row.insert("status".into(), Value::from("unreadable-summary"));
                    row.insert("error".into(), Value::from(message.clone()));
                    problems.push(Problem {
                        case_id: entry.id.clone(),
                        message,
                    });
                }
            }
        }
        rows.push(row);
    }
    let mut columns = Vec::new();
    for spec in CASE_COLUMNS.iter().chain(&SUMMARY_COLUMNS) {
        columns.push((spec.name.to_string(), spec.kind, gather(&rows, spec.name)));
        if spec.name == "settle_version" {
            // The sweep's own variables come right after the case's identity.
            for key in &axes {
                let name = format!("{AXIS_PREFIX}{key}");
                let values = gather(&rows, &name);
                let numeric = values.iter().all(|v| v.is_number() || v.is_null());
                let kind = if numeric {
                    ColumnType::Number
                } else {
                    ColumnType::Text
                };
                columns.push((name, kind, values));
            }
        }
    }
    Ok(Dataset { columns, problems })
}

fn gather(rows: &[BTreeMap<String, Value>], name: &str) -> Vec<Value> {
    rows.iter()
        .map(|r| r.get(name).cloned().unwrap_or(Value::Null))
        .collect()
}

/// The summary columns of the `summary.json` at `path`, each checked for its type.
fn read_summary(path: &Path) -> Result<BTreeMap<String, Value>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let json: Value = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not valid JSON: {e}", path.display()))?;
    let mut values = BTreeMap::new();
    let top = ["settle_version"].iter().map(|&name| (name, ""));
    let summary_columns = SUMMARY_COLUMNS.iter().map(|c| (c.name, c.section));
    for (name, section) in top.chain(summary_columns) {
        let holder = if section.is_empty() {
            Some(&json)
        } else {
            json.get(section)
        };
        let key = if section.is_empty() {
            name.to_string()
        } else {
            format!("{section}.{name}")
        };
        let value = holder
            .and_then(|h| h.get(name))
            .ok_or_else(|| format!("{}: has no `{key}`", path.display()))?;
        let kind = SUMMARY_COLUMNS
            .iter()
            .find(|c| c.name == name)
            .map_or(ColumnType::Text, |c| c.kind);
        let fits = match kind {
            _ if value.is_null() => true,
            ColumnType::Text => value.is_string(),
            ColumnType::Number => value.is_number(),
            ColumnType::Integer => value.is_u64(),
        };
        if !fits {
            return Err(format!(
                "{}: `{key}` should be {}, got {value}",
                path.display(),
                match kind {
                    ColumnType::Text => "a string",
                    ColumnType::Number => "a number",
                    ColumnType::Integer => "a whole number",
                }
            ));
        }
        values.insert(name.to_string(), value.clone());
    }
    // A summary's `status` is the case's outcome (steady, arrested, …).
    let status = json
        .get("status")
        .and_then(Value::as_str)
        .ok_or_else(|| format!("{}: has no `status`", path.display()))?;
    values.insert("status".into(), Value::from(status));
    Ok(values)
}
