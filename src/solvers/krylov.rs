//! What the Krylov solvers of the three velocity components share: the system they solve,
//! $A\mathbf x = \mathbf b$ with a preconditioner $M \approx A$, given by its actions, and the
//! vector operations on the unknowns of three staggered fields,
//!
//! $$\mathbf a\cdot\mathbf b = \sum_{c=1}^{3}\sum_{n \in \text{unknowns}_c} a_{c,n} b_{c,n},
//!   \qquad \mathbf y \leftarrow a\mathbf x + b\mathbf y.$$
//!
//! On a stretched grid the product is weighted by the control volumes,
//! $\sum_c \sum_n V_{c,n} a_{c,n} b_{c,n}$ (`grid::ControlVolumes`): the inner product in which
//! the grid's operators are self-adjoint. Dot products are summed row by row in a fixed order,
//! so the iterates do not depend on the thread count.

use super::multigrid::SolveStats;
use crate::grid::{ControlVolumes, Field, Layout};
use crate::parallel::{for_each_point, max_rows, sum_points, sum_rows, SharedMut};

/// The operator and preconditioner of a Krylov solve on three fields.
pub trait KrylovSystem {
    /// The unknowns of each component.
    fn layouts(&self) -> &[Layout; 3];
    /// $q = A p$ on the unknowns (may refresh `p`'s ghosts).
    fn apply(&mut self, p: &mut [Field; 3], q: &mut [Field; 3]);
    /// $z = M^{-1} r$ on the unknowns.
    fn precondition(&mut self, r: &[Field; 3], z: &mut [Field; 3]);
    /// The norm convergence is judged in (the max norm unless the system says otherwise).
    fn norm(&self, r: &[Field; 3]) -> f64 {
        max_abs(self.layouts(), r)
    }
    /// The inner product the operator is self-adjoint in (the plain one unless the system says
    /// otherwise).
    fn inner(&self, a: &[Field; 3], b: &[Field; 3]) -> f64 {
        dot(self.layouts(), a, b)
    }
}

pub(super) fn dot(layouts: &[Layout; 3], a: &[Field; 3], b: &[Field; 3]) -> f64 {
    (0..3)
        .map(|c| {
            let (x, y) = (&a[c].data, &b[c].data);
            sum_points(a[c].dims, layouts[c].range, |n| x[n] * y[n])
        })
        .sum()
}

/// $\sum_c \sum_n V_{c,n} a_{c,n} b_{c,n}$ over the unknowns ($V = 1$ where `volumes` is
/// absent).
pub fn weighted_dot(
    layouts: &[Layout; 3],
    volumes: Option<&ControlVolumes>,
    a: &[Field; 3],
    b: &[Field; 3],
) -> f64 {
    let Some(volumes) = volumes else {
        return dot(layouts, a, b);
    };
    (0..3)
        .map(|c| {
            let (x, y, layout) = (&a[c], &b[c].data, &layouts[c]);
            let along_x = volumes.lengths(c, 0);
            let (lo, hi) = layout.range[0];
            sum_rows(
                layout.rows_j(),
                layout.rows_k(),
                layout.unknowns(),
                |j, k| {
                    let row = x.index(0, j, k);
                    let sum: f64 = (lo..=hi)
                        .map(|i| along_x[i] * x.data[row + i] * y[row + i])
                        .sum();
                    volumes.row_weight(c, j, k) * sum
                },
            )
        })
        .sum()
}

pub fn max_abs(layouts: &[Layout; 3], a: &[Field; 3]) -> f64 {
    (0..3)
        .map(|c| {
            let (field, layout) = (&a[c], &layouts[c]);
            let (lo, hi) = layout.range[0];
            max_rows(
                layout.rows_j(),
                layout.rows_k(),
                layout.unknowns(),
                |j, k| {
                    let row = field.index(0, j, k);
                    field.data[row + lo..=row + hi]
                        .iter()
                        .fold(0.0f64, |m, v| m.max(v.abs()))
                },
            )
        })
        .fold(0.0, f64::max)
}

/// `y = a x + b y` on the unknowns.
pub(super) fn combine(layouts: &[Layout; 3], a: f64, x: &[Field; 3], b: f64, y: &mut [Field; 3]) {
    for c in 0..3 {
        let xs = &x[c].data;
        let dims = y[c].dims;
        let ys = SharedMut::new(&mut y[c].data);
        // SAFETY: every point is written by exactly one task.
        for_each_point(dims, layouts[c].range, |n| unsafe {
            ys.set(n, a * xs[n] + b * ys.get(n))
        });
    }
}

/// The stats of a solve before its first iteration: the initial residual in the system's norm,
/// converged if it is already within `tolerance`.
pub(super) fn initial_stats(
    system: &impl KrylovSystem,
    residual: &[Field; 3],
    tolerance: f64,
) -> SolveStats {
    let initial = system.norm(residual);
    SolveStats {
        cycles: 0,
        initial_residual: initial,
        final_residual: initial,
        converged: initial <= tolerance,
    }
}
