//! Parameter uncertainty from the Jacobian at the minimum: with $J_{ij} = \partial \tilde r_i /
//! \partial\theta_j$ of the scaled residuals $\tilde r_i = \sqrt{w_i}\,r_i/\sigma_i$ (so that
//! $W$ is inside $J$),
//!
//! $$ C = s^2 (J^\mathsf{T} J)^{-1}, \qquad s^2 = \frac{\sum_i \tilde r_i^2}{N - p}, $$
//!
//! $N$ the data points (arrest constraints add residuals but no degrees of freedom); standard
//! errors $\sqrt{C_{jj}}$, 95 % intervals $\theta_j \pm t_{0.975,\,N-p}\sqrt{C_{jj}}$ (Student),
//! correlations $C_{jk}/\sqrt{C_{jj}C_{kk}}$. $J^\mathsf{T}J$ is inverted through its Cholesky
//! factor with `faer`; a factorisation that fails means the rows do not determine the
//! parameters.

use super::error::FitError;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Side};
use nalgebra::DMatrix;
use statrs::distribution::{ContinuousCDF, StudentsT};

/// The uncertainty of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// $s$: the residual standard deviation (of the scaled log residuals).
    pub residual_deviation: f64,
    pub degrees_of_freedom: usize,
    pub covariance: Vec<Vec<f64>>,
    pub standard_errors: Vec<f64>,
    /// $t_{0.975,\,N-p}$.
    pub t_quantile: f64,
    pub correlation: Vec<Vec<f64>>,
}

/// The uncertainty of the parameters whose scaled residuals are `residuals` with Jacobian
/// `jacobian`, from `data_points` data points.
pub fn uncertainty(
    model: &str,
    residuals: &[f64],
    jacobian: &DMatrix<f64>,
    data_points: usize,
) -> Result<Uncertainty, FitError> {
    let p = jacobian.ncols();
    let degrees_of_freedom = data_points
        .checked_sub(p)
        .filter(|&d| d > 0)
        .ok_or_else(|| FitError::Degenerate {
            model: model.into(),
            reason: format!(
                "{data_points} data points for {p} parameters: need more rows than parameters"
            ),
        })?;
    let s2 = residuals.iter().map(|r| r * r).sum::<f64>() / degrees_of_freedom as f64;
    let j = Mat::from_fn(jacobian.nrows(), p, |i, k| jacobian[(i, k)]);
    let normal = j.transpose() * &j;
    let singular = || FitError::Solve {
        model: model.into(),
        reason: "JᵀWJ is singular at the minimum: the rows do not determine every parameter \
                 (fix one, or add rows that vary what it describes)"
            .into(),
    };
    let cholesky = normal.llt(Side::Lower).map_err(|_| singular())?;
    let inverse = cholesky.inverse();
    let covariance: Vec<Vec<f64>> = (0..p)
        .map(|a| (0..p).map(|b| s2 * inverse[(a, b)]).collect())
        .collect();
    let standard_errors: Vec<f64> = (0..p).map(|a| covariance[a][a].sqrt()).collect();
    if standard_errors.iter().any(|e| !e.is_finite()) {
        return Err(singular());
    }
    let correlation = (0..p)
        .map(|a| {
            (0..p)
                .map(|b| covariance[a][b] / (standard_errors[a] * standard_errors[b]))
                .collect()
        })
        .collect();
    let t_quantile = StudentsT::new(0.0, 1.0, degrees_of_freedom as f64)
        .map_err(|e| FitError::Solve {
            model: model.into(),
            reason: format!("Student t: {e}"),
        })?
        .inverse_cdf(0.975);
    Ok(Uncertainty {
        residual_deviation: s2.sqrt(),
        degrees_of_freedom,
        covariance,
        standard_errors,
        t_quantile,
        correlation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line $y = a + b x$ through five points: the textbook covariance.
    #[test]
    fn a_straight_line_gets_the_textbook_standard_errors() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let residuals = [0.1, -0.2, 0.05, 0.15, -0.1];
        let jacobian = DMatrix::from_fn(5, 2, |i, k| if k == 0 { 1.0 } else { x[i] });
        let u = uncertainty("line", &residuals, &jacobian, 5).unwrap();
        let s2: f64 = residuals.iter().map(|r| r * r).sum::<f64>() / 3.0;
        let sxx: f64 = x.iter().map(|v| (v - 2.0) * (v - 2.0)).sum();
        assert!((u.standard_errors[1] - (s2 / sxx).sqrt()).abs() < 1e-12);
        let se_a = (s2 * (1.0 / 5.0 + 4.0 / sxx)).sqrt();
        assert!((u.standard_errors[0] - se_a).abs() < 1e-12);
        // t_{0.975, 3} = 3.182446.
        assert!((u.t_quantile - 3.182446).abs() < 1e-5);
        // corr(a, b) = −x̄/√(Sxx/n + x̄²).
        assert!((u.correlation[0][1] + 2.0 / (sxx / 5.0 + 4.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn too_few_points_is_degenerate() {
        let jacobian = DMatrix::from_element(2, 2, 1.0);
        assert!(matches!(
            uncertainty("m", &[0.0, 0.0], &jacobian, 2),
            Err(FitError::Degenerate { .. })
        ));
    }
}
