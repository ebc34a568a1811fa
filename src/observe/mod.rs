//! Observers of a running simulation: the health check (and, later, terminal-state detection,
//! drag and yield diagnostics).

mod health;

pub use health::{check_health, HealthFailure, HealthLimits};
