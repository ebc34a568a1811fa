//! The record of a sweep on disk.
//!
//! ```text
//! SWEEP_DIR/manifest.json        every case of the spec: index, id, inputs, state, error
//! SWEEP_DIR/cases/ID/case.toml   the resolved case
//! SWEEP_DIR/cases/ID/status.json its state (running, done, failed) and error; none: pending
//! SWEEP_DIR/cases/ID/...         what its run writes
//! ```
//!
//! A case's `status.json` is the authority on its state: it is written (atomically) when the
//! case starts and when it ends, so a sweep killed at any moment leaves every case pending,
//! running (interrupted), done or failed. `manifest.json` is rewritten from those states
//! whenever one changes; shards of one sweep on a cluster share the case folders, and each
//! rewrites the manifest with what it sees.

use super::design::SweepCase;
use crate::io::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a case stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    Pending,
    Running,
    Done,
    Failed,
}

/// A case's `status.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Status {
    pub state: State,
    /// Why it failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Wall time of its last run [s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_time: Option<f64>,
}

/// One case in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    pub index: usize,
    pub id: String,
    /// Each axis's key and value.
    pub inputs: serde_json::Map<String, serde_json::Value>,
    #[serde(flatten)]
    pub status: Status,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The spec file the sweep ran.
    pub spec: String,
    /// `settle` version that wrote it.
    pub version: String,
    pub cases: Vec<Entry>,
}

/// The folder of case `id`.
pub fn case_folder(sweep: &Path, id: &str) -> PathBuf {
    sweep.join("cases").join(id)
}

/// The state of the case in `folder` (pending if it has no readable status).
pub fn read_status(folder: &Path) -> Status {
    std::fs::read_to_string(folder.join("status.json"))
        .ok()
        .and_then(|text| serde_json::from_str(&text).ok())
        .unwrap_or(Status {
            state: State::Pending,
            error: None,
            wall_time: None,
        })
}

/// Writes the status of the case in `folder`.
pub fn write_status(folder: &Path, status: &Status) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(status).expect("a status serialises");
    write_atomic(&folder.join("status.json"), text.as_bytes())
}

/// The manifest entry of `case` in state `status`.
pub fn entry(case: &SweepCase, status: Status) -> Entry {
    let inputs = case
        .inputs
        .iter()
        .map(|(key, value)| (key.to_string(), toml_to_json(value)))
        .collect();
    Entry {
        index: case.index,
        id: case.id.clone(),
        inputs,
        status,
    }
}

fn toml_to_json(value: &toml::Value) -> serde_json::Value {
    serde_json::to_value(value).unwrap_or(serde_json::Value::Null)
}

/// Writes `manifest` into `sweep`.
pub fn write_manifest(sweep: &Path, manifest: &Manifest) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(manifest).expect("a manifest serialises");
    write_atomic(&sweep.join("manifest.json"), text.as_bytes())
}
