//! The residual of one row, in log space, scaled by the row's uncertainty $\sigma_i$ (the
//! standard deviation of $\ln U$; from `velocity_stderr`/U where reported):
//!
//! * a sphere observed settling at $U_o$ and predicted at $U_p$ with static margin $m$:
//!   $r = [\max(\ln(U_p/U_o), \ln f) - \max(m, 0)]/\sigma$, where a predicted arrest counts as
//!   $U_p = 0$ and $f = 10^{-3}$: continuous across the arrest boundary, and growing with how
//!   far into arrest the law puts a sphere that moved;
//! * a sphere observed arrested (a constraint, not a data point): $r = \min(m, 0)/\sigma$, zero
//!   when the law holds it, and $\ln(F(0^+)/W)$ when the law lets it go;
//! * a towed sphere: $r = \ln(F_p/F_o)/\sigma$;
//! * a law whose drag never balances the weight: $r = -\ln f/\sigma$.

use super::drag_law::Balance;
use super::model::{Model, Prediction};
use super::rows::{Observation, Row};

/// $f$: a predicted arrest of a moving sphere counts as predicting it $1/f$ times too slow.
pub const ARREST_FLOOR: f64 = 1e-3;

/// The unscaled residual of `row` under `prediction`.
pub fn log_residual(row: &Row, prediction: Prediction) -> f64 {
    let floor = ARREST_FLOOR.ln();
    match (row.observation, prediction) {
        (_, Prediction::Settling(Balance::Unbalanced)) => -floor,
        (Observation::Settles { velocity, .. }, Prediction::Settling(balance)) => match balance {
            Balance::Settles {
                velocity: predicted,
                ..
            } => (predicted / velocity).ln().max(floor),
            Balance::Arrested { static_margin } => floor - static_margin,
            Balance::Unbalanced => -floor,
        },
        (Observation::Arrested, Prediction::Settling(balance)) => match balance {
            Balance::Settles { static_margin, .. } => static_margin.min(0.0),
            _ => 0.0,
        },
        (Observation::Towed { drag, .. }, Prediction::Drag(predicted)) => (predicted / drag).ln(),
        // A towed row under a settling prediction (or the reverse) cannot arise: the model
        // predicts by the row's observation.
        _ => -floor,
    }
}

/// The scaled residuals $\sqrt{w_i}\,r_i/\sigma_i$ of `rows` at `theta`, with robust weights
/// `robust` ($w_i = 1$ for plain least squares).
pub fn scaled_residuals(
    model: &dyn Model,
    rows: &[&Row],
    sigma: &[f64],
    robust: &[f64],
    theta: &[f64],
) -> Vec<f64> {
    rows.iter()
        .zip(sigma)
        .zip(robust)
        .map(|((row, s), w)| {
            let r = log_residual(row, model.predict(row, theta));
            if r.is_nan() {
                -ARREST_FLOOR.ln() / s
            } else {
                w.sqrt() * r / s
            }
        })
        .collect()
}

/// Whether a row is a data point (it moved) rather than an arrest constraint.
pub fn is_data_point(row: &Row) -> bool {
    !matches!(row.observation, Observation::Arrested)
}

/// The rows' $\sigma_i$: `velocity_stderr`/U where reported; where some rows report one and
/// others do not, the others take the median reported; where none does, 1 (then the fit's
/// residual variance $s^2$ carries the scatter alone). Arrest constraints take the median too.
pub fn uncertainties(rows: &[&Row]) -> Vec<f64> {
    let reported: Vec<Option<f64>> = rows
        .iter()
        .map(|row| match row.observation {
            Observation::Settles {
                velocity,
                stderr: Some(e),
            } => Some(e / velocity),
            _ => None,
        })
        .collect();
    let mut known: Vec<f64> = reported.iter().flatten().copied().collect();
    known.sort_by(f64::total_cmp);
    let fallback = if known.is_empty() {
        1.0
    } else {
        known[known.len() / 2]
    };
    reported.iter().map(|r| r.unwrap_or(fallback)).collect()
}
