//! The constant-coefficient operator $A x = \sigma x - \kappa \nabla_h^2 x$ on one staggered
//! layout, with its multigrid hierarchy.
//!
//! $\nabla_h^2 = \sum_d L_d$ is axis-separable; along axis $d$ row $i$ reads
//! $(L_d x)_i = a^-_i x_{i-1} + a^0_i x_i + a^+_i x_{i+1}$, the finite-volume difference of the
//! fluxes through the two ends of the point's control volume, over its length $\ell_i$:
//! $a^\pm_i = 1/(\ell_i \delta^\pm_i)$, $a^0_i = -(a^-_i + a^+_i)$, with $\delta^\pm_i$ the
//! distances to the neighbours. At a cell centre $\ell_i = w_i$ and $\delta^\pm$ are the spans
//! $s_{i-1}, s_i$; at a node $\ell_i = s_i$ and $\delta^\pm$ the widths $w_i, w_{i+1}$ (see
//! `grid::AxisCoordinates`). On a uniform axis this is $(1, -2, 1)/h^2$; on a smoothly stretched
//! one it is second order. Boundary rows close the stencil:
//!
//! * **Neumann** (cell-centred, pressure or free-slip tangential velocity), no flux through the
//!   boundary: $a^- = 0$, $a^0 = -a^+$.
//! * **Dirichlet** on a cell-centred axis (no-slip tangential velocity, wall value $x_w$ on the
//!   face half a cell away): the wall flux is the slope at the wall of the parabola through
//!   $(0, x_w)$, $(\xi_1, x_1)$, $(\xi_2, x_2)$ ($\xi$ the distances of the centres from the wall),
//!   $x'_w = -A x_w + B x_1 - C x_2$ with $A = (\xi_1 + \xi_2)/(\xi_1\xi_2)$,
//!   $B = \xi_2/(\xi_1(\xi_2 - \xi_1))$, $C = \xi_1/(\xi_2(\xi_2 - \xi_1))$, so $a^- = 0$,
//!   $a^0 = -(1/s_1 + B)/w_1$, $a^+ = (1/s_1 + C)/w_1$ and a source $A x_w/w_1$ that the caller
//!   moves to the right-hand side ([`dirichlet_wall_source`]). On a uniform axis these are
//!   $-4/h^2$, $\tfrac43/h^2$ and $\tfrac83 x_w/h^2$. The linear ghost $2x_w - x_1$ would leave an
//!   $O(h^2)$ offset of $h^2/H^2$ of the centre velocity in plane Poiseuille flow.
//! * **Dirichlet** on a node-centred axis (normal velocity at a wall): the wall node is held at
//!   zero and is not an unknown.
//! * **Periodic**: ghosts are images; an axis of one cell drops out ($L_d = 0$).
//!
//! Smoothing is red-black Gauss–Seidel: cells of one colour read only cells of the other, so each
//! half-sweep is order-independent and the result does not depend on the thread count. Coarse
//! levels (`hierarchy`) re-discretise the operator on their own coordinates; the coarsest is
//! solved by repeated sweeps.

use super::hierarchy::coarsening_sequence;
use super::multigrid::{MultigridOperator, SweepOrder, Window};
use super::transfer::{prolonged_from, reached_by, AxisTransfer, Taps};
use crate::grid::{wrap_periodic, AxisCoordinates, Centring, Field, Layout};
use crate::parallel::{for_each_row, for_each_row_with_scratch, max_rows, SharedMut};

/// The factor $A/w_1$ of the wall value in the source of the no-slip row next to the wall on
/// `side` of a cell-centred axis (module doc): $\tfrac83/h^2$ on a uniform axis.
pub fn dirichlet_wall_source(axis: &AxisCoordinates, side: usize) -> f64 {
    let (a, _, _) = dirichlet_closure(axis, side);
    a
}

/// $(B, C)$ of the closure next to the Dirichlet face on `side` (module doc): the slope of the
/// parabola at the face, along the inward normal, is $-A x_w + B x_1 - C x_2$.
pub fn dirichlet_wall_slope(axis: &AxisCoordinates, side: usize) -> (f64, f64) {
    let (xi1, xi2) = axis.centre_distances_from_end(side);
    (xi2 / (xi1 * (xi2 - xi1)), xi1 / (xi2 * (xi2 - xi1)))
}

/// $(A, B, C)/w_1$ of the no-slip closure next to the wall on `side` (module doc), with
/// $1/(w_1 s_1)$ folded into $B$ and $C$: the source factor, minus the diagonal, and the inner
/// neighbour's coefficient.
fn dirichlet_closure(axis: &AxisCoordinates, side: usize) -> (f64, f64, f64) {
    let n = axis.cells();
    let (first, span) = if side == 0 {
        (axis.width(1), axis.span(1))
    } else {
        (axis.width(n), axis.span(n - 1))
    };
    if axis.uniform {
        let inv_h2 = 1.0 / (first * first);
        return (8.0 / 3.0 * inv_h2, 4.0 * inv_h2, inv_h2 + inv_h2 / 3.0);
    }
    let (xi1, xi2) = axis.centre_distances_from_end(side);
    let a = (xi1 + xi2) / (xi1 * xi2);
    let b = xi2 / (xi1 * (xi2 - xi1));
    let c = xi1 / (xi2 * (xi2 - xi1));
    (
        a / first,
        (1.0 / span + b) / first,
        (1.0 / span + c) / first,
    )
}

/// The closure of one side of an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisBc {
    Periodic,
    Neumann,
    Dirichlet,
}

/// The 1-D coefficients $a^-, a^0, a^+$ of one axis, by padded index.
#[derive(Debug, Clone, PartialEq)]
struct AxisStencil {
    minus: Vec<f64>,
    centre: Vec<f64>,
    plus: Vec<f64>,
    /// The control volume's length, relative to the first row's (exactly 1 on a uniform axis).
    volume: Vec<f64>,
    /// Whether the interior rows share one set of coefficients.
    uniform: bool,
}

impl AxisStencil {
    fn new(axis: &AxisCoordinates, centring: Centring, bc: [AxisBc; 2]) -> Self {
        let n = axis.cells();
        // The control volume's length and the distances to the lower and upper neighbours.
        let metrics = |i: usize| match centring {
            Centring::Cell => (axis.width(i), axis.span(i - 1), axis.span(i)),
            Centring::Node => (axis.span(i), axis.width(i), axis.width(i + 1)),
        };
        let coefficient = |length: f64, distance: f64| {
            if axis.uniform {
                1.0 / (length * length)
            } else {
                1.0 / (length * distance)
            }
        };
        let (mut minus, mut centre, mut plus) =
            (vec![0.0; n + 2], vec![0.0; n + 2], vec![0.0; n + 2]);
        let mut volume = vec![0.0; n + 2];
        let reference = metrics(1).0;
        for i in 1..=n {
            let (length, below, above) = metrics(i);
            minus[i] = coefficient(length, below);
            plus[i] = coefficient(length, above);
            centre[i] = -(minus[i] + plus[i]);
            volume[i] = length / reference;
        }
        if bc[0] == AxisBc::Periodic && n == 1 {
            minus[1] = 0.0;
            centre[1] = 0.0;
            plus[1] = 0.0;
        } else if centring == Centring::Cell {
            let rows = [(1usize, 0usize), (n, 1)];
            for (row, side) in rows {
                let (outer, inner) = if side == 0 {
                    (&mut minus, &mut plus)
                } else {
                    (&mut plus, &mut minus)
                };
                match bc[side] {
                    AxisBc::Periodic => {}
                    AxisBc::Neumann => {
                        centre[row] += outer[row];
                        outer[row] = 0.0;
                    }
                    AxisBc::Dirichlet => {
                        let (_, diagonal, neighbour) = dirichlet_closure(axis, side);
                        outer[row] = 0.0;
                        centre[row] = -diagonal;
                        inner[row] = neighbour;
                    }
                }
            }
        } else if n >= 2 {
            // A node-centred axis: a Dirichlet end node holds its value and is not an unknown;
            // at a Neumann end (an outflow face's normal velocity, ∂u/∂n = 0) no flux passes
            // between the last unknown and the end node, which is set equal to it afterwards.
            for (row, side) in [(1usize, 0usize), (n - 1, 1)] {
                if bc[side] == AxisBc::Neumann {
                    let outer = if side == 0 { &mut minus } else { &mut plus };
                    centre[row] += outer[row];
                    outer[row] = 0.0;
                }
            }
        }
        AxisStencil {
            minus,
            centre,
            plus,
            volume,
            uniform: axis.uniform,
        }
    }
}

/// One level of the hierarchy.
#[derive(Debug, Clone)]
struct Level {
    layout: Layout,
    /// The layout whose periodic ghosts the stencil reads: periodic axes of more than one cell
    /// (an axis of one cell drops out of the stencil, so its ghosts are never read).
    ghosts: Layout,
    axes: [AxisStencil; 3],
    /// $1/(\sigma - \kappa a^0)$ at every point, where the x axis is stretched (its rows have no
    /// shared coefficients, and the smoother would divide at every point of every sweep).
    inverse_diagonal: Option<Field>,
    /// Transfers to the next coarser level (absent on the coarsest).
    to_coarser: Option<[AxisTransfer; 3]>,
}

/// $\sigma x - \kappa \nabla_h^2 x$ on a layout, with boundary closures per axis side.
#[derive(Debug, Clone)]
pub struct StencilOperator {
    levels: Vec<Level>,
    /// Coefficient of the identity [1/s for the viscous solve, 0 for pressure]
    /// ([`StencilOperator::set_sigma`]).
    sigma: f64,
    /// Coefficient of the Laplacian [m²/s for the viscous solve, 1 for pressure].
    pub kappa: f64,
    has_dirichlet: bool,
}

impl StencilOperator {
    /// Builds the operator and its hierarchy for fields of `layout` on the coordinates `axes`.
    pub fn new(
        layout: Layout,
        axes: &[AxisCoordinates; 3],
        bc: [[AxisBc; 2]; 3],
        sigma: f64,
        kappa: f64,
    ) -> Self {
        let sequence = coarsening_sequence(axes, layout.periodic);
        let mut levels: Vec<Level> = sequence
            .iter()
            .map(|geometry| {
                let cells = geometry.cells();
                let level_layout = Layout::new(cells, layout.centring, layout.periodic);
                let active = std::array::from_fn(|a| layout.periodic[a] && cells[a] > 1);
                Level {
                    layout: level_layout,
                    ghosts: Layout::new(cells, layout.centring, active),
                    axes: std::array::from_fn(|a| {
                        AxisStencil::new(&geometry.axes[a], layout.centring[a], bc[a])
                    }),
                    inverse_diagonal: (!geometry.axes[0].uniform).then(|| Field::zeros(cells)),
                    to_coarser: None,
                }
            })
            .collect();
        for l in 0..levels.len().saturating_sub(1) {
            let (fine, coarse) = (&sequence[l], &sequence[l + 1]);
            levels[l].to_coarser = Some(std::array::from_fn(|a| {
                AxisTransfer::new(
                    &fine.axes[a],
                    &coarse.axes[a],
                    &coarse.merged_from_above[a],
                    layout.centring[a],
                    bc[a],
                )
            }));
        }
        let has_dirichlet = bc.iter().flatten().any(|&b| b == AxisBc::Dirichlet);
        let mut operator = StencilOperator {
            levels,
            sigma,
            kappa,
            has_dirichlet,
        };
        operator.set_sigma(sigma);
        operator
    }

    /// Sets the coefficient of the identity (and the inverse diagonals that depend on it).
    pub fn set_sigma(&mut self, sigma: f64) {
        self.sigma = sigma;
        let kappa = self.kappa;
        for level in &mut self.levels {
            let [ax, ay, az] = &level.axes;
            let Some(inverse) = level.inverse_diagonal.as_mut() else {
                continue;
            };
            let dims = inverse.dims;
            let out = SharedMut::new(&mut inverse.data);
            for_each_row(
                level.layout.rows_j(),
                level.layout.rows_k(),
                level.layout.unknowns(),
                |j, k| {
                    let row = dims[0] * (j + dims[1] * k);
                    let diag_yz = ay.centre[j] + az.centre[k];
                    for i in level.layout.range[0].0..=level.layout.range[0].1 {
                        // SAFETY: each row task writes only its own row.
                        unsafe {
                            out.set(row + i, 1.0 / (sigma - kappa * (ax.centre[i] + diag_yz)))
                        };
                    }
                },
            );
        }
    }

    /// The finest layout.
    pub fn layout(&self) -> &Layout {
        &self.levels[0].layout
    }

    /// One red-black half-sweep of `colour` on the unknowns of `window` of `level`.
    fn half_sweep(&self, level: usize, window: &Window, x: &mut Field, b: &Field, colour: usize) {
        let lv = &self.levels[level];
        let layout = &lv.layout.within(window);
        let (lo, hi) = layout.range[0];
        let [ax, ay, az] = &lv.axes;
        let (sx, sy, sz) = (x.stride(0), x.stride(1), x.stride(2));
        let (sigma, kappa) = (self.sigma, self.kappa);
        let xs = SharedMut::new(&mut x.data);
        let cells = layout.unknowns();
        // On a uniform x axis only the first and last unknowns have their own coefficients; the
        // interior shares one set, scaled once per row: x_n = b_n / a_nn + Σ (κ a_nm / a_nn) x_m.
        for_each_row(layout.rows_j(), layout.rows_k(), cells, |j, k| {
            let row = b.index(0, j, k);
            let diag_yz = ay.centre[j] + az.centre[k];
            let coefficients = |i: usize| {
                let inv = 1.0 / (sigma - kappa * (ax.centre[i] + diag_yz));
                let c = kappa * inv;
                [
                    inv,
                    c * ax.minus[i],
                    c * ax.plus[i],
                    c * ay.minus[j],
                    c * ay.plus[j],
                    c * az.minus[k],
                    c * az.plus[k],
                ]
            };
            let strides = [sx, sy, sz];
            // SAFETY (for every `relax` below): cell n has `colour`; its neighbours have the other
            // colour (periodic axes have even counts or one cell), and only `colour` cells are
            // written now.
            let parity = |i: usize| (i + j + k) % 2 == colour;
            if parity(lo) {
                unsafe { relax(xs, &b.data, row + lo, &coefficients(lo), strides) };
            }
            let first = if parity(lo + 1) { lo + 1 } else { lo + 2 };
            if hi > lo + 1 && ax.uniform {
                let interior = coefficients(lo + 1);
                let mut n = row + first;
                while n < row + hi {
                    unsafe { relax(xs, &b.data, n, &interior, strides) };
                    n += 2;
                }
            } else if hi > lo + 1 {
                let inverse = &lv
                    .inverse_diagonal
                    .as_ref()
                    .expect("a stretched x axis")
                    .data;
                let across = [ay.minus[j], ay.plus[j], az.minus[k], az.plus[k]];
                let mut i = first;
                while i < hi {
                    let n = row + i;
                    let links = [
                        ax.minus[i],
                        ax.plus[i],
                        across[0],
                        across[1],
                        across[2],
                        across[3],
                    ];
                    unsafe { relax_scaled(xs, &b.data, n, inverse[n], kappa, &links, strides) };
                    i += 2;
                }
            }
            if hi > lo && parity(hi) {
                unsafe { relax(xs, &b.data, row + hi, &coefficients(hi), strides) };
            }
        });
        wrap_periodic(x, &lv.ghosts);
    }

    /// The transfers from `fine_level` to the next coarser level.
    fn transfer(&self, fine_level: usize) -> &[AxisTransfer; 3] {
        self.levels[fine_level]
            .to_coarser
            .as_ref()
            .expect("a coarser level")
    }

    /// The control-volume weighted sum of `field` over the unknowns of `level`, and the sum of
    /// the weights. The range of the operator is the fields whose weighted sum vanishes (the
    /// rows are fluxes over volumes), so the mean removed from a singular problem is this one.
    fn weighted_sum(&self, level: usize, field: &Field) -> (f64, f64) {
        let lv = &self.levels[level];
        let layout = &lv.layout;
        let (lo, hi) = layout.range[0];
        let [ax, ay, az] = &lv.axes;
        let rows = crate::parallel::map_rows(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = field.index(0, j, k);
                let across = ay.volume[j] * az.volume[k];
                (lo..=hi).fold((0.0, 0.0), |(sum, weights), i| {
                    let w = ax.volume[i] * across;
                    (sum + field.data[row + i] * w, weights + w)
                })
            },
        );
        rows.into_iter()
            .fold((0.0, 0.0), |(s, w), (a, b)| (s + a, w + b))
    }
}

/// One Gauss–Seidel update $x_n = c_0 b_n + \sum_m c_m x_m$ with the scaled coefficients `c`.
///
/// # Safety
/// `n ± strides` are in bounds, and no other task writes `n` or its neighbours now.
#[inline(always)]
unsafe fn relax(x: SharedMut, b: &[f64], n: usize, c: &[f64; 7], [sx, sy, sz]: [usize; 3]) {
    let value = c[0] * b[n]
        + c[1] * x.get(n - sx)
        + c[2] * x.get(n + sx)
        + c[3] * x.get(n - sy)
        + c[4] * x.get(n + sy)
        + c[5] * x.get(n - sz)
        + c[6] * x.get(n + sz);
    x.set(n, value);
}

/// One Gauss–Seidel update $x_n = d_n (b_n + \kappa \sum_m a_{nm} x_m)$ with the inverse diagonal
/// $d_n$ and the six links $a_{nm}$ (x−, x+, y−, y+, z−, z+).
///
/// # Safety
/// As for [`relax`].
#[inline(always)]
unsafe fn relax_scaled(
    x: SharedMut,
    b: &[f64],
    n: usize,
    inverse_diagonal: f64,
    kappa: f64,
    a: &[f64; 6],
    [sx, sy, sz]: [usize; 3],
) {
    let links = a[0] * x.get(n - sx)
        + a[1] * x.get(n + sx)
        + a[2] * x.get(n - sy)
        + a[3] * x.get(n + sy)
        + a[4] * x.get(n - sz)
        + a[5] * x.get(n + sz);
    x.set(n, inverse_diagonal * (b[n] + kappa * links));
}

/// `target = T source` (or `target += T source` when `add`) on the unknowns of `layout`, for the
/// tensor-product transfer whose per-axis taps (by target index) are `taps`.
pub(super) fn apply_transfer(
    source: &Field,
    target: &mut Field,
    layout: &Layout,
    taps: [&Vec<Taps>; 3],
    add: bool,
) {
    let dims = target.dims;
    let ts = SharedMut::new(&mut target.data);
    let (lo, hi) = layout.range[0];
    for_each_row_with_scratch(
        layout.rows_j(),
        layout.rows_k(),
        layout.unknowns(),
        source.dims[0],
        |j, k, line| {
            weighted_line(source, &taps[1][j], &taps[2][k], line);
            let row = dims[0] * (j + dims[1] * k);
            // SAFETY: each row task reads and writes only its own row of `target`.
            let out = unsafe { ts.row(row + lo, hi + 1 - lo) };
            for (value, x_taps) in out.iter_mut().zip(&taps[0][lo..=hi]) {
                let transferred = apply_taps(line, x_taps);
                *value = if add {
                    *value + transferred
                } else {
                    transferred
                };
            }
        },
    );
}

/// The y–z part of a tensor-product transfer: `line[i] = Σ_{b,c} w_b w_c source[i, j_b, k_c]`
/// over the whole padded x extent of `source`.
fn weighted_line(source: &Field, ty: &Taps, tz: &Taps, line: &mut [f64]) {
    line.fill(0.0);
    let n = source.dims[0];
    for c in 0..tz.len {
        for b in 0..ty.len {
            let weight = ty.weight[b] * tz.weight[c];
            let start = source.index(0, ty.index[b], tz.index[c]);
            for (l, s) in line.iter_mut().zip(&source.data[start..start + n]) {
                *l += weight * s;
            }
        }
    }
}

/// The x part: $\sum_a w_a\, \text{line}[i_a]$.
#[inline(always)]
fn apply_taps(line: &[f64], taps: &Taps) -> f64 {
    (0..taps.len)
        .map(|a| taps.weight[a] * line[taps.index[a]])
        .sum()
}

impl MultigridOperator for StencilOperator {
    fn levels(&self) -> usize {
        self.levels.len()
    }

    fn level_layout(&self, level: usize) -> Layout {
        self.levels[level].layout
    }

    fn residual_within(
        &self,
        level: usize,
        window: &Window,
        x: &mut Field,
        b: &Field,
        r: &mut Field,
    ) -> f64 {
        let lv = &self.levels[level];
        let layout = &lv.layout.within(window);
        wrap_periodic(x, &lv.ghosts);
        let (lo, hi) = layout.range[0];
        let [ax, ay, az] = &lv.axes;
        let (sx, sy, sz) = (x.stride(0), x.stride(1), x.stride(2));
        debug_assert_eq!(sx, 1);
        let (sigma, kappa) = (self.sigma, self.kappa);
        let rs = SharedMut::new(&mut r.data);
        let x = &*x;
        max_rows(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = x.index(0, j, k);
                let cyz = ay.centre[j] + az.centre[k];
                let d = &x.data;
                // r_n = b_n + Σ c_m x_m over the stencil; on a uniform x axis only the first and
                // last unknowns have their own coefficients, the interior shares one set.
                let coefficients = |i: usize| {
                    [
                        kappa * (ax.centre[i] + cyz) - sigma,
                        kappa * ax.minus[i],
                        kappa * ax.plus[i],
                        kappa * ay.minus[j],
                        kappa * ay.plus[j],
                        kappa * az.minus[k],
                        kappa * az.plus[k],
                    ]
                };
                let at = |n: usize, c: &[f64; 7]| {
                    b.data[n]
                        + c[0] * d[n]
                        + c[1] * d[n - sx]
                        + c[2] * d[n + sx]
                        + c[3] * d[n - sy]
                        + c[4] * d[n + sy]
                        + c[5] * d[n - sz]
                        + c[6] * d[n + sz]
                };
                let (first, last) = (row + lo, row + hi);
                // SAFETY: each row task writes only its own row of r.
                let out = unsafe { rs.row(first, last + 1 - first) };
                out[0] = at(first, &coefficients(lo));
                if hi > lo + 1 && !ax.uniform {
                    for i in lo + 1..hi {
                        out[i - lo] = at(row + i, &coefficients(i));
                    }
                } else if hi > lo + 1 {
                    let c = coefficients(lo + 1);
                    let (start, len) = (first + 1, hi - lo - 1);
                    let slice = |offset: isize| &d[(start as isize + offset) as usize..][..len];
                    let (centre, xm, xp) = (slice(0), slice(-1), slice(1));
                    let (ym, yp) = (slice(-(sy as isize)), slice(sy as isize));
                    let (zm, zp) = (slice(-(sz as isize)), slice(sz as isize));
                    let rhs = &b.data[start..][..len];
                    for (t, value) in out[1..=len].iter_mut().enumerate() {
                        *value = rhs[t]
                            + c[0] * centre[t]
                            + c[1] * xm[t]
                            + c[2] * xp[t]
                            + c[3] * ym[t]
                            + c[4] * yp[t]
                            + c[5] * zm[t]
                            + c[6] * zp[t];
                    }
                }
                if hi > lo {
                    out[hi - lo] = at(last, &coefficients(hi));
                }
                out.iter().fold(0.0f64, |m, v| m.max(v.abs()))
            },
        )
    }

    fn smooth_within(
        &self,
        level: usize,
        window: &Window,
        x: &mut Field,
        b: &Field,
        sweeps: usize,
        order: SweepOrder,
    ) {
        wrap_periodic(x, &self.levels[level].ghosts);
        order.red_black(sweeps, |colour| {
            self.half_sweep(level, window, x, b, colour)
        });
    }

    fn solve_coarsest(&self, x: &mut Field, b: &Field) {
        let level = self.levels.len() - 1;
        let longest = *self.levels[level].layout.cells.iter().max().unwrap_or(&1);
        let sweeps = (4 * longest * longest).clamp(20, 2000);
        self.smooth(level, x, b, sweeps, SweepOrder::Forward);
        if self.is_singular() {
            self.remove_mean(level, x);
        }
    }

    fn restrict_within(
        &self,
        fine_level: usize,
        coarse_window: &Window,
        fine: &Field,
        coarse: &mut Field,
    ) {
        let transfer = self.transfer(fine_level);
        let layout = &self.levels[fine_level + 1].layout.within(coarse_window);
        let taps = [
            &transfer[0].restrict,
            &transfer[1].restrict,
            &transfer[2].restrict,
        ];
        apply_transfer(fine, coarse, layout, taps, false);
    }

    fn prolong_add_within(
        &self,
        fine_level: usize,
        fine_window: &Window,
        coarse: &Field,
        fine: &mut Field,
    ) {
        let transfer = self.transfer(fine_level);
        let layout = &self.levels[fine_level].layout.within(fine_window);
        let taps = [
            &transfer[0].prolong,
            &transfer[1].prolong,
            &transfer[2].prolong,
        ];
        apply_transfer(coarse, fine, layout, taps, true);
        wrap_periodic(fine, &self.levels[fine_level].ghosts);
    }

    fn coarse_window(&self, fine_level: usize, fine_window: &Window) -> Window {
        let coarse = self.levels[fine_level + 1].layout.range;
        reached_by(self.transfer(fine_level), &coarse, fine_window)
    }

    fn prolong_reach(&self, fine_level: usize, fine_window: &Window) -> Window {
        let coarse = self.levels[fine_level + 1].layout.range;
        prolonged_from(self.transfer(fine_level), &coarse, fine_window)
    }

    fn is_singular(&self) -> bool {
        self.sigma == 0.0 && !self.has_dirichlet
    }

    fn remove_mean(&self, level: usize, field: &mut Field) {
        let (layout, ghosts) = (self.levels[level].layout, self.levels[level].ghosts);
        let (sum, weights) = self.weighted_sum(level, field);
        let mean = sum / weights;
        let (lo, hi) = layout.range[0];
        let dims = field.dims;
        let fs = SharedMut::new(&mut field.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = dims[0] * (j + dims[1] * k);
                for i in lo..=hi {
                    // SAFETY: each row task writes only its own row.
                    unsafe { fs.set(row + i, fs.get(row + i) - mean) };
                }
            },
        );
        wrap_periodic(field, &ghosts);
    }
}
