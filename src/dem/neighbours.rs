//! Neighbour search: a Verlet list with a skin, built from a cell list.
//!
//! The list holds every pair $i < j$ with $|\mathbf x_i - \mathbf x_j| < r_i + r_j + g_r + s$
//! (nearest periodic image), $g_r$ the reach of the surface forces (the lubrication's cut-off
//! gap, or 0 for contacts alone) and $s$ the skin. It stays valid until some sphere has moved
//! more than $s/2$ since the build (two spheres then close by at most $s$, so every gap below
//! $g_r$ is listed), or the reach changes; then it is rebuilt. The build bins the centres into
//! cells at least $2r_\text{max} + g_r + s$ wide, so every listed pair lies in the same or adjacent cells, whatever
//! the size ratio, and costs $O(N)$ for a bounded number of spheres per cell. The pairs come out
//! sorted by $(i, j)$, independent of the thread count.

use super::packed::Sphere;
use crate::grid::adjacent_cells;
use nalgebra::Vector3;
use rayon::prelude::*;

/// The box the spheres live in: its extent, and which axes wrap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    pub origin: [f64; 3],
    pub length: [f64; 3],
    pub periodic: [bool; 3],
}

impl Domain {
    /// The nearest periodic image of the separation `delta` (one shift by a box length covers
    /// centres inside the box; farther ones are rounded).
    #[inline]
    pub fn minimum_image(&self, mut delta: Vector3<f64>) -> Vector3<f64> {
        for a in 0..3 {
            if self.periodic[a] {
                let (l, half) = (self.length[a], 0.5 * self.length[a]);
                if delta[a] > half {
                    delta[a] -= l;
                } else if delta[a] < -half {
                    delta[a] += l;
                }
                if delta[a].abs() > half {
                    delta[a] -= l * (delta[a] / l).round();
                }
            }
        }
        delta
    }

    /// `position` wrapped into the box along the periodic axes. A sphere within one box length
    /// of it (any sphere after a step) is shifted by one length, which is what `rem_euclid`
    /// gives, without its division.
    #[inline]
    pub fn wrap(&self, mut position: Vector3<f64>) -> Vector3<f64> {
        for a in 0..3 {
            if self.periodic[a] {
                let (origin, length) = (self.origin[a], self.length[a]);
                let offset = position[a] - origin;
                position[a] = if (0.0..length).contains(&offset) {
                    origin + offset
                } else if (-length..0.0).contains(&offset) {
                    origin + (offset + length)
                } else if (length..2.0 * length).contains(&offset) {
                    origin + (offset - length)
                } else {
                    origin + offset.rem_euclid(length)
                };
            }
        }
        position
    }
}

/// A Verlet list of candidate contact pairs.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    /// $s$ [m].
    pub skin: f64,
    /// Candidate pairs, $i < j$, sorted.
    pub pairs: Vec<(u32, u32)>,
    /// The pairs each sphere is in, in the pairs' order: `2k` where it is pair $k$'s $i$,
    /// `2k + 1` where it is its $j$; sphere $s$'s run starts at `first[s]`.
    memberships: Vec<u32>,
    first: Vec<usize>,
    /// Centres at the last build.
    reference: Vec<Vector3<f64>>,
    /// $g_r$ of the last build [m].
    reach: f64,
    /// Builds so far.
    pub builds: u64,
}

impl NeighbourList {
    pub fn new(skin: f64) -> Self {
        NeighbourList {
            skin,
            pairs: Vec::new(),
            memberships: Vec::new(),
            first: Vec::new(),
            reference: Vec::new(),
            reach: 0.0,
            builds: 0,
        }
    }

    /// Rebuilds the list for surface forces of reach `reach` if a sphere moved more than half
    /// the skin since the last build (or the number of spheres or the reach changed); returns
    /// the previous list if it did.
    pub fn update(
        &mut self,
        domain: &Domain,
        spheres: &[Sphere],
        reach: f64,
    ) -> Option<Vec<(u32, u32)>> {
        let limit = (0.5 * self.skin).powi(2);
        let stale = self.reference.len() != spheres.len()
            || self.reach != reach
            || self
                .reference
                .par_iter()
                .zip(spheres)
                .with_min_len(1024)
                .any(|(then, now)| domain.minimum_image(now.centre - then).norm_squared() > limit);
        stale.then(|| {
            let previous = std::mem::take(&mut self.pairs);
            self.build(domain, spheres, reach);
            previous
        })
    }

    /// The pairs sphere `s` is in, in the pairs' order: `2k` where it is pair $k$'s first
    /// sphere, `2k + 1` where it is its second.
    pub fn memberships(&self, s: usize) -> &[u32] {
        &self.memberships[self.first[s]..self.first[s + 1]]
    }

    /// Fills the memberships from the pairs (a counting sort, which keeps the pairs' order).
    fn index_memberships(&mut self, count: usize) {
        self.first.clear();
        self.first.resize(count + 1, 0);
        for &(i, j) in &self.pairs {
            self.first[i as usize + 1] += 1;
            self.first[j as usize + 1] += 1;
        }
        for s in 0..count {
            self.first[s + 1] += self.first[s];
        }
        let mut fill = self.first.clone();
        self.memberships.clear();
        self.memberships.resize(2 * self.pairs.len(), 0);
        for (k, &(i, j)) in self.pairs.iter().enumerate() {
            for (s, side) in [(i, 0), (j, 1)] {
                self.memberships[fill[s as usize]] = 2 * k as u32 + side;
                fill[s as usize] += 1;
            }
        }
    }

    fn build(&mut self, domain: &Domain, spheres: &[Sphere], reach: f64) {
        self.reference.clear();
        self.reference.extend(spheres.iter().map(|s| s.centre));
        self.reach = reach;
        self.builds += 1;
        let r_max = spheres.iter().map(|s| s.radius).fold(0.0, f64::max);
        let margin = reach + self.skin;
        let width = 2.0 * r_max + margin;
        let counts: [usize; 3] =
            std::array::from_fn(|a| ((domain.length[a] / width).floor() as usize).max(1));
        let cell_of = |x: &Vector3<f64>| -> [usize; 3] {
            std::array::from_fn(|a| {
                let unit = (x[a] - domain.origin[a]) / domain.length[a];
                let unit = if domain.periodic[a] {
                    unit.rem_euclid(1.0)
                } else {
                    unit
                };
                ((unit * counts[a] as f64).floor().max(0.0) as usize).min(counts[a] - 1)
            })
        };
        let index = |c: [usize; 3]| c[0] + counts[0] * (c[1] + counts[1] * c[2]);
        // Counting sort of the spheres by cell.
        let total = counts.iter().product::<usize>();
        let cells: Vec<usize> = spheres.iter().map(|s| index(cell_of(&s.centre))).collect();
        let mut start = vec![0usize; total + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut members = vec![0u32; spheres.len()];
        let mut fill = start.clone();
        for (i, &c) in cells.iter().enumerate() {
            members[fill[c]] = i as u32;
            fill[c] += 1;
        }
        let around = |a: usize, c: usize| adjacent_cells(c, counts[a], domain.periodic[a]);
        self.pairs = (0..spheres.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let a = &spheres[i];
                let c = cell_of(&a.centre);
                let mut found: Vec<(u32, u32)> = Vec::new();
                for &cz in &around(2, c[2]) {
                    for &cy in &around(1, c[1]) {
                        for &cx in &around(0, c[0]) {
                            let cell = index([cx, cy, cz]);
                            for &j in &members[start[cell]..start[cell + 1]] {
                                let j_index = j as usize;
                                if j_index <= i {
                                    continue;
                                }
                                let b = &spheres[j_index];
                                let d = domain.minimum_image(a.centre - b.centre);
                                if d.norm() < a.radius + b.radius + margin {
                                    found.push((i as u32, j));
                                }
                            }
                        }
                    }
                }
                found.sort_unstable();
                found
            })
            .collect();
        self.index_memberships(spheres.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute_force(domain: &Domain, x: &[Vector3<f64>], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                if domain.minimum_image(x[i] - x[j]).norm() < r[i] + r[j] + skin {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        pairs
    }

    #[test]
    fn the_cell_list_finds_every_pair_of_a_bidisperse_periodic_cloud_with_size_ratio_4() {
        let domain = Domain {
            origin: [-1.0, 0.0, 0.0],
            length: [10.0, 6.0, 2.5],
            periodic: [true, true, false],
        };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let n = 600;
        // Some centres lie outside the box along the periodic axes, as between wraps.
        let x: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(-1.5 + 11.0 * uniform(), 6.0 * uniform(), 2.5 * uniform()))
            .collect();
        let r: Vec<f64> = (0..n).map(|i| if i % 5 == 0 { 0.4 } else { 0.1 }).collect();
        let spheres = |x: &[Vector3<f64>]| -> Vec<Sphere> {
            x.iter()
                .zip(&r)
                .map(|(&centre, &radius)| Sphere { centre, radius })
                .collect()
        };
        let mut list = NeighbourList::new(0.05);
        assert!(list.update(&domain, &spheres(&x), 0.0).is_some());
        let expected = brute_force(&domain, &x, &r, 0.05);
        assert!(expected.len() > 100);
        assert_eq!(list.pairs, expected);
        for s in [0, 5, 17] {
            let listed: Vec<u32> = (0..expected.len() as u32)
                .flat_map(|k| {
                    let (i, j) = expected[k as usize];
                    [(i, 2 * k), (j, 2 * k + 1)]
                })
                .filter(|&(sphere, _)| sphere == s as u32)
                .map(|(_, m)| m)
                .collect();
            assert_eq!(list.memberships(s), listed.as_slice(), "sphere {s}");
        }
        // A small move keeps the list; a move past half the skin rebuilds it.
        let mut moved = x.clone();
        moved[3].x += 0.02;
        assert!(list.update(&domain, &spheres(&moved), 0.0).is_none());
        moved[3].x += 0.01;
        assert_eq!(list.update(&domain, &spheres(&moved), 0.0), Some(expected));
        // A reach widens the list by itself.
        assert!(list.update(&domain, &spheres(&moved), 0.03).is_some());
        assert_eq!(list.pairs, brute_force(&domain, &moved, &r, 0.08));
    }

    #[test]
    fn two_cells_along_a_periodic_axis_list_each_pair_once() {
        let domain = Domain {
            origin: [0.0; 3],
            length: [1.0, 1.0, 1.0],
            periodic: [true; 3],
        };
        let sphere = |x: f64| Sphere {
            centre: Vector3::new(x, 0.5, 0.5),
            radius: 0.2,
        };
        let mut list = NeighbourList::new(0.01);
        list.update(&domain, &[sphere(0.05), sphere(0.95)], 0.0);
        assert_eq!(list.pairs, vec![(0, 1)]);
    }
}
