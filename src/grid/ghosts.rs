//! Ghost values of the velocity, for advection, strain rates and stresses.
//!
//! Periodic axes copy the opposite layer: ghost $0 \leftarrow n$, ghost $n+1 \leftarrow 1$.
//! At a wall the normal component is zero on the boundary face; a tangential component gets the
//! quadratic no-slip ghost, on a uniform axis $u_g = (8u_w - 6u_1 + u_2)/3$, exact for parabolas,
//! so that $(u_1 - u_g)/h$ is the second-order wall shear rate $(9u_1 - u_2 - 8u_w)/(3h)$ (the
//! closure of `solvers::stencil` too; on a stretched axis the same parabola at the mirrored
//! centre, [`quadratic_ghost_weights`]), or the free-slip ghost $u_g = u_1$. A free-stream face
//! is a wall moving with the stream, its normal velocity included; an outflow face has the
//! zero-gradient ghosts $u_g = u_1$ and keeps the normal velocity the projection gave it. A *correction* of a coupled
//! viscous solve takes the linear ghost $u_g = -u_1$ instead ([`WallGhost::Linear`]), which keeps
//! that operator symmetric. Advection reads the ghosts only multiplied by a zero normal velocity.

use super::{AxisCoordinates, Boundary, Centring, Field, Grid};

/// The no-slip ghost of a tangential velocity component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallGhost {
    /// $u_g = (8u_w - 6u_1 + u_2)/3$: second-order wall shear.
    Quadratic,
    /// $u_g = 2u_w - u_1$: a symmetric operator.
    Linear,
}

/// Fills the ghost layers (and the wall faces) of the three velocity components, with the
/// quadratic no-slip ghost.
pub fn fill_velocity_ghosts(grid: &Grid, velocity: &mut [Field; 3]) {
    fill_velocity_ghosts_with(grid, velocity, WallGhost::Quadratic);
}

/// Fills the ghost layers with the given no-slip closure.
pub fn fill_velocity_ghosts_with(grid: &Grid, velocity: &mut [Field; 3], closure: WallGhost) {
    for (component, field) in velocity.iter_mut().enumerate() {
        let layout = grid.face_layout(component);
        wrap_periodic(field, &layout);
        for axis in 0..3 {
            let n = grid.cells[axis];
            for side in 0..2 {
                let boundary = grid.boundaries[axis][side];
                match (boundary, layout.centring[axis]) {
                    (Boundary::Periodic, _) => {}
                    (Boundary::Outflow, Centring::Node) => {
                        // The face's own value is the projection's; beyond it, the same.
                        if side == 1 {
                            copy_layer(field, axis, n + 1, |_| n, |v| v);
                        }
                    }
                    (_, Centring::Node) => {
                        // A wall's normal velocity is zero, a free stream's its own.
                        let normal = boundary.velocity()[axis];
                        let face = if side == 0 { 0 } else { n };
                        copy_layer(field, axis, face, |_| face, |_| normal);
                        if side == 1 {
                            copy_layer(field, axis, n + 1, |_| n + 1, |_| normal);
                        }
                    }
                    (
                        Boundary::Wall { velocity } | Boundary::FreeStream { velocity },
                        Centring::Cell,
                    ) => {
                        let (ghost, inside, next) = if side == 0 {
                            (0, 1, 2)
                        } else {
                            (n + 1, n, n - 1)
                        };
                        let wall = velocity[component];
                        match closure {
                            WallGhost::Linear => {
                                copy_layer(field, axis, ghost, |_| inside, |v| 2.0 * wall - v)
                            }
                            WallGhost::Quadratic => {
                                let ([to_wall, to_inside, to_next], divisor) =
                                    quadratic_ghost_weights(&grid.axes[axis], side);
                                copy_layer(field, axis, ghost, |_| next, |v| to_next * v / divisor);
                                add_layer(field, axis, ghost, inside, |v| {
                                    (to_wall * wall + to_inside * v) / divisor
                                });
                            }
                        }
                    }
                    (Boundary::FreeSlip | Boundary::Outflow, Centring::Cell) => {
                        let (ghost, inside) = if side == 0 { (0, 1) } else { (n + 1, n) };
                        copy_layer(field, axis, ghost, |_| inside, |v| v);
                    }
                }
            }
        }
    }
}

/// Sets the normal velocity on each outflow face to its neighbour's inside,
/// $\partial u_n/\partial n = 0$: the predictor's value there, which the projection then
/// corrects (`fluid::Projection`).
pub fn extrapolate_outflow(grid: &Grid, velocity: &mut [Field; 3]) {
    for (axis, normal) in velocity.iter_mut().enumerate() {
        let n = grid.cells[axis];
        for side in 0..2 {
            if grid.boundaries[axis][side] != Boundary::Outflow {
                continue;
            }
            let (face, inside) = if side == 0 { (0, 1) } else { (n, n - 1) };
            copy_layer(normal, axis, face, |_| inside, |v| v);
        }
    }
}

/// The weights of the wall value, the first and the second cell inside in the quadratic no-slip
/// ghost next to the wall on `side`, and their common divisor: the parabola through the wall
/// value at distance 0 and the centres at $\xi_1 = w_1/2$, $\xi_2 = w_1 + w_2/2$, evaluated at
/// the ghost's centre $-\xi_1$, has the weights $2(\xi_1 + \xi_2)/\xi_2$,
/// $-(\xi_1 + \xi_2)/(\xi_2 - \xi_1)$ and $2\xi_1^2/(\xi_2(\xi_2 - \xi_1))$; on a uniform axis
/// $(8, -6, 1)/3$, kept in that form so that uniform grids are unchanged bit for bit.
fn quadratic_ghost_weights(axis: &AxisCoordinates, side: usize) -> ([f64; 3], f64) {
    if axis.uniform {
        return ([8.0, -6.0, 1.0], 3.0);
    }
    let (xi1, xi2) = axis.centre_distances_from_end(side);
    (
        [
            2.0 * (xi1 + xi2) / xi2,
            -(xi1 + xi2) / (xi2 - xi1),
            2.0 * xi1 * xi1 / (xi2 * (xi2 - xi1)),
        ],
        1.0,
    )
}

/// Sets the layer `target` along `axis` to `map(value at layer source(target))`, over the whole
/// padded extent of the other two axes (so edges and corners are filled too).
fn copy_layer(
    field: &mut Field,
    axis: usize,
    target: usize,
    source: impl Fn(usize) -> usize,
    map: impl Fn(f64) -> f64,
) {
    let from = source(target);
    update_layer(field, axis, target, from, |_, v| map(v));
}

/// Adds `map(value at layer source)` to the layer `target` along `axis` (whole padded extent).
fn add_layer(
    field: &mut Field,
    axis: usize,
    target: usize,
    source: usize,
    map: impl Fn(f64) -> f64,
) {
    update_layer(field, axis, target, source, |old, v| old + map(v));
}

/// Sets each value of the layer `target` along `axis` to `combine(itself, the value at layer
/// source)`, over the whole padded extent of the other two axes.
fn update_layer(
    field: &mut Field,
    axis: usize,
    target: usize,
    source: usize,
    combine: impl Fn(f64, f64) -> f64,
) {
    let [d0, d1, d2] = field.dims;
    // Blocks of contiguous values that make up one layer normal to `axis`.
    let (blocks, block_stride, run) = match axis {
        0 => (d1 * d2, d0, 1),
        1 => (d2, d0 * d1, d0),
        _ => (1, 0, d0 * d1),
    };
    let stride = field.stride(axis);
    let (to, from) = (target * stride, source * stride);
    for b in 0..blocks {
        let base = b * block_stride;
        for q in base..base + run {
            field.data[q + to] = combine(field.data[q + to], field.data[q + from]);
        }
    }
}

/// Fills the ghost layers of a cell-centred quantity along each cell-centred axis of `layout`:
/// periodic images, the odd image $-q_1$ beyond a no-slip wall and the even image $q_1$ beyond a
/// free-slip one. Strain-rate components other than the wall shear vanish on a no-slip wall
/// (the velocity is uniform along it) and are symmetric about a free-slip one.
pub fn fill_strain_ghosts(grid: &Grid, field: &mut Field, layout: &super::Layout) {
    wrap_periodic(field, layout);
    for axis in (0..3).filter(|&a| layout.centring[a] == Centring::Cell) {
        let n = layout.cells[axis];
        for side in 0..2 {
            let (ghost, inside) = if side == 0 { (0, 1) } else { (n + 1, n) };
            match grid.boundaries[axis][side] {
                Boundary::Periodic => {}
                Boundary::Wall { .. } | Boundary::FreeStream { .. } => {
                    copy_layer(field, axis, ghost, |_| inside, |v| -v)
                }
                Boundary::FreeSlip | Boundary::Outflow => {
                    copy_layer(field, axis, ghost, |_| inside, |v| v)
                }
            }
        }
    }
}

/// Copies the periodic ghost layers of a field with the given layout: ghost $0 \leftarrow n$,
/// ghost $n+1 \leftarrow 1$ along every periodic axis.
pub fn wrap_periodic(field: &mut Field, layout: &super::Layout) {
    for axis in 0..3 {
        let n = layout.cells[axis];
        if layout.periodic[axis] {
            copy_layer(field, axis, 0, |_| n, |v| v);
            copy_layer(field, axis, n + 1, |_| 1, |v| v);
        }
    }
}
