//! Observers of a running simulation: the health check and the yielded envelope of a sphere
//! (and, later, terminal-state detection and drag).

mod envelope;
mod health;

pub use envelope::yielded_envelope;
pub use health::{check_health, HealthFailure, HealthLimits};
