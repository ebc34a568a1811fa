//! The discrete rate of strain $\mathbf D = \tfrac12(\nabla\mathbf u + \nabla\mathbf u^{\mathsf T})$
//! on the MAC grid, and its magnitude $\dot\gamma = \sqrt{2\,\mathbf D:\mathbf D}$.
//!
//! Each component lives where its differences are centred:
//!
//! * the normal rates at cell centres, $D_{cc} = (u_c|_{c+} - u_c|_{c-})/w_c$ ($w$ the cell's
//!   width);
//! * the shear rates on the cell edges parallel to the third axis $t$,
//!   $D_{ab} = \tfrac12\left(\delta_a u_b/s_a + \delta_b u_a/s_b\right)$ ($s$ the span between the
//!   centres either side), node-centred along $a$ and $b$ (edge `t` holds the pair $a, b \ne t$).
//!
//! Wall ghosts are those of `grid::fill_velocity_ghosts` (linear: $u_g = 2u_w - u_1$), so the
//! shear rate on a no-slip wall is $2(u_1 - u_w)/h$: the same closure the coupled viscous
//! operator uses, which makes $\boldsymbol\tau = 2\mu\mathbf D$ *the* discrete stress of the
//! momentum equation. $\dot\gamma$ is needed where $\mu$ is: at a centre the shear rates are
//! averages of the four surrounding edges; on an edge the normal rates are averages of the four
//! surrounding centres and the other two shear rates averages of the four nearest edges of their
//! kind.

use crate::grid::{fill_strain_ghosts, Centring, Field, Grid, Layout};
use crate::parallel::{
    for_each_indexed_point, for_each_point, IndexBox, SharedMut, PARALLEL_THRESHOLD,
};
use rayon::prelude::*;

/// The axes $(a, b)$ of the shear rate held on the edges along `t`.
pub const fn edge_axes(t: usize) -> (usize, usize) {
    match t {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The layout of the edges along `t`: node-centred along the other two axes.
pub fn edge_layout(grid: &Grid, t: usize) -> Layout {
    let centring = std::array::from_fn(|a| {
        if a == t {
            Centring::Cell
        } else {
            Centring::Node
        }
    });
    Layout::new(
        grid.cells,
        centring,
        std::array::from_fn(|a| grid.is_periodic(a)),
    )
}

/// The padded indices where edges along `t` are computed: every node $0..=n$ along the two
/// node axes (walls included), cells $1..=n$ along `t`.
pub fn edge_box(grid: &Grid, t: usize) -> IndexBox {
    std::array::from_fn(|a| {
        if a == t {
            (1, grid.cells[a])
        } else {
            (0, grid.cells[a])
        }
    })
}

/// The cell centres $1..=n$.
pub fn centre_box(grid: &Grid) -> IndexBox {
    grid.cells.map(|n| (1, n))
}

/// A scalar held both at the cell centres and on the three kinds of edges (an apparent viscosity,
/// a strain-rate magnitude).
#[derive(Debug, Clone)]
pub struct StaggeredScalar {
    pub centre: Field,
    /// On the edges along `t`.
    pub edges: [Field; 3],
}

impl StaggeredScalar {
    pub fn new(grid: &Grid) -> Self {
        StaggeredScalar {
            centre: Field::zeros(grid.cells),
            edges: std::array::from_fn(|_| Field::zeros(grid.cells)),
        }
    }

    pub fn bytes(&self) -> usize {
        self.centre.bytes() + self.edges.iter().map(Field::bytes).sum::<usize>()
    }

    /// Applies `map` to every value (ghosts included).
    pub fn map_in_place(&mut self, map: impl Fn(f64) -> f64 + Sync) {
        for field in std::iter::once(&mut self.centre).chain(self.edges.iter_mut()) {
            if field.data.len() >= PARALLEL_THRESHOLD {
                field.data.par_iter_mut().for_each(|v| *v = map(*v));
            } else {
                field.data.iter_mut().for_each(|v| *v = map(*v));
            }
        }
    }
}

/// The strain-rate components of one velocity field.
#[derive(Debug, Clone)]
pub struct StrainRate {
    /// $D_{cc}$ at cell centres, $c = 0, 1, 2$ [1/s].
    pub normal: [Field; 3],
    /// $D_{ab}$ on the edges along $t$ (`shear[t]`, see [`edge_axes`]) [1/s].
    pub shear: [Field; 3],
}

impl StrainRate {
    pub fn new(grid: &Grid) -> Self {
        let zero = || std::array::from_fn(|_| Field::zeros(grid.cells));
        StrainRate {
            normal: zero(),
            shear: zero(),
        }
    }

    pub fn bytes(&self) -> usize {
        self.normal
            .iter()
            .chain(&self.shear)
            .map(Field::bytes)
            .sum()
    }

    /// Computes every component from `velocity`, whose ghosts must be filled.
    pub fn compute(&mut self, grid: &Grid, velocity: &[Field; 3]) {
        self.compute_components(grid, velocity, None);
        let cell_layout = grid.cell_layout();
        for field in &mut self.normal {
            fill_strain_ghosts(grid, field, &cell_layout);
        }
        for (t, field) in self.shear.iter_mut().enumerate() {
            fill_strain_ghosts(grid, field, &edge_layout(grid, t));
        }
    }

    /// The components without their ghosts, each multiplied by `weight` where given (with
    /// $2\nu$ this is the kinematic stress $\boldsymbol\tau/\rho$ the momentum equation needs).
    pub fn compute_components(
        &mut self,
        grid: &Grid,
        velocity: &[Field; 3],
        weight: Option<&StaggeredScalar>,
    ) {
        let dims = velocity[0].dims;
        let stride = [1, dims[0], dims[0] * dims[1]];
        let axes = &grid.axes;
        for (c, out) in self.normal.iter_mut().enumerate() {
            let (u, s) = (&velocity[c].data, stride[c]);
            let w = weight.map(|w| &w.centre.data);
            let os = SharedMut::new(&mut out.data);
            // SAFETY: every point is written by exactly one task.
            for_each_indexed_point(dims, centre_box(grid), |n, index| unsafe {
                let factor = w.map_or(1.0, |w| w[n]);
                let scale = axes[c].inverse_width(index[c]);
                os.set(n, (u[n] - u[n - s]) * scale * factor)
            });
        }
        for (t, out) in self.shear.iter_mut().enumerate() {
            let (a, b) = edge_axes(t);
            let (ua, ub) = (&velocity[a].data, &velocity[b].data);
            let (sa, sb) = (stride[a], stride[b]);
            let w = weight.map(|w| &w.edges[t].data);
            let os = SharedMut::new(&mut out.data);
            // SAFETY: as above.
            for_each_indexed_point(dims, edge_box(grid, t), |n, index| unsafe {
                let factor = w.map_or(1.0, |w| w[n]);
                // Half the inverse spans between the centres on either side of the edge.
                let (ha, hb) = (
                    0.5 * axes[a].inverse_span(index[a]),
                    0.5 * axes[b].inverse_span(index[b]),
                );
                os.set(
                    n,
                    ((ub[n + sa] - ub[n]) * ha + (ua[n + sb] - ua[n]) * hb) * factor,
                )
            });
        }
    }

    /// $\dot\gamma$ at the centres and on the edges; needs [`StrainRate::compute`].
    pub fn magnitude(&self, grid: &Grid, out: &mut StaggeredScalar) {
        self.magnitude_at_centres(grid, &mut out.centre);
        for (t, edges) in out.edges.iter_mut().enumerate() {
            self.magnitude_at_edges(grid, t, edges);
        }
    }

    /// $\dot\gamma$ at the cell centres; needs [`StrainRate::compute`].
    pub fn magnitude_at_centres(&self, grid: &Grid, out: &mut Field) {
        let dims = out.dims;
        let stride = [1, dims[0], dims[0] * dims[1]];
        let os = SharedMut::new(&mut out.data);
        for_each_point(dims, centre_box(grid), |n| {
            let mut sum = 0.0;
            for c in 0..3 {
                let d = self.normal[c].data[n];
                sum += 2.0 * d * d;
            }
            for t in 0..3 {
                let (a, b) = edge_axes(t);
                let e = &self.shear[t].data;
                let (sa, sb) = (stride[a], stride[b]);
                let d = 0.25 * (e[n] + e[n - sa] + e[n - sb] + e[n - sa - sb]);
                sum += 4.0 * d * d;
            }
            // SAFETY: every point is written by exactly one task.
            unsafe { os.set(n, sum.sqrt()) };
        });
    }

    /// $\dot\gamma$ on the edges along `t`; needs [`StrainRate::compute`].
    pub fn magnitude_at_edges(&self, grid: &Grid, t: usize, out: &mut Field) {
        let dims = out.dims;
        let stride = [1, dims[0], dims[0] * dims[1]];
        let (a, b) = edge_axes(t);
        let (sa, sb, st) = (stride[a], stride[b], stride[t]);
        let os = SharedMut::new(&mut out.data);
        let average4 = |f: &Field, n: usize, p: usize, q: usize| {
            0.25 * (f.data[n] + f.data[n + p] + f.data[n + q] + f.data[n + p + q])
        };
        let average4_minus = |f: &Field, n: usize, p: usize, q: usize| {
            0.25 * (f.data[n] + f.data[n + p] + f.data[n - q] + f.data[n + p - q])
        };
        for_each_point(dims, edge_box(grid, t), |n| {
            let own = self.shear[t].data[n];
            let mut sum = 4.0 * own * own;
            for c in 0..3 {
                let d = average4(&self.normal[c], n, sa, sb);
                sum += 2.0 * d * d;
            }
            // D_at on the edges along b (node along a and t): cells J, J+1 along b, nodes
            // k-1, k along t; D_bt on the edges along a likewise.
            let d_at = average4_minus(&self.shear[b], n, sb, st);
            let d_bt = average4_minus(&self.shear[a], n, sa, st);
            sum += 4.0 * (d_at * d_at + d_bt * d_bt);
            // SAFETY: every point is written by exactly one task.
            unsafe { os.set(n, sum.sqrt()) };
        });
    }
}
