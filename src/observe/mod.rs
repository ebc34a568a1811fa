//! Observers of a running simulation: the health check, the yielded envelope of a sphere and
//! the dimensionless groups of its motion (and, later, terminal-state detection).

mod envelope;
mod groups;
mod health;

pub use envelope::yielded_envelope;
pub use groups::{groups, Drag, FlowLaw, Groups};
pub use health::{check_health, HealthFailure, HealthLimits};
