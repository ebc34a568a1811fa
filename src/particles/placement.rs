//! Random non-overlapping placement (random sequential addition) of a mono- or polydisperse
//! population at a target solid volume fraction $\phi = \sum_i N_i V_{p,i} / V$.
//!
//! Species $s$ with volume share $w_s$ ($\sum w_s = 1$) gets $N_s = \mathrm{round}(w_s \phi V /
//! V_{p,s})$ spheres. The largest are placed first; each centre is drawn uniformly (ChaCha8,
//! seeded, so a seed gives the same packing on every machine) in the region that keeps a gap of
//! at least `min_gap` to every non-periodic boundary, and is kept if it keeps that gap to every
//! sphere placed before it (nearest periodic image).

use super::{minimum_image, Motion, Particle};
use crate::grid::Grid;
use nalgebra::Vector3;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One population of spheres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Species {
    /// [m].
    pub diameter: f64,
    /// [kg/m³].
    pub density: f64,
    /// Share of the solid volume, in (0, 1].
    pub share: f64,
    /// Contact material index.
    pub material: usize,
}

/// Attempts per sphere before the placement gives up.
const ATTEMPTS_PER_SPHERE: usize = 20_000;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("placed {placed} of {wanted} spheres (species {species}) before {ATTEMPTS_PER_SPHERE} random attempts failed for one; lower the volume fraction or the gap")]
pub struct PlacementError {
    pub placed: usize,
    pub wanted: usize,
    pub species: usize,
}

/// Places the population of `species` in `grid`'s domain at `volume_fraction`.
pub fn place_random(
    grid: &Grid,
    species: &[Species],
    volume_fraction: f64,
    min_gap: f64,
    seed: u64,
) -> Result<Vec<Particle>, PlacementError> {
    let domain: f64 = (0..3)
        .map(|a| grid.cells[a] as f64 * grid.spacing[a])
        .product();
    let counts: Vec<usize> = species
        .iter()
        .map(|s| {
            let volume = std::f64::consts::PI * s.diameter.powi(3) / 6.0;
            (s.share * volume_fraction * domain / volume).round() as usize
        })
        .collect();
    let wanted = counts.iter().sum();
    let mut order: Vec<usize> = (0..species.len()).collect();
    order.sort_by(|&a, &b| species[b].diameter.total_cmp(&species[a].diameter));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut placed: Vec<Particle> = Vec::with_capacity(wanted);
    for s in order {
        let Species {
            diameter,
            density,
            material,
            ..
        } = species[s];
        let radius = 0.5 * diameter;
        for _ in 0..counts[s] {
            let mut attempt = 0;
            let position = loop {
                if attempt == ATTEMPTS_PER_SPHERE {
                    return Err(PlacementError {
                        placed: placed.len(),
                        wanted,
                        species: s,
                    });
                }
                attempt += 1;
                let candidate = Vector3::from_fn(|a, _| {
                    let length = grid.cells[a] as f64 * grid.spacing[a];
                    let margin = if grid.is_periodic(a) {
                        0.0
                    } else {
                        radius + min_gap
                    };
                    grid.origin[a] + margin + (length - 2.0 * margin) * uniform()
                });
                let free = placed.iter().all(|q| {
                    minimum_image(grid, candidate - q.position).norm() - radius - q.radius()
                        >= min_gap
                });
                if free {
                    break candidate;
                }
            };
            let mut sphere = Particle::new(diameter, density, position, Motion::Free);
            sphere.material = material;
            placed.push(sphere);
        }
    }
    Ok(placed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Boundary;
    use crate::particles::closest_approach;

    fn box_grid(periodic: bool) -> Grid {
        let b = if periodic {
            Boundary::Periodic
        } else {
            Boundary::Wall { velocity: [0.0; 3] }
        };
        Grid {
            cells: [32; 3],
            spacing: [1e-4; 3],
            origin: [0.0; 3],
            boundaries: [[b; 2]; 3],
        }
    }

    #[test]
    fn a_bidisperse_packing_hits_its_fraction_and_keeps_its_gaps() {
        let species = [
            Species {
                diameter: 8e-4,
                density: 2500.0,
                share: 0.5,
                material: 0,
            },
            Species {
                diameter: 4e-4,
                density: 2500.0,
                share: 0.5,
                material: 0,
            },
        ];
        for periodic in [true, false] {
            let grid = box_grid(periodic);
            let particles = place_random(&grid, &species, 0.15, 1e-4, 7).unwrap();
            let solid: f64 = particles.iter().map(Particle::volume).sum();
            let phi = solid / (3.2e-3f64).powi(3);
            // Rounding the counts moves φ by at most half a sphere of each species.
            assert!((phi - 0.15).abs() < 0.01, "φ = {phi}");
            let closest = closest_approach(&grid, &particles).unwrap();
            assert!(closest.gap >= 1e-4 * (1.0 - 1e-12), "{closest}");
            assert_eq!(
                particles,
                place_random(&grid, &species, 0.15, 1e-4, 7).unwrap()
            );
        }
    }

    #[test]
    fn an_impossible_fraction_is_reported_not_looped_on() {
        let species = [Species {
            diameter: 8e-4,
            density: 2500.0,
            share: 1.0,
            material: 0,
        }];
        let err = place_random(&box_grid(true), &species, 0.6, 1e-4, 1).unwrap_err();
        assert!(err.placed < err.wanted);
    }
}
