//! The control volumes of the staggered unknowns on a stretched grid,
//!
//! $$V_{c,p} = \prod_{a=1}^{3} \ell_a(p_a) \,/\, h_a,$$
//!
//! with $\ell_a$ the control length along axis $a$ (a cell's width where component $c$ is
//! cell-centred, the span between the centres on either side where it is node-centred) and $h_a$
//! the core's spacing, so that $V = 1$ in the core. Every MAC operator's row is a sum of fluxes
//! through the control volume's faces divided by $V$; so the operators are self-adjoint in the
//! inner product $\langle \mathbf a, \mathbf b\rangle_V = \sum_c \sum_p V_{c,p}\, a_{c,p} b_{c,p}$
//! (and in the plain one only on a uniform grid), which is the one conjugate gradients needs.

use super::Grid;

/// Per component and axis, the relative control lengths $\ell_a(i)/h_a$ by padded index.
#[derive(Debug, Clone)]
pub struct ControlVolumes {
    lengths: [[Vec<f64>; 3]; 3],
}

impl ControlVolumes {
    /// The control volumes of the face-centred velocity components of `grid`, or `None` on a
    /// uniform grid (all 1).
    pub fn of_velocity(grid: &Grid) -> Option<Self> {
        if grid.is_uniform() {
            return None;
        }
        let lengths = std::array::from_fn(|c| {
            let layout = grid.face_layout(c);
            std::array::from_fn(|a| {
                let axis = &grid.axes[a];
                (0..axis.cells() + 2)
                    .map(|i| axis.control_length(layout.centring[a], i) / grid.spacing[a])
                    .collect()
            })
        });
        Some(ControlVolumes { lengths })
    }

    /// The relative control lengths of component `c` along `axis`, by padded index.
    pub fn lengths(&self, c: usize, axis: usize) -> &[f64] {
        &self.lengths[c][axis]
    }

    /// The volume of component `c`'s row `(j, k)` apart from its length along x.
    pub fn row_weight(&self, c: usize, j: usize, k: usize) -> f64 {
        self.lengths[c][1][j] * self.lengths[c][2][k]
    }

    pub fn bytes(&self) -> usize {
        self.lengths.iter().flatten().map(|l| l.len() * 8).sum()
    }
}
