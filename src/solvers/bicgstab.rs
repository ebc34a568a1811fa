//! Right-preconditioned BiCGStab (van der Vorst 1992) for a nonsymmetric system $A x = b$ whose
//! unknowns are the three velocity components. With the shadow residual $\hat r = r_0$ and
//! $\rho_k = \hat r\cdot r_k$:
//!
//! $$p_k = r_k + \frac{\rho_k}{\rho_{k-1}}\frac{\alpha_{k-1}}{\omega_{k-1}}
//!   \big(p_{k-1} - \omega_{k-1} v_{k-1}\big),\quad v_k = A M^{-1} p_k,\quad
//!   \alpha_k = \frac{\rho_k}{\hat r\cdot v_k},\quad s_k = r_k - \alpha_k v_k,$$
//! $$t_k = A M^{-1} s_k,\quad \omega_k = \frac{t_k\cdot s_k}{t_k\cdot t_k},\quad
//!   x_{k+1} = x_k + M^{-1}(\alpha_k p_k + \omega_k s_k),\quad r_{k+1} = s_k - \omega_k t_k.$$
//!
//! Two applications of $A$ and of $M^{-1}$ per iteration against conjugate gradients' one, and
//! six work vectors against three: it is for operators that are not symmetric (the coupled
//! viscous operator with an outflow face), where CG has no guarantee. Convergence is judged in
//! the system's norm after each half-step, as in `conjugate_gradient`.

use super::krylov::{combine, initial_stats, KrylovSystem};
use super::multigrid::SolveStats;
use crate::grid::Field;

/// Work vectors of the iteration: $\hat r$, $p$, $v$, $M^{-1}p$, $M^{-1}s$, $t$.
#[derive(Debug, Clone)]
pub struct BiCgStabWork {
    shadow: [Field; 3],
    p: [Field; 3],
    v: [Field; 3],
    preconditioned_p: [Field; 3],
    preconditioned_s: [Field; 3],
    t: [Field; 3],
}

impl BiCgStabWork {
    pub fn new(cells: [usize; 3]) -> Self {
        let zero = || std::array::from_fn(|_| Field::zeros(cells));
        BiCgStabWork {
            shadow: zero(),
            p: zero(),
            v: zero(),
            preconditioned_p: zero(),
            preconditioned_s: zero(),
            t: zero(),
        }
    }

    pub fn bytes(&self) -> usize {
        [
            &self.shadow,
            &self.p,
            &self.v,
            &self.preconditioned_p,
            &self.preconditioned_s,
            &self.t,
        ]
        .iter()
        .flat_map(|v| v.iter())
        .map(Field::bytes)
        .sum()
    }
}

/// Solves $A e = r$ for the correction of `x`: on entry `residual` holds $b - A x_0$; on return
/// `x` is updated and `residual` holds the final residual. Stops when `system.norm(r)`
/// $\le$ `tolerance`, after `max_iterations`, or at a breakdown ($\rho = 0$, $\hat r\cdot v = 0$
/// or $t = 0$, unconverged); `cycles` in the stats counts iterations (two applications each).
pub fn bicgstab(
    system: &mut impl KrylovSystem,
    x: &mut [Field; 3],
    residual: &mut [Field; 3],
    work: &mut BiCgStabWork,
    tolerance: f64,
    max_iterations: usize,
) -> SolveStats {
    let layouts = *system.layouts();
    let mut stats = initial_stats(system, residual, tolerance);
    if stats.converged {
        return stats;
    }
    let BiCgStabWork {
        shadow,
        p,
        v,
        preconditioned_p,
        preconditioned_s,
        t,
    } = work;
    combine(&layouts, 1.0, residual, 0.0, shadow);
    combine(&layouts, 0.0, residual, 0.0, p);
    combine(&layouts, 0.0, residual, 0.0, v);
    let (mut rho_previous, mut alpha, mut omega) = (1.0, 1.0, 1.0);
    while stats.cycles < max_iterations {
        let rho = system.inner(shadow, residual);
        if !(rho.is_finite() && rho != 0.0) {
            break;
        }
        let beta = (rho / rho_previous) * (alpha / omega);
        combine(&layouts, -omega, v, 1.0, p);
        combine(&layouts, 1.0, residual, beta, p);
        system.precondition(p, preconditioned_p);
        system.apply(preconditioned_p, v);
        let projection = system.inner(shadow, v);
        if !(projection.is_finite() && projection != 0.0) {
            break;
        }
        alpha = rho / projection;
        combine(&layouts, alpha, preconditioned_p, 1.0, x);
        combine(&layouts, -alpha, v, 1.0, residual);
        stats.cycles += 1;
        stats.final_residual = system.norm(residual);
        if stats.final_residual <= tolerance {
            stats.converged = true;
            break;
        }
        system.precondition(residual, preconditioned_s);
        system.apply(preconditioned_s, t);
        let t_squared = system.inner(t, t);
        if !(t_squared.is_finite() && t_squared > 0.0) {
            break;
        }
        omega = system.inner(t, residual) / t_squared;
        if omega == 0.0 {
            break;
        }
        combine(&layouts, omega, preconditioned_s, 1.0, x);
        combine(&layouts, -omega, t, 1.0, residual);
        stats.final_residual = system.norm(residual);
        if stats.final_residual <= tolerance {
            stats.converged = true;
            break;
        }
        rho_previous = rho;
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Centring, Layout};
    use crate::solvers::max_abs;

    /// A nonsymmetric operator on three 6×5×4 fields: an upwinded convection–diffusion stencil
    /// along x in each component and a skew coupling between components, Jacobi-preconditioned.
    struct Skewed {
        layouts: [Layout; 3],
    }

    impl Skewed {
        const DIAGONAL: f64 = 4.0;
    }

    impl KrylovSystem for Skewed {
        fn layouts(&self) -> &[Layout; 3] {
            &self.layouts
        }

        fn apply(&mut self, p: &mut [Field; 3], q: &mut [Field; 3]) {
            let (lo, hi) = self.layouts[0].range[0];
            for c in 0..3 {
                let (other, field) = (&p[(c + 1) % 3], &p[c]);
                for k in 1..=field.dims[2] - 2 {
                    for j in 1..=field.dims[1] - 2 {
                        for i in lo..=hi {
                            let n = field.index(i, j, k);
                            let left = if i > lo { field.data[n - 1] } else { 0.0 };
                            let right = if i < hi { field.data[n + 1] } else { 0.0 };
                            q[c].data[n] = Self::DIAGONAL * field.data[n] - 1.5 * left
                                + 0.5 * right
                                + 0.3 * other.data[n];
                        }
                    }
                }
            }
        }

        fn precondition(&mut self, r: &[Field; 3], z: &mut [Field; 3]) {
            for (z, r) in z.iter_mut().zip(r) {
                z.data
                    .iter_mut()
                    .zip(&r.data)
                    .for_each(|(z, r)| *z = r / Self::DIAGONAL);
            }
        }
    }

    /// BiCGStab recovers a known solution of the nonsymmetric system to round-off, from zero.
    #[test]
    fn bicgstab_solves_a_nonsymmetric_coupled_system() {
        let cells = [6, 5, 4];
        let layout = Layout::new(cells, [Centring::Cell; 3], [false; 3]);
        let mut system = Skewed {
            layouts: [layout; 3],
        };
        let mut exact: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        for (c, field) in exact.iter_mut().enumerate() {
            for k in 1..=cells[2] {
                for j in 1..=cells[1] {
                    for i in 1..=cells[0] {
                        let n = field.index(i, j, k);
                        field.data[n] = ((i + 2 * j + 3 * k + c) as f64 * 0.37).sin();
                    }
                }
            }
        }
        let mut residual: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        system.apply(&mut exact, &mut residual);
        let mut x: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        let mut work = BiCgStabWork::new(cells);
        let stats = bicgstab(&mut system, &mut x, &mut residual, &mut work, 1e-13, 200);
        assert!(stats.converged, "{stats:?}");
        let error: [Field; 3] = std::array::from_fn(|c| {
            let mut e = x[c].clone();
            e.data
                .iter_mut()
                .zip(&exact[c].data)
                .for_each(|(e, u)| *e -= u);
            e
        });
        let error = max_abs(&system.layouts, &error);
        assert!(error < 1e-11, "error {error}, {stats:?}");
    }
}
