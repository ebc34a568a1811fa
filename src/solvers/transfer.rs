//! Inter-grid transfers, built per axis and applied as tensor products.
//!
//! A coarse cell covers one or two fine cells (`hierarchy::AxisMerge`); positions and widths are
//! those of each level's `AxisCoordinates`. On a uniform axis the weights below are the familiar
//! constants, bit for bit.
//!
//! Cell-centred axis: restriction is the volume average over the coarse cell,
//! $r_C = \sum_{i \in C} w_i r_i / W_C$ ($\tfrac12, \tfrac12$ on a uniform axis); prolongation
//! interpolates linearly between the two coarse centres around the fine centre
//! ($\tfrac34, \tfrac14$): the weight of the neighbour on the fine centre's side is its distance
//! from the coarse centre over the coarse span (a cell left alone keeps its centre only where
//! its neighbours are as well). A missing neighbour is the periodic image, $e_C$ itself (Neumann) or $-e_C$ (Dirichlet: the
//! correction vanishes on the wall).
//!
//! Node-centred axis (the coarse nodes are the fine nodes that bound coarse cells): prolongation
//! injects at the coarse nodes and interpolates linearly at the node inside a merged pair
//! (weight $w_2/(w_1 + w_2)$ on the lower coarse node); restriction is its adjoint in the inner
//! product weighted by the control volumes (the spans), $R = V_c^{-1} P^{\mathsf T} V_f$, each row
//! scaled to sum to one (the spans of centres off their cells' midpoints do not add up exactly),
//! which is full weighting $\tfrac14, \tfrac12, \tfrac14$ on a uniform axis. Boundary nodes (walls) are
//! zero.
//!
//! Both restrictions have weights summing to one, so re-discretised coarse operators are
//! consistent with them.

use super::hierarchy::AxisMerge;
use super::multigrid::Window;
use super::stencil::AxisBc;
use crate::grid::{AxisCoordinates, Centring};

/// Up to three (index, weight) pairs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Taps {
    pub index: [usize; 3],
    pub weight: [f64; 3],
    pub len: usize,
}

impl Taps {
    fn push(&mut self, index: usize, weight: f64) {
        if let Some(existing) = self.index[..self.len].iter().position(|&i| i == index) {
            self.weight[existing] += weight;
        } else {
            self.index[self.len] = index;
            self.weight[self.len] = weight;
            self.len += 1;
        }
    }

    fn single(index: usize) -> Self {
        let mut taps = Taps::default();
        taps.push(index, 1.0);
        taps
    }
}

/// The transfers along one axis between a fine level and the next coarser one.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisTransfer {
    /// Fine-level taps of each coarse padded index.
    pub restrict: Vec<Taps>,
    /// Coarse-level taps of each fine padded index.
    pub prolong: Vec<Taps>,
}

impl AxisTransfer {
    /// Transfers along an axis from the `fine` coordinates to the `coarse` ones, merged by
    /// `merge`.
    pub fn new(
        fine: &AxisCoordinates,
        coarse: &AxisCoordinates,
        merge: &AxisMerge,
        centring: Centring,
        bc: [AxisBc; 2],
    ) -> Self {
        let nf = fine.cells();
        if !merge.merges() {
            let identity: Vec<Taps> = (0..nf + 2).map(Taps::single).collect();
            return AxisTransfer {
                restrict: identity.clone(),
                prolong: identity,
            };
        }
        let nc = coarse.cells();
        let periodic = bc[0] == AxisBc::Periodic;
        let mut restrict = vec![Taps::default(); nc + 2];
        let mut prolong = vec![Taps::default(); nf + 2];
        match centring {
            Centring::Cell => {
                for (c, restricted) in restrict.iter_mut().enumerate().take(nc + 1).skip(1) {
                    let first = merge.first[c];
                    let children = prolong.iter_mut().enumerate().skip(first);
                    for (i, taps) in children.take(merge.count[c]) {
                        restricted.push(i, fine.width(i) / coarse.width(c));
                        // How far the fine centre lies below the coarse centre (negative:
                        // above), measured from the nearer end of the coarse cell.
                        let below = if i == first {
                            coarse.fraction(c) * coarse.width(c) - fine.fraction(i) * fine.width(i)
                        } else {
                            (1.0 - fine.fraction(i)) * fine.width(i)
                                - (1.0 - coarse.fraction(c)) * coarse.width(c)
                        };
                        if below == 0.0 {
                            taps.push(c, 1.0);
                            continue;
                        }
                        let side = if below > 0.0 { 0 } else { 1 };
                        let neighbour = if side == 0 { c - 1 } else { c + 1 };
                        let face = if side == 0 { c - 1 } else { c };
                        let far = below.abs() / coarse.span(face);
                        taps.push(c, 1.0 - far);
                        if (1..=nc).contains(&neighbour) {
                            taps.push(neighbour, far);
                        } else {
                            match bc[side] {
                                AxisBc::Periodic => taps.push(if side == 0 { nc } else { 1 }, far),
                                AxisBc::Neumann => taps.push(c, far),
                                AxisBc::Dirichlet => taps.push(c, -far),
                            }
                        }
                    }
                }
            }
            Centring::Node => {
                // Coarse node c is the fine node above the last fine cell of coarse cell c.
                let node_of = |c: usize| -> usize {
                    if c == 0 {
                        0
                    } else {
                        merge.first[c] + merge.count[c] - 1
                    }
                };
                // Fine node to its unknown index (periodic image), or None for a wall node.
                let unknown_fine = |i: usize| -> Option<usize> {
                    if periodic {
                        Some(if i == 0 { nf } else { i })
                    } else if i == 0 || i >= nf {
                        None
                    } else {
                        Some(i)
                    }
                };
                let unknown_coarse = |c: usize| -> Option<usize> {
                    if periodic {
                        Some(if c == 0 {
                            nc
                        } else if c == nc + 1 {
                            1
                        } else {
                            c
                        })
                    } else if c == 0 || c >= nc {
                        None
                    } else {
                        Some(c)
                    }
                };
                // Prolongation: coarse node c's own fine node, and the node inside each pair.
                for c in 1..=nc {
                    let top = node_of(c);
                    if let Some(i) = unknown_fine(top) {
                        if let Some(cc) = unknown_coarse(c) {
                            prolong[i].push(cc, 1.0);
                        }
                    }
                    if merge.count[c] == 2 {
                        let inside = top - 1;
                        let (lower, upper) = (fine.width(inside), fine.width(top));
                        let lower_weight = upper / (lower + upper);
                        if let Some(i) = unknown_fine(inside) {
                            for (node, weight) in [(c - 1, lower_weight), (c, 1.0 - lower_weight)] {
                                if let Some(cc) = unknown_coarse(node) {
                                    prolong[i].push(cc, weight);
                                }
                            }
                        }
                    }
                }
                // Restriction: R = V_c⁻¹ Pᵀ V_f, with V the spans.
                let last_fine = if periodic { nf } else { nf - 1 };
                for (i, taps) in prolong.iter().enumerate().take(last_fine + 1).skip(1) {
                    for t in 0..taps.len {
                        let (cc, weight) = (taps.index[t], taps.weight[t]);
                        restrict[cc].push(i, weight * fine.span(i) / coarse.span(cc));
                    }
                }
                // Off the cells' midpoints the spans do not add up exactly: scale each row to
                // sum to one (a no-op on a uniform axis).
                for taps in restrict.iter_mut().filter(|t| t.len > 0) {
                    let sum: f64 = taps.weight[..taps.len].iter().sum();
                    taps.weight[..taps.len].iter_mut().for_each(|w| *w /= sum);
                }
            }
        }
        AxisTransfer { restrict, prolong }
    }
}

/// The coarse unknowns within `coarse` whose restriction taps read `fine_window` (per axis, the
/// first and last such index; the whole range where none does).
pub fn reached_by(transfer: &[AxisTransfer; 3], coarse: &Window, fine_window: &Window) -> Window {
    std::array::from_fn(|a| {
        let (lo, hi) = fine_window[a];
        let reads = |c: &usize| {
            let taps = &transfer[a].restrict[*c];
            taps.index[..taps.len].iter().any(|i| (lo..=hi).contains(i))
        };
        let (first, last) = coarse[a];
        match ((first..=last).find(reads), (first..=last).rev().find(reads)) {
            (Some(start), Some(end)) => (start, end),
            _ => (first, last),
        }
    })
}

/// The coarse unknowns within `coarse` that the prolongation taps of `fine_window` read (per
/// axis, the first and last; the whole range where none does).
pub fn prolonged_from(
    transfer: &[AxisTransfer; 3],
    coarse: &Window,
    fine_window: &Window,
) -> Window {
    std::array::from_fn(|a| {
        let (lo, hi) = fine_window[a];
        let read = transfer[a].prolong[lo..=hi]
            .iter()
            .flat_map(|taps| taps.index[..taps.len].iter().copied());
        span_within(read, coarse[a])
    })
}

/// The first and last of `indices` that lie within `range`, or all of `range` if none does.
pub fn span_within(indices: impl Iterator<Item = usize>, range: (usize, usize)) -> (usize, usize) {
    let (first, last) = range;
    indices
        .filter(|c| (first..=last).contains(c))
        .fold(None, |span: Option<(usize, usize)>, c| {
            Some(span.map_or((c, c), |(l, h)| (l.min(c), h.max(c))))
        })
        .unwrap_or(range)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(taps: &Taps, values: &[f64]) -> f64 {
        (0..taps.len)
            .map(|t| taps.weight[t] * values[taps.index[t]])
            .sum()
    }

    fn uniform_pair(fine: usize) -> (AxisCoordinates, AxisCoordinates, AxisMerge) {
        let axes = [
            AxisCoordinates::uniform(fine, 1.0, 0.0),
            AxisCoordinates::uniform(2, 1.0, 0.0),
            AxisCoordinates::uniform(1, 1.0, 0.0),
        ];
        let levels = crate::solvers::hierarchy::coarsening_sequence(&axes, [false; 3]);
        let l = &levels[1];
        (
            axes[0].clone(),
            l.axes[0].clone(),
            l.merged_from_above[0].clone(),
        )
    }

    #[test]
    fn cell_prolongation_is_exact_for_linear_functions_in_the_interior() {
        let (fine, coarse, merge) = uniform_pair(8);
        let t = AxisTransfer::new(&fine, &coarse, &merge, Centring::Cell, [AxisBc::Neumann; 2]);
        let values: Vec<f64> = (0..6).map(|c| coarse.centre(c)).collect();
        for i in 2..=7 {
            assert!((apply(&t.prolong[i], &values) - fine.centre(i)).abs() < 1e-14);
        }
        assert_eq!(t.prolong[3].weight[..2], [0.75, 0.25]);
    }

    #[test]
    fn restriction_weights_sum_to_one() {
        let (fine, coarse, merge) = uniform_pair(8);
        for centring in [Centring::Cell, Centring::Node] {
            for bc in [AxisBc::Periodic, AxisBc::Dirichlet] {
                let t = AxisTransfer::new(&fine, &coarse, &merge, centring, [bc; 2]);
                for taps in t.restrict.iter().filter(|t| t.len > 0) {
                    let sum: f64 = taps.weight[..taps.len].iter().sum();
                    assert!((sum - 1.0).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn stretched_transfers_reproduce_linear_functions_and_restrict_with_unit_weights() {
        let mut widths = crate::grid::geometric_widths(1.0, 1.1, 8);
        widths.reverse();
        widths.extend([1.0; 8]);
        widths.extend(crate::grid::geometric_widths(1.0, 1.1, 8));
        let fine = AxisCoordinates::from_widths(&widths, 0.0, false, (9, 16));
        let one = AxisCoordinates::uniform(1, 1.0, 0.0);
        let axes = [fine.clone(), one.clone(), one];
        let levels = crate::solvers::hierarchy::coarsening_sequence(&axes, [false; 3]);
        for pair in levels.windows(2) {
            let (f, c, m) = (
                &pair[0].axes[0],
                &pair[1].axes[0],
                &pair[1].merged_from_above[0],
            );
            let cells = AxisTransfer::new(f, c, m, Centring::Cell, [AxisBc::Neumann; 2]);
            let centres: Vec<f64> = (0..c.cells() + 2).map(|i| c.centre(i)).collect();
            for i in 2..f.cells() {
                assert!((apply(&cells.prolong[i], &centres) - f.centre(i)).abs() < 1e-12);
            }
            let nodes = AxisTransfer::new(f, c, m, Centring::Node, [AxisBc::Dirichlet; 2]);
            let faces: Vec<f64> = (0..c.cells() + 2).map(|i| c.face(i)).collect();
            for i in 2..f.cells() - 1 {
                assert!((apply(&nodes.prolong[i], &faces) - f.face(i)).abs() < 1e-12);
            }
            for t in [&cells, &nodes] {
                for taps in t.restrict.iter().filter(|t| t.len > 0) {
                    let sum: f64 = taps.weight[..taps.len].iter().sum();
                    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
                }
            }
        }
    }
}
