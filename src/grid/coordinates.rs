//! The cell coordinates of one axis: a uniform core, and outside it cells that grow
//! geometrically towards the domain's ends.
//!
//! Cell $i$ (padded, $1 \le i \le n$) spans $[x_{i-1}, x_i]$, its width $w_i = x_i - x_{i-1}$. The
//! core's cells all have the width $h$; the $m$-th cell out of it, on either side, has the width
//! $h r^m$, with $r$ the side's ratio, so every pair of neighbours differs by at most the factor
//! $r$.
//!
//! The cell's centre, where its pressure and the tangential velocities live, is
//! $\xi_i = x_{i-1} + \theta_i w_i$. In the core $\theta_i = \tfrac12$. Outside it the faces are
//! the integer points of the smooth mapping $x(\eta) = x_c + h r (r^\eta - 1)/(r - 1)$, and the
//! centre is its half-integer point, $\theta_i = 1/(1 + \sqrt{\rho_i})$ with the local growth
//! $\rho_i = \sqrt{w_{i+1}/w_{i-1}}$ ($\rho = r$ in the stretched zone): a little towards the
//! narrower face. Every difference of the MAC scheme (gradient onto a face, divergence into a
//! cell, the fluxes of advection and diffusion) is then centred in the mapping's coordinate, and
//! second order in its spacing; with the centre at the cell's midpoint instead, the gradient and
//! the control volumes of the face velocities are off-centre by $(w_{f+1} - w_f)/4$, an error of
//! order $(r - 1) h$. (On the Taylor–Green vortex at $r = 1.1$ the half-integer centres lower the
//! error only a little, from 4.9–6.1 to 4.8–5.4 times the uniform grid's at the core's spacing:
//! most of it is the wider cells' own $w^2$ error and the mapping's kinks at the core's edges;
//! docs/VALIDATION.md.)
//!
//! The distance between the centres across face $f$ is
//! $s_f = (1 - \theta_f) w_f + \theta_{f+1} w_{f+1}$, the length of the control volume of a
//! velocity on that face. Ghost cells (padded $0$ and $n+1$) are the periodic image, or the mirror
//! of the cell inside beyond a boundary.
//!
//! A uniform axis keeps the positions $x_0 + i h$ of the uniform grid bit for bit.

use super::Centring;

/// The coordinates of one axis, by padded index.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisCoordinates {
    /// Face (cell vertex) positions $x_f$, padded $0..=n+1$ (face $n+1$ is beyond the ghost).
    faces: Vec<f64>,
    /// Cell centres $\xi_c$, padded $0..=n+1$.
    centres: Vec<f64>,
    /// The centre's fraction of its cell from the lower face, $\theta_c$, padded $0..=n+1$.
    fractions: Vec<f64>,
    /// Cell widths $w_c$, padded $0..=n+1$.
    widths: Vec<f64>,
    /// Centre distances $s_f$ across face $f$, padded $0..=n$ (and a copy of the ghost's width
    /// at $n+1$).
    spans: Vec<f64>,
    /// The weight of cell $f$ on face $f$ in the interpolation between cells $f$ and $f+1$,
    /// padded $0..=n$ (and $\tfrac12$ at $n+1$).
    lower_weights: Vec<f64>,
    /// $1/w_c$ and $1/s_f$, by padded index.
    inverse_widths: Vec<f64>,
    inverse_spans: Vec<f64>,
    /// The axis's extent $x_n - x_0$ ($n h$ on a uniform axis).
    pub length: f64,
    /// The padded cells of the uniform core (inclusive).
    pub core: (usize, usize),
    /// Whether every cell has the core's width.
    pub uniform: bool,
}

impl AxisCoordinates {
    /// `cells` cells of width `spacing` from `origin`.
    pub fn uniform(cells: usize, spacing: f64, origin: f64) -> Self {
        let n = cells;
        AxisCoordinates {
            faces: (0..n + 2).map(|i| origin + i as f64 * spacing).collect(),
            centres: (0..n + 2)
                .map(|i| origin + (i as f64 - 0.5) * spacing)
                .collect(),
            fractions: vec![0.5; n + 2],
            lower_weights: vec![0.5; n + 2],
            widths: vec![spacing; n + 2],
            spans: vec![spacing; n + 2],
            inverse_widths: vec![1.0 / spacing; n + 2],
            inverse_spans: vec![1.0 / spacing; n + 2],
            length: n as f64 * spacing,
            core: (1, n),
            uniform: true,
        }
    }

    /// An axis from its interior cell widths (`widths[i]` is padded cell `i + 1`) starting at
    /// `origin`, with `core` the padded range of the uniform core.
    pub fn from_widths(widths: &[f64], origin: f64, periodic: bool, core: (usize, usize)) -> Self {
        let n = widths.len();
        let first = widths[0];
        let last = widths[n - 1];
        let (ghost_low, ghost_high) = if periodic {
            (last, first)
        } else {
            (first, last)
        };
        let mut padded = Vec::with_capacity(n + 2);
        padded.push(ghost_low);
        padded.extend_from_slice(widths);
        padded.push(ghost_high);
        let uniform = padded.iter().all(|&w| w == first);
        if uniform {
            return AxisCoordinates::uniform(n, first, origin);
        }
        let mut faces = vec![origin; n + 2];
        for i in 1..n + 2 {
            faces[i] = faces[i - 1] + padded[i];
        }
        let mut fractions = vec![0.5; n + 2];
        for i in (1..=n).filter(|i| !(core.0..=core.1).contains(i)) {
            let growth = (padded[i + 1] / padded[i - 1]).sqrt();
            fractions[i] = 1.0 / (1.0 + growth.sqrt());
        }
        (fractions[0], fractions[n + 1]) = if periodic {
            (fractions[n], fractions[1])
        } else {
            (1.0 - fractions[1], 1.0 - fractions[n])
        };
        // Face 0 is the lower face of cell 1, so cell i starts at face i - 1 (cell 0 below face 0).
        let centres = (0..n + 2)
            .map(|i| faces[i] - (1.0 - fractions[i]) * padded[i])
            .collect();
        let mut spans: Vec<f64> = (0..=n)
            .map(|f| (1.0 - fractions[f]) * padded[f] + fractions[f + 1] * padded[f + 1])
            .collect();
        spans.push(padded[n + 1]);
        let length = faces[n] - faces[0];
        let mut lower_weights: Vec<f64> = (0..=n)
            .map(|f| fractions[f + 1] * padded[f + 1] / spans[f])
            .collect();
        lower_weights.push(0.5);
        AxisCoordinates {
            faces,
            centres,
            fractions,
            lower_weights,
            inverse_widths: padded.iter().map(|w| 1.0 / w).collect(),
            inverse_spans: spans.iter().map(|s| 1.0 / s).collect(),
            length,
            widths: padded,
            spans,
            core,
            uniform: false,
        }
    }

    /// `core` cells of width `spacing`, with `below` and `above` cells growing by `ratio` each
    /// on either side of it (`geometric_widths`), the first face at `origin`.
    pub fn stretched(
        origin: f64,
        spacing: f64,
        core: usize,
        [below, above]: [usize; 2],
        ratio: [f64; 2],
        periodic: bool,
    ) -> Self {
        let mut widths = geometric_widths(spacing, ratio[0], below);
        widths.reverse();
        widths.extend(std::iter::repeat(spacing).take(core));
        widths.extend(geometric_widths(spacing, ratio[1], above));
        AxisCoordinates::from_widths(&widths, origin, periodic, (below + 1, below + core))
    }

    /// Number of interior cells.
    pub fn cells(&self) -> usize {
        self.widths.len() - 2
    }

    /// Position of face `f` (padded).
    #[inline(always)]
    pub fn face(&self, f: usize) -> f64 {
        self.faces[f]
    }

    /// Position of the centre of cell `c` (padded).
    #[inline(always)]
    pub fn centre(&self, c: usize) -> f64 {
        self.centres[c]
    }

    /// Width of cell `c` (padded).
    #[inline(always)]
    pub fn width(&self, c: usize) -> f64 {
        self.widths[c]
    }

    /// Distance between the centres of cells `f` and `f + 1` (padded face `f`).
    #[inline(always)]
    pub fn span(&self, f: usize) -> f64 {
        self.spans[f]
    }

    /// $1/w_c$ (padded cell `c`).
    #[inline(always)]
    pub fn inverse_width(&self, c: usize) -> f64 {
        self.inverse_widths[c]
    }

    /// $1/s_f$ (padded face `f`).
    #[inline(always)]
    pub fn inverse_span(&self, f: usize) -> f64 {
        self.inverse_spans[f]
    }

    /// The control length of the point at padded index `i` with the given centring: a cell's
    /// width, or a node's span between the centres on either side.
    #[inline(always)]
    pub fn control_length(&self, centring: Centring, i: usize) -> f64 {
        match centring {
            Centring::Cell => self.widths[i],
            Centring::Node => self.spans[i],
        }
    }

    /// All padded spans.
    pub fn spans(&self) -> &[f64] {
        &self.spans
    }

    /// The centre's fraction $\theta_c$ of cell `c` from its lower face.
    #[inline(always)]
    pub fn fraction(&self, c: usize) -> f64 {
        self.fractions[c]
    }

    /// The weight of cell `f` in the linear interpolation of a cell-centred value onto face `f`
    /// (the weight of cell `f + 1` is one minus it): $\theta_{f+1} w_{f+1} / s_f$.
    #[inline(always)]
    pub fn lower_weight(&self, f: usize) -> f64 {
        self.lower_weights[f]
    }

    /// The distances from the face on `side` of the axis (0 lower, 1 upper) to the centres of
    /// the first and second cells inside.
    pub fn centre_distances_from_end(&self, side: usize) -> (f64, f64) {
        let n = self.cells();
        if side == 0 {
            let first = self.fractions[1] * self.widths[1];
            (first, self.widths[1] + self.fractions[2] * self.widths[2])
        } else {
            let first = (1.0 - self.fractions[n]) * self.widths[n];
            (
                first,
                self.widths[n] + (1.0 - self.fractions[n - 1]) * self.widths[n - 1],
            )
        }
    }

    /// The smallest interior cell width.
    pub fn min_width(&self) -> f64 {
        self.widths[1..=self.cells()]
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest ratio of neighbouring interior cell widths.
    pub fn max_ratio(&self) -> f64 {
        self.widths[1..=self.cells()]
            .windows(2)
            .map(|w| (w[1] / w[0]).max(w[0] / w[1]))
            .fold(1.0, f64::max)
    }
}

/// The widths of cells that grow geometrically from `spacing` by `ratio` each, `count` of them:
/// $h r, h r^2, \dots, h r^{count}$.
pub fn geometric_widths(spacing: f64, ratio: f64, count: usize) -> Vec<f64> {
    (1..=count)
        .map(|m| spacing * ratio.powi(m as i32))
        .collect()
}

/// The ratio $r \ge 1$ for which `count` geometrically growing cells from `spacing` fill
/// `length`: $h \sum_{m=1}^{count} r^m = L$. `None` when even $r = 1$ overfills it.
pub fn geometric_ratio(spacing: f64, count: usize, length: f64) -> Option<f64> {
    let filled = |r: f64| spacing * (1..=count).map(|m| r.powi(m as i32)).sum::<f64>();
    if count == 0 || filled(1.0) > length * (1.0 + 1e-12) {
        return None;
    }
    let (mut lo, mut hi) = (1.0f64, 2.0f64);
    while filled(hi) < length {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if filled(mid) < length {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_ratio_fills_the_length() {
        let r = geometric_ratio(0.1, 12, 3.0).unwrap();
        let sum: f64 = geometric_widths(0.1, r, 12).iter().sum();
        assert!((sum - 3.0).abs() < 1e-12, "{sum}");
        assert!(geometric_ratio(0.1, 40, 3.0).is_none());
    }

    #[test]
    fn stretched_axis_has_consistent_faces_centres_and_spans() {
        let mut widths = geometric_widths(1.0, 1.1, 5);
        widths.reverse();
        widths.extend([1.0; 4]);
        widths.extend(geometric_widths(1.0, 1.1, 5));
        let axis = AxisCoordinates::from_widths(&widths, -2.0, false, (6, 9));
        let n = axis.cells();
        assert_eq!(n, 14);
        let total: f64 = widths.iter().sum();
        assert!((axis.face(n) - (-2.0 + total)).abs() < 1e-12);
        for f in 0..n {
            let s = axis.centre(f + 1) - axis.centre(f);
            assert!((s - axis.span(f)).abs() < 1e-12);
            let w = axis.lower_weight(f);
            let interpolated = w * axis.centre(f) + (1.0 - w) * axis.centre(f + 1);
            assert!((interpolated - axis.face(f)).abs() < 1e-12);
        }
        // Centres towards the narrower face outside the core, at the midpoints inside it.
        assert!(axis.fraction(3) > 0.5 && axis.fraction(12) < 0.5);
        assert_eq!(axis.fraction(7), 0.5);
        let expected = 1.0 / (1.0 + 1.1f64.sqrt());
        assert!((axis.fraction(12) - expected).abs() < 1e-12);
        // The mirror ghosts beyond the ends.
        assert_eq!(axis.width(0), axis.width(1));
        assert_eq!(axis.width(n + 1), axis.width(n));
        assert!((axis.max_ratio() - 1.1).abs() < 1e-12);
        assert!(!axis.uniform);
    }

    #[test]
    fn uniform_widths_give_the_uniform_axis() {
        let axis = AxisCoordinates::from_widths(&[0.25; 8], 1.0, true, (1, 8));
        assert_eq!(axis, AxisCoordinates::uniform(8, 0.25, 1.0));
        assert_eq!(axis.lower_weight(3), 0.5);
    }
}
