//! Interpolation and spreading with the delta kernel on one staggered velocity component:
//!
//! $$U_c(\mathbf X) = \sum_{\mathbf x} u_c(\mathbf x)\,\delta_h(\mathbf x - \mathbf X)\,h^3,
//!   \qquad u_c(\mathbf x) \mathrel{+}= \sum_l s_l\,\delta_h(\mathbf x - \mathbf X_l)\,h^3,$$
//!
//! over the $3^3$ nodes of component $c$ nearest $\mathbf X$. Along a periodic axis the node
//! indices wrap onto the unknowns; along a bounded one, interpolation reads the boundary and
//! ghost values (filled by the no-slip closure) and spreading skips every node that is not an
//! unknown (the wall carries its own velocity).

use super::kernel::weights;
use crate::grid::{Field, Grid, Layout};
use nalgebra::Vector3;

/// The 3 × 3 × 3 nodes and weights around one point for one component.
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    /// Padded index per axis, or `usize::MAX` for a node outside the padded array.
    index: [[usize; 3]; 3],
    /// Whether each node is an unknown (spreading writes only those).
    unknown: [[bool; 3]; 3],
    weight: [[f64; 3]; 3],
}

impl Stencil {
    /// The stencil of component `component` (layout `layout`) around `point` [m].
    pub fn new(grid: &Grid, layout: &Layout, component: usize, point: &Vector3<f64>) -> Self {
        let mut index = [[usize::MAX; 3]; 3];
        let mut unknown = [[false; 3]; 3];
        let mut weight = [[0.0; 3]; 3];
        for a in 0..3 {
            let stagger = if a == component { 0.0 } else { 0.5 };
            let s = (point[a] - grid.origin[a]) / grid.spacing[a] + stagger;
            let (m, w) = weights(s);
            let n = grid.cells[a] as i64;
            let (lo, hi) = layout.range[a];
            for q in 0..3 {
                let raw = m + q as i64 - 1;
                let padded = if layout.periodic[a] {
                    (raw - 1).rem_euclid(n) + 1
                } else {
                    raw
                };
                if (0..=n + 1).contains(&padded) {
                    index[a][q] = padded as usize;
                    unknown[a][q] = (lo as i64..=hi as i64).contains(&padded);
                    weight[a][q] = w[q];
                }
            }
        }
        Stencil {
            index,
            unknown,
            weight,
        }
    }

    /// $U(\mathbf X)$ from `field` (ghosts filled).
    pub fn interpolate(&self, field: &Field) -> f64 {
        let mut sum = 0.0;
        for (k, wk) in self.index[2].iter().zip(self.weight[2]) {
            for (j, wj) in self.index[1].iter().zip(self.weight[1]) {
                for (i, wi) in self.index[0].iter().zip(self.weight[0]) {
                    if *i != usize::MAX && *j != usize::MAX && *k != usize::MAX {
                        sum += wi * wj * wk * field.at(*i, *j, *k);
                    }
                }
            }
        }
        sum
    }

    /// Adds `value` × kernel weight to every unknown node of the stencil.
    pub fn spread(&self, field: &mut Field, value: f64) {
        for qk in 0..3 {
            if !self.unknown[2][qk] {
                continue;
            }
            for qj in 0..3 {
                if !self.unknown[1][qj] {
                    continue;
                }
                let wjk = value * self.weight[1][qj] * self.weight[2][qk];
                let row = field.index(0, self.index[1][qj], self.index[2][qk]);
                for qi in 0..3 {
                    if self.unknown[0][qi] {
                        field.data[row + self.index[0][qi]] += wjk * self.weight[0][qi];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;

    fn periodic_grid() -> Grid {
        Grid {
            cells: [8; 3],
            spacing: [0.5; 3],
            origin: [0.0; 3],
            boundaries: [[Boundary::Periodic; 2]; 3],
        }
    }

    #[test]
    fn interpolation_is_exact_for_a_linear_field_and_spreading_conserves_the_total() {
        let grid = Grid {
            boundaries: [
                [Boundary::Periodic; 2],
                [Boundary::Wall { velocity: [0.0; 3] }; 2],
                [Boundary::Periodic; 2],
            ],
            ..periodic_grid()
        };
        let c = 0;
        let layout = grid.face_layout(c);
        let mut u: [Field; 3] = std::array::from_fn(|_| Field::zeros(grid.cells));
        // u = 1 + 0.1 y + 0.2 z on interior nodes, away from the periodic seam in x.
        for k in 0..10 {
            for j in 0..10 {
                for i in 0..10 {
                    let y = grid.centre(1, j);
                    let z = grid.centre(2, k);
                    u[c].set(i, j, k, 1.0 + 0.1 * y + 0.2 * z);
                }
            }
        }
        let point = Vector3::new(1.3, 1.7, 2.1);
        let stencil = Stencil::new(&grid, &layout, c, &point);
        let value = stencil.interpolate(&u[c]);
        assert!(
            (value - (1.0 + 0.1 * 1.7 + 0.2 * 2.1)).abs() < 1e-13,
            "{value}"
        );

        let mut f = Field::zeros(grid.cells);
        Stencil::new(&grid, &layout, c, &Vector3::new(0.1, 2.0, 3.9)).spread(&mut f, 2.5);
        let total: f64 = f.data.iter().sum();
        assert!((total - 2.5).abs() < 1e-13, "{total}");
        // Across the periodic seams the spread lands on unknowns only.
        assert!(f.at(0, 4, 4) == 0.0 && f.at(8, 5, 8) != 0.0);
    }
}
