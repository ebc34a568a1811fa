//! The yielded envelope of a sphere: the yielded cells ($|\tau| > \tau_y$, from the stress)
//! connected through cell faces to the sphere's surface, and its extent from the centre
//! $\mathbf X$,
//!
//! $$E_\parallel = \max |\mathbf r\cdot\hat{\mathbf e}|, \qquad
//!   E_\perp = \max |\mathbf r - (\mathbf r\cdot\hat{\mathbf e})\,\hat{\mathbf e}|,
//!   \qquad \mathbf r = \mathbf x - \mathbf X,$$
//!
//! along the direction $\hat{\mathbf e}$ of gravity (of the sphere's velocity without gravity,
//! of $x$ without either). The search starts from the yielded cells whose centres lie within
//! $1.5h$ outside the surface, walks face neighbours (across periodic boundaries) that are
//! yielded and outside the sphere, and costs time in proportion to the envelope's size.

use crate::grid::{Field, Grid};
use crate::particles::{minimum_image, Particle};
use nalgebra::Vector3;

/// $(E_\parallel, E_\perp)$ [m], or `None` when no yielded cell touches the sphere.
pub fn yielded_envelope(
    grid: &Grid,
    yielded: &Field,
    particle: &Particle,
    gravity: Vector3<f64>,
) -> Option<(f64, f64)> {
    let direction = [gravity, particle.velocity, Vector3::x()]
        .into_iter()
        .find(|v| v.norm() > 0.0)?
        .normalize();
    let h = grid.spacing[0];
    let radius = particle.radius();
    let offset = |i: usize, j: usize, k: usize| {
        let x = Vector3::new(grid.centre(0, i), grid.centre(1, j), grid.centre(2, k));
        minimum_image(grid, x - particle.position)
    };
    let mut visited = vec![false; yielded.data.len()];
    let mut stack: Vec<[usize; 3]> = Vec::new();
    // Seeds: yielded cells in the shell R < |r| ≤ R + 1.5 h.
    let reach = radius + 1.5 * h;
    let wrap = |a: usize, i: i64| -> Option<usize> {
        let n = grid.cells[a] as i64;
        if grid.is_periodic(a) {
            Some(((i - 1).rem_euclid(n) + 1) as usize)
        } else {
            (1..=n).contains(&i).then_some(i as usize)
        }
    };
    let seed_range = |a: usize| {
        let s = |x: f64| ((x - grid.origin[a]) / grid.spacing[a] + 0.5).floor() as i64;
        (s(particle.position[a] - reach) - 1)..=(s(particle.position[a] + reach) + 1)
    };
    for rk in seed_range(2) {
        for rj in seed_range(1) {
            for ri in seed_range(0) {
                let (Some(i), Some(j), Some(k)) = (wrap(0, ri), wrap(1, rj), wrap(2, rk)) else {
                    continue;
                };
                let n = yielded.index(i, j, k);
                let d = offset(i, j, k).norm();
                if !visited[n] && yielded.data[n] > 0.5 && d > radius && d <= reach {
                    visited[n] = true;
                    stack.push([i, j, k]);
                }
            }
        }
    }
    if stack.is_empty() {
        return None;
    }
    let (mut along, mut across) = (0.0f64, 0.0f64);
    while let Some([i, j, k]) = stack.pop() {
        let r = offset(i, j, k);
        let parallel = r.dot(&direction);
        along = along.max(parallel.abs());
        across = across.max((r - parallel * direction).norm());
        for a in 0..3 {
            for step in [-1i64, 1] {
                let mut next = [i as i64, j as i64, k as i64];
                next[a] += step;
                let Some(m) = wrap(a, next[a]) else { continue };
                let mut cell = [i, j, k];
                cell[a] = m;
                let n = yielded.index(cell[0], cell[1], cell[2]);
                if !visited[n]
                    && yielded.data[n] > 0.5
                    && offset(cell[0], cell[1], cell[2]).norm() > radius
                {
                    visited[n] = true;
                    stack.push(cell);
                }
            }
        }
    }
    Some((along, across))
}
