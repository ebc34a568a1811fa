//! The fluid momentum and angular momentum inside a sphere,
//!
//! $$\mathbf I = \int_{V_p}\mathbf u\,dV \approx \sum_c\sum_{\mathbf x_c}\alpha(\mathbf x_c)\,u_c\,h^3
//!   \,\mathbf e_c, \qquad
//!   \mathbf L = \int_{V_p}\mathbf r\times\mathbf u\,dV \approx \sum_c\sum_{\mathbf x_c}
//!   \alpha(\mathbf x_c)\,u_c\,h^3\,(\mathbf r\times\mathbf e_c),$$
//!
//! over the faces $\mathbf x_c$ of each component, $\mathbf r = \mathbf x_c - \mathbf X$ (nearest
//! periodic image), with $\alpha$ the solid fraction of the face's control volume (a cube of side
//! $h$) from the signed distance $\varphi = |\mathbf r| - R$ at its eight corners (Kempe &
//! Fröhlich 2012, eq. 32):
//!
//! $$\alpha = \frac{\sum_m -\varphi_m\,H(-\varphi_m)}{\sum_m |\varphi_m|}.$$

use crate::grid::{Field, Grid};
use nalgebra::Vector3;

/// $\alpha$ of the cube of side `h` centred `r` from the centre of a sphere of `radius`.
pub fn solid_fraction(r: &Vector3<f64>, radius: f64, h: f64) -> f64 {
    let d = r.norm();
    let half_diagonal = 0.5 * 3f64.sqrt() * h;
    if d >= radius + half_diagonal {
        return 0.0;
    }
    if d <= radius - half_diagonal {
        return 1.0;
    }
    let (mut inside, mut total) = (0.0, 0.0);
    for corner in 0..8 {
        let offset = Vector3::from_fn(|a, _| if corner >> a & 1 == 1 { 0.5 } else { -0.5 }) * h;
        let phi = (r + offset).norm() - radius;
        if phi < 0.0 {
            inside -= phi;
        }
        total += phi.abs();
    }
    if total > 0.0 {
        inside / total
    } else {
        0.5
    }
}

/// $(\mathbf I, \mathbf L)$ of the sphere at `centre` of `radius` in `velocity`.
pub fn inner_momentum(
    grid: &Grid,
    velocity: &[Field; 3],
    centre: &Vector3<f64>,
    radius: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = grid.spacing[0];
    let cell = grid.cell_volume();
    let mut momentum = Vector3::zeros();
    let mut angular = Vector3::zeros();
    for (c, field) in velocity.iter().enumerate() {
        let layout = grid.face_layout(c);
        let mut range = [(0i64, 0i64); 3];
        for (a, r) in range.iter_mut().enumerate() {
            let stagger = if a == c { 0.0 } else { 0.5 };
            let s = |x: f64| (x - grid.origin[a]) / grid.spacing[a] + stagger;
            *r = (
                s(centre[a] - radius).floor() as i64 - 1,
                s(centre[a] + radius).ceil() as i64 + 1,
            );
        }
        let e = Vector3::from_fn(|a, _| if a == c { 1.0 } else { 0.0 });
        for rk in range[2].0..=range[2].1 {
            for rj in range[1].0..=range[1].1 {
                for ri in range[0].0..=range[0].1 {
                    let raw = [ri, rj, rk];
                    let mut padded = [0usize; 3];
                    let mut valid = true;
                    let mut r = Vector3::zeros();
                    for a in 0..3 {
                        let stagger = if a == c { 0.0 } else { 0.5 };
                        r[a] = grid.origin[a] + (raw[a] as f64 - stagger) * grid.spacing[a]
                            - centre[a];
                        let n = grid.cells[a] as i64;
                        let p = if layout.periodic[a] {
                            (raw[a] - 1).rem_euclid(n) + 1
                        } else {
                            raw[a]
                        };
                        let (lo, hi) = layout.range[a];
                        valid &= (lo as i64..=hi as i64).contains(&p);
                        padded[a] = p.max(0) as usize;
                    }
                    if !valid {
                        continue;
                    }
                    let alpha = solid_fraction(&r, radius, h);
                    if alpha == 0.0 {
                        continue;
                    }
                    let u = alpha * cell * field.at(padded[0], padded[1], padded[2]);
                    momentum[c] += u;
                    angular += u * r.cross(&e);
                }
            }
        }
    }
    (momentum, angular)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;

    #[test]
    fn a_rigid_motion_gives_the_sphere_volume_times_its_velocity_and_spin() {
        let grid = Grid::uniform([32; 3], [1.0; 3], [0.0; 3], [[Boundary::Periodic; 2]; 3]);
        let (radius, centre) = (6.0, Vector3::new(1.3, 16.2, 30.9));
        let (u0, omega) = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(0.0, 0.0, 0.7));
        let mut velocity: [Field; 3] = std::array::from_fn(|_| Field::zeros(grid.cells));
        for (c, field) in velocity.iter_mut().enumerate() {
            for k in 1..=32 {
                for j in 1..=32 {
                    for i in 1..=32 {
                        let x = Vector3::from_fn(|a, _| {
                            let idx = [i, j, k][a] as f64;
                            if a == c {
                                idx
                            } else {
                                idx - 0.5
                            }
                        });
                        let r = crate::particles::minimum_image(&grid, x - centre);
                        field.set(i, j, k, (u0 + omega.cross(&r))[c]);
                    }
                }
            }
        }
        let (momentum, angular) = inner_momentum(&grid, &velocity, &centre, radius);
        let volume = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        // ∫ r × (Ω × r) dV = J Ω / ρ = (2/5) R² V Ω for a sphere.
        let expected_angular = 0.4 * radius * radius * volume * omega;
        // The corner-distance fraction is biased by the curvature: measured 1.0 % low at
        // R = 6h (the bias falls as h/R).
        assert!(
            (momentum - volume * u0).norm() < 2e-2 * volume * u0.norm(),
            "{momentum}"
        );
        assert!(
            (angular - expected_angular).norm() < 1e-2 * expected_angular.norm(),
            "{angular} vs {expected_angular}"
        );
    }
}
