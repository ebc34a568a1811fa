//! Random non-overlapping placement (random sequential addition) of a mono- or polydisperse
//! population at a target solid volume fraction $\phi = \sum_i N_i V_{p,i} / V$.
//!
//! Species $s$ with volume share $w_s$ ($\sum w_s = 1$) gets $N_s = \mathrm{round}(w_s \phi V /
//! V_{p,s})$ spheres. The largest are placed first; each centre is drawn uniformly (ChaCha8,
//! seeded, so a seed gives the same packing on every machine) in the region that keeps a gap of
//! at least `min_gap` to every non-periodic boundary, and is kept if it keeps that gap to every
//! sphere placed before it (nearest periodic image). The placed spheres are binned, so an
//! attempt checks only those in the neighbouring bins: the cost grows with the number of
//! attempts, not with attempts times spheres (10 000 spheres at φ = 0.3 in 0.2 s). The spheres
//! come out in bin order, neighbours close in memory (a packed bed of 10 000 spheres steps 12 %
//! faster on one thread and 24 % on two than in placement order, `settle bench dem`).

use super::{minimum_image, Motion, Particle};
use crate::grid::{adjacent_cells, Grid};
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

/// $N_s = \mathrm{round}(w_s \phi V / V_{p,s})$: the spheres of each of `species` at
/// `volume_fraction` in a domain of `volume` [m³].
pub fn species_counts(species: &[Species], volume_fraction: f64, volume: f64) -> Vec<usize> {
    species
        .iter()
        .map(|s| {
            let sphere = std::f64::consts::PI * s.diameter.powi(3) / 6.0;
            (s.share * volume_fraction * volume / sphere).round() as usize
        })
        .collect()
}

/// Places the population of `species` in `grid`'s domain at `volume_fraction`.
pub fn place_random(
    grid: &Grid,
    species: &[Species],
    volume_fraction: f64,
    min_gap: f64,
    seed: u64,
) -> Result<Vec<Particle>, PlacementError> {
    let domain: f64 = (0..3).map(|a| grid.length(a)).product();
    let counts = species_counts(species, volume_fraction, domain);
    let wanted = counts.iter().sum();
    let mut order: Vec<usize> = (0..species.len()).collect();
    order.sort_by(|&a, &b| species[b].diameter.total_cmp(&species[a].diameter));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut placed: Vec<Particle> = Vec::with_capacity(wanted);
    let largest = species.iter().map(|s| s.diameter).fold(0.0, f64::max);
    let mut bins = Bins::new(grid, largest + min_gap);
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
                    let length = grid.length(a);
                    let margin = if grid.is_periodic(a) {
                        0.0
                    } else {
                        radius + min_gap
                    };
                    grid.lower(a) + margin + (length - 2.0 * margin) * uniform()
                });
                let free = bins.near(&candidate).all(|k| {
                    let q = &placed[k];
                    minimum_image(grid, candidate - q.position).norm() - radius - q.radius()
                        >= min_gap
                });
                if free {
                    break candidate;
                }
            };
            let mut sphere = Particle::new(diameter, density, position, Motion::Free);
            sphere.material = material;
            bins.insert(placed.len(), &position);
            placed.push(sphere);
        }
    }
    Ok(bins.in_order(&placed))
}

/// The placed spheres binned by centre in cells at least `reach` wide, so that every sphere
/// that can come within the gap of a candidate sits in the candidate's cell or a neighbour
/// (periodic axes wrap): each attempt checks a few spheres, not all of them.
struct Bins {
    counts: [usize; 3],
    origin: [f64; 3],
    width: [f64; 3],
    periodic: [bool; 3],
    members: Vec<Vec<usize>>,
}

impl Bins {
    fn new(grid: &Grid, reach: f64) -> Self {
        let length: [f64; 3] = std::array::from_fn(|a| grid.length(a));
        let counts: [usize; 3] =
            std::array::from_fn(|a| ((length[a] / reach).floor() as usize).max(1));
        Bins {
            counts,
            origin: std::array::from_fn(|a| grid.lower(a)),
            width: std::array::from_fn(|a| length[a] / counts[a] as f64),
            periodic: std::array::from_fn(|a| grid.is_periodic(a)),
            members: vec![Vec::new(); counts.iter().product()],
        }
    }

    fn cell(&self, x: &Vector3<f64>) -> [usize; 3] {
        std::array::from_fn(|a| {
            let k = ((x[a] - self.origin[a]) / self.width[a]).floor() as i64;
            k.clamp(0, self.counts[a] as i64 - 1) as usize
        })
    }

    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.counts[0] * (c[1] + self.counts[1] * c[2])
    }

    fn insert(&mut self, sphere: usize, x: &Vector3<f64>) {
        let k = self.index(self.cell(x));
        self.members[k].push(sphere);
    }

    /// `placed` in bin order (x fastest, z slowest; placement order within a bin), so that
    /// spheres near each other in space are near each other in memory.
    fn in_order(&self, placed: &[Particle]) -> Vec<Particle> {
        self.members
            .iter()
            .flatten()
            .map(|&k| placed[k].clone())
            .collect()
    }

    /// The spheres in the cells around `x`, each once.
    fn near(&self, x: &Vector3<f64>) -> impl Iterator<Item = usize> + '_ {
        let c = self.cell(x);
        let around = |a: usize| adjacent_cells(c[a], self.counts[a], self.periodic[a]);
        let (xs, ys, zs) = (around(0), around(1), around(2));
        let mut cells = Vec::with_capacity(27);
        for &k in &zs {
            for &j in &ys {
                for &i in &xs {
                    cells.push(self.index([i, j, k]));
                }
            }
        }
        cells
            .into_iter()
            .flat_map(move |cell| self.members[cell].iter().copied())
    }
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
        Grid::uniform([32; 3], [1e-4; 3], [0.0; 3], [[b; 2]; 3])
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
