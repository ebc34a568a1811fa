//! How well predictions match a dataset. Over the rows observed and predicted moving, with
//! $q = U_p/U_o$ for a settling sphere (and $C_{d,p}/C_{d,o} = q^{-2}$, the weight being the
//! same) and $q = F_p/F_o$ for a towed one (where $C_{d,p}/C_{d,o} = q$):
//!
//! * MARE on $U_t$: $\langle|q - 1|\rangle$ over the settling rows; MARE on $C_d$:
//!   $\langle|C_{d,p}/C_{d,o} - 1|\rangle$ over all;
//! * RMSE of $\log_{10} q$, and the bias $\langle\log_{10} q\rangle$;
//! * the shares of rows with $|q - 1| \le 0.1$ and $\le 0.2$.
//!
//! Arrests are counted apart: arrested rows the law holds, and moving rows it holds (false
//! arrests, not in the velocity metrics).

use super::drag_law::Balance;
use super::model::Prediction;
use super::rows::{Observation, Row};
use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Rows observed and predicted moving (the velocity metrics' rows).
    pub rows: usize,
    pub mare_velocity: Option<f64>,
    pub mare_cd: Option<f64>,
    pub rmse_log10: Option<f64>,
    pub bias_log10: Option<f64>,
    pub within_10_percent: Option<f64>,
    pub within_20_percent: Option<f64>,
    /// Rows observed arrested, and how many of them the law holds.
    pub arrested_rows: usize,
    pub arrests_predicted: usize,
    /// Rows observed moving that the law holds.
    pub false_arrests: usize,
}

/// The metrics of `predictions` (one per row, `None` where the law does not apply).
pub fn metrics(rows: &[&Row], predictions: &[Option<Prediction>]) -> Metrics {
    let mut settling_errors = Vec::new();
    let mut cd_errors = Vec::new();
    let mut log_ratios = Vec::new();
    let mut m = Metrics {
        rows: 0,
        mare_velocity: None,
        mare_cd: None,
        rmse_log10: None,
        bias_log10: None,
        within_10_percent: None,
        within_20_percent: None,
        arrested_rows: 0,
        arrests_predicted: 0,
        false_arrests: 0,
    };
    for (row, prediction) in rows.iter().zip(predictions) {
        let Some(prediction) = prediction else {
            continue;
        };
        match (row.observation, *prediction) {
            (Observation::Arrested, Prediction::Settling(balance)) => {
                m.arrested_rows += 1;
                if matches!(balance, Balance::Arrested { .. }) {
                    m.arrests_predicted += 1;
                }
            }
            (Observation::Settles { velocity, .. }, Prediction::Settling(balance)) => match balance
            {
                Balance::Settles {
                    velocity: predicted,
                    ..
                } => {
                    let q = predicted / velocity;
                    settling_errors.push((q - 1.0).abs());
                    cd_errors.push((q.powi(-2) - 1.0).abs());
                    log_ratios.push(q.log10());
                }
                _ => m.false_arrests += 1,
            },
            (Observation::Towed { drag, .. }, Prediction::Drag(predicted)) => {
                let q = predicted / drag;
                cd_errors.push((q - 1.0).abs());
                log_ratios.push(q.log10());
            }
            _ => {}
        }
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let share = |limit: f64| {
        let errors: Vec<f64> = log_ratios
            .iter()
            .map(|l| {
                if (10f64.powf(*l) - 1.0).abs() <= limit {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        mean(&errors)
    };
    m.rows = log_ratios.len();
    m.mare_velocity = mean(&settling_errors);
    m.mare_cd = mean(&cd_errors);
    m.rmse_log10 = mean(&log_ratios.iter().map(|l| l * l).collect::<Vec<_>>()).map(f64::sqrt);
    m.bias_log10 = mean(&log_ratios);
    m.within_10_percent = share(0.1 + 1e-12);
    m.within_20_percent = share(0.2 + 1e-12);
    m
}
