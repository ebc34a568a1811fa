//! Boundary conditions on the faces of the domain.
//!
//! * `Periodic`: the opposite face is the same face; both sides of an axis must be periodic.
//! * `Wall { velocity }`: no-slip, $\mathbf{u} = \mathbf{u}_w$, with $\mathbf{u}_w$ tangential
//!   (a wall does not move through itself); pressure has $\partial p / \partial n = 0$.
//! * `FreeSlip`: $u_n = 0$ and $\partial u_t / \partial n = 0$ (zero shear stress).
//! * `FreeStream { velocity }`: a far-field face where the fluid moves at the given velocity,
//!   $\mathbf u = \mathbf U_\infty$, normal component included (an inflow face, or a lateral
//!   face parallel to the stream); pressure has $\partial p/\partial n = 0$.
//! * `Outflow`: a far-field face the fluid leaves through, $\partial \mathbf u/\partial n = 0$
//!   and the reference pressure $p = 0$ on it; its normal velocity is extrapolated before the
//!   projection and then corrected by it, so mass leaves exactly as it must.

/// A face's boundary condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    Periodic,
    Wall { velocity: [f64; 3] },
    FreeSlip,
    FreeStream { velocity: [f64; 3] },
    Outflow,
}

/// The kind of a boundary, without its data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryKind {
    Periodic,
    Wall,
    FreeSlip,
    FreeStream,
    Outflow,
}

impl Boundary {
    pub fn kind(&self) -> BoundaryKind {
        match self {
            Boundary::Periodic => BoundaryKind::Periodic,
            Boundary::Wall { .. } => BoundaryKind::Wall,
            Boundary::FreeSlip => BoundaryKind::FreeSlip,
            Boundary::FreeStream { .. } => BoundaryKind::FreeStream,
            Boundary::Outflow => BoundaryKind::Outflow,
        }
    }

    /// Whether the face is a solid wall (no-slip or free-slip) that spheres can touch and
    /// films form against; far-field faces are not.
    pub fn is_solid(&self) -> bool {
        matches!(self, Boundary::Wall { .. } | Boundary::FreeSlip)
    }

    /// Whether the velocity is given on the face (a no-slip wall or a free stream).
    pub fn is_dirichlet(&self) -> bool {
        matches!(self, Boundary::Wall { .. } | Boundary::FreeStream { .. })
    }

    /// The face's given velocity (a wall's or the free stream's; zero for the others).
    pub fn velocity(&self) -> [f64; 3] {
        match self {
            Boundary::Wall { velocity } | Boundary::FreeStream { velocity } => *velocity,
            _ => [0.0; 3],
        }
    }

    /// The name used in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Boundary::Periodic => "periodic",
            Boundary::Wall { .. } => "wall",
            Boundary::FreeSlip => "free-slip",
            Boundary::FreeStream { .. } => "free-stream",
            Boundary::Outflow => "outflow",
        }
    }
}
