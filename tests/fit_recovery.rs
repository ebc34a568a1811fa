//! Parameter recovery: data generated from each built-in law at known parameters, with seeded
//! 1 % log-normal noise on U, is fitted back, and every true parameter lies inside the fit's
//! 95 % interval; the intervals' coverage over many seeds is near 95 %.

mod common;

use common::synthetic::{csv, design, Groups};
use settle::fit::{builtin, correlation, fit, read_dataset, Fit, Hindered, Loss, Model, Settings};
use statrs::distribution::{ChiSquared, ContinuousCDF, StudentsT};

fn settings(folds: usize) -> Settings {
    Settings {
        loss: Loss::Squared,
        folds,
        group_by: vec!["y".into(), "flow_index".into()],
        compare: true,
    }
}

/// Fits `model` to data it generated at `truth` and returns the fit's report fields.
fn refit<T>(
    model: &dyn Model,
    truth: &[f64],
    cases: &[Groups],
    seed: u64,
    folds: usize,
    check: impl FnOnce(&Fit) -> T,
) -> T {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synthetic.csv");
    std::fs::write(&path, csv(model, truth, cases, NOISE, seed, false)).unwrap();
    let dataset = read_dataset(&path, &[]).unwrap();
    let fitted = fit(&dataset, model, &settings(folds)).unwrap();
    check(&fitted)
}

/// How a law's fits to `seeds` seeded datasets recover `truth`: the share of (seed, parameter)
/// draws inside the 95 % interval, and the largest error in standard errors.
fn recovery(model: &dyn Model, truth: &[f64], cases: &[Groups], seeds: u64) -> (f64, f64) {
    let (mut inside, mut draws, mut worst) = (0, 0, 0.0f64);
    for seed in 0..seeds {
        refit(model, truth, cases, 1000 + seed, 0, |f| {
            assert_noise_recovered(model.name(), f);
            let dof = f.uncertainty.degrees_of_freedom as f64;
            let far = StudentsT::new(0.0, 1.0, dof)
                .unwrap()
                .inverse_cdf(1.0 - 5e-6);
            for (e, &t) in f.estimates.iter().zip(truth) {
                draws += 1;
                if e.ci95[0] <= t && t <= e.ci95[1] {
                    inside += 1;
                }
                worst = worst.max((e.value - t).abs() / e.standard_error / far);
            }
        });
    }
    (inside as f64 / draws as f64, worst)
}

/// The residual deviation is the 1 % noise in ln U (no row reports an uncertainty, so
/// σ_i = 1): (N − p) s²/σ² is χ² with N − p degrees of freedom, inside its central 99.98 %;
/// and every arrest is predicted, no moving sphere held.
fn assert_noise_recovered(name: &str, fitted: &Fit) {
    let dof = fitted.uncertainty.degrees_of_freedom as f64;
    let chi2 = ChiSquared::new(dof).unwrap();
    let s = fitted.uncertainty.residual_deviation;
    let statistic = dof * (s / NOISE).powi(2);
    assert!(
        (chi2.inverse_cdf(1e-4)..chi2.inverse_cdf(1.0 - 1e-4)).contains(&statistic),
        "{name}: s = {s} against the noise {NOISE}"
    );
    assert_eq!(fitted.metrics.false_arrests, 0, "{name}");
    assert_eq!(
        fitted.metrics.arrests_predicted, fitted.metrics.arrested_rows,
        "{name}"
    );
}

/// Honest 95 % intervals hold the truth in 85–100 % of the draws (below 85 % is more than 2.9
/// binomial standard deviations off even for the 40 draws of a 2-parameter law), and no draw
/// is beyond the 10⁻⁵ quantile of its t distribution.
fn assert_recovered(name: &str, (coverage, worst): (f64, f64)) {
    eprintln!(
        "{name}: coverage {:.1} %, worst error {worst:.2} of the 1e-5 quantile",
        100.0 * coverage
    );
    assert!(
        (0.85..=1.0).contains(&coverage),
        "{name}: the 95 % intervals cover the truth in {:.0} % of the draws",
        100.0 * coverage
    );
    assert!(
        worst < 1.0,
        "{name}: a parameter is {worst:.2} × the 10⁻⁵ quantile off"
    );
}

const SEEDS: u64 = 20;
/// The noise: the standard deviation of ln U.
const NOISE: f64 = 0.01;

#[test]
fn newtonian_law_parameters_are_recovered_within_their_confidence_intervals() {
    let model = builtin("newtonian").unwrap();
    let ga: Vec<f64> = (0..16).map(|k| 10f64.powf(k as f64 / 5.0)).collect();
    let cases = design(&ga, &[0.0], &[1.0], &[0.0]);
    assert_recovered("newtonian", recovery(&model, &[0.2, 0.6], &cases, SEEDS));
}

fn yield_stress_design(ga: &[f64]) -> Vec<Groups> {
    design(
        ga,
        &[0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08],
        &[0.4, 0.6, 0.8, 1.0],
        &[0.0],
    )
}

/// a = 1.3: Y_c = 1/(18 a) = 0.0427, so the Y = 0.06 and 0.08 rows are arrested constraints.
#[test]
fn creeping_yield_law_parameters_are_recovered_with_arrested_rows_as_constraints() {
    let model = builtin("creeping-yield").unwrap();
    let truth = [0.4, 1.3, 1.5, 0.6];
    let cases = yield_stress_design(&[1.0, 3.0]);
    assert_recovered("creeping-yield", recovery(&model, &truth, &cases, SEEDS));
    refit(&model, &truth, &cases, 1, 5, |f| {
        assert_eq!((f.data_points, f.constraints), (48, 16));
        let cv = f.cross_validation.as_ref().unwrap();
        assert_eq!((cv.folds, cv.groups, cv.folds_skipped), (5, 32, 0));
        // Held-out fluids are predicted about as well as the noise allows.
        let rmse = cv.metrics.rmse_log10.unwrap();
        assert!(rmse < 2.0 * NOISE / std::f64::consts::LN_10, "{rmse}");
    });
}

#[test]
fn inertial_hb_law_parameters_are_recovered_within_their_confidence_intervals() {
    let model = builtin("inertial-hb").unwrap();
    let truth = [0.4, 1.3, 1.5, 0.6, 0.2, 0.65];
    let cases = yield_stress_design(&[1.0, 10.0, 100.0]);
    assert_recovered("inertial-hb", recovery(&model, &truth, &cases, SEEDS));
}

#[test]
fn hindered_settling_exponents_are_recovered_within_their_confidence_intervals() {
    let model = Hindered::new(correlation("clift-grace-weber").unwrap());
    let ga: Vec<f64> = (0..8).map(|k| 10f64.powf(k as f64 / 2.0)).collect();
    let cases = design(&ga, &[0.0], &[1.0], &[0.05, 0.1, 0.2, 0.3, 0.4]);
    assert_recovered(
        "hindered",
        recovery(&model, &[5.0, 2.5, 0.2], &cases, SEEDS),
    );
}

/// Two rows 30 % fast among 16: the squared loss is pulled off the truth, Huber's is not, and
/// it weights the two down.
#[test]
fn a_huber_fit_discounts_outliers_that_pull_a_squared_fit() {
    let model = builtin("newtonian").unwrap();
    let truth = [0.2, 0.6];
    let ga: Vec<f64> = (0..16).map(|k| 10f64.powf(k as f64 / 5.0)).collect();
    let clean = csv(
        &model,
        &truth,
        &design(&ga, &[0.0], &[1.0], &[0.0]),
        NOISE,
        9,
        false,
    );
    let header: Vec<&str> = clean.lines().next().unwrap().split(',').collect();
    let velocity = header.iter().position(|c| *c == "velocity").unwrap();
    let outliers = [5, 11];
    let data: String = clean
        .lines()
        .enumerate()
        .map(|(line, text)| {
            let mut fields: Vec<String> = text.split(',').map(String::from).collect();
            if outliers.contains(&line) {
                let u: f64 = fields[velocity].parse().unwrap();
                fields[velocity] = (1.3 * u).to_string();
            }
            fields.join(",") + "\n"
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("outliers.csv");
    std::fs::write(&path, data).unwrap();
    let dataset = read_dataset(&path, &[]).unwrap();
    let squared = fit(&dataset, &model, &settings(0)).unwrap();
    let huber_settings = Settings {
        loss: Loss::parse("huber", None).unwrap(),
        ..settings(0)
    };
    let huber = fit(&dataset, &model, &huber_settings).unwrap();
    let error = |f: &Fit| {
        f.estimates
            .iter()
            .zip(&truth)
            .map(|(e, t)| ((e.value - t) / t).abs())
            .fold(0.0, f64::max)
    };
    assert!(
        error(&huber) < 0.5 * error(&squared),
        "huber {:.4} against squared {:.4}",
        error(&huber),
        error(&squared)
    );
    for (i, w) in huber.robust_weights.iter().enumerate() {
        // Line k of the file is row k − 1.
        if outliers.contains(&(i + 1)) {
            assert!(*w < 0.2, "outlier {i}: weight {w}");
        } else {
            assert!(*w > 0.5, "row {i}: weight {w}");
        }
    }
}
