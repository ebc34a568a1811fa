//! Markers in a film: a marker $\mathbf X_l$ cannot be forced where it is while
//!
//! $$s_l = \min\big(\min_{\text{walls}} \operatorname{dist}(\mathbf X_l, \text{wall}),\;
//!   \min_{b} |\mathbf X_l - \mathbf X_b| - R_b\big) < \tfrac32 h,$$
//!
//! the distance to the nearest wall (any non-periodic face of the domain) or to the surface of
//! another sphere $b$ below the half-width of the delta kernel: the marker's kernel then reaches
//! the other surface, and the grid does not resolve the film between them. Forced, such a
//! marker would ask the few fluid nodes between it and a surface that holds the fluid at rest
//! to move rigidly with the sphere, while its neighbours hold the fluid that should leave or
//! fill the gap sideways. That constraint cannot be met, and the forcing, which
//! carries each marker's force from step to step, builds the force up step after step: the
//! squeeze force grows as $1/\Delta t$. Measured on the Gondret St = 100 approach (d/h = 8):
//! without the rule, the hydrodynamic force at a gap of 0.02 d doubled when Δt was halved
//! (0.028 → 0.056 N) while it did not change at gaps above 0.1 d, and e_wet fell with Δt
//! (0.730, 0.667 at 25, 12.5 µs); with a film of one cell the force still doubled at 0.04 d;
//! with $\tfrac32 h$ it agrees within 10 % at every gap (0.0076 / 0.0078 N at 0.04 d) and e_wet
//! is 0.779 / 0.787. The squeeze force of the unresolved film comes from the lubrication
//! correction (`dem::lubrication`), whose cut-off $2h$ lies beyond the film.
//!
//! Such a marker is therefore lifted out of the film, along its normal (the wall's, or the
//! line from the other sphere's centre), onto its edge $\tfrac32 h$ off the other surface
//! ([`FilmRule::lift`]), where it is forced as any other: the lifted markers of a sphere near
//! a wall form a flat lid inside it, and the fluid between the lid and the wall is free. Left
//! unforced where they were, they would open a hole in the shell about $0.65d$ across at
//! contact at $d/h = 8$, through which the fluid inside the sphere is drawn into the refilling
//! gap as the sphere leaves a wall: measured on the Gondret St = 50 rebound, its momentum fell to
//! 0.72 of the rigid body's ($0.47$ against $0.65\,V U_\text{in}$), and the load of that
//! through-flow pushed the sphere off the wall with up to 14 times its buoyant weight for a
//! dozen steps; with the lid the fluid inside follows the sphere (docs/VALIDATION.md). A
//! marker that the lift would leave in another film, or outside its own sphere, stays where
//! it is, unforced, with its carried force dropped.
//!
//! Distances to other spheres are taken to their nearest periodic image; a sphere's own images
//! are not looked at (they come within the film only in a box less than $d + 3h$ across).

use crate::grid::Grid;
use crate::particles::minimum_image;
use nalgebra::Vector3;

/// The film's thickness in grid spacings: the half-width of the delta kernel.
pub const FILM_CELLS: f64 = 1.5;

/// How far beyond the film's edge a lifted marker is put, relative to the film's thickness, so
/// that rounding does not leave it inside.
const LIFT_MARGIN: f64 = 1e-9;

/// Where the film of each wall and sphere begins.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmRule {
    /// $\tfrac32 h$ [m].
    pub thickness: f64,
    /// The grid: its walls, and its periodic images.
    grid: Grid,
}

/// A sphere another one's markers may come near.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    pub centre: Vector3<f64>,
    pub radius: f64,
}

impl FilmRule {
    pub fn new(grid: &Grid) -> Self {
        FilmRule {
            thickness: FILM_CELLS * grid.spacing[0],
            grid: grid.clone(),
        }
    }

    /// Whether `x` lies closer than `reach` to a wall (a solid face: far-field faces hold no
    /// films).
    fn at_wall(&self, x: &Vector3<f64>, reach: f64) -> bool {
        let g = &self.grid;
        (0..3).any(|a| {
            let [low, high] = g.boundaries[a].map(|b| b.is_solid());
            let lo = g.lower(a);
            let hi = lo + g.length(a);
            (low && x[a] - lo < reach) || (high && hi - x[a] < reach)
        })
    }

    /// $|\mathbf a - \mathbf b|$ to the nearest periodic image.
    fn distance(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        minimum_image(&self.grid, a - b).norm()
    }

    /// Whether a sphere of `radius` at `centre` reaches within the film thickness of a wall
    /// or of a `neighbour` (a cheap test before the markers').
    pub fn near(&self, centre: &Vector3<f64>, radius: f64, neighbour: Option<&Neighbour>) -> bool {
        let reach = radius + self.thickness;
        match neighbour {
            Some(b) => self.distance(centre, &b.centre) < reach + b.radius,
            None => self.at_wall(centre, reach),
        }
    }

    /// The shift that lifts `point` out of the films of the walls and of `neighbours` onto
    /// their edge, along each film's normal (zero where it lies in none); `None` where lifting
    /// it out of one film leaves it in another.
    pub fn lift(&self, point: &Vector3<f64>, neighbours: &[Neighbour]) -> Option<Vector3<f64>> {
        let edge = self.thickness * (1.0 + LIFT_MARGIN);
        let g = &self.grid;
        let mut x = *point;
        for a in 0..3 {
            let [low, high] = g.boundaries[a].map(|b| b.is_solid());
            let lo = g.lower(a);
            let hi = lo + g.length(a);
            if low && x[a] - lo < self.thickness {
                x[a] = lo + edge;
            } else if high && hi - x[a] < self.thickness {
                x[a] = hi - edge;
            }
        }
        for b in neighbours {
            let r = minimum_image(g, x - b.centre);
            let gap = r.norm() - b.radius;
            if gap < self.thickness {
                x += r * ((b.radius + edge) / r.norm() - 1.0);
            }
        }
        let shift = x - point;
        (shift == Vector3::zeros() || !self.contains(&x, neighbours)).then_some(shift)
    }

    /// Whether the marker at `point` lies in the film of a wall or of one of `neighbours`.
    pub fn contains(&self, point: &Vector3<f64>, neighbours: &[Neighbour]) -> bool {
        let h = self.thickness;
        self.at_wall(point, h)
            || neighbours
                .iter()
                .any(|b| self.distance(point, &b.centre) - b.radius < h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;

    #[test]
    fn the_film_reaches_the_kernel_half_width_off_a_wall_or_another_sphere() {
        let grid = Grid::uniform(
            [8, 8, 8],
            [0.5; 3],
            [0.0; 3],
            [
                [Boundary::Periodic; 2],
                [Boundary::Periodic; 2],
                [Boundary::Wall { velocity: [0.0; 3] }; 2],
            ],
        );
        let rule = FilmRule::new(&grid);
        let other = Neighbour {
            centre: Vector3::new(2.0, 2.0, 2.0),
            radius: 1.0,
        };
        // The film is 0.75 thick: 0.7 above the floor or below the lid is in it, 0.8 is not.
        assert!(rule.contains(&Vector3::new(1.0, 1.0, 0.7), &[]));
        assert!(rule.contains(&Vector3::new(1.0, 1.0, 3.3), &[]));
        assert!(!rule.contains(&Vector3::new(1.0, 1.0, 0.8), &[]));
        // The periodic faces are no walls, and a sphere's film reaches across them.
        assert!(!rule.contains(&Vector3::new(0.01, 3.99, 2.0), &[]));
        let across = Neighbour {
            centre: Vector3::new(3.5, 2.0, 2.0),
            radius: 1.0,
        };
        assert!(rule.contains(&Vector3::new(0.2, 2.0, 2.0), &[across]));
        // 0.7 off the other sphere's surface: in its film.
        assert!(rule.contains(&Vector3::new(3.7, 2.0, 2.0), &[other]));
        assert!(!rule.contains(&Vector3::new(3.8, 2.0, 2.0), &[other]));
        // Lifted onto the film's edge along its normal: up from the floor, away from the
        // other sphere's centre; out of no film, not moved.
        let up = rule.lift(&Vector3::new(1.0, 1.0, 0.3), &[]).unwrap();
        assert!((up - Vector3::new(0.0, 0.0, 0.45)).norm() < 1e-8, "{up}");
        let away = rule.lift(&Vector3::new(3.5, 2.0, 2.0), &[other]).unwrap();
        assert!(
            (away - Vector3::new(0.25, 0.0, 0.0)).norm() < 1e-8,
            "{away}"
        );
        let free = Vector3::new(0.5, 3.5, 2.0);
        assert_eq!(rule.lift(&free, &[other]), Some(Vector3::zeros()));
        // Lifted off the floor into the film of a sphere resting just above: not liftable.
        let low = Neighbour {
            centre: Vector3::new(1.0, 1.0, 2.0),
            radius: 1.0,
        };
        assert_eq!(rule.lift(&Vector3::new(1.0, 1.0, 0.3), &[low]), None);
        assert!(rule.near(&Vector3::new(2.0, 2.0, 1.7), 1.0, None));
        assert!(!rule.near(&Vector3::new(2.0, 2.0, 1.8), 1.0, None));
        // A sphere of radius 0.25 reaches the other's film within 2.0 of its centre.
        assert!(rule.near(&Vector3::new(3.3, 3.3, 2.0), 0.25, Some(&other)));
        assert!(!rule.near(&Vector3::new(3.5, 3.5, 2.0), 0.25, Some(&other)));
    }
}
