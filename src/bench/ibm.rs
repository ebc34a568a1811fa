//! `settle bench ibm`: the coupled step of resolved spheres settling between two walls, split
//! into the fluid (advection, viscous solve, projection), the immersed boundary (spreading the
//! force estimate, the forcing's GMRES solve with its interpolations, spreads and V-cycles, the
//! inner momenta) and the particles (moving the markers, loads, rigid-body update).
//!
//! $N$ spheres of $d = 1$ cm at 16 cells per diameter, $\rho_p = 1500$, $\rho_f = 1000$ kg/m³,
//! $\mu = 0.1$ Pa s (Stokes settling velocity 2.7 cm/s, $Re \approx 3$), placed at random (seed 1)
//! in a box of side $2d\,N^{1/3}$, periodic across and walled along gravity, so that
//! $\phi = \pi/48 \approx 0.065$ and the cells per sphere stay the same for every $N$
//! (1: 32³ cells, 64: 128³, 512: 256³). Warm-up steps let the spheres start moving; the timed
//! steps then run at CFL 0.5.

use crate::config::Case;
use crate::simulation::Simulation;
use serde::Serialize;
use std::time::Instant;

/// Cells per diameter of the benchmark spheres.
const CELLS_PER_DIAMETER: usize = 16;

/// What one benchmark run measured.
#[derive(Debug, Clone, Serialize)]
pub struct IbmBench {
    pub particles: usize,
    pub markers: usize,
    pub cells: [usize; 3],
    pub threads: usize,
    pub steps: usize,
    /// Wall time per step [s].
    pub seconds_per_step: f64,
    pub ns_per_cell_step: f64,
    /// Share of the step in the fluid, the immersed boundary and the particles.
    pub shares: [f64; 3],
    /// IBM time per marker per step [ns].
    pub ns_per_marker_step: f64,
    pub pressure_cycles_per_step: f64,
    /// V-cycles of the three viscous component solves per step.
    pub viscous_cycles_per_step: f64,
    /// Applications of the forcing's marker operator (GMRES iterations) per step.
    pub forcing_iterations_per_step: f64,
}

/// The case of `particles` spheres (a perfect cube count keeps the box a power of two).
fn settling_case(particles: usize) -> Result<String, String> {
    let side_cells = (2.0 * CELLS_PER_DIAMETER as f64 * (particles as f64).cbrt()).round() as usize;
    if !side_cells.is_power_of_two() {
        return Err(format!(
            "--particles {particles}: the box side 2 d N^(1/3) must be a power-of-two cell count at 16 cells per diameter (N = 1, 8, 64, 512, 4096)"
        ));
    }
    let d = 0.01;
    let side = d * side_cells as f64 / CELLS_PER_DIAMETER as f64;
    let phi = particles as f64 * std::f64::consts::PI * d.powi(3) / 6.0 / side.powi(3);
    Ok(format!(
        r#"
[domain]
size = [{side}, {side}, {side}]
cells = [{side_cells}, {side_cells}, {side_cells}]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "wall"
z_max = "wall"
[fluid]
density = 1000.0
viscosity = 0.1
gravity = [0.0, 0.0, -9.81]
[time]
steps = 1
cfl = 0.5
[packing]
seed = 1
volume_fraction = {phi}
[[packing.species]]
diameter = {d}
density = 1500.0
"#
    ))
}

/// Times `steps` coupled steps of `particles` spheres after `warmup` untimed ones.
pub fn bench_ibm(particles: usize, steps: usize, warmup: usize) -> Result<IbmBench, String> {
    let text = settling_case(particles)?;
    let case = Case::from_toml(&text, "bench_ibm").map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(&case);
    let dt_of = |sim: &Simulation| sim.cfl_time_step(0.5, None).expect("gravity bounds it");
    for _ in 0..warmup {
        sim.step(dt_of(&sim));
    }
    let mut parts = [0.0; 3];
    let mut cycles = [0usize; 3];
    let clock = Instant::now();
    for _ in 0..steps {
        let stats = sim.step(dt_of(&sim));
        let s = stats.fluid.seconds;
        parts[0] += s.explicit + s.viscous + s.projection;
        parts[1] += s.forcing;
        parts[2] += stats.particle_seconds;
        cycles[0] += stats.fluid.pressure.cycles;
        cycles[1] += stats.fluid.viscous.cycles;
        cycles[2] += stats.forcing.iterations;
    }
    let seconds = clock.elapsed().as_secs_f64();
    let total: f64 = parts.iter().sum();
    let cells = sim.grid().cells;
    let markers = sim.marker_count();
    let per_step = seconds / steps as f64;
    Ok(IbmBench {
        particles: sim.particles.len(),
        markers,
        cells,
        threads: rayon::current_num_threads(),
        steps,
        seconds_per_step: per_step,
        ns_per_cell_step: 1e9 * per_step / sim.grid().cell_count() as f64,
        shares: parts.map(|p| p / total),
        ns_per_marker_step: 1e9 * parts[1] / steps as f64 / markers as f64,
        pressure_cycles_per_step: cycles[0] as f64 / steps as f64,
        viscous_cycles_per_step: cycles[1] as f64 / steps as f64,
        forcing_iterations_per_step: cycles[2] as f64 / steps as f64,
    })
}
