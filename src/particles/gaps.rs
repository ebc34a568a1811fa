//! Surface-to-surface gaps: between spheres $i, j$, $g_{ij} = |\mathbf X_i - \mathbf X_j| - R_i - R_j$
//! with the separation taken as the nearest periodic image; between a sphere and the plane
//! boundary at $x_a = L$, $g = |X_a - L| - R$ (walls and free-slip planes alike).

use super::Particle;
use crate::grid::{Grid, AXIS_NAMES};
use nalgebra::Vector3;

/// The nearest periodic image of the separation `delta` [m].
pub fn minimum_image(grid: &Grid, mut delta: Vector3<f64>) -> Vector3<f64> {
    for a in 0..3 {
        if grid.is_periodic(a) {
            let length = grid.length(a);
            delta[a] -= length * (delta[a] / length).round();
        }
    }
    delta
}

/// The closest pair of surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Surface-to-surface distance [m] (negative for an overlap).
    pub gap: f64,
    pub between: Between,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Between {
    /// Particles `i < j`.
    Pair(usize, usize),
    /// Particle `i` and the boundary of `axis` on `side` (0 = min, 1 = max).
    Boundary {
        particle: usize,
        axis: usize,
        side: usize,
    },
}

impl std::fmt::Display for Approach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.between {
            Between::Pair(i, j) => write!(f, "particles {i} and {j} are {:.3e} m apart", self.gap),
            Between::Boundary {
                particle,
                axis,
                side,
            } => write!(
                f,
                "particle {particle} is {:.3e} m from the {}_{} boundary",
                self.gap,
                AXIS_NAMES[axis],
                ["min", "max"][side]
            ),
        }
    }
}

/// The smallest gap of any sphere to another or to a non-periodic boundary, `None` when there
/// is nothing to approach. Pairs are checked all against all (O(N²)).
pub fn closest_approach(grid: &Grid, particles: &[Particle]) -> Option<Approach> {
    let mut closest: Option<Approach> = None;
    let mut consider = |gap: f64, between: Between| {
        if closest.map_or(true, |c| gap < c.gap) {
            closest = Some(Approach { gap, between });
        }
    };
    for (i, p) in particles.iter().enumerate() {
        for a in (0..3).filter(|&a| !grid.is_periodic(a)) {
            let lo = grid.lower(a);
            let hi = lo + grid.length(a);
            for (side, gap) in [p.position[a] - lo, hi - p.position[a]]
                .into_iter()
                .enumerate()
                .filter(|&(side, _)| grid.boundaries[a][side].is_solid())
            {
                let between = Between::Boundary {
                    particle: i,
                    axis: a,
                    side,
                };
                consider(gap - p.radius(), between);
            }
        }
        for (j, q) in particles.iter().enumerate().skip(i + 1) {
            let distance = minimum_image(grid, q.position - p.position).norm();
            consider(distance - p.radius() - q.radius(), Between::Pair(i, j));
        }
    }
    closest
}
