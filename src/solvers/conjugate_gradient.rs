//! Preconditioned conjugate gradients for a symmetric positive definite system $A x = b$ whose
//! unknowns are the three velocity components:
//!
//! $$\alpha_k = \frac{r_k\cdot z_k}{p_k\cdot A p_k},\quad x_{k+1} = x_k + \alpha_k p_k,\quad
//!   r_{k+1} = r_k - \alpha_k A p_k,\quad z_{k+1} = M^{-1} r_{k+1},$$
//! $$\beta_k = \frac{z_{k+1}\cdot(r_{k+1} - r_k)}{r_k\cdot z_k},\qquad p_{k+1} = z_{k+1} + \beta_k p_k.$$
//!
//! The Polak–Ribière form of $\beta$ (flexible CG) equals the classical one for an exactly
//! symmetric preconditioner and keeps the iteration convergent when the multigrid cycle is only
//! nearly symmetric (its coarsest solve is iterative). Convergence is judged in the max norm of
//! the residual, or in a norm the system chooses.

use super::krylov::{combine, initial_stats, KrylovSystem};
use super::multigrid::SolveStats;
use crate::grid::Field;

/// Work vectors of the iteration: $z$, $p$, $q = A p$.
#[derive(Debug, Clone)]
pub struct KrylovWork {
    z: [Field; 3],
    p: [Field; 3],
    q: [Field; 3],
}

impl KrylovWork {
    pub fn new(cells: [usize; 3]) -> Self {
        let zero = || std::array::from_fn(|_| Field::zeros(cells));
        KrylovWork {
            z: zero(),
            p: zero(),
            q: zero(),
        }
    }

    pub fn bytes(&self) -> usize {
        self.z
            .iter()
            .chain(&self.p)
            .chain(&self.q)
            .map(Field::bytes)
            .sum()
    }
}

/// Solves $A e = r$ for the correction of `x`: on entry `residual` holds $b - A x_0$; on return
/// `x` is updated and `residual` holds the final residual. Stops when
/// `system.norm(r)` $\le$ `tolerance`, after `max_iterations`, or when round-off stalls the iteration
/// ($r\cdot z \le 0$ or $p\cdot Ap \le 0$); `cycles` in the stats counts iterations.
pub fn conjugate_gradient(
    system: &mut impl KrylovSystem,
    x: &mut [Field; 3],
    residual: &mut [Field; 3],
    work: &mut KrylovWork,
    tolerance: f64,
    max_iterations: usize,
) -> SolveStats {
    let layouts = *system.layouts();
    let mut stats = initial_stats(system, residual, tolerance);
    if stats.converged {
        return stats;
    }
    let KrylovWork { z, p, q } = work;
    system.precondition(residual, z);
    combine(&layouts, 1.0, z, 0.0, p);
    let mut rho = system.inner(residual, z);
    while stats.cycles < max_iterations {
        system.apply(p, q);
        let curvature = system.inner(p, q);
        if !(curvature > 0.0 && rho.is_finite()) {
            break;
        }
        let alpha = rho / curvature;
        combine(&layouts, alpha, p, 1.0, x);
        combine(&layouts, -alpha, q, 1.0, residual);
        stats.cycles += 1;
        stats.final_residual = system.norm(residual);
        if stats.final_residual <= tolerance {
            stats.converged = true;
            break;
        }
        system.precondition(residual, z);
        // r_{k+1} - r_k = -α q.
        let beta = -alpha * system.inner(z, q) / rho;
        rho = system.inner(residual, z);
        if rho.is_nan() || rho <= 0.0 {
            // Round-off has used up the iteration (r·M⁻¹r must be positive): stop, unconverged.
            break;
        }
        combine(&layouts, 1.0, z, beta, p);
    }
    stats
}
