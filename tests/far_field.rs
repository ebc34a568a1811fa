//! Far-field faces (issue 21): a free stream in, an outflow face out.

use settle::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings};
use settle::grid::{AxisCoordinates, Boundary, Grid};
use settle::rheology::Rheology;

/// A box 2 × 1 × 1, the stream U along x entering at x_min and along the four lateral faces,
/// leaving through the outflow face at x_max.
fn stream_box(axes: [AxisCoordinates; 3]) -> Grid {
    let stream = Boundary::FreeStream {
        velocity: [1.0, 0.0, 0.0],
    };
    Grid::from_axes(
        axes,
        [[stream, Boundary::Outflow], [stream; 2], [stream; 2]],
    )
}

/// A solver for a Newtonian fluid of unit density and kinematic viscosity `viscosity` on `grid`,
/// with tight tolerances, and its fluid at rest.
fn solver_at_rest(grid: &Grid, viscosity: f64) -> (FluidSolver, FluidState) {
    let props = FluidProperties {
        density: 1.0,
        rheology: Rheology::Newtonian { viscosity },
        acceleration: [0.0; 3],
    };
    let settings = SolverSettings {
        divergence_tolerance: 1e-12,
        viscous_tolerance: 1e-12,
        max_cycles: 100,
        max_iterations: 200,
    };
    (
        FluidSolver::new(grid.clone(), props, settings),
        FluidState::at_rest(grid),
    )
}

/// The largest deviation from the uniform stream after `steps` steps started from it (the faces
/// must keep it: no spurious shear at the free-stream faces, no pressure wave from the outflow
/// face), and the largest divergence times Δt.
fn deviation_from_the_stream(grid: Grid, steps: usize) -> (f64, f64) {
    let (mut solver, mut state) = solver_at_rest(&grid, 0.01);
    state.velocity[0].fill(1.0);
    let dt = 0.25 * grid.spacing[0];
    let mut divergence = 0.0f64;
    for _ in 0..steps {
        solver.step(&mut state, dt);
        divergence = divergence.max(settle::fluid::max_divergence(&grid, &state.velocity) * dt);
    }
    let mut deviation = 0.0f64;
    for (c, field) in state.velocity.iter().enumerate() {
        let layout = grid.face_layout(c);
        // Every face, the outflow face included.
        let last = |a: usize| {
            if a == c {
                grid.cells[a]
            } else {
                layout.range[a].1
            }
        };
        for k in layout.range[2].0..=last(2) {
            for j in layout.range[1].0..=last(1) {
                for i in layout.range[0].0..=last(0) {
                    let expected = if c == 0 { 1.0 } else { 0.0 };
                    deviation = deviation.max((field.at(i, j, k) - expected).abs());
                }
            }
        }
    }
    (deviation, divergence)
}

#[test]
fn a_uniform_stream_from_a_free_stream_face_to_an_outflow_face_stays_uniform() {
    let h = 1.0 / 16.0;
    let axes = [
        AxisCoordinates::uniform(32, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
    ];
    let (deviation, divergence) = deviation_from_the_stream(stream_box(axes), 20);
    println!("uniform: max |u − U| = {deviation:.3e}, max |∇·u| Δt = {divergence:.3e}");
    assert!(deviation < 1e-9, "{deviation}");
    assert!(divergence < 1e-11, "{divergence}");
}

#[test]
fn a_uniform_stream_stays_uniform_on_a_stretched_grid() {
    let h = 1.0 / 24.0;
    let stretched = |core: usize, side: usize, length: f64| {
        let growth: f64 = (1..=side).map(|m| 1.08f64.powi(m as i32)).sum();
        let h = length / (core as f64 + 2.0 * growth);
        AxisCoordinates::stretched(0.0, h, core, [side, side], [1.08; 2], false)
    };
    let axes = [
        stretched(24, 8, 2.0),
        stretched(8, 4, 1.0),
        stretched(8, 4, 1.0),
    ];
    let _ = h;
    let (deviation, divergence) = deviation_from_the_stream(stream_box(axes), 20);
    println!("stretched: max |u − U| = {deviation:.3e}, max |∇·u| Δt = {divergence:.3e}");
    assert!(deviation < 1e-9, "{deviation}");
    assert!(divergence < 1e-11, "{divergence}");
}

/// The impulsive start: the box at rest, the stream switched on at the faces. The first
/// projection sets the fluid moving with the inflow, the lateral faces drag the layers next to
/// them like walls moving with the stream, the outflow face lets it go, and the flow relaxes to
/// the uniform stream (measured: 2.9e-5 after 1 s, 3.5e-9 after 2 s, round-off from 3 s).
#[test]
fn an_impulsively_started_stream_relaxes_to_the_uniform_stream() {
    let h = 1.0 / 16.0;
    let grid = stream_box([
        AxisCoordinates::uniform(32, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
    ]);
    let (mut solver, mut state) = solver_at_rest(&grid, 0.1);
    let dt = 0.25 * h;
    let mut history = Vec::new();
    for step in 1..=384 {
        solver.step(&mut state, dt);
        if step % 64 == 0 {
            let deviation = state.velocity[0]
                .data
                .iter()
                .enumerate()
                .filter(|(n, _)| {
                    let (i, j, k) = (n % 34, (n / 34) % 18, n / (34 * 18));
                    (1..=32).contains(&i) && (1..=16).contains(&j) && (1..=16).contains(&k)
                })
                .fold(0.0f64, |m, (_, u)| m.max((u - 1.0).abs()));
            history.push(deviation);
        }
    }
    println!("max |u − U| every 64 steps (1 s): {history:?}");
    assert!(history[1] < 1e-8, "{history:?}");
    assert!(history[2..].iter().all(|&d| d < 1e-10), "{history:?}");
}
