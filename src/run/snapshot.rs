//! Field snapshots: cell-centred velocity $\bar u_c = (1 - \theta) u_c|_- + \theta u_c|_+$ (the
//! linear interpolation to the centre, $\theta = \tfrac12$ on a uniform axis), pressure,
//! divergence and the yield diagnostics of `fluid::YieldDiagnostics` (strain-rate magnitude,
//! apparent viscosity, stress invariant $|\tau|$, yielded mask $|\tau| > \tau_y$), as a VTK
//! rectilinear grid; the particles as VTK poly data (one vertex per sphere with its diameter,
//! density, velocity, angular velocity, force and torque: a Glyph filter scaled by `diameter`
//! draws the spheres); and the `.pvd` index of all snapshots (fields part 0, particles part 1).

use crate::fluid::{divergence_field, FluidState, YieldDiagnostics};
use crate::grid::{Field, Grid};
use crate::io::{write_points, write_pvd, write_rectilinear, PvdEntry, VtkArray};
use crate::particles::{HydrodynamicLoad, Particle};
use crate::rheology::Rheology;
use std::path::{Path, PathBuf};

/// The snapshots of one run: `fields/step_NNNNNNNN.vtr` (and `fields/particles_NNNNNNNN.vtp`
/// when there are particles), indexed by `fields.pvd`.
/// A checkpoint keeps the index; the folder is the run's, set again when the run continues
/// ([`Snapshots::relocate`]).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Snapshots {
    #[serde(skip)]
    folder: PathBuf,
    entries: Vec<PvdEntry>,
    last_step: Option<u64>,
}

impl Snapshots {
    pub fn new(folder: &Path) -> Self {
        Snapshots {
            folder: folder.to_path_buf(),
            entries: Vec::new(),
            last_step: None,
        }
    }

    /// Writes into the run folder `folder` from now on.
    pub fn relocate(&mut self, folder: &Path) {
        self.folder = folder.to_path_buf();
    }

    /// Writes the state's fields and particles and rewrites the index, unless this step is
    /// already written.
    pub fn write_state(
        &mut self,
        grid: &Grid,
        state: &FluidState,
        law: &Rheology,
        particles: &[Particle],
        loads: &[HydrodynamicLoad],
    ) -> std::io::Result<()> {
        if self.last_step == Some(state.step) {
            return Ok(());
        }
        let relative = format!("fields/step_{:08}.vtr", state.step);
        write_fields(
            &self.folder.join(&relative),
            grid,
            &state.velocity,
            &state.pressure,
            law,
        )?;
        self.entries.push(PvdEntry {
            time: state.time,
            part: 0,
            file: relative,
        });
        if !particles.is_empty() {
            self.push_particles(state.step, state.time, 1, particles, loads)?;
        }
        self.last_step = Some(state.step);
        write_pvd(&self.folder.join("fields.pvd"), &self.entries)
    }

    /// Writes the spheres alone (a DEM-only run, part 0) and rewrites the index, unless this
    /// step is already written.
    pub fn write_spheres(
        &mut self,
        step: u64,
        time: f64,
        particles: &[Particle],
        loads: &[HydrodynamicLoad],
    ) -> std::io::Result<()> {
        if self.last_step == Some(step) {
            return Ok(());
        }
        self.push_particles(step, time, 0, particles, loads)?;
        self.last_step = Some(step);
        write_pvd(&self.folder.join("fields.pvd"), &self.entries)
    }

    fn push_particles(
        &mut self,
        step: u64,
        time: f64,
        part: usize,
        particles: &[Particle],
        loads: &[HydrodynamicLoad],
    ) -> std::io::Result<()> {
        let relative = format!("fields/particles_{step:08}.vtp");
        write_particles(&self.folder.join(&relative), particles, loads)?;
        self.entries.push(PvdEntry {
            time,
            part,
            file: relative,
        });
        Ok(())
    }
}

/// Writes one `.vtr` file of the cell-centred fields (`velocity` with its ghosts filled).
pub fn write_fields(
    path: &Path,
    grid: &Grid,
    velocity: &[Field; 3],
    pressure: &Field,
    law: &Rheology,
) -> std::io::Result<()> {
    let mut yield_fields = YieldDiagnostics::new(grid);
    yield_fields.compute(grid, velocity, law);
    let interior = |field: &Field| -> Vec<f64> {
        let mut values = Vec::with_capacity(grid.cell_count());
        for k in 1..=grid.cells[2] {
            for j in 1..=grid.cells[1] {
                let row = field.index(0, j, k);
                values.extend_from_slice(&field.data[row + 1..=row + grid.cells[0]]);
            }
        }
        values
    };
    let shear_rate = interior(&yield_fields.shear_rate);
    let viscosity = interior(&yield_fields.viscosity);
    let stress = interior(&yield_fields.stress);
    let yielded = interior(&yield_fields.yielded);
    let [nx, ny, nz] = grid.cells;
    let cells = nx * ny * nz;
    let mut divergence = Field::zeros(grid.cells);
    divergence_field(grid, velocity, &mut divergence);
    let mut centred = Vec::with_capacity(3 * cells);
    let mut p = Vec::with_capacity(cells);
    let mut div = Vec::with_capacity(cells);
    for k in 1..=nz {
        for j in 1..=ny {
            for i in 1..=nx {
                let n = pressure.index(i, j, k);
                for (c, field) in velocity.iter().enumerate() {
                    let theta = grid.axes[c].fraction([i, j, k][c]);
                    centred.push(
                        (1.0 - theta) * field.data[n - field.stride(c)] + theta * field.data[n],
                    );
                }
                p.push(pressure.data[n]);
                div.push(divergence.data[n]);
            }
        }
    }
    let coordinates: [Vec<f64>; 3] = std::array::from_fn(|a| grid.vertex_coordinates(a));
    write_rectilinear(
        path,
        [&coordinates[0], &coordinates[1], &coordinates[2]],
        &[
            VtkArray {
                name: "velocity",
                components: 3,
                values: &centred,
            },
            VtkArray {
                name: "pressure",
                components: 1,
                values: &p,
            },
            VtkArray {
                name: "divergence",
                components: 1,
                values: &div,
            },
            VtkArray {
                name: "shear_rate",
                components: 1,
                values: &shear_rate,
            },
            VtkArray {
                name: "viscosity",
                components: 1,
                values: &viscosity,
            },
            VtkArray {
                name: "stress_invariant",
                components: 1,
                values: &stress,
            },
            VtkArray {
                name: "yielded",
                components: 1,
                values: &yielded,
            },
        ],
    )
}

/// Writes one `.vtp` file of the spheres and their loads.
pub fn write_particles(
    path: &Path,
    particles: &[Particle],
    loads: &[HydrodynamicLoad],
) -> std::io::Result<()> {
    let points: Vec<[f64; 3]> = particles.iter().map(|p| p.position.into()).collect();
    let scalar = |f: fn(&Particle) -> f64| particles.iter().map(f).collect::<Vec<f64>>();
    let vector = |v: &mut dyn Iterator<Item = nalgebra::Vector3<f64>>| {
        v.flat_map(|x| [x.x, x.y, x.z]).collect::<Vec<f64>>()
    };
    let diameter = scalar(|p| p.diameter);
    let density = scalar(|p| p.density);
    let velocity = vector(&mut particles.iter().map(|p| p.velocity));
    let angular = vector(&mut particles.iter().map(|p| p.angular_velocity));
    let force = vector(&mut loads.iter().map(|l| l.force));
    let torque = vector(&mut loads.iter().map(|l| l.torque));
    let array = |name, components, values| VtkArray {
        name,
        components,
        values,
    };
    write_points(
        path,
        &points,
        &[
            array("diameter", 1, &diameter),
            array("density", 1, &density),
            array("velocity", 3, &velocity),
            array("angular_velocity", 3, &angular),
            array("force", 3, &force),
            array("torque", 3, &torque),
        ],
    )
}
