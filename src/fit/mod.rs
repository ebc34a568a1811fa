//! Drag correlations fitted to a dataset (`settle fit`). A drag law $C_d(\mathrm{Re}_{PL},
//! \mathrm{Re}^*, \mathrm{Bi}, n; \theta)$ is fitted to what a free sphere does with it: for each
//! row, the velocity at which the law's drag balances the sphere's weight,
//!
//! $$ \hat\theta = \arg\min_\theta \sum_i w_i \left(\frac{\ln U_p(\mathrm{Ga}_i, Y_i, n_i,
//!    \varphi_i; \theta) - \ln U_{o,i}}{\sigma_i}\right)^2, $$
//!
//! so the residual is on the measured velocity alone, never on C_d against Re, where the same
//! noisy U sits on both axes. Arrested rows are constraints (the law must hold them), towed rows
//! are fitted on their drag. The pieces, in the order a fit uses them: `rows` (the dataset),
//! `fluid` and `drag_law` (groups, force balance), `forms`, `hindered`, `spec` and `model` (what
//! is fitted), `residuals`, `least_squares` (argmin), `covariance` (faer), `metrics`,
//! `cross_validation`, `published` and `compare`, `report` and `plots`; `fitting` strings them
//! together.

mod compare;
mod covariance;
mod cross_validation;
mod drag_law;
mod error;
mod fitting;
mod fluid;
mod forms;
mod hindered;
mod least_squares;
mod metrics;
mod model;
mod plots;
mod published;
mod report;
mod residuals;
mod rows;
mod spec;

pub use drag_law::{balance, Balance, DragLaw, Sphere};
pub use error::FitError;
pub use fitting::{fit, Estimate, Fit, Settings};
pub use fluid::{Fluid, Groups};
pub use forms::{builtin, NAMES as BUILTIN_NAMES};
pub use hindered::Hindered;
pub use least_squares::Loss;
pub use metrics::Metrics;
pub use model::{DragModel, Model, Parameter, Prediction};
pub use plots::write_plots;
pub use published::{
    ansley_smith_q, atapattu, beris_arrests, clift_grace_weber, correlation, correlations,
    dallavalle, schiller_naumann, Correlation, BERIS_CRITICAL_YIELD_NUMBER,
};
pub use report::{beside, markdown, metrics_table, report, Report};
pub use rows::{read_dataset, DatasetRows, Filter, Observation, Row};
pub use spec::load_spec;
