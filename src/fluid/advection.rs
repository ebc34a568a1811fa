//! Explicit advection in conservative form, second-order central on the MAC grid:
//!
//! $$N_c = \sum_d \frac{\overline{u_d}^{\,c}\,\overline{u_c}^{\,d}\big|_{+} -
//!   \overline{u_d}^{\,c}\,\overline{u_c}^{\,d}\big|_{-}}{h_d},$$
//!
//! where $\overline{\,\cdot\,}^{\,a}$ averages the two neighbours along axis $a$ and $\pm$ are the
//! faces of the control volume of $u_c$ along $d$. On a divergence-free field this form conserves
//! momentum and kinetic energy (central, no numerical dissipation). Ghosts must be filled first.

use crate::grid::{Field, Grid};
use crate::parallel::{for_each_row, SharedMut};

/// Writes $N_c$ into `out[c]` on each component's unknowns.
pub fn advection(grid: &Grid, velocity: &[Field; 3], out: &mut [Field; 3]) {
    for (c, target) in out.iter_mut().enumerate() {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let uc = &velocity[c];
        let strides = [uc.stride(0), uc.stride(1), uc.stride(2)];
        let sc = strides[c];
        let inv_h = grid.spacing.map(|h| 1.0 / h);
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
                    let mut sum = 0.0;
                    for (d, ud_field) in velocity.iter().enumerate() {
                        let sd = strides[d];
                        let ud = &ud_field.data;
                        let flux = if d == c {
                            let plus = 0.5 * (u[n] + u[n + sc]);
                            let minus = 0.5 * (u[n - sc] + u[n]);
                            plus * plus - minus * minus
                        } else {
                            let carrier_plus = 0.5 * (ud[n] + ud[n + sc]);
                            let carrier_minus = 0.5 * (ud[n - sd] + ud[n - sd + sc]);
                            carrier_plus * 0.5 * (u[n] + u[n + sd])
                                - carrier_minus * 0.5 * (u[n - sd] + u[n])
                        };
                        sum += flux * inv_h[d];
                    }
                    // SAFETY: each row task writes only its own row.
                    unsafe { ts.set(n, sum) };
                }
            },
        );
    }
}
