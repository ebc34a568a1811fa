//! The published correlations scored on the fitted model's rows: for a drag law, every
//! published drag curve on the rows it covers (the Newtonian curves on the Newtonian rows) and
//! Beris et al.'s critical yield number as an arrest criterion on the settling spheres; for the
//! hindered-settling law, Richardson–Zaki with Rowe's published exponent.

use super::drag_law::Balance;
use super::metrics::{metrics, Metrics};
use super::model::{predict_with, Model, Prediction};
use super::published::{beris_arrests, correlations, BERIS_CRITICAL_YIELD_NUMBER};
use super::rows::{Observation, Row};
use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Compared {
    pub name: String,
    pub formula: String,
    pub source: String,
    /// Rows it was scored on.
    pub rows: usize,
    pub metrics: Metrics,
}

/// The comparison table for `model` on `rows`.
pub fn compare(model: &dyn Model, rows: &[&Row]) -> Vec<Compared> {
    if model.drag_law().is_none() {
        let published: Vec<f64> = model.parameters().iter().map(|p| p.initial).collect();
        let predictions: Vec<Option<Prediction>> = rows
            .iter()
            .map(|r| Some(model.predict(r, &published)))
            .collect();
        return vec![Compared {
            name: "richardson-zaki-rowe".into(),
            formula: model.formula().into(),
            source: "Richardson & Zaki 1954; Rowe 1987 (the model at its published values)".into(),
            rows: rows.len(),
            metrics: metrics(rows, &predictions),
        }];
    }
    let mut table: Vec<Compared> = correlations()
        .iter()
        .map(|c| {
            let predictions: Vec<Option<Prediction>> = rows
                .iter()
                .map(|r| {
                    (!c.newtonian_only || r.sphere.fluid.is_newtonian())
                        .then(|| predict_with(c, r, &[]))
                })
                .collect();
            Compared {
                name: c.name.into(),
                formula: c.formula.into(),
                source: c.source.into(),
                rows: predictions.iter().flatten().count(),
                metrics: metrics(rows, &predictions),
            }
        })
        .collect();
    table.push(beris(rows));
    table
}

/// Beris et al.'s criterion: arrest counts only, on the settling rows.
fn beris(rows: &[&Row]) -> Compared {
    let settling: Vec<&Row> = rows.iter().copied().filter(|r| !r.is_towed()).collect();
    let predictions: Vec<Option<Prediction>> = settling
        .iter()
        .map(|r| {
            let held = beris_arrests(r.sphere.yield_number);
            match (r.observation, held) {
                (_, true) => Some(Prediction::Settling(Balance::Arrested {
                    static_margin: 0.0,
                })),
                // It predicts no velocity: an arrested row it lets go still counts as missed.
                (Observation::Arrested, false) => Some(Prediction::Settling(Balance::Unbalanced)),
                _ => None,
            }
        })
        .collect();
    Compared {
        name: "beris".into(),
        formula: format!("arrested iff Y >= {BERIS_CRITICAL_YIELD_NUMBER:.4}"),
        source: "Beris, Tsamopoulos, Armstrong & Brown 1985".into(),
        rows: settling.len(),
        metrics: metrics(&settling, &predictions),
    }
}
