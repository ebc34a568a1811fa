//! The back-end that runs a sweep's case with the solver, as `settle run` would, in the case's
//! folder, its progress lines in `run.log` there. An interrupted case starts again from its
//! beginning (its earlier outputs removed first).

use super::design::SweepCase;
use super::runner::Backend;
use crate::config::Input;
use crate::run::{prepare_output, run_case, run_dem_case};
use std::io::Write;
use std::path::Path;

/// Runs cases with the solver.
pub struct Solver;

impl Backend for Solver {
    fn run(&self, case: &SweepCase, folder: &Path) -> Result<(), String> {
        let file = folder.join("case.toml").display().to_string();
        let input = Input::from_toml(&case.resolved, &file).map_err(|e| e.to_string())?;
        prepare_output(folder, true).map_err(|e| e.to_string())?;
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
        let result = match &input {
            Input::Coupled(case) => run_case(case, folder, &mut progress).map(|_| ()),
            Input::DemOnly(case) => run_dem_case(case, folder, &mut progress).map(|_| ()),
        };
        result.map_err(|e| e.to_string())
    }
}
