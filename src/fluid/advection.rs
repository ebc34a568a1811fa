//! Explicit advection in conservative form, second-order central on the MAC grid:
//!
//! $$N_c = \sum_d \frac{\overline{u_d}^{\,c}\,\overline{u_c}^{\,d}\big|_{+} -
//!   \overline{u_d}^{\,c}\,\overline{u_c}^{\,d}\big|_{-}}{\ell_d},$$
//!
//! where $\overline{\,\cdot\,}^{\,a}$ interpolates the two neighbours along axis $a$ linearly to
//! the point between them (a cell centre or a face, `grid::AxisCoordinates`), $\pm$ are the faces
//! of the control volume of $u_c$ along $d$, and $\ell_d$ is its length: the span between the two
//! cell centres along $c$, the cell width across it. On a uniform grid the interpolations are plain averages and the form conserves momentum
//! and kinetic energy on a divergence-free field (central, no numerical dissipation); on a
//! stretched grid the linear weights keep it second order. Ghosts must be filled first.
//!
//! On a grid that translates at $\mathbf V$ (`Grid::velocity`, a sphere-following frame) the
//! carrier is the velocity relative to it, $\overline{u_d}^{\,c} - V_d$: at a fixed grid
//! point $\partial_t\mathbf u|_\text{grid} = \partial_t\mathbf u|_\text{lab} +
//! (\mathbf V\cdot\nabla)\mathbf u$, and $\nabla\cdot[(\mathbf u - \mathbf V)\otimes\mathbf u]
//! = \nabla\cdot(\mathbf u\otimes\mathbf u) - (\mathbf V\cdot\nabla)\mathbf u$ for a
//! uniform $\mathbf V$. Discretely, on a uniform grid and a discretely divergence-free
//! $\mathbf u$, the result equals the fluxes above of $\mathbf u - \mathbf V$ on a grid at rest
//! (Galilean invariance; tested below), and with $\mathbf V = 0$ it is they, bit for bit.

use crate::grid::{AxisCoordinates, Field, Grid};
use crate::parallel::{for_each_row, SharedMut};

/// The metrics of one axis at one padded index $m$ that the fluxes read: the interpolation
/// weights of the lower cell on faces $m$ and $m - 1$, the centre fractions of cells $m + 1$ and
/// $m$, $1/w_m$ and $1/s_m$.
#[derive(Clone, Copy)]
struct Metrics {
    lower_plus: f64,
    lower_minus: f64,
    fraction_above: f64,
    fraction_below: f64,
    inverse_width: f64,
    inverse_span: f64,
}

impl Metrics {
    #[inline(always)]
    fn at(axis: &AxisCoordinates, m: usize) -> Self {
        Metrics {
            lower_plus: axis.lower_weight(m),
            lower_minus: axis.lower_weight(m - 1),
            fraction_above: axis.fraction(m + 1),
            fraction_below: axis.fraction(m),
            inverse_width: axis.inverse_width(m),
            inverse_span: axis.inverse_span(m),
        }
    }
}

/// Writes $N_c$ into `out[c]` on each component's unknowns.
pub fn advection(grid: &Grid, velocity: &[Field; 3], out: &mut [Field; 3]) {
    let axes = &grid.axes;
    for (c, target) in out.iter_mut().enumerate() {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let uc = &velocity[c];
        let strides = [uc.stride(0), uc.stride(1), uc.stride(2)];
        let sc = strides[c];
        let moving = grid.velocity;
        let ts = SharedMut::new(&mut target.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = uc.index(0, j, k);
                let u = &uc.data;
                // The y and z metrics are the row's; the x ones change along it.
                let (along_y, along_z) = (Metrics::at(&axes[1], j), Metrics::at(&axes[2], k));
                for i in lo..=hi {
                    let n = row + i;
                    let metrics = [Metrics::at(&axes[0], i), along_y, along_z];
                    let own = &metrics[c];
                    // The weight of the lower cell on this face along c.
                    let along = own.lower_plus;
                    let mut sum = 0.0;
                    for (d, ud_field) in velocity.iter().enumerate() {
                        let sd = strides[d];
                        let ud = &ud_field.data;
                        let flux = if d == c {
                            // u_c at the centres of the cells above and below its face.
                            let (above, below) = (own.fraction_above, own.fraction_below);
                            let plus = (1.0 - above) * u[n] + above * u[n + sc];
                            let minus = (1.0 - below) * u[n - sc] + below * u[n];
                            ((plus - moving[c]) * plus - (minus - moving[c]) * minus)
                                * own.inverse_span
                        } else {
                            let across = &metrics[d];
                            let (plus_weight, minus_weight) =
                                (across.lower_plus, across.lower_minus);
                            let carrier_plus =
                                along * ud[n] + (1.0 - along) * ud[n + sc] - moving[d];
                            let carrier_minus =
                                along * ud[n - sd] + (1.0 - along) * ud[n - sd + sc] - moving[d];
                            let carried_plus = plus_weight * u[n] + (1.0 - plus_weight) * u[n + sd];
                            let carried_minus =
                                minus_weight * u[n - sd] + (1.0 - minus_weight) * u[n];
                            (carrier_plus * carried_plus - carrier_minus * carried_minus)
                                * across.inverse_width
                        };
                        sum += flux;
                    }
                    // SAFETY: each row task writes only its own row.
                    unsafe { ts.set(n, sum) };
                }
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::max_divergence;
    use crate::grid::{fill_velocity_ghosts, Boundary};
    use std::f64::consts::TAU;

    #[test]
    fn a_translating_grid_advects_what_a_grid_at_rest_does_with_the_relative_velocity() {
        let cells = [12, 10, 8];
        let spacing = [0.1, 0.12, 0.09];
        let mut grid = Grid::uniform(cells, spacing, [0.0; 3], [[Boundary::Periodic; 2]; 3]);
        // A stream function on the x–y edges at the upper corner of each cell: its discrete
        // curl is divergence-free cell by cell, and w varies along x only.
        let psi = |i: usize, j: usize, k: usize| {
            let (x, y, z) = (
                i as f64 / cells[0] as f64,
                j as f64 / cells[1] as f64,
                (k as f64 - 0.5) / cells[2] as f64,
            );
            (TAU * x).sin() * (TAU * y).cos() * (1.0 + 0.5 * (TAU * z).sin())
                + 0.3 * (2.0 * TAU * y).sin()
        };
        let mut velocity: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        for k in 1..=cells[2] {
            for j in 1..=cells[1] {
                for i in 1..=cells[0] {
                    let n = velocity[0].index(i, j, k);
                    velocity[0].data[n] = (psi(i, j, k) - psi(i, j - 1, k)) / spacing[1];
                    velocity[1].data[n] = -(psi(i, j, k) - psi(i - 1, j, k)) / spacing[0];
                    velocity[2].data[n] = 0.2 * (TAU * i as f64 / cells[0] as f64).cos();
                }
            }
        }
        fill_velocity_ghosts(&grid, &mut velocity);
        assert!(max_divergence(&grid, &velocity) < 1e-12);

        let frame = [0.3, -0.2, 0.5];
        let mut relative = velocity.clone();
        for (field, v) in relative.iter_mut().zip(frame) {
            field.data.iter_mut().for_each(|u| *u -= v);
        }
        let mut at_rest: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        advection(&grid, &relative, &mut at_rest);
        grid.velocity = frame;
        let mut moving: [Field; 3] = std::array::from_fn(|_| Field::zeros(cells));
        advection(&grid, &velocity, &mut moving);

        let scale = at_rest
            .iter()
            .flat_map(|f| &f.data)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1.0, "a field that advects: {scale}");
        for (a, b) in at_rest.iter().zip(&moving) {
            for (x, y) in a.data.iter().zip(&b.data) {
                assert!((x - y).abs() <= 1e-12 * scale, "{x} against {y}");
            }
        }
    }
}
