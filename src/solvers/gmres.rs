//! GMRES (Saad & Schultz 1986) for a small system $K\mathbf y = \mathbf b$ whose operator is
//! given only by its action, in the weighted inner product
//! $\langle\mathbf a, \mathbf b\rangle = \sum_i w_i a_i b_i$:
//!
//! $$\mathbf y_k = \arg\min_{\mathbf y \in \mathcal K_k(K, \mathbf b)}
//!   \|\mathbf b - K\mathbf y\|_w, \qquad
//!   \mathcal K_k = \operatorname{span}\{\mathbf b, K\mathbf b, \dots, K^{k-1}\mathbf b\},$$
//!
//! from $\mathbf y_0 = 0$, with the Arnoldi basis orthonormalised by modified Gram–Schmidt and the
//! least-squares problem kept triangular by Givens rotations, so the residual norm is known at
//! every iteration without forming $\mathbf y_k$. Restarted after `restart` iterations (the
//! basis is `restart` vectors of the system's size). The operator need not be symmetric.
//! Each cycle ends by applying the operator to its solution for the true residual, so the last
//! application of a solve that iterated at all is to the solution it returns: an operator that
//! builds a field on the way (the immersed boundary's response) can keep that one.

/// What a solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GmresStats {
    /// Applications of the operator.
    pub iterations: usize,
    /// $\|\mathbf b\|_w$ and $\|\mathbf b - K\mathbf y\|_w$ at return.
    pub initial_residual: f64,
    pub final_residual: f64,
}

/// Limits of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresSettings {
    /// Stop once $\|\mathbf b - K\mathbf y\|_w \le$ `tolerance`.
    pub tolerance: f64,
    pub max_iterations: usize,
    pub restart: usize,
}

/// $\mathbf y \approx K^{-1}\mathbf b$ for `apply(p, Kp)`, with the weights `weights`.
pub fn gmres(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    rhs: &[f64],
    weights: &[f64],
    settings: GmresSettings,
) -> (Vec<f64>, GmresStats) {
    let n = rhs.len();
    let dot = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .zip(weights)
            .map(|((x, y), w)| w * x * y)
            .sum()
    };
    let mut solution = vec![0.0; n];
    let mut residual = rhs.to_vec();
    let mut beta = dot(&residual, &residual).sqrt();
    let mut stats = GmresStats {
        iterations: 0,
        initial_residual: beta,
        final_residual: beta,
    };
    let m = settings.restart.max(1);
    let mut work = vec![0.0; n];
    while beta > settings.tolerance && stats.iterations < settings.max_iterations {
        let mut basis: Vec<Vec<f64>> = vec![residual.iter().map(|r| r / beta).collect()];
        // Columns of the Hessenberg matrix, rotated to triangular form as they come.
        let mut columns: Vec<Vec<f64>> = Vec::new();
        let mut rotations: Vec<(f64, f64)> = Vec::new();
        let mut g = vec![beta];
        while columns.len() < m && stats.iterations < settings.max_iterations {
            let j = columns.len();
            apply(&basis[j], &mut work);
            stats.iterations += 1;
            let mut column = vec![0.0; j + 2];
            for (i, v) in basis.iter().enumerate() {
                column[i] = dot(&work, v);
                work.iter_mut()
                    .zip(v)
                    .for_each(|(w, v)| *w -= column[i] * v);
            }
            column[j + 1] = dot(&work, &work).sqrt();
            for (i, &(c, s)) in rotations.iter().enumerate() {
                let (a, b) = (column[i], column[i + 1]);
                column[i] = c * a + s * b;
                column[i + 1] = -s * a + c * b;
            }
            let (a, b) = (column[j], column[j + 1]);
            let r = a.hypot(b);
            let (c, s) = if r == 0.0 { (1.0, 0.0) } else { (a / r, b / r) };
            let next = column[j + 1];
            column[j] = r;
            column[j + 1] = 0.0;
            rotations.push((c, s));
            g.push(-s * g[j]);
            g[j] *= c;
            columns.push(column);
            stats.final_residual = g[j + 1].abs();
            if next == 0.0 || stats.final_residual <= settings.tolerance {
                break;
            }
            basis.push(work.iter().map(|w| w / next).collect());
        }
        // Back-substitution for the coefficients of the basis, then y += V z.
        let k = columns.len();
        let mut z = vec![0.0; k];
        for i in (0..k).rev() {
            let tail: f64 = (i + 1..k).map(|q| columns[q][i] * z[q]).sum();
            z[i] = if columns[i][i] == 0.0 {
                0.0
            } else {
                (g[i] - tail) / columns[i][i]
            };
        }
        for (v, zi) in basis.iter().zip(&z) {
            solution.iter_mut().zip(v).for_each(|(y, v)| *y += zi * v);
        }
        // The true residual for the restart (and for the figure returned).
        apply(&solution, &mut work);
        stats.iterations += 1;
        residual
            .iter_mut()
            .zip(rhs.iter().zip(&work))
            .for_each(|(r, (b, k))| *r = b - k);
        beta = dot(&residual, &residual).sqrt();
        stats.final_residual = beta;
    }
    (solution, stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonsymmetric, diagonally dominant tridiagonal system with uneven weights: GMRES reaches
    /// the exact solution to round-off within its dimension, and respects the tolerance.
    #[test]
    fn gmres_solves_a_nonsymmetric_system_in_a_weighted_norm() {
        let n = 12;
        let apply = |p: &[f64], out: &mut [f64]| {
            for i in 0..n {
                let left = if i > 0 { p[i - 1] } else { 0.0 };
                let right = if i + 1 < n { p[i + 1] } else { 0.0 };
                out[i] = 4.0 * p[i] - 1.5 * left + 0.5 * right;
            }
        };
        let exact: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() + 0.1).collect();
        let mut rhs = vec![0.0; n];
        apply(&exact, &mut rhs);
        let weights: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        for restart in [n, 4] {
            let settings = GmresSettings {
                tolerance: 1e-12,
                max_iterations: 200,
                restart,
            };
            let (y, stats) = gmres(apply, &rhs, &weights, settings);
            let error = y
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(error < 1e-11, "restart {restart}: error {error}");
            assert!(stats.final_residual <= 1e-12, "{stats:?}");
            if restart == n {
                assert!(stats.iterations <= n + 1, "{stats:?}");
            }
        }
    }
}
