//! Which cell counts the multigrid can coarsen well.
//!
//! A count must be $m \cdot 2^k$ with odd $m \le 7$ (1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20,
//! 24, 28, 32, 40, 48, 56, 64, 80, 96, 112, 128, 160, …), so that the hierarchy reaches a
//! coarsest level of at most 7 cells per axis. A periodic axis must be a power of two (or a
//! single cell): red-black ordering needs an even count along every periodic axis of every level.

/// `Ok(())` if `n` suits the multigrid, else the rule it breaks.
pub fn multigrid_friendly(n: usize, periodic: bool) -> Result<(), String> {
    if n == 0 {
        return Err("be at least 1".into());
    }
    let odd = n >> n.trailing_zeros();
    if periodic && odd != 1 {
        return Err(format!(
            "be a power of two on a periodic axis (red-black multigrid), e.g. {} or {}",
            1usize << (usize::BITS - 1 - n.leading_zeros()),
            1usize << (usize::BITS - n.leading_zeros())
        ));
    }
    if odd > 7 {
        return Err("be m·2^k with odd m ≤ 7 so the multigrid can coarsen it (e.g. 48, 64, 80, 96, 112, 128)".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_small_odd_factors_and_rejects_large_ones() {
        for n in [1, 2, 3, 5, 6, 7, 12, 48, 96, 112, 160] {
            assert!(multigrid_friendly(n, false).is_ok(), "{n}");
        }
        for n in [0, 9, 11, 100, 99] {
            assert!(multigrid_friendly(n, false).is_err(), "{n}");
        }
        assert!(multigrid_friendly(64, true).is_ok());
        assert!(multigrid_friendly(1, true).is_ok());
        assert!(multigrid_friendly(48, true).is_err());
    }
}
