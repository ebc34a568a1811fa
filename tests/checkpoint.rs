//! Checkpoint and restart: a run paused, or killed with SIGKILL, and continued with
//! `settle run --resume` writes the same outputs, bit for bit, as the run never stopped; and a
//! checkpoint that cannot be taken up is refused with exit status 2 and why.
//!
//! The case carries every kind of state a step hands to the next: a regularised Bingham fluid
//! (the coupled viscous solve and its lagged viscosity), two immersed spheres (marker forces,
//! inner momenta) resting on the floor and on each other with Hertz–Mindlin contacts
//! (tangential springs, cached contact loads) and lubrication.

mod common;

use common::{settle, SMALL_SETTLING};
use std::path::Path;
use std::time::{Duration, Instant};

const STEPS: u64 = 40;

/// Two steel spheres in a Bingham fluid, the lower one 10 µm above the floor and the upper one
/// 10 µm from the lower, offset sideways so that it rolls off it: both touch within a few steps.
fn resting_pair() -> String {
    format!(
        r#"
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
gravity = [0.0, 0.0, -9.81]

[fluid.rheology]
model = "bingham"
yield_stress = 0.5
plastic_viscosity = 0.05
regularisation = "papanastasiou"
exponent = 100.0

[time]
steps = {STEPS}
cfl = 0.5
# The pair must stay in contact across the restart. At its CFL step (about 1e-2 s, ν Δt/h² ≈ 500
# at the plateau viscosity) the start of a sphere in a nearly rigid fluid rings for some 20 steps
# and separates the two by 0.07 mm (docs/VALIDATION.md, issue 20), so the steps are held at the
# plateau's relaxation time, as the explicit coupling held them.
dt_max = 5e-4

[output]
series_every = 2
fields_interval = 0.001

[[particles]]
diameter = 0.008
density = 8000.0
material = "steel"
position = [0.012, 0.012, 0.00401]

[[particles]]
diameter = 0.008
density = 8000.0
material = "steel"
position = [0.0135, 0.012, 0.011878]
{}"#,
        common::CONTACTS
    )
}

/// The run folder `name` of `resting_pair` in `dir`, run straight through.
fn straight(dir: &Path, name: &str) {
    let out = settle(&["run", "pair.toml", "--out", name], dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `timeseries.csv` without its wall-time column.
fn series_without_wall_time(run: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let wall = header.iter().position(|h| *h == "wall_time").unwrap();
    text.lines()
        .map(|line| {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells.remove(wall);
            cells.join(",")
        })
        .collect()
}

fn summary_without_wall_time(run: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(run.join("summary.json")).unwrap();
    let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    summary["run"]["wall_time"] = serde_json::Value::Null;
    summary
}

/// Asserts that the runs in `a` and `b` wrote the same outputs, bit for bit (the snapshots'
/// arrays are raw binary doubles, the CSV numbers print every bit), wall times apart.
fn assert_same_outputs(a: &Path, b: &Path) {
    assert_eq!(series_without_wall_time(a), series_without_wall_time(b));
    let read = |run: &Path, file: &str| std::fs::read(run.join(file)).unwrap();
    assert!(read(a, "particles.csv") == read(b, "particles.csv"));
    assert_eq!(read(a, "fields.pvd"), read(b, "fields.pvd"));
    let mut snapshots: Vec<_> = std::fs::read_dir(a.join("fields"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    snapshots.sort();
    for name in &snapshots {
        let file = Path::new("fields").join(name);
        let file = file.to_str().unwrap();
        assert!(read(a, file) == read(b, file), "{file} differs");
    }
    assert_eq!(summary_without_wall_time(a), summary_without_wall_time(b));
    assert!(
        !b.join("checkpoint.bin").exists(),
        "a finished run keeps no checkpoint"
    );
}

/// The spheres touch the floor and each other at the end (so the contacts' state was live
/// across the restart).
fn assert_in_contact(run: &Path) {
    let mut reader = csv::Reader::from_path(run.join("particles.csv")).unwrap();
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let [lower, upper] = [&rows[rows.len() - 2], &rows[rows.len() - 1]];
    let (centre, radius) = (|r: &Vec<f64>| [r[3], r[4], r[5]], 0.004);
    let (a, b) = (centre(lower), centre(upper));
    let distance = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    assert!(
        a[2] < radius,
        "the lower sphere is off the floor: z = {}",
        a[2]
    );
    assert!(distance < 2.0 * radius, "the spheres are apart: {distance}");
}

#[test]
fn a_run_paused_and_resumed_is_bit_for_bit_the_run_never_stopped() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pair.toml"), resting_pair()).unwrap();
    straight(dir.path(), "straight");
    assert_in_contact(&dir.path().join("straight"));
    let snapshots = std::fs::read_dir(dir.path().join("straight/fields")).unwrap();
    assert!(
        snapshots.count() > 4,
        "snapshots on both sides of the restart"
    );

    let half = (STEPS / 2).to_string();
    let out = settle(
        &[
            "run",
            "pair.toml",
            "--out",
            "halves",
            "--pause-at-step",
            &half,
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("paused after 20 steps"), "{stderr}");
    assert!(stderr.contains("settle run --resume halves"), "{stderr}");
    let halves = dir.path().join("halves");
    assert!(halves.join("checkpoint.bin").exists());
    assert!(!halves.join("summary.json").exists());

    let out = settle(&["run", "--resume", "halves", "--threads", "1"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("resumed from"), "{stderr}");
    assert_same_outputs(&dir.path().join("straight"), &halves);
}

#[test]
fn a_run_killed_after_a_checkpoint_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pair.toml"), resting_pair()).unwrap();
    straight(dir.path(), "straight");

    // A checkpoint at every health check (every 10 steps), killed once the first is written.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_settle"))
        .args(["run", "pair.toml", "--out", "killed"])
        .args(["--checkpoint-interval", "1e-9"])
        .current_dir(dir.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let killed = dir.path().join("killed");
    let clock = Instant::now();
    while !killed.join("checkpoint.bin").exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "it ended before its first checkpoint"
        );
        assert!(
            clock.elapsed() < Duration::from_secs(120),
            "no checkpoint after 2 min"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !killed.join("summary.json").exists(),
        "the run finished before it was killed"
    );

    let out = settle(&["run", "--resume", "killed"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert_same_outputs(&dir.path().join("straight"), &killed);
}

#[test]
fn a_checkpoint_that_cannot_be_taken_up_is_refused_with_why() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pair.toml"), resting_pair()).unwrap();
    let refused = |args: &[&str], expected: &str| {
        let out = settle(args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{args:?}: expected `{expected}` in {stderr}"
        );
    };

    // A finished run has nothing to continue.
    straight(dir.path(), "finished");
    refused(&["run", "--resume", "finished"], "holds no checkpoint");

    // A case file edited after the checkpoint is another case. (A wall limit already spent
    // pauses at the first health check, step 10.)
    let out = settle(
        &[
            "run",
            "pair.toml",
            "--out",
            "edited",
            "--wall-limit",
            "1e-6",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("paused after 10 steps"), "{stderr}");
    let case = dir.path().join("edited/case.toml");
    let text = std::fs::read_to_string(&case).unwrap();
    std::fs::write(&case, text.replace("steps = 40", "steps = 50")).unwrap();
    refused(
        &["run", "--resume", "edited"],
        "was written for another case",
    );

    // A damaged checkpoint.
    std::fs::write(&case, &text).unwrap();
    let checkpoint = dir.path().join("edited/checkpoint.bin");
    let bytes = std::fs::read(&checkpoint).unwrap();
    std::fs::write(&checkpoint, &bytes[..bytes.len() / 2]).unwrap();
    refused(
        &["run", "--resume", "edited"],
        "is not a checkpoint this settle",
    );

    // A case file and --resume at once, and a checkpoint interval that is not a time.
    refused(
        &["run", "pair.toml", "--resume", "edited"],
        "cannot be used with",
    );
    refused(
        &[
            "run",
            "pair.toml",
            "--out",
            "x",
            "--checkpoint-interval",
            "0",
        ],
        "--checkpoint-interval must be a positive number of seconds",
    );
}

#[test]
fn a_settling_column_paused_and_resumed_reaches_the_same_terminal_state() {
    // The arrested column of `settling_cases` (Y = 0.1, Ga = 10): its terminal monitor's window
    // (at least 10 steps, and the run's last) spans the restart, which lands on the health
    // check (every 2 steps) after half the steps.
    let dir = tempfile::tempdir().unwrap();
    let case = "kind = \"settling-column\"\n[settling]\ndensity_ratio = 2.0\ngalileo = 10.0\nyield_number = 0.1\nwidth = 4\nheight = 8\n[output]\nseries_every = 10\n[health]\nevery = 2\n";
    std::fs::write(dir.path().join("column.toml"), case).unwrap();
    let out = settle(&["run", "column.toml", "--out", "straight"], dir.path());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let straight = dir.path().join("straight");
    let steps = summary_without_wall_time(&straight)["run"]["steps"]
        .as_u64()
        .unwrap();
    assert!(steps > 10, "it ended after {steps} steps");

    let half = (steps / 2).to_string();
    let out = settle(
        &[
            "run",
            "column.toml",
            "--out",
            "halves",
            "--pause-at-step",
            &half,
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = settle(&["run", "--resume", "halves"], dir.path());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let halves = dir.path().join("halves");
    assert_eq!(summary_without_wall_time(&halves)["status"], "arrested");
    assert_same_outputs(&straight, &halves);
}

/// A sphere settling in water through the uniform core of a box stretched along x and y (5
/// cells growing by about 1.06 on each side of a 24-cell core), 12 steps: the small settling
/// box, widened and stretched.
fn stretched_settling() -> String {
    let text = SMALL_SETTLING
        .replacen(
            "size = [0.024, 0.024, 0.032]\ncells = [24, 24, 32]\n",
            "size = [0.036, 0.036, 0.032]\ncells = [34, 34, 32]\n\n[domain.core]\nlower = [0.006, 0.006, 0.0]\nsize = [0.024, 0.024, 0.032]\ncells = [24, 24, 32]\n",
            1,
        )
        .replacen("steps = 6\n", "steps = 12\n", 1)
        .replacen("fields_interval = 0.01\n", "fields_interval = 0.002\n", 1)
        .replacen("position = [0.012, 0.012, 0.02]", "position = [0.018, 0.018, 0.02]", 1);
    assert!(
        text.contains("[domain.core]")
            && text.contains("steps = 12")
            && text.contains("0.018, 0.018")
    );
    text
}

#[test]
fn a_run_on_a_stretched_grid_paused_and_resumed_is_bit_for_bit_the_run_never_stopped() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("stretched.toml"), stretched_settling()).unwrap();
    let out = settle(&["run", "stretched.toml", "--out", "straight"], dir.path());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = settle(
        &[
            "run",
            "stretched.toml",
            "--out",
            "halves",
            "--pause-at-step",
            "6",
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = settle(&["run", "--resume", "halves", "--threads", "1"], dir.path());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_outputs(&dir.path().join("straight"), &dir.path().join("halves"));
}
