//! `settle bench dem`: particle-steps per second of the contact model on a poured packing, and
//! the same case as LIGGGHTS input, so that both codes run it from the same initial state.
//!
//! $N$ spheres of $d = 1$ mm, $\rho = 2500$ kg/m³, $E = 10^7$ Pa, $\nu = 0.3$, $e = 0.5$,
//! $\mu_f = 0.5$ (Hertz–Mindlin, tangential history, no rolling friction), placed at random
//! (seed 1) at $\phi = 0.3$ in a box $20d \times 20d$ across (periodic) and $H = N V_p/(0.3 \cdot
//! 400 d^2)$ high (43.6 d for $N = 10^4$) between a floor and a lid, falling under gravity.
//! $\Delta t = t_c/20$ with $t_c$ the Hertz contact time of two spheres at 1 m/s (5.1 µs),
//! Verlet skin $0.5d$ (as LIGGGHTS' bin list in the comparison). Untimed warm-up steps start
//! the pour; the timed steps follow.

use crate::dem::{Dem, DemSettings, Domain, Material, Wall, WallShape};
use crate::grid::{Boundary, Grid};
use crate::particles::{place_random, Particle, Species};
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write;
use std::time::Instant;

const DIAMETER: f64 = 1e-3;
const DENSITY: f64 = 2500.0;
const WIDTH: f64 = 20.0 * DIAMETER;
const PACKING: f64 = 0.3;
const MATERIAL: Material = Material {
    young_modulus: 1e7,
    poisson_ratio: 0.3,
    restitution: 0.5,
    friction: 0.5,
    rolling_friction: 0.0,
};

/// What one benchmark run measured.
#[derive(Debug, Clone, Serialize)]
pub struct DemBench {
    pub particles: usize,
    pub threads: usize,
    pub steps: usize,
    /// [s].
    pub dt: f64,
    /// Wall time of the timed steps [s].
    pub seconds: f64,
    pub particle_steps_per_second: f64,
    /// Touching pairs per sphere at the end.
    pub contacts_per_particle: f64,
    /// Neighbour-list builds during the timed steps.
    pub neighbour_builds: u64,
}

/// The box height and the placed spheres of an `n`-sphere pour.
fn pour(n: usize) -> Result<(f64, Vec<Particle>), String> {
    if n == 0 {
        return Err("--particles must be ≥ 1".into());
    }
    let volume = std::f64::consts::PI * DIAMETER.powi(3) / 6.0;
    let height = n as f64 * volume / (PACKING * WIDTH * WIDTH);
    if height < 2.0 * DIAMETER {
        return Err(format!(
            "--particles {n}: too few to fill two layers of the 20 d × 20 d box (at least 92)"
        ));
    }
    let periodic = [Boundary::Periodic; 2];
    let wall = [Boundary::Wall { velocity: [0.0; 3] }; 2];
    let grid = Grid::uniform(
        [1; 3],
        [WIDTH, WIDTH, height],
        [0.0; 3],
        [periodic, periodic, wall],
    );
    let species = [Species {
        diameter: DIAMETER,
        density: DENSITY,
        share: 1.0,
        material: 0,
    }];
    // The fraction the counts round to is that of `n` spheres.
    let particles = place_random(&grid, &species, PACKING, 0.0, 1).map_err(|e| e.to_string())?;
    Ok((height, particles))
}

fn dem(height: f64) -> Dem {
    let plane = |z: f64, up: f64| Wall {
        shape: WallShape::Plane {
            point: Vector3::new(0.0, 0.0, z),
            normal: Vector3::new(0.0, 0.0, up),
        },
        velocity: Vector3::zeros(),
        material: 0,
    };
    Dem::new(
        DemSettings {
            steps_per_collision: 20.0,
            impact_velocity: 1.0,
            skin: 0.5 * DIAMETER,
        },
        vec![MATERIAL],
        vec![plane(0.0, 1.0), plane(height, -1.0)],
        Domain {
            origin: [0.0; 3],
            length: [WIDTH, WIDTH, height],
            periodic: [true, true, false],
        },
    )
}

/// Times `steps` steps of the pour of about `particles` spheres after `warmup` untimed ones.
pub fn bench_dem(particles: usize, steps: usize, warmup: usize) -> Result<DemBench, String> {
    let (height, mut spheres) = pour(particles)?;
    let mut dem = dem(height);
    let dt = dem.time_step(&spheres);
    let g = Vector3::new(0.0, 0.0, -9.81);
    dem.steps(&mut spheres, &[], g, dt, warmup, None);
    let builds = dem.neighbour_builds();
    let clock = Instant::now();
    dem.steps(&mut spheres, &[], g, dt, steps, None);
    let seconds = clock.elapsed().as_secs_f64();
    Ok(DemBench {
        particles: spheres.len(),
        threads: rayon::current_num_threads(),
        steps,
        dt,
        seconds,
        particle_steps_per_second: (spheres.len() * steps) as f64 / seconds,
        contacts_per_particle: dem.contact_count() as f64 / spheres.len() as f64,
        neighbour_builds: dem.neighbour_builds() - builds,
    })
}

/// The same pour for LIGGGHTS 3.8: its input script (`in.bench`, which reads `bench.data`) and
/// the data file of the initial spheres. The script runs the warm-up, then the timed steps;
/// LIGGGHTS' "Loop time" line of the second run is the figure to compare.
pub fn liggghts_case(
    particles: usize,
    steps: usize,
    warmup: usize,
) -> Result<(String, String), String> {
    let (height, spheres) = pour(particles)?;
    let dt = dem(height).time_step(&spheres);
    let mut data = format!(
        "settle bench dem: {n} spheres\n\n{n} atoms\n1 atom types\n\n0 {w:e} xlo xhi\n0 {w:e} ylo yhi\n0 {h:e} zlo zhi\n\nAtoms\n\n",
        n = spheres.len(),
        w = WIDTH,
        h = height
    );
    for (i, p) in spheres.iter().enumerate() {
        writeln!(
            data,
            "{} 1 {:e} {:e} {:e} {:e} {:e}",
            i + 1,
            p.diameter,
            p.density,
            p.position.x,
            p.position.y,
            p.position.z
        )
        .expect("a string takes writes");
    }
    let m = MATERIAL;
    let input = format!(
        r#"# settle bench dem: the same pour (settle bench dem --liggghts writes this file)
atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
units si
read_data bench.data
neighbor {skin:e} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {young:e}
fix m2 all property/global poissonsRatio peratomtype {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {e}
fix m4 all property/global coefficientFriction peratomtypepair 1 {mu}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt:e}
fix gravity all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix lid all wall/gran model hertz tangential history primitive type 1 zplane {height:e}
fix integrate all nve/sphere
thermo 1000
run {warmup}
run {steps}
"#,
        skin = 0.5 * DIAMETER,
        young = m.young_modulus,
        nu = m.poisson_ratio,
        e = m.restitution,
        mu = m.friction,
    );
    Ok((input, data))
}
