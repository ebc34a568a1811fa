//! A uniform stream through a periodic box, kept by a fringe region (Nordström, Nordin &
//! Henningson 1999, SIAM J. Sci. Comput. 20, 1365):
//!
//! $$\mathbf f = \lambda(x)\,(\mathbf U_\infty - \mathbf u), \qquad
//!   \lambda(x) = \lambda_\max\Big[S\Big(\frac{x - x_a}{\delta}\Big)
//!   - S\Big(\frac{x - x_b}{\delta} + 1\Big)\Big], \qquad \delta = \tfrac14 (x_b - x_a),$$
//!
//! with $x$ the coordinate along the stream, $[x_a, x_b]$ the fringe and $S$ the smooth step
//! $S(t) = 1/(1 + e^{1/(t-1) + 1/t})$ on $0 < t < 1$ ($0$ below, $1$ above). The wake that leaves
//! the box through its downstream end is damped in the fringe and re-enters upstream as the
//! uniform stream $\mathbf U_\infty$ (all three components relax, so cross-flow dies out too).
//! In a periodic box the mean velocity is $\mathbf U_\infty$; the force integrates the fringe
//! implicitly over the predictor, $u^{**} = (u^* + \tau\lambda U_\infty)/(1 + \tau\lambda)$
//! with $\tau = \Delta t/\alpha_0$, so any $\lambda_\max$ is stable. A body upstream of the fringe
//! then sees a free stream whose confinement is set by the box's cross-section alone.

use super::{ImmersedForcing, ViscousResponse};
use crate::grid::{fill_velocity_ghosts, Field, Grid, Layout};

/// The free stream and its fringe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformStream {
    /// $\mathbf U_\infty$ [m/s], along one periodic axis.
    pub velocity: [f64; 3],
    /// The axis of the stream.
    pub axis: usize,
    /// $[x_a, x_b]$ along `axis` [m].
    pub fringe: [f64; 2],
    /// $\lambda_\max$ [1/s].
    pub rate: f64,
}

impl UniformStream {
    /// The default rate $\lambda_\max = 10\,|U_\infty| / (x_b - x_a)$: $\int\lambda\,dx =
    /// \tfrac34\lambda_\max (x_b - x_a)$, so a velocity defect carried across the fringe is
    /// damped by $e^{-7.5}$.
    pub fn default_rate(speed: f64, fringe: [f64; 2]) -> f64 {
        10.0 * speed / (fringe[1] - fringe[0])
    }

    /// $\lambda(x)$ [1/s].
    pub fn rate_at(&self, x: f64) -> f64 {
        let [a, b] = self.fringe;
        let rise = 0.25 * (b - a);
        self.rate * (smooth_step((x - a) / rise) - smooth_step((x - b) / rise + 1.0))
    }

    /// Sets `velocity` to the uniform stream everywhere (an impulsive start).
    pub fn fill(&self, velocity: &mut [Field; 3]) {
        for (field, &value) in velocity.iter_mut().zip(&self.velocity) {
            field.fill(value);
        }
    }
}

/// $S(t)$: 0 for $t \le 0$, 1 for $t \ge 1$, infinitely smooth in between.
fn smooth_step(t: f64) -> f64 {
    if t <= 0.0 {
        0.0
    } else if t >= 1.0 {
        1.0
    } else {
        1.0 / (1.0 + (1.0 / (t - 1.0) + 1.0 / t).exp())
    }
}

impl ImmersedForcing for UniformStream {
    fn predict(&mut self, _: &Grid, _: &mut [Field; 3]) {}

    /// Relaxes the predictor in the fringe, then refills the ghosts.
    fn correct(
        &mut self,
        grid: &Grid,
        velocity: &mut [Field; 3],
        _dt: f64,
        tau: f64,
        _: &mut dyn ViscousResponse,
    ) {
        let a = self.axis;
        for (component, field) in velocity.iter_mut().enumerate() {
            let layout = Layout::face_centred(grid, component);
            let target = self.velocity[component];
            let (lo, hi) = layout.range[a];
            for along in lo..=hi {
                let x = if component == a {
                    grid.face(a, along)
                } else {
                    grid.centre(a, along)
                };
                let damping = tau * self.rate_at(x);
                if damping == 0.0 {
                    continue;
                }
                relax_plane(field, &layout, a, along, target, damping);
            }
        }
        fill_velocity_ghosts(grid, velocity);
    }
}

/// $u \leftarrow (u + d\,U)/(1 + d)$ on the unknowns of the plane `along` normal to `axis`.
fn relax_plane(field: &mut Field, layout: &Layout, axis: usize, along: usize, target: f64, d: f64) {
    let mut range = layout.range;
    range[axis] = (along, along);
    for k in range[2].0..=range[2].1 {
        for j in range[1].0..=range[1].1 {
            for i in range[0].0..=range[0].1 {
                let u = field.at(i, j, k);
                field.set(i, j, k, (u + d * target) / (1.0 + d));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fringe_rate_rises_to_its_plateau_and_falls_back_to_zero() {
        let stream = UniformStream {
            velocity: [1.0, 0.0, 0.0],
            axis: 0,
            fringe: [6.0, 8.0],
            rate: 5.0,
        };
        assert_eq!(stream.rate_at(5.9), 0.0);
        assert_eq!(stream.rate_at(7.0), 5.0);
        assert_eq!(stream.rate_at(8.1), 0.0);
        assert!((stream.rate_at(6.25) - 2.5).abs() < 1e-12, "S(1/2) = 1/2");
        let rising: Vec<f64> = (0..=10)
            .map(|q| stream.rate_at(6.0 + 0.05 * q as f64))
            .collect();
        assert!(rising.windows(2).all(|w| w[1] >= w[0]));
    }
}
