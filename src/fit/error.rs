//! What can go wrong in a fit, each naming the file, row, column, key or rule concerned.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum FitError {
    #[error("{path}: {reason}")]
    Read { path: PathBuf, reason: String },
    #[error("{path}: the dataset has no column `{column}`, which {why}")]
    MissingColumn {
        path: PathBuf,
        column: String,
        why: String,
    },
    #[error("{path}, line {line}, column `{column}`: {value:?} must be {rule}")]
    BadValue {
        path: PathBuf,
        line: usize,
        column: String,
        value: String,
        rule: String,
    },
    #[error("{0}")]
    BadArgument(String),
    #[error("{path}: `{key}` must {rule}")]
    Spec {
        path: PathBuf,
        key: String,
        rule: String,
    },
    #[error("model `{model}`: {reason}")]
    Degenerate { model: String, reason: String },
    #[error("model `{model}`: {reason}")]
    Solve { model: String, reason: String },
    #[error("cannot write {path}: {reason}")]
    Write { path: PathBuf, reason: String },
}

impl From<crate::io::FigureError> for FitError {
    fn from(e: crate::io::FigureError) -> Self {
        FitError::Write {
            path: e.path,
            reason: e.reason,
        }
    }
}

impl FitError {
    /// Whether the error is the input's (exit status 2) rather than the fit's or the disk's.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, FitError::Solve { .. } | FitError::Write { .. })
    }
}
