//! The regularised three-point delta kernel of Roma, Peskin & Berger (1999, J. Comput. Phys.
//! 153, 509), in units of the grid spacing $r = (x - X)/h$:
//!
//! $$\phi(r) = \begin{cases}
//!   \tfrac13\left(1 + \sqrt{1 - 3r^2}\right) & |r| \le \tfrac12 \\
//!   \tfrac16\left(5 - 3|r| - \sqrt{1 - 3(1 - |r|)^2}\right) & \tfrac12 \le |r| \le \tfrac32 \\
//!   0 & \text{otherwise,}
//! \end{cases}$$
//!
//! and $\delta_h(\mathbf x - \mathbf X) = h^{-3}\,\phi(r_x)\phi(r_y)\phi(r_z)$. Its weights at the
//! three nearest nodes sum to one and have zero first moment, so interpolation is exact for
//! linear fields and spreading conserves force and torque.

/// $\phi(r)$.
#[inline]
pub fn roma(r: f64) -> f64 {
    let a = r.abs();
    if a <= 0.5 {
        (1.0 + (1.0 - 3.0 * a * a).sqrt()) / 3.0
    } else if a <= 1.5 {
        let b = 1.0 - a;
        (5.0 - 3.0 * a - (1.0 - 3.0 * b * b).max(0.0).sqrt()) / 6.0
    } else {
        0.0
    }
}

/// The nearest node `m` to position `s` (in units of the node spacing, nodes at integers) and
/// the weights of nodes `m - 1, m, m + 1`.
#[inline]
pub fn weights(s: f64) -> (i64, [f64; 3]) {
    let m = s.round();
    let r = s - m;
    (m as i64, [roma(r + 1.0), roma(r), roma(r - 1.0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_with_zero_first_moment_and_vanish_beyond_one_and_a_half() {
        for i in 0..=100 {
            let s = -0.5 + i as f64 / 100.0;
            let (m, w) = weights(3.0 + s);
            let sum: f64 = w.iter().sum();
            let r = 3.0 + s - m as f64;
            let moment = -w[0] * (r + 1.0) - w[1] * r - w[2] * (r - 1.0);
            assert!((sum - 1.0).abs() < 1e-14, "sum {sum} at {s}");
            assert!(moment.abs() < 1e-14, "moment {moment} at {s}");
        }
        assert_eq!(roma(1.5), 0.0);
        assert_eq!(roma(2.0), 0.0);
        assert!((roma(0.0) - 2.0 / 3.0).abs() < 1e-15);
    }
}
