//! The pressure a moving sphere carries with it into the next step's predictor:
//!
//! $$p^\sharp(\mathbf x) = p^n(\mathbf x) + w\big(|\mathbf x - \mathbf X|\big)\,
//!   \big[p^n(\mathbf x - \Delta\mathbf X) - p^n(\mathbf x)\big], \qquad
//!   w(r) = \min\Big(1, \max\Big(0, \frac{R + 4h - r}{2h}\Big)\Big),$$
//!
//! with $\Delta\mathbf X$ the displacement of the sphere's markers over the step,
//! $\mathbf X$ their new centre, and $p^n(\mathbf x - \Delta\mathbf X)$ tricubic in the cell
//! centres. The pressure of a diffuse immersed boundary jumps across its markers, where it
//! balances their forces; those forces move with the sphere (`forcing`), and so must the jump.
//! Left where it was, the incremental projection has to move it: its increment is then
//! $\phi \approx -\Delta\mathbf X\cdot\nabla p$ across the jump, and the velocity it takes away,
//! $\Delta t\,\nabla\phi/(\alpha_0\rho)$, is a slip at the markers that grows with the step
//! (2.3 % of U on average at half a cell per step, a 5 % drag deficit that grows with Δt;
//! docs/VALIDATION.md). Carried along, $\phi$ is left with the pressure's change in the frame
//! of the sphere. Within $R + 2h$ the whole pattern moves; the blend to $R + 4h$ keeps $p^\sharp$
//! continuous where the pressure is smooth.

use crate::grid::{Field, Grid};
use nalgebra::Vector3;

/// Moves `pressure` $p^n$ into `moved` around the sphere at `centre` of `radius` whose markers
/// moved by `displacement` [m] (see the module doc); `moved` is $p^n$ elsewhere.
pub fn carry_pressure(
    grid: &Grid,
    pressure: &Field,
    moved: &mut Field,
    centre: &Vector3<f64>,
    radius: f64,
    displacement: &Vector3<f64>,
) {
    if *displacement == Vector3::zeros() {
        return;
    }
    let h = grid.spacing[0];
    let (inner, outer) = (radius + 2.0 * h, radius + 4.0 * h);
    let mut range = [(0i64, 0i64); 3];
    for (a, r) in range.iter_mut().enumerate() {
        // Padded index of a cell centre: origin + (i − ½) h.
        let s = |x: f64| (x - grid.origin[a]) / grid.spacing[a] + 0.5;
        *r = (
            s(centre[a] - outer).floor() as i64,
            s(centre[a] + outer).ceil() as i64,
        );
    }
    for rk in range[2].0..=range[2].1 {
        for rj in range[1].0..=range[1].1 {
            for ri in range[0].0..=range[0].1 {
                let raw = [ri, rj, rk];
                let Some(cell) = cell_index(grid, raw) else {
                    continue;
                };
                let x = Vector3::from_fn(|a, _| {
                    grid.origin[a] + (raw[a] as f64 - 0.5) * grid.spacing[a]
                });
                let weight = ((outer - (x - centre).norm()) / (outer - inner)).clamp(0.0, 1.0);
                if weight == 0.0 {
                    continue;
                }
                let here = pressure.at(cell[0], cell[1], cell[2]);
                let there = tricubic(grid, pressure, &(x - displacement));
                moved.set(cell[0], cell[1], cell[2], here + weight * (there - here));
            }
        }
    }
}

/// The padded index of the cell at unwrapped padded index `raw`: wrapped along periodic axes,
/// `None` outside the domain along bounded ones.
fn cell_index(grid: &Grid, raw: [i64; 3]) -> Option<[usize; 3]> {
    let mut cell = [0usize; 3];
    for a in 0..3 {
        let n = grid.cells[a] as i64;
        let i = if grid.is_periodic(a) {
            (raw[a] - 1).rem_euclid(n) + 1
        } else if (1..=n).contains(&raw[a]) {
            raw[a]
        } else {
            return None;
        };
        cell[a] = i as usize;
    }
    Some(cell)
}

/// `field` (cell-centred) at `point`, tricubic (Catmull–Rom) between the cell centres: exact
/// for a quadratic, an error of $O(h^3)$ where trilinear interpolation's is $O(h^2)$. That
/// matters at the jump, which spans the kernel's three cells: at a third of a cell per step,
/// trilinear interpolation of it left a mean slip of 0.22 % of U at the markers after the
/// projection (docs/VALIDATION.md). Indices are clamped to the outermost centres along bounded
/// axes.
fn tricubic(grid: &Grid, field: &Field, point: &Vector3<f64>) -> f64 {
    let mut index = [[0usize; 4]; 3];
    let mut weight = [[0.0; 4]; 3];
    for a in 0..3 {
        let n = grid.cells[a] as i64;
        let mut s = (point[a] - grid.origin[a]) / grid.spacing[a] + 0.5;
        if !grid.is_periodic(a) {
            s = s.clamp(1.0, n as f64);
        }
        let low = s.floor() as i64;
        for (q, i) in (low - 1..=low + 2).enumerate() {
            let i = if grid.is_periodic(a) {
                (i - 1).rem_euclid(n) + 1
            } else {
                i.clamp(1, n)
            };
            index[a][q] = i as usize;
        }
        weight[a] = catmull_rom(s - low as f64);
    }
    let mut sum = 0.0;
    for (k, wk) in index[2].iter().zip(weight[2]) {
        for (j, wj) in index[1].iter().zip(weight[1]) {
            for (i, wi) in index[0].iter().zip(weight[0]) {
                sum += wi * wj * wk * field.at(*i, *j, *k);
            }
        }
    }
    sum
}

/// The Catmull–Rom weights of the four centres around a point a fraction `t` past the second.
fn catmull_rom(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t + 2.0 * t2 - t3),
        0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
        0.5 * (t + 4.0 * t2 - 3.0 * t3),
        0.5 * (t3 - t2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;

    #[test]
    fn a_linear_pressure_moves_by_the_displacement_within_the_sphere_and_not_beyond() {
        let grid = Grid::uniform(
            [16, 16, 16],
            [1.0; 3],
            [0.0; 3],
            [
                [Boundary::Periodic; 2],
                [Boundary::Periodic; 2],
                [Boundary::Wall { velocity: [0.0; 3] }; 2],
            ],
        );
        let mut p = Field::zeros(grid.cells);
        for k in 0..18 {
            for j in 0..18 {
                for i in 0..18 {
                    p.set(i, j, k, 2.0 * grid.centre(2, k));
                }
            }
        }
        let mut moved = p.clone();
        let centre = Vector3::new(8.0, 8.0, 8.0);
        let shift = Vector3::new(0.0, 0.0, 0.3);
        carry_pressure(&grid, &p, &mut moved, &centre, 3.0, &shift);
        // Within R + 2h the pattern moved up by 0.3: p(z − 0.3) = p − 0.6.
        assert!((moved.at(9, 9, 9) - (p.at(9, 9, 9) - 0.6)).abs() < 1e-12);
        // Beyond R + 4h it is untouched.
        assert_eq!(moved.at(1, 9, 9), p.at(1, 9, 9));
    }

    #[test]
    fn a_quadratic_pressure_moves_exactly_inside_the_sphere() {
        let grid = Grid::uniform(
            [16, 16, 16],
            [0.5; 3],
            [0.0; 3],
            [[Boundary::Periodic; 2]; 3],
        );
        let centre = Vector3::new(4.0, 4.0, 4.0);
        let quadratic = |x: &Vector3<f64>| (x - centre).norm_squared() + 0.7 * x.x * x.z;
        let mut p = Field::zeros(grid.cells);
        for k in 1..=16 {
            for j in 1..=16 {
                for i in 1..=16 {
                    let x = Vector3::new(grid.centre(0, i), grid.centre(1, j), grid.centre(2, k));
                    p.set(i, j, k, quadratic(&x));
                }
            }
        }
        let mut moved = p.clone();
        let shift = Vector3::new(0.13, -0.21, 0.37);
        carry_pressure(&grid, &p, &mut moved, &centre, 1.0, &shift);
        // A cell centre within R + 2h of the centre now holds p(x − ΔX).
        let x = Vector3::new(grid.centre(0, 9), grid.centre(1, 8), grid.centre(2, 9));
        assert!((x - centre).norm() < 2.0);
        let expected = quadratic(&(x - shift));
        assert!((moved.at(9, 8, 9) - expected).abs() < 1e-12 * expected.abs().max(1.0));
    }
}
