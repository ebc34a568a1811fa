//! The variable-coefficient diffusion operator
//!
//! $$A x = \sigma x - \sum_a \partial_a (k_a\, \partial_a x)$$
//!
//! on one staggered layout, with its multigrid hierarchy. Along axis $a$ the row of point $p$
//! reads $\big[k^+_a (x_{p+1} - x_p)/\delta^+ - k^-_a (x_p - x_{p-1})/\delta^-\big]/\ell_p$
//! ($[\dots]/h_a^2$ on a uniform axis), where $k^\pm_a$ is the coefficient on the link between
//! $p$ and its neighbour, $\delta^\pm$ the distance to it and $\ell_p$ the point's control
//! length (a cell's width, or a node's span between the centres on either side). A link lies
//! between its two points: on a node (cell face) between two cell-centred points, in a cell between two
//! node-centred ones. Boundary rows close the stencil as the viscous ghosts do: a no-slip wall
//! half a cell away (`Dirichlet` on a cell-centred axis) has the odd ghost $x_0 = -x_1$, so the
//! wall link adds $2k_w/h^2$ to the diagonal; a free-slip wall (`Neumann`) has no flux; a wall
//! node (`Dirichlet` on a node-centred axis) is held at zero and is not an unknown; an outflow
//! face's node (`Neumann` on a node-centred axis) is not an unknown either, and no flux passes
//! between it and the last unknown. The rows are stored multiplied by the control volume $V_p$
//! (relative to the first unknown's, exactly 1 on a uniform grid), which makes the matrix
//! symmetric on a stretched grid too, and positive definite for $\sigma > 0$ or with a
//! Dirichlet side; residuals and smoothing divide it out again, so the equation solved is the
//! row above.
//!
//! Coarse levels follow the hierarchy's semi-coarsening (`hierarchy`: on a stretched axis the
//! core's cells pair first) and are re-discretised on their own coordinates with coarsened
//! coefficients: along the link direction the fine links in series, combined harmonically with
//! the weights of the restriction of the link's location (on a uniform axis nodes
//! $\tfrac14, \tfrac12, \tfrac14$, cells $\tfrac12, \tfrac12$; on a stretched one the lengths
//! they cover, [`coarsen`]), which is exact for a layered medium; across it the links in
//! parallel, combined arithmetically. This keeps the coarse operators faithful at viscosity
//! contrasts of $10^6$, where plain averaging lets the stiff regions short-circuit the soft
//! ones. A stretched grid's hierarchy stops at the first level of at most 512 cells, which is
//! factored: below it the pairs grow very uneven (33.7 h beside 7.5 h) and the re-discretised
//! operator misses a jump of $10^6$ by enough to make the V-cycle diverge.
//! Smoothing is red-black Gauss–Seidel, its colour order reversed on the way up, so that a
//! V-cycle from zero is a symmetric preconditioner.

use super::hierarchy::{coarsening_sequence, AxisMerge};
use super::multigrid::{MultigridOperator, SweepOrder, Window};
use super::stencil::{apply_transfer, AxisBc};
use super::transfer::{reached_by, span_within, AxisTransfer};
use crate::grid::{wrap_periodic, AxisCoordinates, Centring, Field, Layout};
use crate::parallel::{for_each_point, for_each_row, max_rows, sum_points, SharedMut};

/// One level: the raw link coefficients and the assembled stencil.
#[derive(Debug, Clone)]
struct Level {
    layout: Layout,
    /// Periodic axes of more than one point (the others drop out of the stencil).
    ghosts: Layout,
    axes: [AxisCoordinates; 3],
    /// Per axis and padded index, the metric factors $1/(\delta^\pm_i \ell_i)$ of the links to
    /// the upper and lower neighbours (exactly $1/h^2$ on a uniform axis).
    metric_plus: [Vec<f64>; 3],
    metric_minus: [Vec<f64>; 3],
    /// The control volume $V_p$ relative to the first unknown's, on a level with a stretched
    /// axis (absent where it is 1 everywhere).
    volume: Option<Field>,
    /// $k_a$ at the link locations along each axis.
    coefficients: [Field; 3],
    /// $V_p k^+_a/(\delta^+ \ell_p)$ at each unknown (zero where the neighbour is not an
    /// unknown), and the diagonal likewise times $V_p$.
    plus: [Field; 3],
    diagonal: Field,
    /// How the cells of each axis are merged on the way to the next coarser level.
    merged_below: Option<[AxisMerge; 3]>,
    to_coarser: Option<[AxisTransfer; 3]>,
    /// Prolongation from the next coarser level, per axis: the coarse taps of each fine index
    /// (the second absent where the correction has one tap), and at every point the weight of
    /// the first tap (the second has one minus it).
    prolong_taps: [Vec<[Option<usize>; 2]>; 3],
    prolong_weight: [Field; 3],
}

/// $\sigma x - \nabla\cdot(k \nabla x)$ on a layout; coefficients are set on the finest level and
/// [`DiffusionOperator::assemble`] propagates them down.
#[derive(Debug, Clone)]
pub struct DiffusionOperator {
    levels: Vec<Level>,
    bc: [[AxisBc; 2]; 3],
    sigma: f64,
    has_dirichlet: bool,
    /// The Cholesky factor of the coarsest level (absent when it is singular).
    coarsest: Option<DenseCholesky>,
}

/// A dense Cholesky factor $L L^{\mathsf T}$ of the coarsest level's matrix, over its unknowns
/// in linear-index order. The coarsest level of a uniform grid has at most $7^3$ unknowns, and
/// Gauss–Seidel alone cannot solve it when a stiff region is tied to the walls only by soft
/// links (its slowest mode then converges at a rate $1 - k_\text{soft}/k_\text{stiff}$). A
/// stretched grid's may hold more (its coarsening stops where nothing can be merged): above
/// [`DENSE_UNKNOWNS`] it is swept instead.
#[derive(Debug, Clone)]
struct DenseCholesky {
    /// Linear indices of the unknowns.
    points: Vec<usize>,
    /// Row-major lower factor.
    lower: Vec<f64>,
}

/// The most unknowns the coarsest level is factored with (a 32 MB factor).
const DENSE_UNKNOWNS: usize = 2000;

/// A stretched grid's hierarchy stops at the first level of at most this many cells (its
/// factor 2 MB, its factorisation 45 Mflop per assembly), [`DiffusionOperator::new`].
const STRETCHED_COARSEST_CELLS: usize = 512;

impl DenseCholesky {
    /// Factors the level's (volume-weighted) matrix; `None` if it is not positive definite or
    /// has more than [`DENSE_UNKNOWNS`] unknowns.
    fn new(level: &Level) -> Option<Self> {
        if level.layout.unknowns() > DENSE_UNKNOWNS {
            return None;
        }
        let dims = level.diagonal.dims;
        let s = [1, dims[0], dims[0] * dims[1]];
        let mut points = Vec::new();
        let layout = &level.layout;
        for k in layout.range[2].0..=layout.range[2].1 {
            for j in layout.range[1].0..=layout.range[1].1 {
                for i in layout.range[0].0..=layout.range[0].1 {
                    points.push(level.diagonal.index(i, j, k));
                }
            }
        }
        let m = points.len();
        let position = |n: usize| points.binary_search(&n).ok();
        let mut a = vec![0.0; m * m];
        for (row, &n) in points.iter().enumerate() {
            a[row * m + row] += level.diagonal.data[n];
            for (plus, stride) in level.plus.iter().zip(s) {
                // The neighbour may be a periodic ghost: map it to its image.
                for (neighbour, weight) in [
                    (n + stride, plus.data[n]),
                    (n - stride, plus.data[n - stride]),
                ] {
                    if weight == 0.0 {
                        continue;
                    }
                    let image = periodic_image(neighbour, dims, &layout.periodic);
                    if let Some(col) = position(image) {
                        a[row * m + col] -= weight;
                    }
                }
            }
        }
        for j in 0..m {
            let mut d = a[j * m + j];
            for p in 0..j {
                d -= a[j * m + p] * a[j * m + p];
            }
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            let d = d.sqrt();
            a[j * m + j] = d;
            for i in j + 1..m {
                let mut v = a[i * m + j];
                for p in 0..j {
                    v -= a[i * m + p] * a[j * m + p];
                }
                a[i * m + j] = v / d;
            }
        }
        Some(DenseCholesky { points, lower: a })
    }

    /// Solves the level's volume-weighted system for the right-hand side `b` of the unweighted
    /// rows, with the level's control volumes `volume` (absent: all 1).
    fn solve(&self, x: &mut Field, b: &Field, volume: Option<&Field>) {
        let m = self.points.len();
        let l = &self.lower;
        let mut y: Vec<f64> = self
            .points
            .iter()
            .map(|&n| volume.map_or(b.data[n], |v| v.data[n] * b.data[n]))
            .collect();
        for i in 0..m {
            for p in 0..i {
                y[i] -= l[i * m + p] * y[p];
            }
            y[i] /= l[i * m + i];
        }
        for i in (0..m).rev() {
            for p in i + 1..m {
                y[i] -= l[p * m + i] * y[p];
            }
            y[i] /= l[i * m + i];
        }
        for (&n, v) in self.points.iter().zip(y) {
            x.data[n] = v;
        }
    }
}

/// The unknown that a padded linear index stands for (periodic ghosts map to their images).
fn periodic_image(n: usize, dims: [usize; 3], periodic: &[bool; 3]) -> usize {
    let mut index = [
        n % dims[0],
        (n / dims[0]) % dims[1],
        n / (dims[0] * dims[1]),
    ];
    for a in 0..3 {
        let cells = dims[a] - 2;
        if periodic[a] {
            if index[a] == 0 {
                index[a] = cells;
            } else if index[a] == cells + 1 {
                index[a] = 1;
            }
        }
    }
    index[0] + dims[0] * (index[1] + dims[1] * index[2])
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

/// The control length $\ell_i$ of the point at padded index `i` along `axis` (a cell's width, a
/// node's span between the centres on either side) and the distance $\delta^+_i$ to its upper
/// neighbour (a span between centres, a cell's width between nodes).
fn length_and_distance(axis: &AxisCoordinates, centring: Centring, i: usize) -> (f64, f64) {
    let distance = match centring {
        Centring::Cell => axis.span(i),
        Centring::Node => axis.width((i + 1).min(axis.cells() + 1)),
    };
    (axis.control_length(centring, i), distance)
}

/// The metric factor $1/(\delta\,\ell_i)$ of each padded point's link to its upper (`side` 1)
/// or lower (`side` 0) neighbour: $1/h^2$, computed as such, on a uniform axis. The lower link
/// of point $i$ spans $\delta^+_{i-1}$; at a no-slip wall half a cell from a centre that is the
/// span to the mirrored ghost, twice the wall distance, which the wall weight 2 of the linear
/// ghost then halves.
fn link_metric(axis: &AxisCoordinates, centring: Centring, side: usize) -> Vec<f64> {
    let n = axis.cells();
    if axis.uniform {
        let h = axis.width(1);
        return vec![1.0 / (h * h); n + 2];
    }
    (0..n + 2)
        .map(|i| {
            let (length, _) = length_and_distance(axis, centring, i);
            let neighbour = if side == 1 { i } else { i.max(1) - 1 };
            let (_, distance) = length_and_distance(axis, centring, neighbour);
            1.0 / (distance * length)
        })
        .collect()
}

/// The control volumes of a level's points relative to the first unknown's, or `None` when every
/// axis is uniform (all 1).
fn control_volumes(axes: &[AxisCoordinates; 3], layout: &Layout) -> Option<Field> {
    if axes.iter().all(|a| a.uniform) {
        return None;
    }
    let relative: [Vec<f64>; 3] = std::array::from_fn(|a| {
        let n = axes[a].cells();
        let length = |i: usize| length_and_distance(&axes[a], layout.centring[a], i).0;
        let reference = length(layout.range[a].0);
        (0..n + 2).map(|i| length(i) / reference).collect()
    });
    let mut volume = Field::zeros(layout.cells);
    let dims = volume.dims;
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let n = volume.index(i, j, k);
                volume.data[n] = relative[0][i] * relative[1][j] * relative[2][k];
            }
        }
    }
    Some(volume)
}

impl DiffusionOperator {
    /// The hierarchy for `layout` on the coordinates `axes` (uniform or stretched); all
    /// coefficients zero.
    pub fn new(layout: Layout, axes: &[AxisCoordinates; 3], bc: [[AxisBc; 2]; 3]) -> Self {
        let mut sequence = coarsening_sequence(axes, layout.periodic);
        if !axes.iter().all(|a| a.uniform) {
            // The stretched hierarchy's last levels pair cells of very different widths (a
            // core cell of 8 h with a stretched one of 9.1 h, then 33.7 h beside 7.5 h), where
            // the re-discretised operator misses a jump of the coefficient by enough to make
            // the V-cycle diverge at a contrast of 10⁶: stop at the first level small enough
            // to factor, and solve it exactly.
            if let Some(last) = sequence
                .iter()
                .position(|g| g.cells().iter().product::<usize>() <= STRETCHED_COARSEST_CELLS)
            {
                sequence.truncate(last + 1);
            }
        }
        let count = sequence.len();
        let levels = (0..count)
            .map(|l| {
                let geometry = &sequence[l];
                let cells = geometry.cells();
                let level_layout = Layout::new(cells, layout.centring, layout.periodic);
                let below = sequence.get(l + 1);
                let zero = || std::array::from_fn(|_| Field::zeros(cells));
                let has_coarser = l + 1 < count;
                Level {
                    layout: level_layout,
                    ghosts: Layout::new(
                        cells,
                        layout.centring,
                        std::array::from_fn(|a| layout.periodic[a] && cells[a] > 1),
                    ),
                    metric_plus: std::array::from_fn(|a| {
                        link_metric(&geometry.axes[a], layout.centring[a], 1)
                    }),
                    metric_minus: std::array::from_fn(|a| {
                        link_metric(&geometry.axes[a], layout.centring[a], 0)
                    }),
                    volume: control_volumes(&geometry.axes, &level_layout),
                    axes: geometry.axes.clone(),
                    coefficients: zero(),
                    plus: zero(),
                    diagonal: Field::zeros(cells),
                    merged_below: below.map(|coarse| coarse.merged_from_above.clone()),
                    to_coarser: below.map(|coarse| {
                        std::array::from_fn(|a| {
                            AxisTransfer::new(
                                &geometry.axes[a],
                                &coarse.axes[a],
                                &coarse.merged_from_above[a],
                                layout.centring[a],
                                bc[a],
                            )
                        })
                    }),
                    prolong_taps: std::array::from_fn(|_| Vec::new()),
                    prolong_weight: if has_coarser {
                        zero()
                    } else {
                        std::array::from_fn(|_| Field::zeros([0; 3]))
                    },
                }
            })
            .collect();
        DiffusionOperator {
            levels,
            bc,
            sigma: 0.0,
            has_dirichlet: bc.iter().flatten().any(|&b| b == AxisBc::Dirichlet),
            coarsest: None,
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
                    .chain(&l.prolong_weight)
                    .chain(std::iter::once(&l.diagonal))
                    .map(Field::bytes)
                    .sum::<usize>()
            })
            .sum()
    }

    /// $\max |x_p / A_{pp}|$ over the finest unknowns, $A_{pp}$ the unweighted row's diagonal: a
    /// residual expressed as the correction a Jacobi step would make.
    pub fn max_scaled(&self, x: &Field) -> f64 {
        let level = &self.levels[0];
        let (lo, hi) = level.layout.range[0];
        max_rows(
            level.layout.rows_j(),
            level.layout.rows_k(),
            level.layout.unknowns(),
            |j, k| {
                let row = x.index(0, j, k);
                (row + lo..=row + hi)
                    .map(|n| match &level.volume {
                        Some(volume) => (x.data[n] * volume.data[n] / level.diagonal.data[n]).abs(),
                        None => (x.data[n] / level.diagonal.data[n]).abs(),
                    })
                    .fold(0.0, f64::max)
            },
        )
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
                    let merges = fine.merged_below.as_ref().expect("a coarser level");
                    let axes = [&fine.axes, &coarse.axes];
                    coarse.coefficients[a] =
                        coarsen(&fine.coefficients[a], merges, axes, link, a, periodic);
                }
            }
            let level = &mut self.levels[l];
            let wrap = Layout::new(level.layout.cells, level.layout.centring, periodic);
            for field in &mut level.coefficients {
                wrap_periodic(field, &wrap);
            }
            assemble_level(level, &self.bc, sigma);
        }
        self.coarsest = self.levels.last().and_then(DenseCholesky::new);
        for l in 0..self.levels.len() - 1 {
            self.tabulate_prolongation(l);
        }
    }

    /// Fills the prolongation taps and weights of `level` from its coefficients.
    fn tabulate_prolongation(&mut self, level: usize) {
        let layout = self.levels[level].layout;
        let dims = self.levels[level].diagonal.dims;
        let first_row = self.levels[level].diagonal.index(
            layout.range[0].0,
            layout.range[1].0,
            layout.range[2].0,
        );
        for a in 0..3 {
            let s = self.levels[level].diagonal.stride(a);
            let (lo, hi) = layout.range[a];
            let representative = first_row - lo * s;
            let table: Vec<[Option<usize>; 2]> = (0..dims[a])
                .map(|i| {
                    if i < lo || i > hi {
                        return [None, None];
                    }
                    let taps = self.resistance_taps(level, a, i, representative + i * s);
                    let present: Vec<usize> =
                        taps.iter().filter(|t| t.1 != 0.0).map(|t| t.0).collect();
                    [present.first().copied(), present.get(1).copied()]
                })
                .collect();
            let mut weights = std::mem::replace(
                &mut self.levels[level].prolong_weight[a],
                Field::zeros([0; 3]),
            );
            let out = SharedMut::new(&mut weights.data);
            let this = &*self;
            for_each_point(dims, layout.range, |n| {
                let i = (n / s) % dims[a];
                let taps = this.resistance_taps(level, a, i, n);
                let first = taps.iter().find(|t| t.1 != 0.0).map_or(0.0, |t| t.1);
                // SAFETY: every point is written by exactly one task.
                unsafe { out.set(n, first) };
            });
            self.levels[level].prolong_weight[a] = weights;
            self.levels[level].prolong_taps[a] = table;
        }
    }

    fn half_sweep(&self, level: usize, window: &Window, x: &mut Field, b: &Field, colour: usize) {
        let lv = &self.levels[level];
        let layout = &lv.layout.within(window);
        let (lo, hi) = layout.range[0];
        let s = [1, x.dims[0], x.dims[0] * x.dims[1]];
        let xs = SharedMut::new(&mut x.data);
        let [px, py, pz] = [&lv.plus[0].data, &lv.plus[1].data, &lv.plus[2].data];
        let diagonal = &lv.diagonal.data;
        let volume = lv.volume.as_ref().map(|v| v.data.as_slice());
        let [sx, sy, sz] = s;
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
                        let source = match volume {
                            Some(volume) => volume[n] * b.data[n],
                            None => b.data[n],
                        };
                        let sum = source
                            + px[n] * xs.get(n + sx)
                            + px[n - sx] * xs.get(n - sx)
                            + py[n] * xs.get(n + sy)
                            + py[n - sy] * xs.get(n - sy)
                            + pz[n] * xs.get(n + sz)
                            + pz[n - sz] * xs.get(n - sz);
                        xs.set(n, sum / diagonal[n]);
                    }
                }
            },
        );
        wrap_periodic(x, &lv.ghosts);
    }

    /// The coarse indices and weights along `axis` of the correction at fine index `i` (linear
    /// index `n`). Along a coarsened axis the weights make the prolonged correction piecewise
    /// linear in the *resistance* $\int dx/k$ between the two nearest coarse points, the exact
    /// interpolant of $\partial_a(k\,\partial_a e) = 0$: across a jump of $k$ the correction
    /// bends where the flux stays continuous, instead of leaking the soft side's slope into the
    /// stiff side (where linear interpolation leaves residuals $10^6$ times too large). For
    /// constant $k$ these are the linear weights, in the real distances on a stretched axis. A
    /// point whose cell was not merged is its own coarse point; a tap on a wall is dropped (zero
    /// correction), a tap beyond a free-slip wall folds onto the near point.
    fn resistance_taps(
        &self,
        fine_level: usize,
        axis: usize,
        i: usize,
        n: usize,
    ) -> [(usize, f64); 2] {
        let lv = &self.levels[fine_level];
        let layout = &lv.layout;
        let merge = match &lv.merged_below {
            Some(merges) if merges[axis].merges() => &merges[axis],
            _ => return [(i, 1.0), (i, 0.0)],
        };
        let fine = &lv.axes[axis];
        let nf = layout.cells[axis];
        let nc = merge.first.len() - 2;
        let periodic = layout.periodic[axis];
        // Merged pairs counted across a periodic seam by their images.
        let count = |c: usize| match (periodic, c) {
            (true, 0) => merge.count[nc],
            (true, c) if c == nc + 1 => merge.count[1],
            _ => merge.count[c],
        };
        let k = &lv.coefficients[axis];
        let stride = k.stride(axis);
        // The link coefficient at padded link index `m` along the axis, for this point's row.
        let link = |m: isize| -> f64 {
            let m = if periodic {
                (m + nf as isize - 1).rem_euclid(nf as isize) + 1
            } else {
                m.clamp(0, nf as isize + 1)
            };
            k.data[n - i * stride + m as usize * stride]
        };
        // Distances inside fine cell `j` from its lower face to its centre and from its centre
        // to its upper face, a span between centres and a cell's width: in units of the cell
        // on a uniform axis (only their ratios count), so that uniform grids keep the weights
        // they always had, bit for bit.
        let uniform = fine.uniform;
        let below_centre = |j: usize| {
            if uniform {
                0.5
            } else {
                fine.fraction(j) * fine.width(j)
            }
        };
        let above_centre = |j: usize| {
            if uniform {
                0.5
            } else {
                (1.0 - fine.fraction(j)) * fine.width(j)
            }
        };
        let span = |f: usize| if uniform { 1.0 } else { fine.span(f) };
        let width = |j: usize| if uniform { 1.0 } else { fine.width(j) };
        let wrap = |c: usize| {
            if c == 0 {
                nc
            } else if c == nc + 1 {
                1
            } else {
                c
            }
        };
        // The coarse cell holding fine cell i.
        let c = merge.first.partition_point(|&f| f <= i).max(1) - 1;
        let i_s = i as isize;
        match layout.centring[axis] {
            Centring::Cell => {
                if count(c) == 1 {
                    return [(c, 1.0), (c, 0.0)];
                }
                // A pair's coarse point is the face between its halves; the far coarse point is
                // the next pair's middle face, or the centre of an unmerged neighbour.
                let lower_half = i == merge.first[c];
                let (r_near, r_far, far, side) = if lower_half {
                    let beyond = if count(c - 1) == 2 {
                        below_centre(i - 1) / link(i_s - 2)
                    } else {
                        0.0
                    };
                    (
                        above_centre(i) / link(i_s),
                        span(i - 1) / link(i_s - 1) + beyond,
                        c - 1,
                        0,
                    )
                } else {
                    let beyond = if count(c + 1) == 2 {
                        above_centre(i + 1) / link(i_s + 1)
                    } else {
                        0.0
                    };
                    (
                        below_centre(i) / link(i_s - 1),
                        span(i) / link(i_s) + beyond,
                        c + 1,
                        1,
                    )
                };
                let beyond = !periodic && (far == 0 || far == nc + 1);
                if beyond {
                    // Only the wall's part of the cell lies between the point and the wall.
                    let r_wall = if side == 0 {
                        below_centre(i) / link(i_s - 1)
                    } else {
                        above_centre(i) / link(i_s)
                    };
                    return match self.bc[axis][side] {
                        AxisBc::Dirichlet => [(c, r_wall / (r_near + r_wall)), (c, 0.0)],
                        _ => [(c, 1.0), (c, 0.0)],
                    };
                }
                let total = r_near + r_far;
                [(c, r_far / total), (wrap(far), r_near / total)]
            }
            Centring::Node => {
                // Fine node i is face i, the upper face of fine cell i.
                if count(c) == 1 || i == merge.first[c] + 1 {
                    return [(c, 1.0), (c, 0.0)];
                }
                let (left, right) = (c - 1, c);
                let (r_left, r_right) = (width(i) / link(i_s), width(i + 1) / link(i_s + 1));
                let total = r_left + r_right;
                let mut taps = [(left, r_right / total), (right, r_left / total)];
                for (tap, node) in taps.iter_mut().zip([left, right]) {
                    if periodic {
                        tap.0 = wrap(node);
                    } else if node == 0 || node == nc {
                        *tap = (1, 0.0);
                    }
                }
                taps
            }
        }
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
    let (metric_plus, metric_minus) = (&level.metric_plus, &level.metric_minus);
    let volume = level.volume.as_ref();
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
                    (Centring::Node, AxisBc::Neumann) => 0.0,
                    (Centring::Node, _) => 1.0,
                };
                let (m_plus, m_minus) = (metric_plus[a][index], metric_minus[a][index]);
                diagonal += k_minus * m_minus * if boundary_minus { wall_weight(0) } else { 1.0 };
                diagonal += k_plus * m_plus * if boundary_plus { wall_weight(1) } else { 1.0 };
                if !boundary_plus {
                    plus = k_plus * m_plus;
                }
            }
            // The volume-weighted (symmetric) row: V_p times the row of the module doc.
            if let Some(volume) = volume {
                plus *= volume.data[n];
            }
            // SAFETY: every point is written by exactly one task.
            unsafe { plus_out[a].set(n, plus) };
        }
        if let Some(volume) = volume {
            diagonal *= volume.data[n];
        }
        // SAFETY: as above.
        unsafe { diag_out.set(n, diagonal) };
    });
    for field in &mut level.plus {
        wrap_periodic(field, &level.ghosts);
    }
}

/// The coefficients of the next coarser level: along each merged axis $b$, restricted with the
/// weights of the link location's centring, harmonically along the link direction `axis`,
/// arithmetically across it. A coarse cell's links are its fine cells' in proportion to their
/// widths. A coarse node's link spans the two coarse centres on either side; on a uniform axis
/// halved whole its fine links are the coincident node's (½) and its neighbours' (¼ each),
/// renormalised at a wall, and on a stretched axis each fine node's link counts with the length
/// of its own span between fine centres that lies between the coarse centres (which is the
/// same on a uniform axis). Series resistances and parallel conductances are both exact for
/// a layered medium that way.
fn coarsen(
    fine: &Field,
    merges: &[AxisMerge; 3],
    [fine_axes, coarse_axes]: [&[AxisCoordinates; 3]; 2],
    link: [Centring; 3],
    axis: usize,
    periodic: [bool; 3],
) -> Field {
    let mut current = fine.clone();
    for b in (0..3).filter(|&b| merges[b].merges()) {
        let (merge, coordinates, coarse_axis) = (&merges[b], &fine_axes[b], &coarse_axes[b]);
        let uniform = coordinates.uniform && coarse_axis.uniform;
        let harmonic = b == axis;
        let nf = current.dims[b] - 2;
        let nc = merge.first.len() - 2;
        let mut cells: [usize; 3] = std::array::from_fn(|a| current.dims[a] - 2);
        cells[b] = nc;
        let mut next = Field::zeros(cells);
        let (fs, cs) = (current.stride(b), next.stride(b));
        // Merged pairs counted across a periodic seam by their images.
        let count = |c: usize| match (periodic[b], c) {
            (true, 0) => merge.count[nc],
            (true, c) if c == nc + 1 => merge.count[1],
            _ => merge.count[c],
        };
        // Taps (fine index, weight) of coarse index c along b, tabulated once per axis.
        let taps_of = |c: usize| -> Vec<(usize, f64)> {
            let candidates: Vec<(isize, f64)> = match link[b] {
                Centring::Node if !uniform => {
                    // The fine spans [centre f, centre f + 1] between the coarse centres.
                    let (lower, upper) = (
                        coarse_axis.centre(c),
                        coarse_axis.centre((c + 1).min(nc + 1)),
                    );
                    let coincident = merge.first[c] + merge.count[c] - 1;
                    (coincident.saturating_sub(1)..=(coincident + 1).min(nf + 1))
                        .map(|f| {
                            let from = coordinates.centre(f).max(lower);
                            let to = coordinates.centre((f + 1).min(nf + 1)).min(upper);
                            (f as isize, (to - from).max(0.0))
                        })
                        .filter(|&(_, w)| w > 0.0)
                        .collect()
                }
                Centring::Node => {
                    let coincident = (merge.first[c] + merge.count[c] - 1) as isize;
                    let mut taps = vec![(coincident, 0.5)];
                    if count(c) == 2 {
                        taps.push((coincident - 1, 0.25));
                    }
                    if c <= nc && count(c + 1) == 2 {
                        taps.push((coincident + 1, 0.25));
                    }
                    taps
                }
                Centring::Cell => (merge.first[c]..merge.first[c] + merge.count[c])
                    .map(|i| (i as isize, coordinates.width(i)))
                    .collect(),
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
        let table: Vec<Vec<(usize, f64)>> = (0..nc + 2).map(taps_of).collect();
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
                1.0 / table[c]
                    .iter()
                    .map(|&(i, w)| w / source.data[fine_base + i * fs])
                    .sum::<f64>()
            } else {
                table[c]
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
        wrap_periodic(x, &lv.ghosts);
        let layout = &lv.layout.within(window);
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
                let [px, py, pz] = [&lv.plus[0].data, &lv.plus[1].data, &lv.plus[2].data];
                let [sx, sy, sz] = s;
                let d = &x.data;
                let volume = lv.volume.as_ref().map(|v| v.data.as_slice());
                for n in row + lo..=row + hi {
                    let source = match volume {
                        Some(volume) => volume[n] * b.data[n],
                        None => b.data[n],
                    };
                    let mut value = source - lv.diagonal.data[n] * d[n]
                        + px[n] * d[n + sx]
                        + px[n - sx] * d[n - sx]
                        + py[n] * d[n + sy]
                        + py[n - sy] * d[n - sy]
                        + pz[n] * d[n + sz]
                        + pz[n - sz] * d[n - sz];
                    if let Some(volume) = volume {
                        value /= volume[n];
                    }
                    largest = largest.max(value.abs());
                    // SAFETY: each row task writes only its own row.
                    unsafe { rs.set(n, value) };
                }
                largest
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
        if let Some(factor) = &self.coarsest {
            factor.solve(x, b, self.levels[level].volume.as_ref());
            wrap_periodic(x, &self.levels[level].ghosts);
            return;
        }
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

    fn restrict_within(
        &self,
        fine_level: usize,
        coarse_window: &Window,
        fine: &Field,
        coarse: &mut Field,
    ) {
        let t = self.transfer(fine_level);
        let layout = &self.levels[fine_level + 1].layout.within(coarse_window);
        apply_transfer(
            fine,
            coarse,
            layout,
            [&t[0].restrict, &t[1].restrict, &t[2].restrict],
            false,
        );
    }

    fn prolong_add_within(
        &self,
        fine_level: usize,
        fine_window: &Window,
        coarse: &Field,
        fine: &mut Field,
    ) {
        let lv = &self.levels[fine_level];
        let layout = lv.layout.within(fine_window);
        let dims = fine.dims;
        let fs = SharedMut::new(&mut fine.data);
        for_each_point(dims, layout.range, |n| {
            let index = [
                n % dims[0],
                (n / dims[0]) % dims[1],
                n / (dims[0] * dims[1]),
            ];
            let taps: [[(usize, f64); 2]; 3] = std::array::from_fn(|a| {
                let w = lv.prolong_weight[a].data[n];
                match lv.prolong_taps[a][index[a]] {
                    [Some(first), Some(second)] => [(first, w), (second, 1.0 - w)],
                    [Some(first), None] => [(first, w), (first, 0.0)],
                    _ => [(1, 0.0), (1, 0.0)],
                }
            });
            let mut correction = 0.0;
            for &(ci, wi) in &taps[0] {
                for &(cj, wj) in &taps[1] {
                    for &(ck, wk) in &taps[2] {
                        let weight = wi * wj * wk;
                        if weight != 0.0 {
                            correction += weight * coarse.at(ci, cj, ck);
                        }
                    }
                }
            }
            // SAFETY: every point is written by exactly one task.
            unsafe { fs.set(n, fs.get(n) + correction) };
        });
        wrap_periodic(fine, &lv.ghosts);
    }

    fn coarse_window(&self, fine_level: usize, fine_window: &Window) -> Window {
        let coarse = self.levels[fine_level + 1].layout.range;
        reached_by(self.transfer(fine_level), &coarse, fine_window)
    }

    fn prolong_reach(&self, fine_level: usize, fine_window: &Window) -> Window {
        let taps = &self.levels[fine_level].prolong_taps;
        let coarse = self.levels[fine_level + 1].layout.range;
        std::array::from_fn(|a| {
            let (lo, hi) = fine_window[a];
            span_within(
                taps[a][lo..=hi].iter().flatten().flatten().copied(),
                coarse[a],
            )
        })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::uniform_axes;
    use crate::solvers::{Multigrid, MultigridSettings};

    /// V-cycle convergence factor on a cube of `n` cells, Dirichlet on y, periodic x and z,
    /// for a cell-centred layout with coefficient `k(y)` along every axis.
    fn factor(n: usize, k: impl Fn(f64) -> f64, sigma: f64) -> f64 {
        let layout = Layout::new([n; 3], [Centring::Cell; 3], [true, false, true]);
        let bc = [
            [AxisBc::Periodic; 2],
            [AxisBc::Dirichlet; 2],
            [AxisBc::Periodic; 2],
        ];
        let axes = uniform_axes(layout.cells, [1.0 / n as f64; 3]);
        factor_on(layout, &axes, bc, k, sigma)
    }

    /// V-cycle convergence factor of $\sigma x - \nabla\cdot(k\nabla x)$ on `layout` over
    /// `axes`, with coefficient `k(y)` along every axis and a random right-hand side.
    fn factor_on(
        layout: Layout,
        axes: &[AxisCoordinates; 3],
        bc: [[AxisBc; 2]; 3],
        k: impl Fn(f64) -> f64,
        sigma: f64,
    ) -> f64 {
        let mut op = DiffusionOperator::new(layout, axes, bc);
        let cells = layout.cells;
        for a in 0..3 {
            // Links along a lie where the points' centring along a is flipped.
            let link = link_centring(layout.centring, a);
            let field = op.coefficients_mut(a);
            for kk in 0..cells[2] + 2 {
                for j in 0..cells[1] + 2 {
                    for i in 0..cells[0] + 2 {
                        let y = match link[1] {
                            Centring::Node => axes[1].face(j),
                            Centring::Cell => axes[1].centre(j),
                        };
                        field.set(i, j, kk, k(y));
                    }
                }
            }
        }
        op.assemble(sigma);
        let mut mg = Multigrid::new(
            &op,
            MultigridSettings {
                max_cycles: 12,
                ..MultigridSettings::default()
            },
        );
        let mut b = Field::zeros(cells);
        let mut seed = 12345u64;
        for v in b.data.iter_mut() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *v = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        }
        let mut x = Field::zeros(cells);
        let stats = mg.solve(&op, &mut x, &mut b, 0.0);
        stats.convergence_factor()
    }

    /// A box of 32 cells per axis: a uniform core of 16 and 8 cells on either side growing by
    /// 1.1 each, walls on every face; the `centring` of a velocity component's layout.
    fn stretched_factor(centring: [Centring; 3], k: impl Fn(f64) -> f64) -> f64 {
        let axis = AxisCoordinates::stretched(0.0, 1.0 / 16.0, 16, [8, 8], [1.1, 1.1], false);
        let axes = [axis.clone(), axis.clone(), axis];
        let layout = Layout::new([32; 3], centring, [false; 3]);
        let bc = [[AxisBc::Dirichlet; 2]; 3];
        factor_on(layout, &axes, bc, k, 0.0)
    }

    #[test]
    fn constant_coefficient_v_cycle_reduces_the_residual_tenfold() {
        let rho = factor(32, |_| 1.0, 0.0);
        assert!(rho < 0.15, "factor {rho}");
    }

    #[test]
    fn layered_contrast_of_a_million_keeps_the_v_cycle_factor_below_a_quarter() {
        let rho = factor(32, |y| if (y - 0.5).abs() < 0.25 { 1e6 } else { 1.0 }, 0.0);
        println!("layered 1e6 factor {rho}");
        assert!(rho < 0.25, "factor {rho}");
    }

    /// A layered coefficient $k(y)$, $1$ outside the band $|y - y_0| < 0.25$ and `contrast`
    /// inside it.
    fn band(centre: f64, contrast: f64) -> impl Fn(f64) -> f64 {
        move |y| {
            if (y - centre).abs() < 0.25 {
                contrast
            } else {
                1.0
            }
        }
    }

    /// The centre of the stretched test box's uniform core (8 cells of 1.1-growth below it).
    const CORE_CENTRE: f64 = 1.286;

    /// The semi-coarsened hierarchy of a stretched grid (ratio 1.1) keeps the V-cycle factor of
    /// a uniform grid, for the cell-centred layout and for a velocity component's (node-centred
    /// along its own axis): with constant coefficients (uniform 32³ box with walls: 0.088 for
    /// both), a band of contrast 10² in the core and one of 10⁶ (the uniform grid's layered
    /// test, 0.25). Measured: 0.101 and 0.105; 0.116 and 0.119; 0.117 and 0.119. Without the
    /// stretched hierarchy's early stop the 10⁶ band gave 4.2 for the cell-centred layout.
    #[test]
    fn stretched_grid_v_cycle_factor_matches_the_uniform_grids() {
        let cell = [Centring::Cell; 3];
        let face = [Centring::Cell, Centring::Node, Centring::Cell];
        let figures = [
            stretched_factor(cell, |_| 1.0),
            stretched_factor(face, |_| 1.0),
            stretched_factor(cell, band(CORE_CENTRE, 1e2)),
            stretched_factor(face, band(CORE_CENTRE, 1e2)),
            stretched_factor(cell, band(CORE_CENTRE, 1e6)),
            stretched_factor(face, band(CORE_CENTRE, 1e6)),
        ];
        println!("stretched factors: constant {:.3} {:.3}, band 1e2 in the core {:.3} {:.3}, band 1e6 in the core {:.3} {:.3}", figures[0], figures[1], figures[2], figures[3], figures[4], figures[5]);
        assert!(figures[..4].iter().all(|&f| f < 0.15), "{figures:?}");
        assert!(figures[4..].iter().all(|&f| f < 0.25), "{figures:?}");
    }

    /// A band of 10⁶ whose edges fall inside cells, not on coarse faces, slows the V-cycle on
    /// a uniform grid too (0.085 and 0.099 become 0.350 and 0.369 with the band shifted by
    /// 0.03 of the box); across the stretched cells it costs at most half as much again.
    /// Measured: stretched cells 0.121 (cells) and 0.427 (face).
    #[test]
    fn a_misaligned_band_costs_a_stretched_grid_no_more_than_a_uniform_one() {
        let cell = [Centring::Cell; 3];
        let face = [Centring::Cell, Centring::Node, Centring::Cell];
        let walls = [[AxisBc::Dirichlet; 2]; 3];
        let uniform = uniform_axes([32; 3], [1.0 / 32.0; 3]);
        let shifted = band(0.53, 1e6);
        let figures = [cell, face].map(|centring| {
            let layout = Layout::new([32; 3], centring, [false; 3]);
            let on_uniform = factor_on(layout, &uniform, walls, &shifted, 0.0);
            let on_stretched = stretched_factor(centring, band(0.5, 1e6));
            (on_uniform, on_stretched)
        });
        println!(
            "misaligned band 1e6: uniform {:.3} {:.3}, stretched cells {:.3} {:.3}",
            figures[0].0, figures[1].0, figures[0].1, figures[1].1
        );
        assert!(
            figures.iter().all(|&(u, s)| s < 1.5 * u.max(0.1)),
            "{figures:?}"
        );
    }
}
