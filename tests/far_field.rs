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
    let props = FluidProperties {
        density: 1.0,
        rheology,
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

/// A channel 0 ≤ y ≤ 2 between walls (h = 1), 8 h long, fed by a uniform stream at its
/// flow rate through a free-stream face and left through an outflow face, in creeping flow
/// (Re = U h ρ/μ ≲ 0.1). The flow develops from the uniform inflow to the Herschel–Bulkley
/// Poiseuille profile of that flow rate, G = −∂p/∂x = 1 (VALIDATION.md §5.1), within a few h;
/// the developed profile, its pressure gradient and its plug must reach the outflow face
/// unchanged. The periodic channel gives the profile within 1 % of u_plug at 32 cells
/// (`hb_poiseuille_profile`), the bound held here up to the face.
#[test]
#[ignore = "not met yet (issue 21): the last cells before the outflow face never settle with a yield-stress fluid (docs/VALIDATION.md, far-field faces); 90 s: cargo test --release --test far_field -- --ignored"]
fn a_herschel_bulkley_channel_develops_to_the_exact_profile_and_leaves_through_the_outflow_face() {
    let (cells, length) = (32, 8.0);
    let h = 2.0 / cells as f64;
    let law = herschel_bulkley();
    let exact = HbPoiseuille {
        yield_stress: law.yield_stress,
        consistency: law.consistency,
        flow_index: law.flow_index,
    };
    let mean = exact.flow_rate() / 2.0;
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let inflow = Boundary::FreeStream {
        velocity: [mean, 0.0, 0.0],
    };
    let grid = Grid::from_axes(
        [
            AxisCoordinates::uniform((length / h) as usize, h, 0.0),
            AxisCoordinates::uniform(cells, h, 0.0),
            AxisCoordinates::uniform(1, h, 0.0),
        ],
        [
            [inflow, Boundary::Outflow],
            [wall; 2],
            [Boundary::Periodic; 2],
        ],
    );
    let rheology = Rheology::HerschelBulkley(law);
    let (mut solver, mut state) = solver_for(&grid, rheology);
    let u_plug = exact.velocity(0.0);
    let dt = 0.05;
    while state.max_change() > 1e-9 * u_plug || state.step < 10 {
        let stats = solver.step(&mut state, dt);
        assert!(stats.viscous.converged, "step {}: {stats:?}", state.step);
        assert!(
            state.step < 1500,
            "not steady after 1500 steps: max change {:.3e} per step",
            state.max_change()
        );
    }
    let nx = grid.cells[0];
    let profile_error = |i: usize| {
        (1..=cells)
            .map(|j| {
                let u = 0.5 * (state.velocity[0].at(i - 1, j, 1) + state.velocity[0].at(i, j, 1));
                (u - exact.velocity(grid.centre(1, j) - 1.0)).abs() / u_plug
            })
            .fold(0.0, f64::max)
    };
    let mut diagnostics = YieldDiagnostics::new(&grid);
    diagnostics.compute(&grid, &state.velocity, &rheology);
    let plug_error_cells = |i: usize| {
        let unyielded = (1..=cells)
            .filter(|&j| diagnostics.yielded.at(i, j, 1) < 0.5)
            .count();
        (0.5 * unyielded as f64 * h - exact.yield_stress).abs() / h
    };
    // −∂p/∂x at the centre line over the developed half, against G = 1.
    let gradient = |i: usize| {
        let p = |i: usize| {
            0.5 * (state.pressure.at(i, cells / 2, 1) + state.pressure.at(i, cells / 2 + 1, 1))
        };
        -(p(i + 1) - p(i - 1)) / (2.0 * h)
    };
    println!(
        "steady after {} steps; profile error / u_plug at x = 2h, 4h, 6h, the outflow cell: {:.4} {:.4} {:.4} {:.4}; plug error [cells] at 6h and the outflow cell: {:.2} {:.2}; G at 5h, 6h, 7h: {:.4} {:.4} {:.4}",
        state.step,
        profile_error(nx / 4),
        profile_error(nx / 2),
        profile_error(3 * nx / 4),
        profile_error(nx),
        plug_error_cells(3 * nx / 4),
        plug_error_cells(nx),
        gradient(5 * nx / 8),
        gradient(3 * nx / 4),
        gradient(7 * nx / 8),
    );
    for i in [nx / 2, 3 * nx / 4, nx] {
        assert!(
            profile_error(i) < 0.01,
            "profile at cell {i}: {}",
            profile_error(i)
        );
        assert!(
            plug_error_cells(i) <= 1.0,
            "plug at cell {i}: {} cells",
            plug_error_cells(i)
        );
    }
    for i in [5 * nx / 8, 3 * nx / 4, 7 * nx / 8] {
        assert!(
            (gradient(i) - 1.0).abs() < 0.01,
            "G at cell {i}: {}",
            gradient(i)
        );
    }
}
