//! The advective time step:
//!
//! $$\Delta t = \min\Big( \frac{C}{\sum_d U_d / h_d},\ \sqrt{\frac{2 C h_\text{min}}{|\mathbf a|}},\
//!   g\, \Delta t_\text{prev},\ \Delta t_\text{max} \Big),$$
//!
//! with $U_d$ the largest speed along $d$ in the field or of any wall, $h_d$ the narrowest cell
//! along $d$ (on a stretched grid the bound pairs the fastest flow anywhere with the core's
//! cells, which is where a settling sphere's fastest flow is), $\mathbf a$ the body
//! acceleration (a fluid starting from rest moves $\tfrac12 |\mathbf a| \Delta t^2 \le C h$ in one
//! step) and the growth factor $g = 1.2$, well inside the zero-stability limit of variable-step
//! BDF2 ($\omega < 1 + \sqrt 2$). The viscosity never limits it. Returns `None` when nothing
//! bounds the step (no flow, no forcing, no moving wall, no $\Delta t_\text{max}$).

use super::max_speed_per_axis;
use crate::grid::{Field, Grid};

/// Largest ratio of consecutive time steps.
pub const GROWTH_LIMIT: f64 = 1.2;

pub fn cfl_time_step(
    grid: &Grid,
    velocity: &[Field; 3],
    cfl: f64,
    acceleration: [f64; 3],
    previous: Option<f64>,
    dt_max: Option<f64>,
) -> Option<f64> {
    let mut speed = max_speed_per_axis(grid, velocity);
    for sides in &grid.boundaries {
        for boundary in sides {
            let wall = boundary.velocity();
            for d in 0..3 {
                speed[d] = speed[d].max(wall[d].abs());
            }
        }
    }
    let rate: f64 = (0..3).map(|d| speed[d] / grid.axes[d].min_width()).sum();
    let mut dt = f64::INFINITY;
    if rate > 0.0 {
        dt = cfl / rate;
    }
    let a = acceleration.iter().map(|x| x * x).sum::<f64>().sqrt();
    if a > 0.0 {
        let h_min = (0..3)
            .map(|d| grid.axes[d].min_width())
            .fold(f64::INFINITY, f64::min);
        dt = dt.min((2.0 * cfl * h_min / a).sqrt());
    }
    if let Some(previous) = previous {
        dt = dt.min(GROWTH_LIMIT * previous);
    }
    if let Some(dt_max) = dt_max {
        dt = dt.min(dt_max);
    }
    dt.is_finite().then_some(dt)
}
