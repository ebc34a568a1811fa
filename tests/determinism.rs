//! Results do not depend on the thread count: a 32³ cavity (large enough for the parallel
//! kernels to split) advanced 8 steps on 1 and on 2 threads gives bit-identical fields, for a
//! Newtonian fluid and for a Bingham fluid (coupled viscous solve, CG reductions); and a box
//! of settling spheres (parallel marker loops and spreading) gives bit-identical fields and
//! particle states.

use settle::config::Case;
use settle::fluid::{FluidSolver, FluidState};
use settle::simulation::Simulation;

const CASE: &str = r#"
[domain]
size = [1.0, 1.0, 1.0]
cells = [32, 32, 32]
[boundary]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = { type = "wall", velocity = [1.0, 0.0, 0.5] }
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1.0
viscosity = 0.001
[time]
steps = 8
"#;

const BINGHAM: &str = r#"
[fluid.rheology]
model = "bingham"
yield_stress = 0.05
plastic_viscosity = 0.001
regularisation = "papanastasiou"
exponent = 1000.0
"#;

fn run_on(threads: usize, text: &str) -> FluidState {
    let case = Case::from_toml(text, "determinism.toml").unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut solver = FluidSolver::new(case.grid.clone(), case.fluid, case.solver);
        let mut state = FluidState::at_rest(&case.grid);
        for _ in 0..8 {
            let dt = solver.cfl_time_step(&state, 0.5, None).unwrap();
            solver.step(&mut state, dt);
        }
        state
    })
}

fn assert_identical(text: &str) {
    let one = run_on(1, text);
    let two = run_on(2, text);
    assert!(one.velocity[0].data.iter().any(|&u| u != 0.0));
    for c in 0..3 {
        assert!(
            one.velocity[c].data == two.velocity[c].data,
            "component {c} differs"
        );
    }
    assert!(one.pressure.data == two.pressure.data, "pressure differs");
    assert_eq!(one.time.to_bits(), two.time.to_bits());
}

#[test]
fn fields_are_bit_identical_on_one_and_two_threads() {
    assert_identical(CASE);
}

#[test]
fn bingham_fields_are_bit_identical_on_one_and_two_threads() {
    let text = CASE.replace("viscosity = 0.001\n", "") + BINGHAM;
    assert_identical(&text);
}

/// Eight spheres placed by a packing in a 32³ box walled along gravity.
const SPHERES: &str = r#"
[domain]
size = [0.032, 0.032, 0.032]
cells = [32, 32, 32]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "wall"
z_max = "wall"
[fluid]
density = 1000.0
viscosity = 0.05
gravity = [0.0, 0.0, -9.81]
[time]
steps = 8
[packing]
seed = 2
volume_fraction = 0.065
[[packing.species]]
diameter = 0.008
density = 1500.0
"#;

#[test]
fn settling_spheres_are_bit_identical_on_one_and_two_threads() {
    let case = Case::from_toml(SPHERES, "spheres.toml").unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = Simulation::new(&case);
            for _ in 0..8 {
                let dt = sim.cfl_time_step(0.5, None).unwrap();
                sim.step(dt);
            }
            sim
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one.particles.len() >= 8, "{} spheres", one.particles.len());
    for c in 0..3 {
        assert!(
            one.state.velocity[c].data == two.state.velocity[c].data,
            "component {c} differs"
        );
    }
    assert!(one.particles == two.particles, "particle states differ");
    assert!(one.loads == two.loads, "loads differ");
}
