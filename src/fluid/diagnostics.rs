//! Diagnostics of the velocity field: the discrete divergence
//! $(\nabla\cdot u)_{c} = \sum_d (u_d|_{c+} - u_d|_{c-})/h_d$ (the one the projection zeroes),
//! the kinetic energy $\tfrac12 \rho \sum_\text{faces} u^2 \Delta V$, and the CFL number
//! $\Delta t \sum_d \max|u_d| / h_d$.

use crate::grid::{Field, Grid};
use crate::parallel::{for_each_row, max_rows, sum_rows, SharedMut};

/// Writes the divergence at every cell centre into `out`.
pub fn divergence_field(grid: &Grid, velocity: &[Field; 3], out: &mut Field) {
    let layout = grid.cell_layout();
    let (lo, hi) = layout.range[0];
    let inv_h = grid.spacing.map(|h| 1.0 / h);
    let strides = [out.stride(0), out.stride(1), out.stride(2)];
    let os = SharedMut::new(&mut out.data);
    for_each_row(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        |j, k| {
            let row = velocity[0].index(0, j, k);
            for i in lo..=hi {
                let n = row + i;
                let div: f64 = (0..3)
                    .map(|d| (velocity[d].data[n] - velocity[d].data[n - strides[d]]) * inv_h[d])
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
    let inv_h = grid.spacing.map(|h| 1.0 / h);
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
            (lo..=hi)
                .map(|i| {
                    let n = row + i;
                    (0..3)
                        .map(|d| {
                            (velocity[d].data[n] - velocity[d].data[n - strides[d]]) * inv_h[d]
                        })
                        .sum::<f64>()
                        .abs()
                })
                .fold(0.0, f64::max)
        },
    )
}

/// $\sum f(u)$ over the unknown faces of `field`, velocity component `c`.
fn sum_over_faces(grid: &Grid, c: usize, field: &Field, f: impl Fn(f64) -> f64 + Sync) -> f64 {
    let layout = grid.face_layout(c);
    let (lo, hi) = layout.range[0];
    sum_rows(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        |j, k| {
            let row = field.index(0, j, k);
            field.data[row + lo..=row + hi].iter().map(|&u| f(u)).sum()
        },
    )
}

/// The mean of each velocity component over its unknown faces [m/s] (on a periodic axis,
/// the volume average of the fluid, fictitious fluid inside spheres included).
pub fn mean_velocity(grid: &Grid, velocity: &[Field; 3]) -> [f64; 3] {
    std::array::from_fn(|c| {
        let faces = grid.face_layout(c).unknowns() as f64;
        sum_over_faces(grid, c, &velocity[c], |u| u) / faces
    })
}

/// $\tfrac12 \rho \sum u^2 \Delta V$ over every component's unknown faces [J].
pub fn kinetic_energy(grid: &Grid, velocity: &[Field; 3], density: f64) -> f64 {
    let sum: f64 = (0..3)
        .map(|c| sum_over_faces(grid, c, &velocity[c], |u| u * u))
        .sum();
    0.5 * density * sum * grid.cell_volume()
}

/// $\max |u_d|$ over each component's unknowns; NaN if any value is not finite.
pub fn max_speed_per_axis(grid: &Grid, velocity: &[Field; 3]) -> [f64; 3] {
    std::array::from_fn(|c| {
        let layout = grid.face_layout(c);
        let (lo, hi) = layout.range[0];
        let field = &velocity[c];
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
                    values.iter().fold(0.0f64, |m, v| m.max(v.abs()))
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

/// $\Delta t \sum_d \max|u_d|/h_d$.
pub fn cfl_number(grid: &Grid, velocity: &[Field; 3], dt: f64) -> f64 {
    let speed = max_speed_per_axis(grid, velocity);
    dt * (0..3).map(|d| speed[d] / grid.spacing[d]).sum::<f64>()
}
