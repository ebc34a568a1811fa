//! The staggered (MAC) Cartesian grid.
//!
//! Cell $(i, j, k)$ spans $[x_{i-1}, x_i] \times [y_{j-1}, y_j] \times [z_{k-1}, z_k]$ in padded
//! indices, with the per-axis coordinates of `coordinates` (uniform, or stretched outside a core).
//! Pressure and every scalar live at cell centres; the velocity component $u_d$ lives on the faces
//! normal to axis $d$. Arrays are padded with one ghost layer on each side:
//!
//! * along a **cell-centred** axis, cell $i$ is stored at padded index $i + 1$ (ghosts $0$, $n+1$);
//! * along a **node-centred** axis (the component's own axis), face $i$ at $x_i$ is stored at
//!   padded index $i$, $0 \le i \le n$ (index $n+1$ is a ghost).
//!
//! So cell padded $c$ is bounded by faces padded $c-1$ and $c$, and the face padded $f$ lies
//! between cells padded $f$ and $f+1$.

mod adjacent;
mod boundary;
mod control_volumes;
mod coordinates;
mod field;
mod ghosts;
mod staggering;

pub use adjacent::adjacent_cells;
pub use boundary::{Boundary, BoundaryKind};
pub use control_volumes::ControlVolumes;
pub use coordinates::{geometric_ratio, geometric_widths, AxisCoordinates};
pub use field::Field;
pub use ghosts::{
    extrapolate_outflow, fill_strain_ghosts, fill_velocity_ghosts, fill_velocity_ghosts_with,
    wrap_periodic, WallGhost,
};
pub use staggering::{Centring, Layout};

/// Uniform coordinates for `cells` cells of size `spacing` from the origin.
pub fn uniform_axes(cells: [usize; 3], spacing: [f64; 3]) -> [AxisCoordinates; 3] {
    std::array::from_fn(|a| AxisCoordinates::uniform(cells[a], spacing[a], 0.0))
}

/// Axis names for messages.
pub const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// A Cartesian grid with a boundary condition on each of its six faces: uniform, or a uniform
/// core with cells growing geometrically outside it (`AxisCoordinates`).
///
/// `spacing` and `origin` describe the core's lattice: inside the core, face $i$ lies at
/// `origin + i * spacing` (on a uniform axis, everywhere). The immersed boundary's kernels use
/// that lattice and must stay in the core; everything else asks the grid for positions, widths
/// and spans by padded index.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Number of cells along x, y, z.
    pub cells: [usize; 3],
    /// Cell size of the uniform core along each axis [m].
    pub spacing: [f64; 3],
    /// Where face 0 of the core's lattice lies [m]: the domain's lower corner on a uniform axis.
    pub origin: [f64; 3],
    /// `boundaries[axis][side]`, side 0 = lower (min), 1 = upper (max).
    pub boundaries: [[Boundary; 2]; 3],
    /// The cell coordinates of each axis.
    pub axes: [AxisCoordinates; 3],
    /// The velocity at which the grid translates through the lab [m/s]: zero for a grid at
    /// rest, the sphere's for a grid that follows one (`particles::frame`). Velocities,
    /// boundary values and positions on the grid are the lab's; what moves with the grid is
    /// the place they are measured at, so advection carries $\mathbf u - \mathbf V$
    /// (`fluid::advection`) and the CFL bound counts the speeds relative to it.
    pub velocity: [f64; 3],
}

impl Grid {
    /// A uniform grid of `cells` cells of size `spacing` from the corner `origin`.
    pub fn uniform(
        cells: [usize; 3],
        spacing: [f64; 3],
        origin: [f64; 3],
        boundaries: [[Boundary; 2]; 3],
    ) -> Self {
        Grid {
            cells,
            spacing,
            origin,
            boundaries,
            axes: std::array::from_fn(|a| {
                AxisCoordinates::uniform(cells[a], spacing[a], origin[a])
            }),
            velocity: [0.0; 3],
        }
    }

    /// A grid from the coordinates of each axis.
    pub fn from_axes(axes: [AxisCoordinates; 3], boundaries: [[Boundary; 2]; 3]) -> Self {
        let spacing = std::array::from_fn(|a| axes[a].width(axes[a].core.0));
        let origin = std::array::from_fn(|a| {
            let first = axes[a].core.0;
            axes[a].face(first - 1) - (first - 1) as f64 * spacing[a]
        });
        Grid {
            cells: std::array::from_fn(|a| axes[a].cells()),
            spacing,
            origin,
            boundaries,
            axes,
            velocity: [0.0; 3],
        }
    }

    /// Total number of cells.
    pub fn cell_count(&self) -> usize {
        self.cells.iter().product()
    }

    /// Whether `axis` is periodic (both sides are, by validation).
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.boundaries[axis][0].kind() == BoundaryKind::Periodic
    }

    /// The velocity of the free stream [m/s]: that of the free-stream faces when there are some
    /// and they all give the same one.
    pub fn free_stream(&self) -> Option<[f64; 3]> {
        let mut streams = self.boundaries.iter().flatten().filter_map(|b| match b {
            Boundary::FreeStream { velocity } => Some(*velocity),
            _ => None,
        });
        let first = streams.next()?;
        streams.all(|v| v == first).then_some(first)
    }

    /// Whether every axis is uniform.
    pub fn is_uniform(&self) -> bool {
        self.axes.iter().all(|a| a.uniform)
    }

    /// Volume of one cell of the core [m³].
    pub fn cell_volume(&self) -> f64 {
        self.spacing.iter().product()
    }

    /// The domain's volume [m³] (on a uniform grid, the cell's times the cell count, as ever).
    pub fn domain_volume(&self) -> f64 {
        if self.is_uniform() {
            self.cell_volume() * self.cell_count() as f64
        } else {
            (0..3).map(|a| self.length(a)).product()
        }
    }

    /// Position along `axis` of the face (cell vertex) at padded index `i` [m].
    pub fn face(&self, axis: usize, i: usize) -> f64 {
        self.axes[axis].face(i)
    }

    /// Position along `axis` of the centre of the cell at padded index `i` [m].
    pub fn centre(&self, axis: usize, i: usize) -> f64 {
        self.axes[axis].centre(i)
    }

    /// The domain's lower end along `axis` [m].
    pub fn lower(&self, axis: usize) -> f64 {
        self.axes[axis].face(0)
    }

    /// The domain's extent along `axis` [m].
    pub fn length(&self, axis: usize) -> f64 {
        self.axes[axis].length
    }

    /// The core's extent along `axis`: its lower and upper faces [m].
    pub fn core_bounds(&self, axis: usize) -> (f64, f64) {
        let (first, last) = self.axes[axis].core;
        (self.face(axis, first - 1), self.face(axis, last))
    }

    /// The padded index of the cell along `axis` that holds the coordinate `x`: wrapped along a
    /// periodic axis, clamped to the domain along the others.
    pub fn cell_holding(&self, axis: usize, x: f64) -> usize {
        let n = self.cells[axis];
        let (lower, length) = (self.lower(axis), self.length(axis));
        let x = if self.is_periodic(axis) {
            lower + (x - lower).rem_euclid(length)
        } else {
            x
        };
        let faces = &self.axes[axis];
        // The first face above x, among faces 1..=n.
        let above = (1..=n).find(|&f| faces.face(f) > x).unwrap_or(n);
        above.max(1)
    }

    /// Physical coordinates of the cell vertices along `axis` (n + 1 values).
    pub fn vertex_coordinates(&self, axis: usize) -> Vec<f64> {
        (0..=self.cells[axis]).map(|i| self.face(axis, i)).collect()
    }

    /// Layout of the pressure (and every cell-centred scalar).
    pub fn cell_layout(&self) -> Layout {
        Layout::cell_centred(self)
    }

    /// Layout of velocity component `component` (0 = u, 1 = v, 2 = w).
    pub fn face_layout(&self, component: usize) -> Layout {
        Layout::face_centred(self, component)
    }
}
