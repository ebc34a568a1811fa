//! Far-field faces (issue 21): a free stream in, an outflow face out.

use settle::fluid::{FluidProperties, FluidSolver, FluidState, SolverSettings, YieldDiagnostics};
use settle::grid::{AxisCoordinates, Boundary, Grid};
use settle::rheology::{HerschelBulkley, Regularisation, Rheology};
use settle::verify::HbPoiseuille;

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
    solver_for(grid, Rheology::Newtonian { viscosity })
}

/// A solver for `rheology` at unit density on `grid`, with tight tolerances, and its fluid at
/// rest.
fn solver_for(grid: &Grid, rheology: Rheology) -> (FluidSolver, FluidState) {
    solver_with(grid, rheology, None)
}

/// [`solver_for`] with the viscous solve's `reduction` (`SolverSettings::viscous_reduction`).
fn solver_with(
    grid: &Grid,
    rheology: Rheology,
    reduction: Option<f64>,
) -> (FluidSolver, FluidState) {
    let props = FluidProperties {
        density: 1.0,
        rheology,
        acceleration: [0.0; 3],
    };
    let settings = SolverSettings {
        divergence_tolerance: 1e-12,
        viscous_tolerance: 1e-12,
        viscous_reduction: reduction,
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
    deviation_of(grid, Rheology::Newtonian { viscosity: 0.01 }, steps)
}

/// [`deviation_from_the_stream`] for a fluid of `rheology`.
fn deviation_of(grid: Grid, rheology: Rheology, steps: usize) -> (f64, f64) {
    let (mut solver, mut state) = solver_for(&grid, rheology);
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

/// A Herschel–Bulkley fluid (τ_y = 0.3, K = 1, n = 0.7; Papanastasiou m = 10³ s).
fn herschel_bulkley() -> HerschelBulkley {
    HerschelBulkley::new(
        0.3,
        1.0,
        0.7,
        Regularisation::Papanastasiou { exponent: 1e3 },
    )
    .unwrap()
}

/// A plug: the uniform stream of a yield-stress fluid is rigid, |τ| = 0 everywhere, and must
/// cross the outflow face as it entered (issue 21: an unyielded plug crosses the boundary
/// unharmed). Its viscosity is the regularisation's plateau, 301 Pa s, where the coupled solve
/// holds it.
#[test]
fn a_yield_stress_plug_crosses_the_outflow_face_unharmed() {
    let h = 1.0 / 16.0;
    let grid = stream_box([
        AxisCoordinates::uniform(32, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
        AxisCoordinates::uniform(16, h, 0.0),
    ]);
    let law = Rheology::HerschelBulkley(herschel_bulkley());
    let (deviation, divergence) = deviation_of(grid.clone(), law, 20);
    println!("plug: max |u − U| = {deviation:.3e}, max |∇·u| Δt = {divergence:.3e}");
    assert!(deviation < 1e-9, "{deviation}");
    assert!(divergence < 1e-11, "{divergence}");
}

/// The cells across the channel of [`developing_channel`].
const CHANNEL_CELLS: usize = 32;

/// A channel 0 ≤ y ≤ 2 between walls (h = 1), 8 h long at 32 cells across (128 × 32 × 1), fed
/// by a uniform stream of speed `mean` through a free-stream face and left through an outflow
/// face, run with steps of 0.05 until the largest change per step is below 1e-9 `scale` (at
/// most `max_steps`). Returns the grid and the final state.
fn developing_channel(
    rheology: Rheology,
    mean: f64,
    scale: f64,
    max_steps: u64,
) -> (Grid, FluidState) {
    let (grid, state, _) = developing_channel_with(rheology, mean, scale, max_steps, None);
    (grid, state)
}

/// [`developing_channel`] with the viscous solve's `reduction`; also returns the viscous
/// solve's iterations summed over the steps.
fn developing_channel_with(
    rheology: Rheology,
    mean: f64,
    scale: f64,
    max_steps: u64,
    reduction: Option<f64>,
) -> (Grid, FluidState, usize) {
    let h = 2.0 / CHANNEL_CELLS as f64;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let inflow = Boundary::FreeStream {
        velocity: [mean, 0.0, 0.0],
    };
    let grid = Grid::from_axes(
        [
            AxisCoordinates::uniform(4 * CHANNEL_CELLS, h, 0.0),
            AxisCoordinates::uniform(CHANNEL_CELLS, h, 0.0),
            AxisCoordinates::uniform(1, h, 0.0),
        ],
        [
            [inflow, Boundary::Outflow],
            [wall; 2],
            [Boundary::Periodic; 2],
        ],
    );
    let (mut solver, mut state) = solver_with(&grid, rheology, reduction);
    let mut iterations = 0;
    while state.max_change() > 1e-9 * scale || state.step < 10 {
        let stats = solver.step(&mut state, 0.05);
        assert!(stats.viscous.converged, "step {}: {stats:?}", state.step);
        assert!(
            state.step < max_steps,
            "not steady after {max_steps} steps: max change {:.3e} per step",
            state.max_change()
        );
        iterations += stats.viscous.cycles;
    }
    (grid, state, iterations)
}

/// The largest |u − exact(y − 1)| / `scale` over the centres of column `i`.
fn column_error(
    grid: &Grid,
    state: &FluidState,
    i: usize,
    exact: impl Fn(f64) -> f64,
    scale: f64,
) -> f64 {
    (1..=CHANNEL_CELLS)
        .map(|j| {
            let u = 0.5 * (state.velocity[0].at(i - 1, j, 1) + state.velocity[0].at(i, j, 1));
            (u - exact(grid.centre(1, j) - 1.0)).abs() / scale
        })
        .fold(0.0, f64::max)
}

/// −∂p/∂x on the centre line at column `i`.
fn centre_line_gradient(state: &FluidState, i: usize) -> f64 {
    let h = 2.0 / CHANNEL_CELLS as f64;
    let mid = CHANNEL_CELLS / 2;
    let p = |i: usize| 0.5 * (state.pressure.at(i, mid, 1) + state.pressure.at(i, mid + 1, 1));
    -(p(i + 1) - p(i - 1)) / (2.0 * h)
}

/// The Newtonian control of the channel below: with ν = 1 (Re = U h/ν = 0.1) the flow develops
/// to the Poiseuille parabola u = (3U/2)(1 − η²), G = 3μU/h², which the quadratic wall closure
/// represents exactly on a uniform grid; the outflow face must let it leave unchanged. The one
/// discrete defect is the flow rate: the cell-centre sum of the parabola misses its integral by
/// δ²/8 = 4.9e-4 (δ = h/16), so the discrete parabola carries U by being that much steeper; 1e-3
/// bounds it. Measured: 4.88e-4 at 4 h, 6 h and the outflow cell, G/(3μU/h²) = 0.999512, steady
/// (1e-9 U per step) after 45 steps (319 with the outflow face's normal velocity held through
/// the viscous solve, before the Neumann closure).
#[test]
fn a_newtonian_channel_develops_to_poiseuille_flow_and_leaves_through_the_outflow_face() {
    let mean = 0.1;
    let (grid, state) =
        developing_channel(Rheology::Newtonian { viscosity: 1.0 }, mean, mean, 2000);
    let nx = grid.cells[0];
    let exact = |eta: f64| 1.5 * mean * (1.0 - eta * eta);
    let errors: Vec<f64> = [nx / 2, 3 * nx / 4, nx]
        .iter()
        .map(|&i| column_error(&grid, &state, i, exact, 1.5 * mean))
        .collect();
    let gradients: Vec<f64> = [5 * nx / 8, 3 * nx / 4, 7 * nx / 8]
        .iter()
        .map(|&i| centre_line_gradient(&state, i) / (3.0 * mean))
        .collect();
    println!(
        "steady after {} steps; profile error / u_max at 4h, 6h, the outflow cell: {:.3e} {:.3e} {:.3e}; G / (3μU/h²) at 5h, 6h, 7h: {:.6} {:.6} {:.6}",
        state.step, errors[0], errors[1], errors[2], gradients[0], gradients[1], gradients[2]
    );
    assert!(errors.iter().all(|&e| e < 1e-3), "{errors:?}");
    assert!(
        gradients.iter().all(|&g| (g - 1.0).abs() < 1e-3),
        "{gradients:?}"
    );
}

/// The Herschel–Bulkley fluid above and its plane Poiseuille flow at G = 1 (VALIDATION.md §5.1).
fn herschel_bulkley_poiseuille() -> (Rheology, HbPoiseuille) {
    let law = herschel_bulkley();
    let exact = HbPoiseuille {
        yield_stress: law.yield_stress,
        consistency: law.consistency,
        flow_index: law.flow_index,
    };
    (Rheology::HerschelBulkley(law), exact)
}

/// The same channel with the Herschel–Bulkley fluid above: it must develop to the
/// Herschel–Bulkley Poiseuille profile of the inflow's flow rate, G = −∂p/∂x = 1 (VALIDATION.md
/// §5.1), and its plug must reach the outflow face unchanged. The periodic channel gives the
/// profile within 1 % of u_plug at 32 cells (`hb_poiseuille_profile`), the bound held here up
/// to the face. This needs the outflow face's normal velocity tied to its last unknown inside
/// the coupled viscous operator: with it held from the step before, the last cells never
/// settled (still 2e-2 u_plug a step after 1500 steps). Measured: steady (1e-9 u_plug per step)
/// after 137 steps; profile error 3.6e-3, 2.7e-3, 2.5e-3 of u_plug at 4 h, 6 h and the outflow
/// cell; the plug's edge within 0.2 cell in all three; G = 0.9938–0.9947 at 5 h–7 h.
#[test]
fn a_herschel_bulkley_channel_develops_to_the_exact_profile_and_leaves_through_the_outflow_face() {
    let (rheology, exact) = herschel_bulkley_poiseuille();
    let u_plug = exact.velocity(0.0);
    let (grid, state) = developing_channel(rheology, exact.flow_rate() / 2.0, u_plug, 1500);
    let (nx, cells) = (grid.cells[0], CHANNEL_CELLS);
    let h = grid.spacing[1];
    let mut diagnostics = YieldDiagnostics::new(&grid);
    diagnostics.compute(&grid, &state.velocity, &rheology);
    let plug_error_cells = |i: usize| {
        let unyielded = (1..=cells)
            .filter(|&j| diagnostics.yielded.at(i, j, 1) < 0.5)
            .count();
        (0.5 * unyielded as f64 * h - exact.yield_stress).abs() / h
    };
    let columns = [nx / 2, 3 * nx / 4, nx];
    let errors = columns.map(|i| column_error(&grid, &state, i, |eta| exact.velocity(eta), u_plug));
    let plugs = columns.map(plug_error_cells);
    let gradients = [5 * nx / 8, 3 * nx / 4, 7 * nx / 8].map(|i| centre_line_gradient(&state, i));
    println!(
        "steady after {} steps; profile error / u_plug at 4h, 6h, the outflow cell: {:.3e} {:.3e} {:.3e}; plug edge error [cells]: {plugs:?}; G at 5h, 6h, 7h: {:.6} {:.6} {:.6}",
        state.step, errors[0], errors[1], errors[2], gradients[0], gradients[1], gradients[2]
    );
    assert!(errors.iter().all(|&e| e < 0.01), "{errors:?}");
    assert!(plugs.iter().all(|&p| p <= 1.0), "{plugs:?}");
    assert!(
        gradients.iter().all(|&g| (g - 1.0).abs() < 0.01),
        "{gradients:?}"
    );
}

/// The inexact viscous solve of a path to a steady state (`SolverSettings::viscous_reduction`)
/// must reach the exact solves' steady state: each step's solve starts from the extrapolated
/// guess, whose residual vanishes at the steady state, so the two paths share their fixed point.
/// The Herschel–Bulkley channel above, once with every step solved to 1e-12 and once with each
/// solve stopped at 1e-2 of its initial residual, both to 1e-9 u_plug a step: the two steady
/// fields must agree to what that stopping rule leaves of each (a change of 1e-9 a step at a
/// contraction of at most 0.99 a step leaves 1e-7; 1e-6 u_plug bounds it). Measured: 9.0e-9;
/// 137 and 189 steps, 1 434 and 395 BiCGStab iterations in all (at this Δt the inexact steps
/// contract the error less per step, and cost a quarter of the iterations).
#[test]
fn an_inexact_viscous_solve_reaches_the_steady_state_of_the_exact_one() {
    let (rheology, exact) = herschel_bulkley_poiseuille();
    let u_plug = exact.velocity(0.0);
    let mean = exact.flow_rate() / 2.0;
    let (_, solved, solved_iterations) =
        developing_channel_with(rheology, mean, u_plug, 1500, None);
    let (_, inexact, inexact_iterations) =
        developing_channel_with(rheology, mean, u_plug, 1500, Some(1e-2));
    let difference = solved
        .velocity
        .iter()
        .zip(&inexact.velocity)
        .flat_map(|(a, b)| a.data.iter().zip(&b.data))
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / u_plug;
    println!(
        "max |u_exact − u_inexact| / u_plug = {difference:.3e}; steps {} and {}, BiCGStab iterations {solved_iterations} and {inexact_iterations}",
        solved.step, inexact.step
    );
    assert!(difference < 1e-6, "{difference:.3e}");
}
