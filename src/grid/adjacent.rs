//! The cells next to a cell along one axis of a binning: $c - 1, c, c + 1$ among $0 \dots n-1$,
//! wrapped when the axis is periodic and clipped when it is not, each once (with fewer than
//! three cells a periodic wrap would otherwise visit one twice).

/// The distinct cells around `c` along an axis of `n` cells.
pub fn adjacent_cells(c: usize, n: usize, periodic: bool) -> Vec<usize> {
    let n = n as i64;
    let mut out: Vec<usize> = (-1i64..=1)
        .filter_map(|o| {
            let k = c as i64 + o;
            if periodic {
                Some(k.rem_euclid(n) as usize)
            } else {
                (0..n).contains(&k).then_some(k as usize)
            }
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_wrap_or_clip_and_never_repeat() {
        assert_eq!(adjacent_cells(0, 5, true), vec![0, 1, 4]);
        assert_eq!(adjacent_cells(0, 5, false), vec![0, 1]);
        assert_eq!(adjacent_cells(1, 2, true), vec![0, 1]);
        assert_eq!(adjacent_cells(0, 1, true), vec![0]);
    }
}
