//! The multigrid hierarchy: which cells are merged on the way to each coarser level.
//!
//! Coarse cells are pairs of fine cells merged along an axis, and the coarsening keeps them
//! near-cubic, which point Gauss–Seidel needs. On a uniform axis every cell is paired (the axis
//! is halved) when its cell count is even, its spacing is within 1.5× of the level's finest
//! spacing $h_\text{min}$ (over all axes with more than one cell), and it keeps enough cells (a
//! periodic axis may go down to 1 cell; an axis between walls keeps at least 2). On a stretched
//! axis the rule is applied cell by cell: neighbours are paired, from the lower end, when the
//! pair is at most $1.5 \cdot 2H_\ell$ wide, with $H_\ell = 2^\ell h_\text{min}$ the core's width
//! on level $\ell$ (of the finest level's $h_\text{min}$), so the core coarsens first and the
//! stretched cells wait until the core has grown to their width: semi-coarsening that follows
//! the stretching, which keeps point smoothing effective where the cells are long and thin. A periodic stretched axis
//! keeps an even count (red-black colouring across the seam), undoing its last pair if needed.
//! Coarsening stops at 8 cells or when nothing can be merged. A uniform cell count
//! $m \cdot 2^k$ with odd $m \le 7$ therefore reaches a coarsest level of at most $7^3$ cells.

use crate::grid::AxisCoordinates;

/// The coarsest level has at most this many cells, unless nothing can be merged.
pub const COARSEST_CELLS: usize = 8;

/// How the cells of one axis are grouped into the next coarser level's: coarse padded cell
/// `c` (1..=n_c) covers the `count[c]` fine cells from padded `first[c]` (one or two).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisMerge {
    pub first: Vec<usize>,
    pub count: Vec<usize>,
}

impl AxisMerge {
    /// Every cell on its own.
    fn identity(cells: usize) -> Self {
        AxisMerge {
            first: (0..cells + 2).collect(),
            count: vec![1; cells + 2],
        }
    }

    /// Whether any pair is merged.
    pub fn merges(&self) -> bool {
        self.count.iter().any(|&c| c > 1)
    }

    /// The coarse cells' widths from the fine axis (interior only).
    fn widths(&self, fine: &AxisCoordinates) -> Vec<f64> {
        let n = self.first.len() - 2;
        (1..=n)
            .map(|c| {
                let f = self.first[c];
                (f..f + self.count[c]).map(|i| fine.width(i)).sum()
            })
            .collect()
    }
}

/// One level of the hierarchy: its axes, and how they were merged from the level above
/// (identity on the finest).
#[derive(Debug, Clone, PartialEq)]
pub struct LevelGeometry {
    pub axes: [AxisCoordinates; 3],
    pub merged_from_above: [AxisMerge; 3],
}

impl LevelGeometry {
    pub fn cells(&self) -> [usize; 3] {
        std::array::from_fn(|a| self.axes[a].cells())
    }
}

/// The levels from the finest (`axes`) down, by the rule of the module doc.
pub fn coarsening_sequence(axes: &[AxisCoordinates; 3], periodic: [bool; 3]) -> Vec<LevelGeometry> {
    let mut levels = vec![LevelGeometry {
        axes: axes.clone(),
        merged_from_above: std::array::from_fn(|a| AxisMerge::identity(axes[a].cells())),
    }];
    let finest_of = |level: &LevelGeometry| {
        let n = level.cells();
        (0..3)
            .filter(|&a| n[a] > 1)
            .map(|a| level.axes[a].min_width())
            .fold(f64::INFINITY, f64::min)
    };
    let mut core_width = finest_of(&levels[0]);
    loop {
        let current = &levels[levels.len() - 1];
        let n = current.cells();
        if n.iter().product::<usize>() <= COARSEST_CELLS {
            break;
        }
        let finest = finest_of(current);
        let merges: [AxisMerge; 3] =
            std::array::from_fn(|a| axis_merge(&current.axes[a], periodic[a], finest, core_width));
        core_width *= 2.0;
        if !merges.iter().any(AxisMerge::merges) {
            break;
        }
        let coarse_axes = std::array::from_fn(|a| {
            let fine = &current.axes[a];
            if !merges[a].merges() {
                return fine.clone();
            }
            let widths = merges[a].widths(fine);
            let (core_first, core_last) = fine.core;
            let inside = |c: usize| {
                let f = merges[a].first[c];
                f >= core_first && f + merges[a].count[c] - 1 <= core_last
            };
            let nc = widths.len();
            let first = (1..=nc).find(|&c| inside(c)).unwrap_or(1);
            let last = (1..=nc).rev().find(|&c| inside(c)).unwrap_or(nc);
            AxisCoordinates::from_widths(&widths, fine.face(0), periodic[a], (first, last))
        });
        levels.push(LevelGeometry {
            axes: coarse_axes,
            merged_from_above: merges,
        });
    }
    levels
}

/// The grouping of one axis's cells for the next level, with `finest` the level's narrowest cell
/// and `core_width` the core's width $H_\ell$ on this level.
fn axis_merge(axis: &AxisCoordinates, periodic: bool, finest: f64, core_width: f64) -> AxisMerge {
    let n = axis.cells();
    if n <= 1 {
        return AxisMerge::identity(n);
    }
    if axis.uniform {
        let keeps_enough = if periodic { n >= 2 } else { n >= 4 };
        if !(n % 2 == 0 && keeps_enough && axis.width(1) <= 1.5 * finest) {
            return AxisMerge::identity(n);
        }
    }
    let pairs = |i: usize| axis.uniform || axis.width(i) + axis.width(i + 1) <= 3.0 * core_width;
    let (mut first, mut count) = (vec![0], vec![1]);
    let mut i = 1;
    while i <= n {
        let pair = i < n && pairs(i);
        first.push(i);
        count.push(if pair { 2 } else { 1 });
        i += if pair { 2 } else { 1 };
    }
    let mut coarse = first.len() - 1;
    let minimum = if periodic { 1 } else { 2 };
    let needs_even = periodic && !axis.uniform;
    if needs_even && coarse % 2 == 1 && coarse > 1 {
        // Undo the last pair: one more coarse cell makes the count even.
        if let Some(c) = (1..=coarse).rev().find(|&c| count[c] == 2) {
            count[c] = 1;
            first.insert(c + 1, first[c] + 1);
            count.insert(c + 1, 1);
            coarse += 1;
        }
    }
    if coarse < minimum || (needs_even && coarse % 2 == 1 && coarse > 1) {
        return AxisMerge::identity(n);
    }
    first.push(n + 1);
    count.push(1);
    AxisMerge { first, count }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::geometric_widths;

    fn uniform(n: [usize; 3]) -> [AxisCoordinates; 3] {
        std::array::from_fn(|a| AxisCoordinates::uniform(n[a], 1.0, 0.0))
    }

    fn counts(levels: &[LevelGeometry]) -> Vec<[usize; 3]> {
        levels.iter().map(LevelGeometry::cells).collect()
    }

    #[test]
    fn cube_halves_every_axis_down_to_two_cells_per_side() {
        let levels = coarsening_sequence(&uniform([64; 3]), [false; 3]);
        assert_eq!(counts(&levels).last(), Some(&[2, 2, 2]));
        assert_eq!(levels.len(), 6);
    }

    #[test]
    fn thin_periodic_axis_goes_to_one_cell() {
        let levels = coarsening_sequence(&uniform([128, 128, 4]), [false, false, true]);
        assert_eq!(counts(&levels)[2], [32, 32, 1]);
        assert_eq!(counts(&levels).last(), Some(&[2, 2, 1]));
    }

    #[test]
    fn odd_factor_stops_its_axis_and_keeps_cells_near_cubic() {
        let levels = coarsening_sequence(&uniform([96, 64, 64]), [false; 3]);
        for level in &levels {
            let n = level.cells();
            let active: Vec<f64> = (0..3)
                .filter(|&a| n[a] > 1)
                .map(|a| level.axes[a].width(1))
                .collect();
            let ratio = active.iter().cloned().fold(0.0, f64::max)
                / active.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(ratio <= 2.0, "{n:?}");
        }
        assert_eq!(counts(&levels).last(), Some(&[3, 2, 2]));
    }

    #[test]
    fn stretched_cells_wait_for_the_core_and_the_coarse_axes_cover_the_domain() {
        let mut widths = geometric_widths(1.0, 1.1, 20);
        widths.reverse();
        widths.extend([1.0; 24]);
        widths.extend(geometric_widths(1.0, 1.1, 20));
        let stretched = AxisCoordinates::from_widths(&widths, 0.0, false, (21, 44));
        let axes = [stretched.clone(), stretched.clone(), stretched];
        let levels = coarsening_sequence(&axes, [false; 3]);
        let length = axes[0].face(64);
        for level in &levels[1..] {
            let axis = &level.axes[0];
            assert!((axis.face(axis.cells()) - length).abs() < 1e-9 * length);
            // A merged pair is at most 1.5 times the level's core width.
            let core = axis.width(axis.core.0);
            for (c, &count) in level.merged_from_above[0].count.iter().enumerate() {
                if count == 2 && (1..=axis.cells()).contains(&c) {
                    assert!(axis.width(c) <= 1.5 * core * (1.0 + 1e-12), "{c}");
                }
            }
        }
        // The far cells (width ≈ 6.7) are not merged on the first level.
        let first = &levels[1].merged_from_above[0];
        assert_eq!(first.count[1], 1);
        assert_eq!(first.count[first.count.len() - 2], 1);
        let last = levels.last().unwrap().cells();
        assert!(
            last.iter().product::<usize>() <= 64,
            "{:?}",
            counts(&levels)
        );
    }
}
