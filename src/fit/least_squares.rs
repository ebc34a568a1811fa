//! Minimises $\tfrac12\sum_i w_i (r_i/\sigma_i)^2$ over the parameters with `argmin`: a
//! Nelder–Mead simplex first (robust to a poor start and to the kink of the arrest residuals),
//! then Gauss–Newton with a backtracking line search to polish, keeping whichever ends lower.
//! Bounds are removed by a change of variables $z \mapsto \theta$: $\theta = l + (u-l)/(1+e^{-z})$
//! between two bounds, $l + e^z$ above one, $z$ itself when free. The robust losses are
//! iteratively reweighted least squares: $w_i = \psi(t_i)/t_i$ with $t_i = r_i/(\sigma_i s_R)$,
//! $s_R = 1.4826\,\mathrm{MAD}$ of the data points' scaled residuals, Huber
//! $w = \min(1, c/|t|)$ ($c = 1.345$) or Cauchy $w = 1/(1 + (t/c)^2)$ ($c = 2.385$).

use super::error::FitError;
use super::model::{Model, Parameter};
use super::residuals::{is_data_point, scaled_residuals};
use super::rows::Row;
use argmin::core::{CostFunction, Executor, Jacobian, Operator, State};
use argmin::solver::gaussnewton::GaussNewtonLS;
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::BacktrackingLineSearch;
use argmin::solver::neldermead::NelderMead;
use nalgebra::{DMatrix, DVector};

/// The loss applied to the scaled residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Loss {
    Squared,
    Huber { scale: f64 },
    Cauchy { scale: f64 },
}

impl Loss {
    /// The loss `name` with its tuning constant (`scale`, or the 95 %-efficiency default).
    pub fn parse(name: &str, scale: Option<f64>) -> Result<Loss, FitError> {
        let loss = match name {
            "squared" => Loss::Squared,
            "huber" => Loss::Huber {
                scale: scale.unwrap_or(1.345),
            },
            "cauchy" => Loss::Cauchy {
                scale: scale.unwrap_or(2.385),
            },
            other => {
                return Err(FitError::BadArgument(format!(
                    "--loss must be squared, huber or cauchy, not {other:?}"
                )))
            }
        };
        match loss {
            Loss::Huber { scale } | Loss::Cauchy { scale }
                if !(scale > 0.0 && scale.is_finite()) =>
            {
                Err(FitError::BadArgument(format!(
                    "--loss-scale must be a positive number, not {scale}"
                )))
            }
            Loss::Squared if scale.is_some() => Err(FitError::BadArgument(
                "--loss-scale goes with --loss huber or cauchy".into(),
            )),
            _ => Ok(loss),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Loss::Squared => "squared",
            Loss::Huber { .. } => "huber",
            Loss::Cauchy { .. } => "cauchy",
        }
    }

    pub fn scale(self) -> Option<f64> {
        match self {
            Loss::Squared => None,
            Loss::Huber { scale } | Loss::Cauchy { scale } => Some(scale),
        }
    }

    fn weight(self, t: f64) -> f64 {
        match self {
            Loss::Squared => 1.0,
            Loss::Huber { scale } => (scale / t.abs()).min(1.0),
            Loss::Cauchy { scale } => 1.0 / (1.0 + (t / scale).powi(2)),
        }
    }
}

/// A parameter's change of variables.
fn to_theta(p: &Parameter, z: f64) -> f64 {
    match (p.lower.is_finite(), p.upper.is_finite()) {
        (true, true) => p.lower + (p.upper - p.lower) / (1.0 + (-z).exp()),
        (true, false) => p.lower + z.exp(),
        (false, true) => p.upper - (-z).exp(),
        (false, false) => z,
    }
}

fn to_z(p: &Parameter, theta: f64) -> f64 {
    match (p.lower.is_finite(), p.upper.is_finite()) {
        (true, true) => {
            let s = ((theta - p.lower) / (p.upper - p.lower)).clamp(1e-12, 1.0 - 1e-12);
            (s / (1.0 - s)).ln()
        }
        (true, false) => (theta - p.lower).max(1e-300).ln(),
        (false, true) => -(p.upper - theta).max(1e-300).ln(),
        (false, false) => theta,
    }
}

/// The problem in the free variables $z$, for `argmin`.
struct Problem<'a> {
    model: &'a dyn Model,
    rows: &'a [&'a Row],
    sigma: &'a [f64],
    robust: &'a [f64],
}

impl Problem<'_> {
    fn theta(&self, z: &DVector<f64>) -> Vec<f64> {
        self.model
            .parameters()
            .iter()
            .zip(z.iter())
            .map(|(p, &z)| to_theta(p, z))
            .collect()
    }

    fn residuals(&self, z: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(scaled_residuals(
            self.model,
            self.rows,
            self.sigma,
            self.robust,
            &self.theta(z),
        ))
    }
}

impl CostFunction for Problem<'_> {
    type Param = DVector<f64>;
    type Output = f64;

    fn cost(&self, z: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(0.5 * self.residuals(z).norm_squared())
    }
}

impl Operator for Problem<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;

    fn apply(&self, z: &Self::Param) -> Result<Self::Output, argmin::core::Error> {
        Ok(self.residuals(z))
    }
}

impl Jacobian for Problem<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;

    fn jacobian(&self, z: &Self::Param) -> Result<DMatrix<f64>, argmin::core::Error> {
        Ok(central_jacobian(|z| self.residuals(z), z))
    }
}

/// $\partial r_i/\partial x_j$ by central differences, step $10^{-6}\max(|x_j|, 1)$.
pub fn central_jacobian(
    f: impl Fn(&DVector<f64>) -> DVector<f64>,
    x: &DVector<f64>,
) -> DMatrix<f64> {
    let columns: Vec<DVector<f64>> = (0..x.len())
        .map(|j| {
            let h = 1e-6 * x[j].abs().max(1.0);
            let (mut up, mut down) = (x.clone(), x.clone());
            up[j] += h;
            down[j] -= h;
            (f(&up) - f(&down)) / (2.0 * h)
        })
        .collect();
    DMatrix::from_columns(&columns)
}

/// Iterations of each solver, and of the robust reweighting.
const SIMPLEX_ITERATIONS: u64 = 20_000;
const GAUSS_NEWTON_ITERATIONS: u64 = 100;
const REWEIGHTINGS: usize = 30;

/// The parameters minimising the weighted loss from `start`, and the robust weights at the end.
pub fn minimise(
    model: &dyn Model,
    rows: &[&Row],
    sigma: &[f64],
    loss: Loss,
    start: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), FitError> {
    let mut robust = vec![1.0; rows.len()];
    let mut theta = start.to_vec();
    for _ in 0..REWEIGHTINGS {
        theta = minimise_weighted(model, rows, sigma, &robust, &theta)?;
        if loss == Loss::Squared {
            break;
        }
        let plain = vec![1.0; rows.len()];
        let scaled = scaled_residuals(model, rows, sigma, &plain, &theta);
        let spread = robust_spread(rows, &scaled);
        let next: Vec<f64> = scaled
            .iter()
            .zip(rows)
            .map(|(r, row)| {
                if is_data_point(row) && spread > 0.0 {
                    loss.weight(r / spread)
                } else {
                    1.0
                }
            })
            .collect();
        let change = next
            .iter()
            .zip(&robust)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        robust = next;
        if change < 1e-6 {
            break;
        }
    }
    Ok((theta, robust))
}

/// $1.4826\,\mathrm{MAD}$ of the data points' scaled residuals.
fn robust_spread(rows: &[&Row], scaled: &[f64]) -> f64 {
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            0.0
        } else {
            v[v.len() / 2]
        }
    };
    let data: Vec<f64> = scaled
        .iter()
        .zip(rows)
        .filter(|(_, row)| is_data_point(row))
        .map(|(r, _)| *r)
        .collect();
    let centre = median(data.clone());
    1.4826 * median(data.iter().map(|r| (r - centre).abs()).collect())
}

fn minimise_weighted(
    model: &dyn Model,
    rows: &[&Row],
    sigma: &[f64],
    robust: &[f64],
    start: &[f64],
) -> Result<Vec<f64>, FitError> {
    let solve_error = |stage: &str, e: argmin::core::Error| FitError::Solve {
        model: model.name().into(),
        reason: format!("{stage}: {e}"),
    };
    let problem = || Problem {
        model,
        rows,
        sigma,
        robust,
    };
    let parameters = model.parameters();
    let z0 = DVector::from_iterator(
        parameters.len(),
        parameters.iter().zip(start).map(|(p, &t)| to_z(p, t)),
    );
    let mut simplex = vec![z0.clone()];
    for j in 0..z0.len() {
        let mut vertex = z0.clone();
        vertex[j] += 0.25 * z0[j].abs().max(1.0);
        simplex.push(vertex);
    }
    let simplex_solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-13)
        .map_err(|e| solve_error("Nelder–Mead", e))?;
    let result = Executor::new(problem(), simplex_solver)
        .configure(|state| state.max_iters(SIMPLEX_ITERATIONS))
        .run()
        .map_err(|e| solve_error("Nelder–Mead", e))?;
    let mut best = result
        .state()
        .get_best_param()
        .cloned()
        .unwrap_or(z0.clone());
    let mut best_cost = problem().cost(&best).unwrap_or(f64::INFINITY);
    // Polish; Gauss–Newton may meet a singular JᵀJ (a parameter the rows do not determine, or
    // one pressed against its bound), and then the simplex's answer stands.
    let line_search = BacktrackingLineSearch::new(
        ArmijoCondition::new(1e-4).map_err(|e| solve_error("line search", e))?,
    );
    let gauss_newton = GaussNewtonLS::new(line_search)
        .with_tolerance(1e-15)
        .map_err(|e| solve_error("Gauss–Newton", e))?;
    let polished = Executor::new(problem(), gauss_newton)
        .configure(|state| state.param(best.clone()).max_iters(GAUSS_NEWTON_ITERATIONS))
        .run();
    if let Ok(polished) = polished {
        if let Some(z) = polished.state().get_best_param() {
            let cost = problem().cost(z).unwrap_or(f64::INFINITY);
            if cost < best_cost {
                best_cost = cost;
                best = z.clone();
            }
        }
    }
    if !best_cost.is_finite() {
        return Err(FitError::Solve {
            model: model.name().into(),
            reason: "the loss is not finite at the minimum found".into(),
        });
    }
    Ok(problem().theta(&best))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_change_of_variables_round_trips_inside_the_bounds() {
        for p in [
            Parameter::new("both", 0.3, 0.1, 1.5),
            Parameter::new("lower", 2.0, 0.0, f64::INFINITY),
            Parameter::new("upper", -2.0, f64::NEG_INFINITY, 1.0),
            Parameter::new("free", -7.0, f64::NEG_INFINITY, f64::INFINITY),
        ] {
            let back = to_theta(&p, to_z(&p, p.initial));
            assert!((back - p.initial).abs() < 1e-12, "{}: {back}", p.name);
        }
    }
}
