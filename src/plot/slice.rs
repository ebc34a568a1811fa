//! The plane through a sphere's centre $\mathbf X$ that holds its axis of motion
//! $\hat{\mathbf e}$, sampled from a snapshot's cell-centred stress invariant:
//!
//! $$s(\xi, \zeta) = \frac{|\boldsymbol\tau|}{\tau_y}, \qquad
//!   |\boldsymbol\tau|(\mathbf x) = (1 - w)\,|\boldsymbol\tau|_k + w\,|\boldsymbol\tau|_{k+1},
//!   \quad w = \frac{X_\nu - c_k}{c_{k+1} - c_k},$$
//!
//! linear between the two cell layers $k, k+1$ whose centres $c$ bracket the centre along the
//! plane's normal axis $\nu$ (wrapped across a periodic axis, the nearest layer at a wall). The
//! plane's axes are the grid axis closest to $\hat{\mathbf e}$ ("along") and the lower-numbered of
//! the other two ("across"); coordinates are measured from the centre, periodic images unwrapped
//! so that the sphere sits in the middle.
//!
//! Two regions touch the sphere: the yielded envelope ($s > 1$) and the unyielded caps
//! ($s \le 1$), each the cells outside the sphere connected through cell edges to those within
//! $1.5$ cells of its surface. The envelope's extent in the plane is the slice's view of the
//! summary's `envelope_along` / `envelope_across`; a cap's height is how far it reaches beyond
//! the surface along the motion, ahead of the sphere or behind it.

use crate::grid::Grid;
use nalgebra::Vector3;

/// One plane of $|\tau|/\tau_y$ through a sphere.
#[derive(Debug, Clone, PartialEq)]
pub struct YieldSlice {
    /// The grid axes of the picture: `[across, along]`.
    pub axes: [usize; 2],
    /// The grid axis normal to the plane.
    pub normal: usize,
    /// Cell edges along `across` and `along`, from the sphere's centre [m].
    pub edges: [Vec<f64>; 2],
    /// Cell centres along `across` and `along`, from the sphere's centre [m].
    pub centres: [Vec<f64>; 2],
    /// $|\tau|/\tau_y$ at the centres, `across` fastest.
    pub ratio: Vec<f64>,
    /// 1 for a cell of the yielded envelope, 2 for one of an unyielded cap, 0 otherwise.
    pub region: Vec<u8>,
    pub radius: f64,
    /// +1 or −1: the sign of the motion along `along`.
    pub heading: f64,
}

/// The envelope and caps as the slice sees them [m].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SliceExtents {
    /// The envelope's largest distance from the centre along and across the motion.
    pub envelope: Option<(f64, f64)>,
    /// How far the cap ahead of the sphere and the one behind it reach beyond its surface.
    pub front_cap: Option<f64>,
    pub rear_cap: Option<f64>,
}

pub const ENVELOPE: u8 = 1;
pub const CAP: u8 = 2;

/// The order of one axis's cells in the picture, each with the shift that unwraps it [m].
fn picture_order(grid: &Grid, axis: usize, centre: f64) -> Vec<(usize, f64)> {
    let length = grid.length(axis);
    let mut cells: Vec<(usize, f64)> = (1..=grid.cells[axis])
        .map(|i| {
            let offset = grid.centre(axis, i) - centre;
            let shift = if grid.is_periodic(axis) {
                -length * (offset / length).round()
            } else {
                0.0
            };
            (i, shift)
        })
        .collect();
    cells.sort_by(|a, b| {
        let at = |&(i, shift): &(usize, f64)| grid.centre(axis, i) + shift;
        at(a).total_cmp(&at(b))
    });
    cells
}

/// The two layers along `normal` that bracket `x`, and the weight of the second.
fn bracketing_layers(grid: &Grid, normal: usize, x: f64) -> (usize, usize, f64) {
    let n = grid.cells[normal];
    let order = picture_order(grid, normal, x);
    let at = |&(i, shift): &(usize, f64)| grid.centre(normal, i) + shift;
    match order.iter().position(|c| at(c) > x) {
        Some(0) if grid.is_periodic(normal) && n > 1 => {
            let (below, above) = (order[n - 1], order[0]);
            let (xb, xa) = (at(&below) - grid.length(normal), at(&above));
            (below.0, above.0, (x - xb) / (xa - xb))
        }
        Some(0) => (order[0].0, order[0].0, 0.0),
        Some(p) => {
            let (below, above) = (order[p - 1], order[p]);
            (
                below.0,
                above.0,
                (x - at(&below)) / (at(&above) - at(&below)),
            )
        }
        None => (order[n - 1].0, order[n - 1].0, 0.0),
    }
}

impl YieldSlice {
    /// The slice of `stress` ($|\tau|$ at the interior cells, x fastest) through a sphere of
    /// `radius` at `centre` moving along `direction`, in a fluid of yield stress `yield_stress`.
    pub fn through(
        grid: &Grid,
        stress: &[f64],
        centre: Vector3<f64>,
        radius: f64,
        direction: Vector3<f64>,
        yield_stress: f64,
    ) -> Self {
        assert_eq!(stress.len(), grid.cell_count(), "one stress per cell");
        let along = direction.iamax();
        let (across, normal) = match along {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let axes = [across, along];
        let orders = axes.map(|a| picture_order(grid, a, centre[a]));
        let centres: [Vec<f64>; 2] = std::array::from_fn(|p| {
            let a = axes[p];
            orders[p]
                .iter()
                .map(|&(i, shift)| grid.centre(a, i) + shift - centre[a])
                .collect()
        });
        let edges: [Vec<f64>; 2] = std::array::from_fn(|p| {
            let a = axes[p];
            let mut edges: Vec<f64> = orders[p]
                .iter()
                .map(|&(i, shift)| grid.face(a, i - 1) + shift - centre[a])
                .collect();
            let &(last, shift) = orders[p].last().expect("an axis has cells");
            edges.push(grid.face(a, last) + shift - centre[a]);
            edges
        });
        let (k0, k1, w) = bracketing_layers(grid, normal, centre[normal]);
        let [nx, ny, _] = grid.cells;
        let at =
            |cell: [usize; 3]| stress[(cell[0] - 1) + nx * ((cell[1] - 1) + ny * (cell[2] - 1))];
        let mut ratio = Vec::with_capacity(orders[0].len() * orders[1].len());
        for &(m, _) in &orders[1] {
            for &(h, _) in &orders[0] {
                let mut cell = [0; 3];
                cell[across] = h;
                cell[along] = m;
                cell[normal] = k0;
                let lower = at(cell);
                cell[normal] = k1;
                let upper = at(cell);
                ratio.push(((1.0 - w) * lower + w * upper) / yield_stress);
            }
        }
        let mut slice = YieldSlice {
            axes,
            normal,
            edges,
            centres,
            region: vec![0; ratio.len()],
            ratio,
            radius,
            heading: direction[along].signum(),
        };
        slice.mark(ENVELOPE, |s| s > 1.0);
        slice.mark(CAP, |s| s <= 1.0);
        slice
    }

    /// Marks as `region` the cells outside the sphere where `holds` and that connect through
    /// cell edges to such a cell within 1.5 cells of the surface.
    fn mark(&mut self, region: u8, holds: impl Fn(f64) -> bool) {
        let [nh, nm] = [self.centres[0].len(), self.centres[1].len()];
        let distance = |h: usize, m: usize| self.centres[0][h].hypot(self.centres[1][m]);
        let width = |p: usize, i: usize| self.edges[p][i + 1] - self.edges[p][i];
        let mut stack: Vec<(usize, usize)> = Vec::new();
        for m in 0..nm {
            for h in 0..nh {
                let r = distance(h, m);
                let reach = 1.5 * width(0, h).max(width(1, m));
                if r > self.radius && r <= self.radius + reach && holds(self.ratio[h + nh * m]) {
                    self.region[h + nh * m] = region;
                    stack.push((h, m));
                }
            }
        }
        while let Some((h, m)) = stack.pop() {
            let neighbours = [
                (h.wrapping_sub(1), m),
                (h + 1, m),
                (h, m.wrapping_sub(1)),
                (h, m + 1),
            ];
            for (p, q) in neighbours {
                if p >= nh || q >= nm {
                    continue;
                }
                let n = p + nh * q;
                if self.region[n] == 0 && distance(p, q) > self.radius && holds(self.ratio[n]) {
                    self.region[n] = region;
                    stack.push((p, q));
                }
            }
        }
    }

    /// The envelope's extent and the caps' heights.
    pub fn extents(&self) -> SliceExtents {
        let nh = self.centres[0].len();
        let mut out = SliceExtents::default();
        for (n, &region) in self.region.iter().enumerate() {
            let (across, along) = (self.centres[0][n % nh], self.centres[1][n / nh]);
            match region {
                ENVELOPE => {
                    let (a, c) = out.envelope.unwrap_or((0.0, 0.0));
                    out.envelope = Some((a.max(along.abs()), c.max(across.abs())));
                }
                CAP => {
                    let height = along.abs() - self.radius;
                    let cap = if along * self.heading > 0.0 {
                        &mut out.front_cap
                    } else {
                        &mut out.rear_cap
                    };
                    *cap = Some(cap.unwrap_or(0.0).max(height));
                }
                _ => {}
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Boundary, Grid};

    fn periodic_grid(n: usize) -> Grid {
        Grid::uniform(
            [n; 3],
            [1.0 / n as f64; 3],
            [0.0; 3],
            [[Boundary::Periodic; 2]; 3],
        )
    }

    #[test]
    fn the_slice_interpolates_between_layers_and_centres_the_sphere_across_the_period() {
        let n = 16;
        let grid = periodic_grid(n);
        // |τ| = 1 + z + 10 y + 100 x at the centres: linear in the normal axis y.
        let mut stress = Vec::new();
        for k in 1..=n {
            for j in 1..=n {
                for i in 1..=n {
                    let c = |a: usize, i: usize| grid.centre(a, i);
                    stress.push(1.0 + c(2, k) + 10.0 * c(1, j) + 100.0 * c(0, i));
                }
            }
        }
        // A sphere near the upper x end, falling along −z; its y between two layers.
        let centre = Vector3::new(0.95, 0.51, 0.5);
        let slice = YieldSlice::through(&grid, &stress, centre, 0.1, -Vector3::z(), 2.0);
        assert_eq!((slice.axes, slice.normal, slice.heading), ([0, 2], 1, -1.0));
        // The picture runs from half a period below the centre to half above.
        let across = &slice.centres[0];
        assert!(across.windows(2).all(|w| w[1] > w[0]));
        assert!(
            across[0] >= -0.5 && *across.last().unwrap() < 0.5,
            "{across:?}"
        );
        assert_eq!(slice.edges[0].len(), n + 1);
        assert!(slice.edges[0]
            .windows(2)
            .all(|w| (w[1] - w[0] - 1.0 / n as f64).abs() < 1e-12));
        // The interpolated value is the linear field at the plane y = 0.51.
        let nh = across.len();
        for (p, m) in [(3usize, 5usize), (10, 12)] {
            let x = 0.95 + across[p];
            let x = x - x.floor();
            let z = 0.5 + slice.centres[1][m];
            let expected = (1.0 + z + 10.0 * 0.51 + 100.0 * x) / 2.0;
            assert!((slice.ratio[p + nh * m] - expected).abs() < 1e-9, "{p} {m}");
        }
    }

    #[test]
    fn the_envelope_and_caps_are_the_regions_that_touch_the_sphere() {
        let n = 40;
        let grid = periodic_grid(n);
        let centre = Vector3::new(0.5, 0.5, 0.5);
        let radius = 0.1;
        // Yielded in a shell r < 0.3 except for unyielded caps at the poles (|z| > 0.05 and
        // r < 0.16), unyielded beyond it, and a detached yielded blob that belongs to neither.
        let mut stress = Vec::new();
        for k in 1..=n {
            for j in 1..=n {
                for i in 1..=n {
                    let r = Vector3::new(grid.centre(0, i), grid.centre(1, j), grid.centre(2, k))
                        - centre;
                    let cap = r.z.abs() > 0.05 && r.norm() < 0.16;
                    let shell = r.norm() < 0.3 && !cap;
                    let blob = (r - Vector3::new(0.38, 0.0, 0.38)).norm() < 0.05;
                    stress.push(if shell || blob { 3.0 } else { 0.5 });
                }
            }
        }
        let slice = YieldSlice::through(&grid, &stress, centre, radius, Vector3::z(), 1.0);
        let extents = slice.extents();
        let h = 1.0 / n as f64;
        let (along, across) = extents.envelope.unwrap();
        assert!(along < 0.3 && along > 0.3 - h, "{along}");
        assert!(across < 0.3 && across > 0.3 - h, "{across}");
        for cap in [extents.front_cap, extents.rear_cap] {
            let height = cap.unwrap();
            assert!(height < 0.06 && height > 0.06 - h, "{height}");
        }
        // The blob is in no region.
        let nh = slice.centres[0].len();
        let blob = (0..slice.ratio.len())
            .find(|&c| {
                let (x, z) = (slice.centres[0][c % nh], slice.centres[1][c / nh]);
                (x - 0.38).hypot(z - 0.38) < 0.02
            })
            .unwrap();
        assert_eq!(slice.region[blob], 0);
    }
}
