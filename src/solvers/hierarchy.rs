//! The multigrid hierarchy: which axes are halved on the way to each coarser level.
//!
//! Semi-coarsening keeps the coarse cells near-cubic, which point Gauss–Seidel needs: an axis
//! is halved when its cell count is even, its spacing is within 1.5× of the finest active
//! spacing, and it keeps enough cells (a periodic axis may go down to 1 cell; an axis between
//! walls keeps at least 2). Coarsening stops at 8 cells or when no axis can be halved. A
//! cell count $m \cdot 2^k$ with odd $m \le 7$ therefore reaches a coarsest level of at most
//! $7^3$ cells, where Gauss–Seidel sweeps solve cheaply.

/// The coarsest level has at most this many cells, unless no axis can be halved.
pub const COARSEST_CELLS: usize = 8;

/// Returns, for each level below the finest, the cell counts and which axes were halved to get
/// there from the level above; `result[0]` is the finest level (nothing halved).
pub fn coarsening_sequence(
    cells: [usize; 3],
    spacing: [f64; 3],
    periodic: [bool; 3],
) -> Vec<([usize; 3], [f64; 3], [bool; 3])> {
    let mut levels = vec![(cells, spacing, [false; 3])];
    let (mut n, mut h) = (cells, spacing);
    while n.iter().product::<usize>() > COARSEST_CELLS {
        let finest = (0..3)
            .filter(|&a| n[a] > 1)
            .map(|a| h[a])
            .fold(f64::INFINITY, f64::min);
        let halve: [bool; 3] = std::array::from_fn(|a| {
            let keeps_enough = if periodic[a] { n[a] >= 2 } else { n[a] >= 4 };
            n[a] > 1 && n[a] % 2 == 0 && keeps_enough && h[a] <= 1.5 * finest
        });
        if !halve.iter().any(|&x| x) {
            break;
        }
        for a in 0..3 {
            if halve[a] {
                n[a] /= 2;
                h[a] *= 2.0;
            }
        }
        levels.push((n, h, halve));
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_halves_every_axis_down_to_two_cells_per_side() {
        let levels = coarsening_sequence([64; 3], [1.0; 3], [false; 3]);
        let counts: Vec<_> = levels.iter().map(|l| l.0).collect();
        assert_eq!(counts.last(), Some(&[2, 2, 2]));
        assert_eq!(levels.len(), 6);
    }

    #[test]
    fn thin_periodic_axis_goes_to_one_cell() {
        let levels = coarsening_sequence([128, 128, 4], [1.0; 3], [false, false, true]);
        assert_eq!(levels[2].0, [32, 32, 1]);
        assert_eq!(levels.last().unwrap().0, [2, 2, 1]);
    }

    #[test]
    fn odd_factor_stops_its_axis_and_keeps_cells_near_cubic() {
        let levels = coarsening_sequence([96, 64, 64], [1.0; 3], [false; 3]);
        for (n, h, _) in &levels {
            let active: Vec<f64> = (0..3).filter(|&a| n[a] > 1).map(|a| h[a]).collect();
            let ratio = active.iter().cloned().fold(0.0, f64::max)
                / active.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(ratio <= 2.0, "{n:?} {h:?}");
        }
        assert_eq!(levels.last().unwrap().0, [3, 2, 2]);
    }
}
