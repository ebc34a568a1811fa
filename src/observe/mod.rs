//! Observers of a running simulation: the health check, the yielded envelope of a sphere, the
//! dimensionless groups of its motion, its terminal state and the run's summary.

mod batch_means;
mod envelope;
mod groups;
mod health;
mod summary;
mod terminal;

pub use batch_means::{batch_means, BatchEstimate};
pub use envelope::yielded_envelope;
pub use groups::{groups, Drag, FlowLaw, Groups};
pub use health::{check_health, check_step, HealthFailure, HealthLimits, MIN_STEP_RATIO};
pub use summary::{flow_law, Inputs, Outputs, RunFacts, Summary, SummaryGroups, VERSION};
pub use terminal::{relaxation_time, SteadyWindow, WindowMagnitudes, MIN_WINDOW_SAMPLES};
