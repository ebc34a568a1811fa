//! The one error type of case input: what is wrong, where, and what the rule is.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum CaseError {
    #[error("{file}: cannot read: {reason}")]
    Unreadable { file: String, reason: String },
    #[error("{file}:{line}:{column}: TOML syntax error: {message}")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{file}: unknown key `{key}` (allowed here: {allowed})")]
    UnknownKey {
        file: String,
        key: String,
        allowed: String,
    },
    #[error("{file}: {key} is required ({hint})")]
    Missing {
        file: String,
        key: String,
        hint: String,
    },
    #[error("{file}: {key} has the wrong type: {message}")]
    Type {
        file: String,
        key: String,
        message: String,
    },
    #[error("{file}: {key} must {rule}, got {value}")]
    Invalid {
        file: String,
        key: String,
        rule: String,
        value: String,
    },
    #[error("{file}: {key} is no longer an input: {replacement}")]
    Withdrawn {
        file: String,
        key: String,
        replacement: String,
    },
}
