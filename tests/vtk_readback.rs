//! Snapshots read back with the real VTK library (PyPI `vtk`, installed by `.ci/run`): a field
//! with known values survives the round trip, and every file of a run's `.pvd` opens.

mod common;
use common::{settle, SMALL_CAVITY, SMALL_SETTLING};
use settle::grid::{AxisCoordinates, Boundary, Field, Grid};
use std::process::Command;

fn python_has_vtk() -> bool {
    Command::new("python3")
        .args(["-c", "import vtk"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// In CI the check must run; elsewhere a missing `vtk` is reported and the test returns.
fn require_vtk() -> bool {
    if python_has_vtk() {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "python3 cannot import vtk (pip install vtk)"
    );
    eprintln!("vtk_readback: python3 cannot import vtk (pip install vtk); not checked here");
    false
}

fn python(script: &str, args: &[&str]) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vtk_readback.py");
    let out = Command::new("python3")
        .arg(path)
        .arg(script)
        .args(args)
        .output()
        .unwrap();
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "vtk check failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// u = x, v = 10 + y, w = 100 + z at every face of `grid`, ghosts included.
fn linear_velocity(grid: &Grid) -> [Field; 3] {
    let mut velocity: [Field; 3] = std::array::from_fn(|_| Field::zeros(grid.cells));
    for (c, field) in velocity.iter_mut().enumerate() {
        for k in 0..grid.cells[2] + 2 {
            for j in 0..grid.cells[1] + 2 {
                for i in 0..grid.cells[0] + 2 {
                    let face = grid.face(c, [i, j, k][c]);
                    field.set(i, j, k, [0.0, 10.0, 100.0][c] + face);
                }
            }
        }
    }
    velocity
}

#[test]
fn linear_field_round_trips_through_vtk() {
    if !require_vtk() {
        return;
    }
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let grid = Grid::uniform([4, 3, 2], [0.5, 0.5, 0.5], [1.0, 2.0, 3.0], [[wall; 2]; 3]);
    // u = x, v = 10 + y, w = 100 + z on the faces: cell averages are exact, ∇·u = 3.
    let velocity = linear_velocity(&grid);
    let mut pressure = Field::zeros(grid.cells);
    for k in 1..=2 {
        for j in 1..=3 {
            for i in 1..=4 {
                let value = grid.centre(0, i) + 2.0 * grid.centre(1, j) + 3.0 * grid.centre(2, k);
                pressure.set(i, j, k, value);
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("linear.vtr");
    let water = settle::rheology::Rheology::Newtonian { viscosity: 1e-3 };
    settle::run::write_fields(&path, &grid, &velocity, &pressure, &water).unwrap();
    python("linear", &[path.to_str().unwrap()]);
}

#[test]
fn stretched_coordinates_round_trip_through_vtk() {
    if !require_vtk() {
        return;
    }
    let wall = Boundary::Wall { velocity: [0.0; 3] };
    let x = AxisCoordinates::stretched(1.0, 0.5, 4, [3, 3], [1.1, 1.1], false);
    let grid = Grid::from_axes(
        [
            x,
            AxisCoordinates::uniform(3, 0.5, 2.0),
            AxisCoordinates::uniform(2, 0.5, 3.0),
        ],
        [[wall; 2]; 3],
    );
    // u = x, v = 10 + y, w = 100 + z on the faces: ∇·u = 3 on any grid.
    let velocity = linear_velocity(&grid);
    let pressure = Field::zeros(grid.cells);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stretched.vtr");
    let water = settle::rheology::Rheology::Newtonian { viscosity: 1e-3 };
    settle::run::write_fields(&path, &grid, &velocity, &pressure, &water).unwrap();
    let coordinates: Vec<String> = grid
        .vertex_coordinates(0)
        .iter()
        .map(|x| format!("{x:.17e}"))
        .collect();
    std::fs::write(dir.path().join("stretched.vtr.x"), coordinates.join("\n")).unwrap();
    python("stretched", &[path.to_str().unwrap()]);
}

#[test]
fn every_snapshot_of_a_run_opens_in_vtk() {
    if !require_vtk() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cavity.toml"), SMALL_CAVITY).unwrap();
    let out = settle(&["run", "cavity.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    python(
        "pvd",
        &[dir.path().join("run/fields.pvd").to_str().unwrap()],
    );
}

#[test]
fn particle_snapshots_open_in_vtk_in_the_same_series() {
    if !require_vtk() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("settling.toml"), SMALL_SETTLING).unwrap();
    let out = settle(&["run", "settling.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index = std::fs::read_to_string(dir.path().join("run/fields.pvd")).unwrap();
    assert!(
        index.contains(r#"part="1" file="fields/particles_00000000.vtp""#),
        "{index}"
    );
    python(
        "pvd",
        &[dir.path().join("run/fields.pvd").to_str().unwrap()],
    );
}
