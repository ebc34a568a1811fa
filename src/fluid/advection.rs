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

use crate::grid::{Field, Grid};
use crate::parallel::{for_each_row, SharedMut};

/// Writes $N_c$ into `out[c]` on each component's unknowns.
pub fn advection(grid: &Grid, velocity: &[Field; 3], out: &mut [Field; 3]) {
    let axes = &grid.axes;
    for (c, target) in out.iter_mut().enumerate() {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let uc = &velocity[c];
        let strides = [uc.stride(0), uc.stride(1), uc.stride(2)];
        let sc = strides[c];
        let ts = SharedMut::new(&mut target.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = uc.index(0, j, k);
                let u = &uc.data;
                for i in lo..=hi {
                    let n = row + i;
                    let index = [i, j, k];
                    // The weight of the lower cell on this face along c.
                    let along = axes[c].lower_weight(index[c]);
                    let mut sum = 0.0;
                    for (d, ud_field) in velocity.iter().enumerate() {
                        let sd = strides[d];
                        let ud = &ud_field.data;
                        let flux = if d == c {
                            // u_c at the centres of the cells above and below its face.
                            let (above, below) =
                                (axes[c].fraction(index[c] + 1), axes[c].fraction(index[c]));
                            let plus = (1.0 - above) * u[n] + above * u[n + sc];
                            let minus = (1.0 - below) * u[n - sc] + below * u[n];
                            (plus * plus - minus * minus) * axes[c].inverse_span(index[c])
                        } else {
                            let (plus_weight, minus_weight) = (
                                axes[d].lower_weight(index[d]),
                                axes[d].lower_weight(index[d] - 1),
                            );
                            let carrier_plus = along * ud[n] + (1.0 - along) * ud[n + sc];
                            let carrier_minus =
                                along * ud[n - sd] + (1.0 - along) * ud[n - sd + sc];
                            let carried_plus = plus_weight * u[n] + (1.0 - plus_weight) * u[n + sd];
                            let carried_minus =
                                minus_weight * u[n - sd] + (1.0 - minus_weight) * u[n];
                            (carrier_plus * carried_plus - carrier_minus * carried_minus)
                                * axes[d].inverse_width(index[d])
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
