//! The back-end that runs a sweep's case with the solver, as `settle run` would, in the case's
//! folder, its progress lines in `run.log` there. An interrupted case continues from its
//! checkpoint when it has one (as `settle run --resume`), so a killed sweep loses at most
//! the wall time since each running case's last checkpoint; without one, or with one this
//! `settle` cannot take up, the case starts again from its beginning (its earlier outputs
//! removed first).

use super::design::SweepCase;
use super::runner::Backend;
use crate::config::Input;
use crate::run::{prepare_output, run_case, run_dem_case, RunError, RunOptions, CHECKPOINT_FILE};
use std::io::Write;
use std::path::Path;

/// Runs cases with the solver.
pub struct Solver {
    /// Wall time between a case's checkpoints [s].
    pub checkpoint_interval: f64,
}

impl Backend for Solver {
    fn run(&self, case: &SweepCase, folder: &Path) -> Result<(), String> {
        let file = folder.join("case.toml").display().to_string();
        let input = Input::from_toml(&case.resolved, &file).map_err(|e| e.to_string())?;
        let log_path = folder.join("run.log");
        let mut log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log_path)
            .map_err(|e| format!("cannot open {}: {e}", log_path.display()))?;
        let mut progress = |line: &str| {
            // A log line that cannot be written is not worth failing the case for.
            let _ = writeln!(log, "{line}");
        };
        let fresh = RunOptions {
            checkpoint_interval: self.checkpoint_interval,
            ..RunOptions::default()
        };
        let result = match &input {
            Input::Coupled(case) => {
                let resumed = if folder.join(CHECKPOINT_FILE).exists() {
                    let options = RunOptions {
                        resume: true,
                        ..fresh
                    };
                    match run_case(case, folder, &options, &mut progress) {
                        Err(RunError::Resume(e)) => {
                            progress(&format!("cannot resume: {e}; starting the case again"));
                            None
                        }
                        other => Some(other),
                    }
                } else {
                    None
                };
                match resumed {
                    Some(result) => result,
                    None => {
                        prepare_output(folder, true).map_err(|e| e.to_string())?;
                        run_case(case, folder, &fresh, &mut progress)
                    }
                }
            }
            Input::DemOnly(case) => {
                prepare_output(folder, true).map_err(|e| e.to_string())?;
                run_dem_case(case, folder, &mut progress)
            }
        };
        result.map(|_| ()).map_err(|e| e.to_string())
    }
}
