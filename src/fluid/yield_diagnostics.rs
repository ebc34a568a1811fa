//! Yield diagnostics at the cell centres, from the discrete strain rate of `strain_rate`:
//!
//! $$\dot\gamma = \sqrt{2\,\mathbf D:\mathbf D}, \qquad \mu = \mu(\dot\gamma), \qquad
//!   |\boldsymbol\tau| = \mu\dot\gamma, \qquad \text{yielded} \iff |\boldsymbol\tau| > \tau_y,$$
//!
//! the same apparent viscosity and stress the momentum equation uses, and the yielded volume
//! $\sum_\text{yielded} \Delta V$. A fluid without a yield stress is yielded wherever it is
//! strained.

use super::strain_rate::{centre_box, StrainRate};
use crate::grid::{Field, Grid};
use crate::parallel::{for_each_point, sum_points, SharedMut};
use crate::rheology::{Rheology, ViscosityLaw};

/// The centre fields of one velocity field, with their workspace.
#[derive(Debug, Clone)]
pub struct YieldDiagnostics {
    strain: StrainRate,
    /// $\dot\gamma$ [1/s].
    pub shear_rate: Field,
    /// $\mu$ [Pa s].
    pub viscosity: Field,
    /// $|\tau|$ [Pa].
    pub stress: Field,
    /// 1 where $|\tau| > \tau_y$, else 0.
    pub yielded: Field,
}

/// Totals over the domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YieldSummary {
    /// Volume where $|\tau| > \tau_y$ [m³].
    pub yielded_volume: f64,
    /// Smallest and largest apparent viscosity at the centres [Pa s].
    pub min_viscosity: f64,
    pub max_viscosity: f64,
}

impl YieldDiagnostics {
    pub fn new(grid: &Grid) -> Self {
        let zero = || Field::zeros(grid.cells);
        YieldDiagnostics {
            strain: StrainRate::new(grid),
            shear_rate: zero(),
            viscosity: zero(),
            stress: zero(),
            yielded: zero(),
        }
    }

    /// Computes the fields from `velocity` (ghosts filled) and returns the totals.
    pub fn compute(&mut self, grid: &Grid, velocity: &[Field; 3], law: &Rheology) -> YieldSummary {
        self.strain.compute(grid, velocity);
        self.strain.magnitude_at_centres(grid, &mut self.shear_rate);
        let dims = self.shear_rate.dims;
        let rates = &self.shear_rate.data;
        let tau_y = law.yield_stress();
        let (mu, stress, yielded) = (
            SharedMut::new(&mut self.viscosity.data),
            SharedMut::new(&mut self.stress.data),
            SharedMut::new(&mut self.yielded.data),
        );
        // SAFETY: every point is written by exactly one task.
        for_each_point(dims, centre_box(grid), |n| unsafe {
            let viscosity = law.apparent_viscosity(rates[n]);
            let tau = viscosity * rates[n];
            mu.set(n, viscosity);
            stress.set(n, tau);
            yielded.set(n, if tau > tau_y { 1.0 } else { 0.0 });
        });
        let volume = grid.cell_volume();
        let yielded = &self.yielded.data;
        let viscosity = &self.viscosity.data;
        let mut min_viscosity = f64::INFINITY;
        let mut max_viscosity = 0.0f64;
        for k in 1..=grid.cells[2] {
            for j in 1..=grid.cells[1] {
                let row = self.viscosity.index(0, j, k);
                for mu in &viscosity[row + 1..=row + grid.cells[0]] {
                    min_viscosity = min_viscosity.min(*mu);
                    max_viscosity = max_viscosity.max(*mu);
                }
            }
        }
        YieldSummary {
            yielded_volume: volume * sum_points(dims, centre_box(grid), |n| yielded[n]),
            min_viscosity,
            max_viscosity,
        }
    }
}
