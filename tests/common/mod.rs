//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod synthetic;

use std::path::Path;
use std::process::{Command, Output};

/// Runs the case `text` as `NAME.toml` in `dir` and asserts exit status 2 with one line of
/// stderr containing `expected`.
pub fn rejected_with(dir: &std::path::Path, name: &str, text: &str, what: &str, expected: &str) {
    let file = format!("{name}.toml");
    std::fs::write(dir.join(&file), text).unwrap();
    let out = settle(&["run", &file, "--out", &format!("out_{name}")], dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{what}: {stderr}");
    assert!(
        stderr.contains(expected),
        "{what}: expected `{expected}` in: {stderr}"
    );
}

/// Runs the case `text` as `NAME.toml` in `dir` into `dir/NAME` and asserts that it succeeds.
pub fn run_case(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
    let out = settle(&["run", &format!("{name}.toml"), "--out", name], dir);
    assert!(
        out.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs the `settle` binary with `args` in `dir`.
pub fn settle(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_settle"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the settle binary runs")
}

/// The header and the numeric rows of a CSV file.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `case` (the small cavity or a variant) with its Newtonian water replaced by a Bingham fluid of
/// τ_y = 0.1 Pa and μ_p = 0.01 Pa s (Papanastasiou, m = 100 s).
pub fn with_bingham_fluid(case: &str) -> String {
    assert!(
        case.contains("viscosity = 0.01"),
        "the case has the small cavity's fluid"
    );
    case.replacen(
        "viscosity = 0.01",
        "[fluid.rheology]\nmodel = \"bingham\"\nyield_stress = 0.1\nplastic_viscosity = 0.01\nregularisation = \"papanastasiou\"\nexponent = 100.0",
        1,
    )
}

/// A small valid case: 2-D lid-driven cavity, 16², a few steps.
pub const SMALL_CAVITY: &str = r#"
[domain]
size = [1.0, 1.0, 0.0625]
cells = [16, 16, 1]

[boundary]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = { type = "wall", velocity = [1.0, 0.0, 0.0] }
z_min = "periodic"
z_max = "periodic"

[fluid]
density = 1.0
viscosity = 0.01

[time]
steps = 20
cfl = 0.5

[output]
series_every = 5
fields_interval = 0.05
"#;

/// A small settling case: a sphere of 8 cells across in a closed 24 × 24 × 32 box, a few steps.
pub const SMALL_SETTLING: &str = r#"
[domain]
size = [0.024, 0.024, 0.032]
cells = [24, 24, 32]

[boundary]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = "wall"
z_min = "wall"
z_max = "wall"

[fluid]
density = 1000.0
viscosity = 0.05
gravity = [0.0, 0.0, -9.81]

[time]
steps = 6
cfl = 0.5

[output]
series_every = 2
fields_interval = 0.01

[[particles]]
diameter = 0.008
density = 1500.0
position = [0.012, 0.012, 0.02]
"#;

/// A sphere (8 cells across) held in a uniform stream along x through a periodic 32 × 16 × 16
/// box walled along z, the fringe over the last 12 cells; Re = ρ U d/μ = 8.
pub const SMALL_STREAM: &str = r#"
[domain]
size = [0.032, 0.016, 0.016]
cells = [32, 16, 16]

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

[time]
steps = 6
cfl = 0.5

[output]
series_every = 2
fields_interval = 0.0

[stream]
velocity = [0.1, 0.0, 0.0]
fringe = [0.02, 0.032]

[[particles]]
diameter = 0.008
density = 1000.0
position = [0.008, 0.008, 0.008]
motion = "fixed"
"#;

/// `SMALL_SETTLING`'s sphere made of steel, with contacts.
pub const CONTACTS: &str = r#"
[contacts]
impact_velocity = 0.2
steps_per_collision = 20

[[materials]]
name = "steel"
collision_time = 1e-3
poisson_ratio = 0.3
restitution = 0.9
friction = 0.3
"#;
