//! A fluid at rest under gravity in a closed box stays at rest, and the projection builds the
//! hydrostatic pressure $\partial p/\partial z = -\rho g$: the body force and the pressure
//! gradient live on the same faces, so they balance discretely.

use settle::config::Case;
use settle::fluid::{max_speed_per_axis, FluidSolver, FluidState};

const BOX: &str = r#"
[domain]
size = [0.1, 0.1, 0.2]
cells = [8, 8, 16]
[boundary]
x_min = "wall"
x_max = "wall"
y_min = "free-slip"
y_max = "free-slip"
z_min = "wall"
z_max = "wall"
[fluid]
density = 1000.0
viscosity = 0.001
gravity = [0.0, 0.0, -9.81]
[time]
steps = 50
dt = 0.001
[solver]
divergence_tolerance = 1e-13
viscous_tolerance = 1e-13
[health]
max_divergence = 1e-9
"#;

#[test]
fn hydrostatic_box_stays_at_rest() {
    let case = Case::from_toml(BOX, "box.toml").unwrap();
    let grid = case.grid.clone();
    let mut solver = FluidSolver::new(grid.clone(), case.fluid, case.solver);
    let mut state = FluidState::at_rest(&grid);
    let largest = |state: &FluidState| {
        let speed = max_speed_per_axis(&grid, &state.velocity);
        speed.iter().cloned().fold(0.0, f64::max)
    };
    let dt = 0.001;
    let speeds: Vec<f64> = (0..50)
        .map(|_| {
            solver.step(&mut state, dt);
            largest(&state)
        })
        .collect();
    // Starting from p = 0, the viscous predictor of the first steps is not a pure gradient next
    // to the no-slip walls: a splitting error of order (ν Δt / h²) g Δt (here 6.3e-8 m/s; the wall
    // rows carry a coefficient up to 4), added in geometrically shrinking amounts while the
    // pressure converges to hydrostatic. It must stay below that bound, and not grow once the
    // pressure is hydrostatic. An unbalanced force would give the free-fall speed 50 g Δt ≈ 0.5 m/s.
    let nu = 1e-6;
    let h = grid.spacing[0];
    let bound = 4.0 * nu * dt / (h * h) * 9.81 * dt;
    let worst = speeds.iter().cloned().fold(0.0, f64::max);
    assert!(worst <= bound, "max |u| = {worst:e} > {bound:e} m/s");
    // An instability would grow geometrically; the startup tail adds well under 1 % after step 10.
    let (after_10, after_50) = (speeds[9], speeds[49]);
    assert!(
        after_50 <= after_10 * 1.01,
        "grew: {after_10:e} → {after_50:e} m/s"
    );
    let dz = grid.spacing[2];
    let expected = -1000.0 * 9.81 * dz;
    for k in 1..16 {
        for (i, j) in [(1, 1), (4, 5), (8, 8)] {
            let jump = state.pressure.at(i, j, k + 1) - state.pressure.at(i, j, k);
            assert!(
                (jump - expected).abs() <= 1e-6 * expected.abs(),
                "pressure jump {jump} vs {expected} at k = {k}"
            );
        }
    }
    println!(
        "max |u|: {:e} after 1 step, {after_50:e} after 50 (bound {bound:e})",
        speeds[0]
    );
}
