//! Checkpoints: everything a run carries from step to step, in the run folder's
//! `checkpoint.bin`, so that `settle run --resume DIR` continues a killed run and takes the
//! same steps, bit for bit, as a run never stopped.
//!
//! ```text
//! checkpoint.bin = MAGIC ‖ postcard(Header) ‖ postcard(SimulationState, Progress)
//! Header   = format, settle version, the resolved case file, step, time, wall time so far
//! Progress = time-series rows, snapshot index, next snapshot time, terminal monitor,
//!            last step's statistics, longest step, warning flag
//! ```
//!
//! postcard stores an `f64` as its eight bytes, so every value (NaN included) comes back exactly.
//! A checkpoint is written atomically (write, then rename) at a step whose health was checked,
//! so the last healthy state a divergence report needs is the checkpointed one; it is read
//! back only by the same `settle` version for the same resolved case.

use super::{Monitor, Snapshots};
use crate::config::Case;
use crate::fluid::StepStats;
use crate::io::{write_atomic, ParticleRow, TimeSeries};
use crate::simulation::{Simulation, SimulationState};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The checkpoint's file name in the run folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// The first bytes of a checkpoint file.
const MAGIC: &[u8] = b"settle checkpoint\n";

/// The layout of the file; a change to it or to any checkpointed type changes the version too.
const FORMAT: u32 = 2;

/// What identifies a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    format: u32,
    version: String,
    /// The resolved case file of the run.
    case: String,
    step: u64,
    time: f64,
    /// Wall time of the run up to the checkpoint [s].
    wall_seconds: f64,
}

/// The run loop's own state: what it has recorded and what it watches.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Progress {
    pub series: TimeSeries,
    pub particle_series: TimeSeries<ParticleRow>,
    pub snapshots: Snapshots,
    /// Simulated time of the next snapshot [s] (infinite without snapshots in between).
    pub next_snapshot: f64,
    pub monitor: Option<Monitor>,
    pub last_stats: StepStats,
    /// The longest step chosen so far [s] (the step-collapse check).
    pub longest_step: f64,
    pub warned_unconverged: bool,
}

impl Progress {
    /// The progress of a new run of `case` in `out`.
    pub fn new(case: &Case, out: &Path) -> Self {
        let interval = case.output.fields_interval;
        Progress {
            series: TimeSeries::new(out.join("timeseries.csv")),
            particle_series: TimeSeries::new(out.join("particles.csv")),
            snapshots: Snapshots::new(out),
            next_snapshot: if interval > 0.0 {
                interval
            } else {
                f64::INFINITY
            },
            monitor: case.kind.map(|kind| Monitor::new(case, kind)),
            last_stats: StepStats::default(),
            longest_step: 0.0,
            warned_unconverged: false,
        }
    }

    /// Points the outputs at the run folder `out`.
    fn relocate(&mut self, out: &Path) {
        self.series.relocate(out.join("timeseries.csv"));
        self.particle_series.relocate(out.join("particles.csv"));
        self.snapshots.relocate(out);
    }
}

/// Why a run cannot continue from its folder.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    #[error("{0} holds no checkpoint ({CHECKPOINT_FILE}): the run there finished (summary.json), or was stopped before its first checkpoint; start it again with --overwrite")]
    Missing(PathBuf),
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path} is not a checkpoint this settle ({version}, format {FORMAT}) can read: {why}", version = env!("CARGO_PKG_VERSION"))]
    Unreadable { path: PathBuf, why: String },
    #[error("{path} was written for another case than {out}/case.toml; start the run again with --overwrite")]
    OtherCase { path: PathBuf, out: PathBuf },
    #[error("{path} does not fit the case: {why}")]
    Mismatch { path: PathBuf, why: String },
}

/// Writes the checkpoint of `sim` and `progress` (with `wall_seconds` of wall time so far)
/// into the run folder `out`; returns its size [bytes].
pub fn write_checkpoint(
    out: &Path,
    case_toml: &str,
    sim: &Simulation,
    progress: &Progress,
    wall_seconds: f64,
) -> std::io::Result<usize> {
    let header = Header {
        format: FORMAT,
        version: env!("CARGO_PKG_VERSION").into(),
        case: case_toml.into(),
        step: sim.state.step,
        time: sim.state.time,
        wall_seconds,
    };
    let encode =
        |e: postcard::Error| std::io::Error::other(format!("cannot encode the checkpoint: {e}"));
    let bytes = postcard::to_extend(&header, MAGIC.to_vec()).map_err(encode)?;
    // Read back as `(SimulationState, Progress)`: a reference encodes as its value.
    let bytes = postcard::to_extend(&(sim.save(), progress), bytes).map_err(encode)?;
    write_atomic(&out.join(CHECKPOINT_FILE), &bytes)?;
    Ok(bytes.len())
}

/// A run taken up from its checkpoint.
pub struct Resumed {
    pub sim: Simulation,
    pub progress: Progress,
    /// Wall time of the run up to the checkpoint [s].
    pub wall_seconds: f64,
}

/// The simulation and progress of `case` checkpointed in the run folder `out`.
pub fn read_checkpoint(case: &Case, out: &Path) -> Result<Resumed, ResumeError> {
    let path = out.join(CHECKPOINT_FILE);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ResumeError::Missing(out.to_path_buf()))
        }
        Err(source) => return Err(ResumeError::Io { path, source }),
    };
    let unreadable = |why: String| ResumeError::Unreadable {
        path: path.clone(),
        why,
    };
    let body = bytes
        .strip_prefix(MAGIC)
        .ok_or_else(|| unreadable("it does not start as a checkpoint does".into()))?;
    let (header, body): (Header, _) =
        postcard::take_from_bytes(body).map_err(|e| unreadable(e.to_string()))?;
    if header.format != FORMAT || header.version != env!("CARGO_PKG_VERSION") {
        return Err(unreadable(format!(
            "it was written by settle {} in format {}",
            header.version, header.format
        )));
    }
    if header.case != case.to_toml() {
        return Err(ResumeError::OtherCase {
            path,
            out: out.to_path_buf(),
        });
    }
    let (saved, mut progress): (SimulationState, Progress) =
        postcard::from_bytes(body).map_err(|e| unreadable(e.to_string()))?;
    let sim = Simulation::resume(case, saved).map_err(|why| ResumeError::Mismatch {
        path: path.clone(),
        why,
    })?;
    progress.relocate(out);
    Ok(Resumed {
        sim,
        progress,
        wall_seconds: header.wall_seconds,
    })
}
