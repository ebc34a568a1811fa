//! A fit from start to end: the rows the model applies to, their uncertainties, the minimum
//! (`least_squares`), the parameters' uncertainty (`covariance`), the metrics, grouped
//! cross-validation and the comparison with published correlations.

use super::compare::{compare, Compared};
use super::covariance::{uncertainty, Uncertainty};
use super::cross_validation::{cross_validate, CrossValidation};
use super::error::FitError;
use super::least_squares::{central_jacobian, minimise, Loss};
use super::metrics::{metrics, Metrics};
use super::model::{Model, Prediction};
use super::residuals::{is_data_point, scaled_residuals, uncertainties};
use super::rows::{DatasetRows, Row};
use nalgebra::DVector;
use serde::Serialize;

/// How to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub loss: Loss,
    /// Folds of the cross-validation (0: none).
    pub folds: usize,
    /// The columns whose values together name a row's fluid (its cross-validation group).
    pub group_by: Vec<String>,
    /// Compare with the published correlations.
    pub compare: bool,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    pub name: String,
    pub value: f64,
    pub standard_error: f64,
    /// The 95 % confidence interval.
    pub ci95: [f64; 2],
    pub initial: f64,
    pub lower: f64,
    pub upper: f64,
    /// Within 10⁻⁶ (relative to the interval) of a bound: the uncertainty is then not to be
    /// trusted.
    pub at_bound: bool,
}

/// A fitted model.
#[derive(Debug, Clone)]
pub struct Fit<'a> {
    pub rows: Vec<&'a Row>,
    pub theta: Vec<f64>,
    pub estimates: Vec<Estimate>,
    pub uncertainty: Uncertainty,
    pub robust_weights: Vec<f64>,
    pub predictions: Vec<Prediction>,
    pub metrics: Metrics,
    pub cross_validation: Option<CrossValidation>,
    pub comparison: Vec<Compared>,
    /// Data points (rows that moved) and arrest constraints among `rows`.
    pub data_points: usize,
    pub constraints: usize,
}

/// Checks that `rows` can determine `model`'s parameters.
pub fn check_rows(model: &dyn Model, rows: &[&Row], terminal: usize) -> Result<(), FitError> {
    let degenerate = |reason: String| FitError::Degenerate {
        model: model.name().into(),
        reason,
    };
    let p = model.parameters().len();
    if rows.is_empty() {
        return Err(degenerate(format!(
            "none of the dataset's {terminal} terminal rows is one this model is fitted to"
        )));
    }
    let data_points = rows.iter().filter(|r| is_data_point(r)).count();
    if data_points == 0 {
        return Err(degenerate(format!(
            "all {} rows are arrested: a law is fitted to spheres that moved, and arrested ones only constrain it",
            rows.len()
        )));
    }
    if data_points <= p {
        return Err(degenerate(format!(
            "{data_points} rows that moved for {p} parameters: need more rows than parameters"
        )));
    }
    Ok(())
}

/// Fits `model` to the rows of `dataset` it applies to.
pub fn fit<'a>(
    dataset: &'a DatasetRows,
    model: &dyn Model,
    settings: &Settings,
) -> Result<Fit<'a>, FitError> {
    let rows: Vec<&Row> = dataset
        .rows
        .iter()
        .filter(|r| model.applies_to(r))
        .collect();
    check_rows(model, &rows, dataset.rows.len())?;
    let sigma = uncertainties(&rows);
    let start: Vec<f64> = model.parameters().iter().map(|p| p.initial).collect();
    let (theta, robust_weights) = minimise(model, &rows, &sigma, settings.loss, &start)?;
    let residuals = scaled_residuals(model, &rows, &sigma, &robust_weights, &theta);
    let jacobian = central_jacobian(
        |t| {
            DVector::from_vec(scaled_residuals(
                model,
                &rows,
                &sigma,
                &robust_weights,
                t.as_slice(),
            ))
        },
        &DVector::from_column_slice(&theta),
    );
    let data_points = rows.iter().filter(|r| is_data_point(r)).count();
    let uncertainty = uncertainty(model.name(), &residuals, &jacobian, data_points)?;
    let estimates = model
        .parameters()
        .iter()
        .zip(&theta)
        .zip(&uncertainty.standard_errors)
        .map(|((p, &value), &se)| {
            let half = uncertainty.t_quantile * se;
            let span = if (p.upper - p.lower).is_finite() {
                p.upper - p.lower
            } else {
                value.abs().max(1.0)
            };
            Estimate {
                name: p.name.clone(),
                value,
                standard_error: se,
                ci95: [value - half, value + half],
                initial: p.initial,
                lower: p.lower,
                upper: p.upper,
                at_bound: (value - p.lower).abs() < 1e-6 * span
                    || (p.upper - value).abs() < 1e-6 * span,
            }
        })
        .collect();
    let predictions: Vec<Prediction> = rows.iter().map(|r| model.predict(r, &theta)).collect();
    let all: Vec<Option<Prediction>> = predictions.iter().copied().map(Some).collect();
    let cross_validation = if settings.folds > 0 {
        cross_validate(model, &rows, settings, &theta)?
    } else {
        None
    };
    let comparison = if settings.compare {
        compare(model, &rows)
    } else {
        Vec::new()
    };
    Ok(Fit {
        metrics: metrics(&rows, &all),
        data_points,
        constraints: rows.len() - data_points,
        rows,
        theta,
        estimates,
        uncertainty,
        robust_weights,
        predictions,
        cross_validation,
        comparison,
    })
}
