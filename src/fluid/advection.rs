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
                            (plus * plus - minus * minus) * own.inverse_span
                        } else {
                            let across = &metrics[d];
                            let (plus_weight, minus_weight) =
                                (across.lower_plus, across.lower_minus);
                            let carrier_plus = along * ud[n] + (1.0 - along) * ud[n + sc];
                            let carrier_minus =
                                along * ud[n - sd] + (1.0 - along) * ud[n - sd + sc];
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
