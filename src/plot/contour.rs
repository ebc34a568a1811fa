//! The level line $f = L$ of a field sampled on a rectilinear lattice, by marching squares: on
//! each lattice square the line crosses the edges whose ends lie on opposite sides of $L$, at
//!
//! $$\mathbf x = \mathbf x_a + \frac{L - f_a}{f_b - f_a}\,(\mathbf x_b - \mathbf x_a),$$
//!
//! joined in pairs; a saddle (the diagonal corners on the same side) is resolved by the mean of
//! the four corners, the bilinear interpolant's value at the square's centre. The line is second
//! order in the lattice spacing where $f$ is smooth.

/// A segment of the level line, its ends in the lattice's coordinates.
pub type Segment = [(f64, f64); 2];

/// The segments of $f = $ `level` on the lattice of points `(x[i], y[j])`, with
/// `values[i + x.len() * j]`.
pub fn level_line(x: &[f64], y: &[f64], values: &[f64], level: f64) -> Vec<Segment> {
    let nx = x.len();
    assert_eq!(values.len(), nx * y.len(), "one value per lattice point");
    let mut segments = Vec::new();
    for j in 0..y.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from (i, j): a, b, c, d.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let f = corners.map(|(p, q)| values[p + nx * q]);
            if f.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let above = f.map(|v| v > level);
            // Crossings on the edges a–b, b–c, c–d, d–a, in that order.
            let crossing = |e: usize| {
                let (s, t) = (e, (e + 1) % 4);
                (above[s] != above[t]).then(|| {
                    let w = (level - f[s]) / (f[t] - f[s]);
                    let (ps, pt) = (corners[s], corners[t]);
                    (
                        x[ps.0] + w * (x[pt.0] - x[ps.0]),
                        y[ps.1] + w * (y[pt.1] - y[ps.1]),
                    )
                })
            };
            let edges: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|e| crossing(e).map(|p| (e, p))).collect();
            match edges.len() {
                2 => segments.push([edges[0].1, edges[1].1]),
                4 => {
                    let point = |e: usize| edges[e].1;
                    let centre_above = f.iter().sum::<f64>() / 4.0 > level;
                    if centre_above == above[0] {
                        // a and c are joined through the centre: cut off b and d.
                        segments.push([point(0), point(1)]);
                        segments.push([point(2), point(3)]);
                    } else {
                        // b and d are joined: cut off a and c.
                        segments.push([point(3), point(0)]);
                        segments.push([point(1), point(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The level line r = R of f = r on a lattice of spacing h: its length against 2πR.
    fn circle_length_error(h: f64) -> (f64, f64) {
        let radius = 1.0;
        let n = (3.0 / h).round() as usize;
        // An offset lattice, so that no point sits on the circle by symmetry.
        let axis: Vec<f64> = (0..=n).map(|i| -1.5 + 0.137 * h + i as f64 * h).collect();
        let values: Vec<f64> = axis
            .iter()
            .flat_map(|&y| axis.iter().map(move |&x| (x * x + y * y).sqrt()))
            .collect();
        let segments = level_line(&axis, &axis, &values, radius);
        let length: f64 = segments
            .iter()
            .map(|[p, q]| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt())
            .sum();
        let farthest = segments
            .iter()
            .flatten()
            .map(|p| ((p.0 * p.0 + p.1 * p.1).sqrt() - radius).abs())
            .fold(0.0, f64::max);
        (
            (length - 2.0 * std::f64::consts::PI * radius).abs() / (2.0 * std::f64::consts::PI),
            farthest,
        )
    }

    #[test]
    fn the_level_line_of_a_circle_converges_at_second_order() {
        let (coarse, coarse_gap) = circle_length_error(0.1);
        let (fine, fine_gap) = circle_length_error(0.05);
        let order = (coarse / fine).log2();
        assert!(
            order > 1.8,
            "observed order {order} ({coarse:e} → {fine:e})"
        );
        // The crossings interpolate r linearly along an edge, whose r'' ≤ 1/r with r ≥ R − h
        // there: they lie off the circle by at most h²/(8(R − h)).
        assert!(coarse_gap <= 0.1f64.powi(2) / (8.0 * 0.9), "{coarse_gap}");
        assert!(fine_gap <= 0.05f64.powi(2) / (8.0 * 0.95), "{fine_gap}");
    }

    #[test]
    fn a_saddle_is_resolved_by_the_centre_value() {
        let axis = [0.0, 1.0];
        // a and c above 1, b and d below; the centre mean (1.25) is above: a and c connect.
        let segments = level_line(&axis, &axis, &[2.0, 0.5, 0.5, 2.0], 1.0);
        assert_eq!(segments.len(), 2);
        // Each segment cuts off one of the low corners b = (1, 0) and d = (0, 1).
        for [p, q] in segments {
            let near_b = p.0 > 0.5 && q.0 > 0.5;
            let near_d = p.1 > 0.5 && q.1 > 0.5;
            assert!(near_b != near_d, "{p:?} {q:?}");
        }
    }
}
