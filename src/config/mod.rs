//! Case files: TOML → raw serde schema (`raw`) → validated [`Case`] in SI units (`validate`).
//!
//! Every rule lives in `validate` (the rheology table in `rheology`); every error names the file, the key, the rule and the value
//! (`case.toml: fluid.viscosity must be > 0, got -1`). `Case::to_toml` writes the case back with
//! every default filled in, and reading that file gives the same `Case`.

mod case;
mod cell_counts;
mod contacts;
mod error;
mod particles;
mod raw;
mod rheology;
mod stream;
mod validate;

pub use case::{Case, HealthControl, OutputControl, StepControl, StopControl, TimeControl};
pub use cell_counts::multigrid_friendly;
pub use contacts::{contact_domain, ContactSetup, Pipe, MIN_STEPS_PER_COLLISION};
pub use error::CaseError;
pub use particles::MIN_CELLS_PER_DIAMETER;

use std::path::Path;

impl Case {
    /// Reads and validates a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Unreadable {
            file: name.clone(),
            reason: e.to_string(),
        })?;
        Case::from_toml(&text, &name)
    }

    /// Validates a case given as TOML text; `file` names it in messages.
    pub fn from_toml(text: &str, file: &str) -> Result<Case, CaseError> {
        let raw = raw::parse(text, file)?;
        validate::validate(&raw, file)
    }

    /// The case as TOML with every default filled in.
    pub fn to_toml(&self) -> String {
        raw::to_toml(&self.to_raw())
    }
}
