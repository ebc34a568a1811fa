//! The variable-coefficient diffusion operator
//!
//! $$A x = \sigma x - \sum_a \partial_a (k_a\, \partial_a x)$$
//!
//! on one staggered layout, with its multigrid hierarchy. Along axis $a$ the row of point $p$
//! reads $\big[k^+_a (x_{p+1} - x_p) - k^-_a (x_p - x_{p-1})\big]/h_a^2$, where $k^\pm_a$ is the
//! coefficient on the link between $p$ and its neighbour. A link lies halfway between its two
//! points: on a node (cell face) between two cell-centred points, in a cell between two
//! node-centred ones. Boundary rows close the stencil as the viscous ghosts do: a no-slip wall
//! half a cell away (`Dirichlet` on a cell-centred axis) has the odd ghost $x_0 = -x_1$, so the
//! wall link adds $2k_w/h^2$ to the diagonal; a free-slip wall (`Neumann`) has no flux; a wall
//! node (`Dirichlet` on a node-centred axis) is held at zero and is not an unknown. The matrix is
//! symmetric, and positive definite for $\sigma > 0$ or with a Dirichlet side.
//!
//! Coarse levels are re-discretised with coarsened coefficients: along the link direction the
//! fine links in series, combined harmonically with the weights of the restriction of the link's
//! location (nodes $\tfrac14, \tfrac12, \tfrac14$, cells $\tfrac12, \tfrac12$), which is exact
//! for a layered medium; across it the links in parallel, combined arithmetically. This keeps the
//! coarse operators faithful at viscosity contrasts of $10^6$, where plain averaging lets the
//! stiff regions short-circuit the soft ones. Smoothing is red-black Gauss–Seidel, its colour
//! order reversed on the way up, so that a V-cycle from zero is a symmetric preconditioner.

use super::hierarchy::coarsening_sequence;
use super::multigrid::{MultigridOperator, SweepOrder};
use super::stencil::{apply_transfer, AxisBc};
use super::transfer::AxisTransfer;
use crate::grid::{wrap_periodic, Centring, Field, Layout};
use crate::parallel::{for_each_point, for_each_row, max_rows, sum_points, SharedMut};

/// One level: the raw link coefficients and the assembled stencil.
#[derive(Debug, Clone)]
struct Level {
    layout: Layout,
    /// Periodic axes of more than one point (the others drop out of the stencil).
    ghosts: Layout,
    spacing: [f64; 3],
    /// $k_a$ at the link locations along each axis.
    coefficients: [Field; 3],
    /// $k^+_a/h_a^2$ at each unknown (zero where the neighbour is not an unknown).
    plus: [Field; 3],
    diagonal: Field,
    /// Axes halved on the way to the next coarser level.
    halved_below: [bool; 3],
    to_coarser: Option<[AxisTransfer; 3]>,
}

/// $\sigma x - \nabla\cdot(k \nabla x)$ on a layout; coefficients are set on the finest level and
/// [`DiffusionOperator::assemble`] propagates them down.
#[derive(Debug, Clone)]
pub struct DiffusionOperator {
    levels: Vec<Level>,
    bc: [[AxisBc; 2]; 3],
    sigma: f64,
    has_dirichlet: bool,
}

/// Where the links along `axis` lie, for points of `centring`.
fn link_centring(centring: [Centring; 3], axis: usize) -> [Centring; 3] {
    let mut link = centring;
    link[axis] = match centring[axis] {
        Centring::Cell => Centring::Node,
        Centring::Node => Centring::Cell,
    };
    link
}

impl DiffusionOperator {
    /// The hierarchy for `layout` with cell sizes `spacing`; all coefficients zero.
    pub fn new(layout: Layout, spacing: [f64; 3], bc: [[AxisBc; 2]; 3]) -> Self {
        let sequence = coarsening_sequence(layout.cells, spacing, layout.periodic);
        let count = sequence.len();
        let levels = (0..count)
            .map(|l| {
                let (cells, h, _) = sequence[l];
                let level_layout = Layout::new(cells, layout.centring, layout.periodic);
                let halved_below = if l + 1 < count {
                    sequence[l + 1].2
                } else {
                    [false; 3]
                };
                let zero = || std::array::from_fn(|_| Field::zeros(cells));
                Level {
                    layout: level_layout,
                    ghosts: Layout::new(
                        cells,
                        layout.centring,
                        std::array::from_fn(|a| layout.periodic[a] && cells[a] > 1),
                    ),
                    spacing: h,
                    coefficients: zero(),
                    plus: zero(),
                    diagonal: Field::zeros(cells),
                    halved_below,
                    to_coarser: (l + 1 < count).then(|| {
                        std::array::from_fn(|a| {
                            AxisTransfer::new(cells[a], halved_below[a], layout.centring[a], bc[a])
                        })
                    }),
                }
            })
            .collect();
        DiffusionOperator {
            levels,
            bc,
            sigma: 0.0,
            has_dirichlet: bc.iter().flatten().any(|&b| b == AxisBc::Dirichlet),
        }
    }

    /// The finest layout.
    pub fn layout(&self) -> &Layout {
        &self.levels[0].layout
    }

    /// Bytes of storage.
    pub fn bytes(&self) -> usize {
        self.levels
            .iter()
            .map(|l| {
                l.coefficients
                    .iter()
                    .chain(&l.plus)
                    .chain(std::iter::once(&l.diagonal))
                    .map(Field::bytes)
                    .sum::<usize>()
            })
            .sum()
    }

    /// The finest-level coefficient field of `axis`, to be filled at the link locations
    /// (every link that touches an unknown, walls included).
    pub fn coefficients_mut(&mut self, axis: usize) -> &mut Field {
        &mut self.levels[0].coefficients[axis]
    }

    /// Coarsens the coefficients through the hierarchy and assembles every level with `sigma`.
    pub fn assemble(&mut self, sigma: f64) {
        self.sigma = sigma;
        let periodic = self.levels[0].layout.periodic;
        for l in 0..self.levels.len() {
            if l > 0 {
                let (fine, coarse) = self.levels.split_at_mut(l);
                let fine = &fine[l - 1];
                let coarse = &mut coarse[0];
                for a in 0..3 {
                    let link = link_centring(fine.layout.centring, a);
                    coarse.coefficients[a] =
                        coarsen(&fine.coefficients[a], fine.halved_below, link, a, periodic);
                }
            }
            let level = &mut self.levels[l];
            let wrap = Layout::new(level.layout.cells, level.layout.centring, periodic);
            for field in &mut level.coefficients {
                wrap_periodic(field, &wrap);
            }
            assemble_level(level, &self.bc, sigma);
        }
    }

    fn half_sweep(&self, level: usize, x: &mut Field, b: &Field, colour: usize) {
        let lv = &self.levels[level];
        let layout = &lv.layout;
        let (lo, hi) = layout.range[0];
        let s = [1, x.dims[0], x.dims[0] * x.dims[1]];
        let xs = SharedMut::new(&mut x.data);
        let (plus, diagonal) = (&lv.plus, &lv.diagonal.data);
        for_each_row(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = b.index(0, j, k);
                let first = lo + (lo + j + k + colour) % 2;
                for i in (first..=hi).step_by(2) {
                    let n = row + i;
                    // SAFETY: n has `colour`, its six neighbours the other colour (periodic axes
                    // have even counts or drop out), and only `colour` points are written now.
                    unsafe {
                        let mut sum = b.data[n];
                        for a in 0..3 {
                            let p = &plus[a].data;
                            sum += p[n] * xs.get(n + s[a]) + p[n - s[a]] * xs.get(n - s[a]);
                        }
                        xs.set(n, sum / diagonal[n]);
                    }
                }
            },
        );
        wrap_periodic(x, &lv.ghosts);
    }

    fn transfer(&self, fine_level: usize) -> &[AxisTransfer; 3] {
        self.levels[fine_level]
            .to_coarser
            .as_ref()
            .expect("a coarser level")
    }
}

/// The plus links and the diagonal of one level from its coefficients.
fn assemble_level(level: &mut Level, bc: &[[AxisBc; 2]; 3], sigma: f64) {
    let layout = level.layout;
    let dims = level.diagonal.dims;
    let s = [1, dims[0], dims[0] * dims[1]];
    let inv_h2 = level.spacing.map(|h| 1.0 / (h * h));
    let active: [bool; 3] = std::array::from_fn(|a| !(layout.periodic[a] && layout.cells[a] == 1));
    let plus_out: [SharedMut; 3] = {
        let [p0, p1, p2] = &mut level.plus;
        [
            SharedMut::new(&mut p0.data),
            SharedMut::new(&mut p1.data),
            SharedMut::new(&mut p2.data),
        ]
    };
    let diag_out = SharedMut::new(&mut level.diagonal.data);
    let k = &level.coefficients;
    let range = layout.range;
    for_each_point(dims, range, |n| {
        let mut diagonal = sigma;
        for a in 0..3 {
            let mut plus = 0.0;
            if active[a] {
                let index = (n / s[a]) % dims[a];
                let (k_minus, k_plus) = match layout.centring[a] {
                    Centring::Cell => (k[a].data[n - s[a]], k[a].data[n]),
                    Centring::Node => (k[a].data[n], k[a].data[n + s[a]]),
                };
                let boundary_minus = !layout.periodic[a] && index == range[a].0;
                let boundary_plus = !layout.periodic[a] && index == range[a].1;
                let wall_weight = |side: usize| match (layout.centring[a], bc[a][side]) {
                    (Centring::Cell, AxisBc::Dirichlet) => 2.0,
                    (Centring::Cell, _) => 0.0,
                    (Centring::Node, _) => 1.0,
                };
                diagonal += k_minus * inv_h2[a] * if boundary_minus { wall_weight(0) } else { 1.0 };
                diagonal += k_plus * inv_h2[a] * if boundary_plus { wall_weight(1) } else { 1.0 };
                if !boundary_plus {
                    plus = k_plus * inv_h2[a];
                }
            }
            // SAFETY: every point is written by exactly one task.
            unsafe { plus_out[a].set(n, plus) };
        }
        // SAFETY: as above.
        unsafe { diag_out.set(n, diagonal) };
    });
    for field in &mut level.plus {
        wrap_periodic(field, &level.ghosts);
    }
}

/// The coefficients of the next coarser level: along each halved axis $b$, restricted with the
/// weights of the link location's centring, harmonically along the link direction `axis`,
/// arithmetically across it.
fn coarsen(
    fine: &Field,
    halved: [bool; 3],
    link: [Centring; 3],
    axis: usize,
    periodic: [bool; 3],
) -> Field {
    let mut current = fine.clone();
    for b in (0..3).filter(|&b| halved[b]) {
        let harmonic = b == axis;
        let nf = current.dims[b] - 2;
        let nc = nf / 2;
        let mut cells: [usize; 3] = std::array::from_fn(|a| current.dims[a] - 2);
        cells[b] = nc;
        let mut next = Field::zeros(cells);
        let (fs, cs) = (current.stride(b), next.stride(b));
        // Taps (fine index, weight) of coarse index c along b.
        let taps = |c: usize| -> Vec<(usize, f64)> {
            let candidates: Vec<(isize, f64)> = match link[b] {
                Centring::Node => vec![
                    (2 * c as isize - 1, 0.25),
                    (2 * c as isize, 0.5),
                    (2 * c as isize + 1, 0.25),
                ],
                Centring::Cell => vec![(2 * c as isize - 1, 0.5), (2 * c as isize, 0.5)],
            };
            let upper = if periodic[b] { nf + 1 } else { nf } as isize;
            let kept: Vec<(usize, f64)> = candidates
                .into_iter()
                .filter(|&(i, _)| i >= 0 && i <= upper)
                .map(|(i, w)| (i as usize, w))
                .collect();
            let total: f64 = kept.iter().map(|t| t.1).sum();
            kept.into_iter().map(|(i, w)| (i, w / total)).collect()
        };
        let (first, last) = match (link[b], periodic[b]) {
            (Centring::Node, false) => (0, nc),
            _ => (1, nc),
        };
        let dims = next.dims;
        let mut box_ = [(0, dims[0] - 1), (0, dims[1] - 1), (0, dims[2] - 1)];
        box_[b] = (first, last);
        let out = SharedMut::new(&mut next.data);
        let source = &current;
        for_each_point(dims, box_, |n| {
            let c = (n / cs) % dims[b];
            // The same point with index 0 along b, in the fine array.
            let mut fine_base = n - c * cs;
            // Other axes keep their indices; rebuild the fine linear index.
            fine_base = rebase(fine_base, dims, source.dims);
            let value = if harmonic {
                1.0 / taps(c)
                    .iter()
                    .map(|&(i, w)| w / source.data[fine_base + i * fs])
                    .sum::<f64>()
            } else {
                taps(c)
                    .iter()
                    .map(|&(i, w)| w * source.data[fine_base + i * fs])
                    .sum()
            };
            // SAFETY: every point is written by exactly one task.
            unsafe { out.set(n, value) };
        });
        let wrap = Layout::new(cells, link, periodic);
        wrap_periodic(&mut next, &wrap);
        current = next;
    }
    current
}

/// The linear index in an array of `to` dims of the point with linear index `n` in `from` dims
/// (the coordinates must fit both).
fn rebase(n: usize, from: [usize; 3], to: [usize; 3]) -> usize {
    let i = n % from[0];
    let j = (n / from[0]) % from[1];
    let k = n / (from[0] * from[1]);
    i + to[0] * (j + to[1] * k)
}

impl MultigridOperator for DiffusionOperator {
    fn levels(&self) -> usize {
        self.levels.len()
    }

    fn cells(&self, level: usize) -> [usize; 3] {
        self.levels[level].layout.cells
    }

    fn residual(&self, level: usize, x: &mut Field, b: &Field, r: &mut Field) -> f64 {
        let lv = &self.levels[level];
        wrap_periodic(x, &lv.ghosts);
        let layout = &lv.layout;
        let (lo, hi) = layout.range[0];
        let s = [1, x.dims[0], x.dims[0] * x.dims[1]];
        let rs = SharedMut::new(&mut r.data);
        let x = &*x;
        max_rows(
            layout.rows_j(),
            layout.rows_k(),
            layout.unknowns(),
            |j, k| {
                let row = b.index(0, j, k);
                let mut largest = 0.0f64;
                for n in row + lo..=row + hi {
                    let mut value = b.data[n] - lv.diagonal.data[n] * x.data[n];
                    for a in 0..3 {
                        let p = &lv.plus[a].data;
                        value += p[n] * x.data[n + s[a]] + p[n - s[a]] * x.data[n - s[a]];
                    }
                    largest = largest.max(value.abs());
                    // SAFETY: each row task writes only its own row.
                    unsafe { rs.set(n, value) };
                }
                largest
            },
        )
    }

    fn smooth(&self, level: usize, x: &mut Field, b: &Field, sweeps: usize, order: SweepOrder) {
        wrap_periodic(x, &self.levels[level].ghosts);
        let colours = match order {
            SweepOrder::Forward => [0, 1],
            SweepOrder::Reverse => [1, 0],
        };
        for _ in 0..sweeps {
            for colour in colours {
                self.half_sweep(level, x, b, colour);
            }
        }
    }

    fn solve_coarsest(&self, x: &mut Field, b: &Field) {
        let level = self.levels.len() - 1;
        let longest = *self.levels[level].layout.cells.iter().max().unwrap_or(&1);
        let pairs = (2 * longest * longest).clamp(10, 1000);
        for _ in 0..pairs {
            self.smooth(level, x, b, 1, SweepOrder::Forward);
            self.smooth(level, x, b, 1, SweepOrder::Reverse);
        }
        if self.is_singular() {
            self.remove_mean(level, x);
        }
    }

    fn restrict(&self, fine_level: usize, fine: &Field, coarse: &mut Field) {
        let t = self.transfer(fine_level);
        let layout = &self.levels[fine_level + 1].layout;
        apply_transfer(
            fine,
            coarse,
            layout,
            [&t[0].restrict, &t[1].restrict, &t[2].restrict],
            false,
        );
    }

    fn prolong_add(&self, fine_level: usize, coarse: &Field, fine: &mut Field) {
        let t = self.transfer(fine_level);
        let layout = &self.levels[fine_level].layout;
        apply_transfer(
            coarse,
            fine,
            layout,
            [&t[0].prolong, &t[1].prolong, &t[2].prolong],
            true,
        );
        wrap_periodic(fine, &self.levels[fine_level].ghosts);
    }

    fn is_singular(&self) -> bool {
        self.sigma == 0.0 && !self.has_dirichlet
    }

    fn remove_mean(&self, level: usize, field: &mut Field) {
        let lv = &self.levels[level];
        let dims = field.dims;
        let mean =
            sum_points(dims, lv.layout.range, |n| field.data[n]) / lv.layout.unknowns() as f64;
        let fs = SharedMut::new(&mut field.data);
        // SAFETY: every point is written by exactly one task.
        for_each_point(dims, lv.layout.range, |n| unsafe {
            fs.set(n, fs.get(n) - mean)
        });
        wrap_periodic(field, &lv.ghosts);
    }
}
