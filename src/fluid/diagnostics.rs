//! Diagnostics of the velocity field: the discrete divergence
//! $(\nabla\cdot u)_{c} = \sum_d (u_d|_{c+} - u_d|_{c-})/h_d$ (the one the projection zeroes),
//! the kinetic energy $\tfrac12 \rho \sum_\text{faces} u^2 \Delta V$, and the CFL number
//! $\Delta t \sum_d \max|u_d| / h_d$.

use crate::grid::{Field, Grid};
use crate::parallel::{for_each_row, max_rows, SharedMut};

/// Writes the divergence at every cell centre into `out`.
pub fn divergence_field(grid: &Grid, velocity: &[Field; 3], out: &mut Field) {
    let layout = grid.cell_layout();
    let (lo, hi) = layout.range[0];
    let axes = &grid.axes;
    let strides = [out.stride(0), out.stride(1), out.stride(2)];
    let os = SharedMut::new(&mut out.data);
    for_each_row(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        |j, k| {
            let row = velocity[0].index(0, j, k);
            let (inv_y, inv_z) = (axes[1].inverse_width(j), axes[2].inverse_width(k));
            for i in lo..=hi {
                let n = row + i;
                let inv_w = [axes[0].inverse_width(i), inv_y, inv_z];
                let div: f64 = (0..3)
                    .map(|d| (velocity[d].data[n] - velocity[d].data[n - strides[d]]) * inv_w[d])
                    .sum();
                // SAFETY: each row task writes only its own row.
                unsafe { os.set(n, div) };
            }
        },
    );
}

/// $\max |\nabla\cdot u|$ over the cells [1/s].
pub fn max_divergence(grid: &Grid, velocity: &[Field; 3]) -> f64 {
    let layout = grid.cell_layout();
    let (lo, hi) = layout.range[0];
    let axes = &grid.axes;
    let strides = [
        velocity[0].stride(0),
        velocity[0].stride(1),
        velocity[0].stride(2),
    ];
    max_rows(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        |j, k| {
            let row = velocity[0].index(0, j, k);
            let (inv_y, inv_z) = (axes[1].inverse_width(j), axes[2].inverse_width(k));
            (lo..=hi)
                .map(|i| {
                    let n = row + i;
                    let inv_w = [axes[0].inverse_width(i), inv_y, inv_z];
                    (0..3)
                        .map(|d| {
                            (velocity[d].data[n] - velocity[d].data[n - strides[d]]) * inv_w[d]
                        })
                        .sum::<f64>()
                        .abs()
                })
                .fold(0.0, f64::max)
        },
    )
}

/// $\sum_f f(u_f)\,V_f/V_h$ over the unknown faces of velocity component `c`, and
/// $\sum_f V_f/V_h$: the control volumes $V_f$ of the faces (the span along `c` times the widths
/// across it) in units of the core's cell $V_h$, which is exactly one on a uniform grid.
fn weighted_sum_over_faces(
    grid: &Grid,
    c: usize,
    field: &Field,
    f: impl Fn(f64) -> f64 + Sync,
) -> (f64, f64) {
    let layout = grid.face_layout(c);
    let (lo, hi) = layout.range[0];
    // The control volume's length along axis a at padded index i, over the core's spacing.
    let relative = |a: usize, i: usize| {
        let axis = &grid.axes[a];
        let length = if a == c { axis.span(i) } else { axis.width(i) };
        length / grid.spacing[a]
    };
    let sums = crate::parallel::map_rows(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        |j, k| {
            let row = field.index(0, j, k);
            let across = relative(1, j) * relative(2, k);
            (lo..=hi).fold((0.0, 0.0), |(sum, volume), i| {
                let v = relative(0, i) * across;
                (sum + f(field.data[row + i]) * v, volume + v)
            })
        },
    );
    sums.into_iter()
        .fold((0.0, 0.0), |(s, v), (a, b)| (s + a, v + b))
}

/// The volume mean of each velocity component over its unknown faces [m/s] (on a periodic
/// axis, the volume average of the fluid, fictitious fluid inside spheres included).
pub fn mean_velocity(grid: &Grid, velocity: &[Field; 3]) -> [f64; 3] {
    std::array::from_fn(|c| {
        let (sum, volume) = weighted_sum_over_faces(grid, c, &velocity[c], |u| u);
        sum / volume
    })
}

/// $\tfrac12 \rho \sum u^2 V_f$ over every component's unknown faces [J].
pub fn kinetic_energy(grid: &Grid, velocity: &[Field; 3], density: f64) -> f64 {
    let sum: f64 = (0..3)
        .map(|c| weighted_sum_over_faces(grid, c, &velocity[c], |u| u * u).0)
        .sum();
    0.5 * density * sum * grid.cell_volume()
}

/// $\max |u_d - V_d|$ over each component's unknowns, relative to the grid's velocity
/// $\mathbf V$ (zero for a grid at rest); NaN if any value is not finite.
pub fn max_speed_per_axis(grid: &Grid, velocity: &[Field; 3]) -> [f64; 3] {
    std::array::from_fn(|c| {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let field = &velocity[c];
        let moving = grid.velocity[c];
        let rows = crate::parallel::map_rows(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = field.index(0, j, k);
                let values = &field.data[row + lo..=row + hi];
                if values.iter().any(|v| !v.is_finite()) {
                    f64::NAN
                } else {
                    values.iter().fold(0.0f64, |m, v| m.max((v - moving).abs()))
                }
            },
        );
        if rows.iter().any(|v| v.is_nan()) {
            f64::NAN
        } else {
            rows.into_iter().fold(0.0, f64::max)
        }
    })
}

/// $\Delta t \sum_d \max|u_d|/\min w_d$ (on a stretched grid, a bound: the fastest flow
/// anywhere over the narrowest cell).
pub fn cfl_number(grid: &Grid, velocity: &[Field; 3], dt: f64) -> f64 {
    let speed = max_speed_per_axis(grid, velocity);
    dt * (0..3)
        .map(|d| speed[d] / grid.axes[d].min_width())
        .sum::<f64>()
}
