//! Interpolation and spreading with the delta kernel on one staggered velocity component:
//!
//! $$U_c(\mathbf X) = \sum_{\mathbf x} u_c(\mathbf x)\,\delta_h(\mathbf x - \mathbf X)\,h^3,
//!   \qquad u_c(\mathbf x) \mathrel{+}= \sum_l s_l\,\delta_h(\mathbf x - \mathbf X_l)\,h^3,$$
//!
//! over the $3^3$ nodes of component $c$ nearest $\mathbf X$. Along a periodic axis the node
//! indices wrap onto the unknowns. Along a bounded one the kernel is cut to the unknowns and
//! its weights renormalised to sum to one, where part of it reaches the wall or beyond: a
//! marker within 1.5 h of a wall then interpolates from, and spreads into, the fluid nodes
//! alone. (Read with the wall's own value, the marker could reach its velocity only by driving
//! the nearest fluid node several times faster than itself: a sphere touching a wall would pull
//! the fluid in the gap along ever harder, the force growing as Δt shrinks. Cut and
//! renormalised, all of a marker's force goes into the fluid, so the load on the sphere is the
//! momentum the fluid received.)

use super::kernel::weights;
use crate::grid::{Field, Grid, Layout};
use nalgebra::Vector3;

/// The 3 × 3 × 3 nodes and weights around one point for one component.
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    /// Padded index per axis, or `usize::MAX` for a node that is not an unknown.
    index: [[usize; 3]; 3],
    /// Kernel weight per axis (0 off the unknowns), summing to one along each axis.
    weight: [[f64; 3]; 3],
}

impl Stencil {
    /// The stencil of component `component` (layout `layout`) around `point` [m].
    pub fn new(grid: &Grid, layout: &Layout, component: usize, point: &Vector3<f64>) -> Self {
        let mut index = [[usize::MAX; 3]; 3];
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
                if (lo as i64..=hi as i64).contains(&padded) {
                    index[a][q] = padded as usize;
                    weight[a][q] = w[q];
                }
            }
            if index[a].contains(&usize::MAX) {
                let total: f64 = weight[a].iter().sum();
                for w in &mut weight[a] {
                    *w = if total > 0.0 { *w / total } else { 0.0 };
                }
            }
        }
        Stencil { index, weight }
    }

    /// Whether no unknown lies within the kernel (a point outside the fluid).
    pub fn is_empty(&self) -> bool {
        self.weight.iter().any(|w| w.iter().all(|&wq| wq == 0.0))
    }

    /// $U(\mathbf X)$ from `field` (0 for an empty stencil).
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

    /// Adds `value` × kernel weight to every node of the stencil.
    pub fn spread(&self, field: &mut Field, value: f64) {
        let [ii, ij, ik] = self.index;
        for qk in (0..3).filter(|&q| ik[q] != usize::MAX) {
            for qj in (0..3).filter(|&q| ij[q] != usize::MAX) {
                let wjk = value * self.weight[1][qj] * self.weight[2][qk];
                let row = field.index(0, ij[qj], ik[qk]);
                for qi in (0..3).filter(|&q| ii[q] != usize::MAX) {
                    field.data[row + ii[qi]] += wjk * self.weight[0][qi];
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
        Grid::uniform([8; 3], [0.5; 3], [0.0; 3], [[Boundary::Periodic; 2]; 3])
    }

    /// Walls at y = 0 and y = 4, periodic along x and z.
    fn channel_grid() -> Grid {
        Grid {
            boundaries: [
                [Boundary::Periodic; 2],
                [Boundary::Wall { velocity: [0.0; 3] }; 2],
                [Boundary::Periodic; 2],
            ],
            ..periodic_grid()
        }
    }

    #[test]
    fn interpolation_is_exact_for_a_linear_field_and_spreading_conserves_the_total() {
        let grid = channel_grid();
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

    #[test]
    fn near_a_wall_the_kernel_reads_and_feeds_the_fluid_nodes_alone() {
        let grid = channel_grid();
        // The wall-normal component v, 0.07 h above the wall y = 0: the wall node and the ghost
        // below it are cut from the kernel.
        let c = 1;
        let layout = grid.face_layout(c);
        let point = Vector3::new(1.3, 0.035, 2.1);
        let stencil = Stencil::new(&grid, &layout, c, &point);
        let mut v = Field::zeros(grid.cells);
        v.fill(1.0);
        // The wall's own value would pull the interpolation below 1.
        for k in 0..v.dims[2] {
            for i in 0..v.dims[0] {
                v.set(i, 0, k, 0.0);
            }
        }
        assert!((stencil.interpolate(&v) - 1.0).abs() < 1e-14);
        let mut f = Field::zeros(grid.cells);
        stencil.spread(&mut f, 2.5);
        let total: f64 = f.data.iter().sum();
        assert!((total - 2.5).abs() < 1e-13, "{total}");
        // A point beyond the wall has no fluid node in reach.
        assert!(Stencil::new(&grid, &layout, c, &Vector3::new(1.3, -0.8, 2.1)).is_empty());
    }
}
