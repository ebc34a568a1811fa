//! The staggered (MAC) Cartesian grid.
//!
//! Cell $(i, j, k)$, $0 \le i < n_x$, spans $[x_0 + i h_x, x_0 + (i+1) h_x]$ (likewise in $y, z$).
//! Pressure and every scalar live at cell centres; the velocity component $u_d$ lives on the faces
//! normal to axis $d$. Arrays are padded with one ghost layer on each side:
//!
//! * along a **cell-centred** axis, cell $i$ is stored at padded index $i + 1$ (ghosts $0$, $n+1$);
//! * along a **node-centred** axis (the component's own axis), face $i$ at $x_0 + i h$ is stored at
//!   padded index $i$, $0 \le i \le n$ (index $n+1$ is a ghost).
//!
//! So cell padded $c$ is bounded by faces padded $c-1$ and $c$, and the face padded $f$ lies
//! between cells padded $f$ and $f+1$.

mod adjacent;
mod boundary;
mod field;
mod ghosts;
mod staggering;

pub use adjacent::adjacent_cells;
pub use boundary::{Boundary, BoundaryKind};
pub use field::Field;
pub use ghosts::{
    fill_strain_ghosts, fill_velocity_ghosts, fill_velocity_ghosts_with, wrap_periodic, WallGhost,
};
pub use staggering::{Centring, Layout};

/// Axis names for messages.
pub const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// A uniform Cartesian grid with a boundary condition on each of its six faces.
///
/// The spacing is stored per axis, and positions are asked of the grid (`face`, `centre`), so
/// that a stretched grid can replace it later without changing its users.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Number of cells along x, y, z.
    pub cells: [usize; 3],
    /// Cell size along each axis [m].
    pub spacing: [f64; 3],
    /// Position of the domain's lower corner [m].
    pub origin: [f64; 3],
    /// `boundaries[axis][side]`, side 0 = lower (min), 1 = upper (max).
    pub boundaries: [[Boundary; 2]; 3],
}

impl Grid {
    /// Total number of cells.
    pub fn cell_count(&self) -> usize {
        self.cells.iter().product()
    }

    /// Whether `axis` is periodic (both sides are, by validation).
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.boundaries[axis][0].kind() == BoundaryKind::Periodic
    }

    /// Volume of one cell [m³].
    pub fn cell_volume(&self) -> f64 {
        self.spacing.iter().product()
    }

    /// Position along `axis` of the face (cell vertex) at padded index `i` [m].
    pub fn face(&self, axis: usize, i: usize) -> f64 {
        self.origin[axis] + i as f64 * self.spacing[axis]
    }

    /// Position along `axis` of the centre of the cell at padded index `i` [m].
    pub fn centre(&self, axis: usize, i: usize) -> f64 {
        self.origin[axis] + (i as f64 - 0.5) * self.spacing[axis]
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
