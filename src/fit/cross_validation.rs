//! k-fold cross-validation grouped by fluid: the rows' groups (the values of the `--group-by`
//! columns, by default the fluid's dimensionless rheology Y and n) are sorted and dealt to the
//! folds in turn, so that every row of one fluid is held out together; each fold is predicted by
//! the law refitted to the others (from the full fit's parameters), and the held-out
//! predictions are scored together. It measures how the law carries to a fluid it has not seen.

use super::error::FitError;
use super::fitting::{check_rows, Settings};
use super::least_squares::minimise;
use super::metrics::{metrics, Metrics};
use super::model::{Model, Prediction};
use super::residuals::uncertainties;
use super::rows::Row;
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossValidation {
    pub folds: usize,
    pub groups: usize,
    pub group_by: Vec<String>,
    /// Folds whose training rows were too few to refit (their rows are not scored).
    pub folds_skipped: usize,
    /// The held-out predictions' metrics.
    pub metrics: Metrics,
}

/// The group of `row`: its `group_by` values, joined.
fn group_of(row: &Row, group_by: &[String]) -> String {
    group_by
        .iter()
        .map(|c| row.fields.get(c).map(String::as_str).unwrap_or(""))
        .collect::<Vec<_>>()
        .join(",")
}

/// Cross-validates `model` on `rows`; `None` when the rows form fewer than two groups.
pub fn cross_validate(
    model: &dyn Model,
    rows: &[&Row],
    settings: &Settings,
    theta: &[f64],
) -> Result<Option<CrossValidation>, FitError> {
    let mut groups: BTreeMap<String, usize> = BTreeMap::new();
    for row in rows {
        groups.insert(group_of(row, &settings.group_by), 0);
    }
    if groups.len() < 2 {
        return Ok(None);
    }
    for (index, fold) in groups.values_mut().enumerate() {
        *fold = index;
    }
    let folds = settings.folds.min(groups.len());
    let fold_of = |row: &Row| groups[&group_of(row, &settings.group_by)] % folds;
    let mut held_out: Vec<Option<Prediction>> = vec![None; rows.len()];
    let mut folds_skipped = 0;
    for fold in 0..folds {
        let training: Vec<&Row> = rows
            .iter()
            .copied()
            .filter(|r| fold_of(r) != fold)
            .collect();
        if check_rows(model, &training, training.len()).is_err() {
            folds_skipped += 1;
            continue;
        }
        let sigma = uncertainties(&training);
        let (refit, _) = minimise(model, &training, &sigma, settings.loss, theta)?;
        for (i, row) in rows.iter().enumerate() {
            if fold_of(row) == fold {
                held_out[i] = Some(model.predict(row, &refit));
            }
        }
    }
    Ok(Some(CrossValidation {
        folds,
        groups: groups.len(),
        group_by: settings.group_by.clone(),
        folds_skipped,
        metrics: metrics(rows, &held_out),
    }))
}
