//! What a fit writes: `NAME.json` (machine-readable: the model, the dataset's hash and counts,
//! the settings, the parameters with their standard errors, 95 % intervals, covariance and
//! correlations, the metrics, the cross-validation, the comparison table and every row's
//! prediction) and `NAME.md`, the same for a reader.

use super::compare::Compared;
use super::cross_validation::CrossValidation;
use super::drag_law::Balance;
use super::fitting::{Estimate, Fit, Settings};
use super::metrics::Metrics;
use super::model::{Model, Prediction};
use super::rows::{DatasetRows, Observation};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub settle_version: String,
    pub model: ModelInfo,
    pub dataset: DatasetInfo,
    pub settings: SettingsInfo,
    pub parameters: Vec<Estimate>,
    pub covariance: Vec<Vec<f64>>,
    pub correlation_matrix: Vec<Vec<f64>>,
    /// $s$ of the scaled log residuals.
    pub residual_deviation: f64,
    pub degrees_of_freedom: usize,
    pub t_quantile: f64,
    pub metrics: Metrics,
    pub cross_validation: Option<CrossValidation>,
    pub comparison: Vec<Compared>,
    pub rows: Vec<RowResult>,
    pub plots: Vec<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ModelInfo {
    pub name: String,
    pub formula: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct DatasetInfo {
    pub path: String,
    pub sha256: String,
    /// Data rows in the file.
    pub rows_in_file: usize,
    /// Terminal rows read (before the model's own selection).
    pub terminal_rows: usize,
    /// Rows the model was fitted to: data points and arrest constraints.
    pub rows_fitted: usize,
    pub data_points: usize,
    pub arrest_constraints: usize,
    /// Rows not read, by reason.
    pub skipped: BTreeMap<String, usize>,
}

#[derive(Debug, Clone, Serialize)]
pub struct SettingsInfo {
    pub loss: String,
    pub loss_scale: Option<f64>,
    pub folds: usize,
    pub group_by: Vec<String>,
    pub filters: Vec<String>,
    /// How the rows were weighted.
    pub weights: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct RowResult {
    pub line: usize,
    pub case_id: String,
    /// `settles`, `arrested` or `towed`.
    pub observed: &'static str,
    /// `settles`, `arrested`, `unbalanced` or `drag`.
    pub predicted: &'static str,
    pub observed_velocity: Option<f64>,
    pub predicted_velocity: Option<f64>,
    pub observed_drag: Option<f64>,
    pub predicted_drag: Option<f64>,
    pub robust_weight: f64,
}

/// The file `STEM` + `suffix` beside the output stem (`fitting/hb` + `.json`, `_parity`).
pub fn beside(stem: &Path, suffix: &str) -> PathBuf {
    let name = stem
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    stem.with_file_name(format!("{name}{suffix}"))
}

/// The report of `fit`.
pub fn report(
    dataset: &DatasetRows,
    model: &dyn Model,
    settings: &Settings,
    filters: &[String],
    fit: &Fit,
    plots: Vec<String>,
) -> Report {
    let rows = fit
        .rows
        .iter()
        .zip(&fit.predictions)
        .zip(&fit.robust_weights)
        .map(|((row, prediction), &robust_weight)| {
            let (observed, observed_velocity, observed_drag) = match row.observation {
                Observation::Settles { velocity, .. } => ("settles", Some(velocity), None),
                Observation::Arrested => ("arrested", None, None),
                Observation::Towed { velocity, drag } => ("towed", Some(velocity), Some(drag)),
            };
            let (predicted, predicted_velocity, predicted_drag) = match prediction {
                Prediction::Settling(Balance::Settles { velocity, .. }) => {
                    ("settles", Some(*velocity), None)
                }
                Prediction::Settling(Balance::Arrested { .. }) => ("arrested", None, None),
                Prediction::Settling(Balance::Unbalanced) => ("unbalanced", None, None),
                Prediction::Drag(f) => ("drag", None, Some(*f)),
            };
            RowResult {
                line: row.line,
                case_id: row.case_id.clone(),
                observed,
                predicted,
                observed_velocity,
                predicted_velocity,
                observed_drag,
                predicted_drag,
                robust_weight,
            }
        })
        .collect();
    let reported = fit.rows.iter().any(|r| {
        matches!(
            r.observation,
            Observation::Settles {
                stderr: Some(_),
                ..
            }
        )
    });
    Report {
        settle_version: env!("CARGO_PKG_VERSION").into(),
        model: ModelInfo {
            name: model.name().into(),
            formula: model.formula().into(),
        },
        dataset: DatasetInfo {
            path: dataset.path.display().to_string(),
            sha256: dataset.sha256.clone(),
            rows_in_file: dataset.total,
            terminal_rows: dataset.rows.len(),
            rows_fitted: fit.rows.len(),
            data_points: fit.data_points,
            arrest_constraints: fit.constraints,
            skipped: dataset.skipped.clone(),
        },
        settings: SettingsInfo {
            loss: settings.loss.name().into(),
            loss_scale: settings.loss.scale(),
            folds: settings.folds,
            group_by: settings.group_by.clone(),
            filters: filters.to_vec(),
            weights: if reported {
                "1/σ² with σ = velocity_stderr/velocity (the median where not reported)".into()
            } else {
                "equal (no row reports an uncertainty; s² carries the scatter)".into()
            },
        },
        parameters: fit.estimates.clone(),
        covariance: fit.uncertainty.covariance.clone(),
        correlation_matrix: fit.uncertainty.correlation.clone(),
        residual_deviation: fit.uncertainty.residual_deviation,
        degrees_of_freedom: fit.uncertainty.degrees_of_freedom,
        t_quantile: fit.uncertainty.t_quantile,
        metrics: fit.metrics.clone(),
        cross_validation: fit.cross_validation.clone(),
        comparison: fit.comparison.clone(),
        rows,
        plots,
    }
}

fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

fn percent(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{:.1} %", 100.0 * v))
}

fn plain(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.4}"))
}

fn metrics_row(name: &str, rows: usize, m: &Metrics) -> String {
    format!(
        "| {name} | {rows} | {} | {} | {} | {} | {} | {} | {}/{} | {} |\n",
        percent(m.mare_velocity),
        percent(m.mare_cd),
        plain(m.rmse_log10),
        plain(m.bias_log10),
        percent(m.within_10_percent),
        percent(m.within_20_percent),
        m.arrests_predicted,
        m.arrested_rows,
        m.false_arrests
    )
}

/// The metrics table: the fit, its cross-validation and the comparison, one row each.
pub fn metrics_table(report: &Report) -> String {
    let mut text = String::from(
        "| law | rows | MARE U_t | MARE C_d | RMSE log10 | bias log10 | within ±10 % | within ±20 % | arrests held | false arrests |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    text += &metrics_row(
        &format!("**{}** (fitted)", report.model.name),
        report.dataset.rows_fitted,
        &report.metrics,
    );
    if let Some(cv) = &report.cross_validation {
        text += &metrics_row(
            &format!(
                "{} ({}-fold cross-validated by {})",
                report.model.name,
                cv.folds,
                cv.group_by.join(", ")
            ),
            report.dataset.rows_fitted,
            &cv.metrics,
        );
    }
    for c in &report.comparison {
        text += &metrics_row(&c.name, c.rows, &c.metrics);
    }
    text
}

/// The readable report.
pub fn markdown(report: &Report) -> String {
    let mut t = String::new();
    let d = &report.dataset;
    let _ = writeln!(
        t,
        "# `{}` fitted to `{}`\n\n`{}`\n",
        report.model.name, d.path, report.model.formula
    );
    let _ = writeln!(
        t,
        "Dataset: {} rows in the file (SHA-256 `{}`), {} terminal; fitted to {} ({} data points, {} arrest constraints). Skipped: {}.\n",
        d.rows_in_file,
        d.sha256,
        d.terminal_rows,
        d.rows_fitted,
        d.data_points,
        d.arrest_constraints,
        if d.skipped.is_empty() {
            "none".to_string()
        } else {
            d.skipped
                .iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    let s = &report.settings;
    let _ = writeln!(
        t,
        "Loss: {}{}; weights: {}; filters: {}. Written by settle {}.\n",
        s.loss,
        s.loss_scale
            .map_or(String::new(), |c| format!(" (c = {c})")),
        s.weights,
        if s.filters.is_empty() {
            "none".into()
        } else {
            s.filters.join(", ")
        },
        report.settle_version
    );
    t += "## Parameters\n\n| parameter | value | standard error | 95 % interval | bounds |\n|---|---|---|---|---|\n";
    for p in &report.parameters {
        let _ = writeln!(
            t,
            "| {} | {} | {} | [{}, {}] | [{}, {}]{} |",
            p.name,
            number(p.value),
            number(p.standard_error),
            number(p.ci95[0]),
            number(p.ci95[1]),
            p.lower,
            p.upper,
            if p.at_bound {
                " **at a bound: its interval is not to be trusted**"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        t,
        "\nResidual standard deviation s = {:.4} (of ln U, scaled), {} degrees of freedom, t(0.975) = {:.4}.\n",
        report.residual_deviation, report.degrees_of_freedom, report.t_quantile
    );
    t += "Correlation matrix:\n\n|   |";
    for p in &report.parameters {
        let _ = write!(t, " {} |", p.name);
    }
    t += "\n|---|";
    t += &"---|".repeat(report.parameters.len());
    t += "\n";
    for (p, row) in report.parameters.iter().zip(&report.correlation_matrix) {
        let _ = write!(t, "| {} |", p.name);
        for c in row {
            let _ = write!(t, " {c:+.3} |");
        }
        t += "\n";
    }
    t += "\n## Metrics\n\n";
    t += &metrics_table(report);
    if report.cross_validation.is_none() && s.folds > 0 {
        let _ = writeln!(
            t,
            "\nCross-validation: not run, the rows form fewer than two groups by {}.",
            s.group_by.join(", ")
        );
    }
    t += "\nMARE: mean absolute relative error over the rows observed and predicted moving; RMSE and bias of log10(predicted/observed) of the fitted quantity (U_t, or the drag of a towed sphere); arrests held: arrested rows the law holds, of all arrested; false arrests: moving rows the law holds.\n";
    if !report.plots.is_empty() {
        t += "\n## Plots\n\n";
        for plot in report.plots.iter().filter(|p| p.ends_with(".png")) {
            let name = std::path::Path::new(plot)
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            let _ = writeln!(t, "![{name}]({name})");
        }
    }
    t
}
