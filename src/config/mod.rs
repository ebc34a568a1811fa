//! Case files: TOML → raw serde schema (`raw`) → validated [`Case`] in SI units (`validate`), or
//! a [`DemCase`] when the file has `[contacts]` and no `[fluid]` (`dem_case`); [`Input`] reads
//! either.
//!
//! Every rule lives in `validate` (the rheology table in `rheology`); every error names the file, the key, the rule and the value
//! (`case.toml: fluid.viscosity must be > 0, got -1`). `Case::to_toml` writes the case back with
//! every default filled in, and reading that file gives the same `Case`.

mod case;
mod cell_counts;
mod contacts;
mod dem_case;
mod error;
mod frame;
mod mean_flow;
mod particles;
mod raw;
mod rheology;
mod stream;
mod stretching;
mod terminal;
pub use terminal::DEFAULT_SETTLING_WINDOW;
mod validate;

pub use case::{
    Case, HealthControl, OutputControl, StepControl, StopControl, TerminalControl, TimeControl,
};
pub use cell_counts::multigrid_friendly;
pub use contacts::{contact_domain, ContactSetup, Pipe, MIN_STEPS_PER_COLLISION};
pub use dem_case::DemCase;
pub use error::CaseError;
pub use particles::MIN_CELLS_PER_DIAMETER;
pub(crate) use raw::map_serde_error;
pub use stretching::{DEFAULT_MAX_RATIO, MAX_RATIO_LIMIT};
pub use validate::{DEFAULT_CFL, DEFAULT_VISCOUS_REDUCTION, STEP_LIMIT_CFL, STEP_LIMIT_STABILITY};

use std::path::Path;

/// What a case file describes: a simulation with a fluid, or spheres and contacts alone.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    Coupled(Box<Case>),
    DemOnly(Box<DemCase>),
}

impl Input {
    /// Reads and validates a case file of either kind.
    pub fn load(path: &Path) -> Result<Input, CaseError> {
        let name = path.display().to_string();
        let text = read(path)?;
        Input::from_toml(&text, &name)
    }

    /// The case as TOML with every default filled in.
    pub fn to_toml(&self) -> String {
        match self {
            Input::Coupled(case) => case.to_toml(),
            Input::DemOnly(case) => case.to_toml(),
        }
    }

    /// Validates TOML text of either kind; `file` names it in messages.
    pub fn from_toml(text: &str, file: &str) -> Result<Input, CaseError> {
        let raw = raw::parse(text, file)?;
        if raw.fluid.is_none() && raw.contacts.is_some() {
            Ok(Input::DemOnly(Box::new(dem_case::validate_dem(
                &raw, file,
            )?)))
        } else {
            Ok(Input::Coupled(Box::new(validate::validate(&raw, file)?)))
        }
    }
}

fn read(path: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(path).map_err(|e| CaseError::Unreadable {
        file: path.display().to_string(),
        reason: e.to_string(),
    })
}

impl DemCase {
    /// Validates a DEM-only case given as TOML text; `file` names it in messages.
    pub fn from_toml(text: &str, file: &str) -> Result<DemCase, CaseError> {
        match Input::from_toml(text, file)? {
            Input::DemOnly(case) => Ok(*case),
            Input::Coupled(_) => Err(CaseError::Invalid {
                file: file.into(),
                key: "fluid".into(),
                rule: "be left out of a DEM-only case".into(),
                value: "a [fluid] table".into(),
            }),
        }
    }
}

impl Case {
    /// Reads and validates a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        Case::from_toml(&read(path)?, &path.display().to_string())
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
