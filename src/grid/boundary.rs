//! Boundary conditions on the faces of the domain.
//!
//! * `Periodic`: the opposite face is the same face; both sides of an axis must be periodic.
//! * `Wall { velocity }`: no-slip, $\mathbf{u} = \mathbf{u}_w$, with $\mathbf{u}_w$ tangential
//!   (a wall does not move through itself); pressure has $\partial p / \partial n = 0$.
//! * `FreeSlip`: $u_n = 0$ and $\partial u_t / \partial n = 0$ (zero shear stress).

/// A face's boundary condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    Periodic,
    Wall { velocity: [f64; 3] },
    FreeSlip,
}

/// The kind of a boundary, without its data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryKind {
    Periodic,
    Wall,
    FreeSlip,
}

impl Boundary {
    pub fn kind(&self) -> BoundaryKind {
        match self {
            Boundary::Periodic => BoundaryKind::Periodic,
            Boundary::Wall { .. } => BoundaryKind::Wall,
            Boundary::FreeSlip => BoundaryKind::FreeSlip,
        }
    }

    /// The wall velocity (zero for anything but a moving wall).
    pub fn velocity(&self) -> [f64; 3] {
        match self {
            Boundary::Wall { velocity } => *velocity,
            _ => [0.0; 3],
        }
    }

    /// The name used in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Boundary::Periodic => "periodic",
            Boundary::Wall { .. } => "wall",
            Boundary::FreeSlip => "free-slip",
        }
    }
}
