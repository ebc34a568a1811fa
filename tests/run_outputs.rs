//! A run's folder, exit statuses and failure handling (issue 2, "Outputs" and "health check").

mod common;
use common::{read_csv, settle, with_bingham_fluid, SMALL_CAVITY};
use settle::config::Case;

#[test]
fn a_run_writes_the_resolved_case_the_series_and_snapshots() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cavity.toml"), SMALL_CAVITY).unwrap();
    let out = settle(
        &["run", "cavity.toml", "--out", "run", "--threads", "2"],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = dir.path().join("run");

    // The resolved case has every default and parses to the same case.
    let resolved = std::fs::read_to_string(run.join("case.toml")).unwrap();
    for key in [
        "divergence_tolerance",
        "max_cycles",
        "max_cfl",
        "origin",
        "gravity",
        "body_force",
    ] {
        assert!(
            resolved.contains(key),
            "resolved case lacks {key}:\n{resolved}"
        );
    }
    let original = Case::from_toml(SMALL_CAVITY, "cavity.toml").unwrap();
    assert_eq!(Case::from_toml(&resolved, "case.toml").unwrap(), original);

    // The time series has a row every 5 steps with the documented columns.
    let series = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let mut lines = series.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "step,time,dt,kinetic_energy,max_divergence,max_divergence_dt,cfl,pressure_cycles,pressure_residual,pressure_converged,viscous_iterations,viscous_residual,viscous_converged,yielded_volume,min_viscosity,max_viscosity,envelope_along,envelope_across,wall_time"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        rows.iter().map(|r| r[0] as u64).collect::<Vec<_>>(),
        vec![5, 10, 15, 20]
    );
    for row in &rows {
        assert!(row[3] > 0.0, "the lid puts energy in");
        assert!(
            row[5] <= original.solver.divergence_tolerance,
            "divergence within tolerance"
        );
        assert!(row[6] <= 0.5 + 1e-9, "CFL within the target");
    }
    assert!(run.join("fields.pvd").exists());
    assert!(run.join("fields/step_00000000.vtr").exists());
    assert!(run.join("fields/step_00000020.vtr").exists());
}

#[test]
fn a_diverging_run_stops_with_status_1_and_saves_the_last_healthy_state() {
    let dir = tempfile::tempdir().unwrap();
    // Re = 10⁴ at a fixed step 20 times the advective limit: the CFL check must stop it.
    let case = SMALL_CAVITY
        .replace("viscosity = 0.01", "viscosity = 0.0001")
        .replace("cfl = 0.5", "dt = 0.5")
        .replace("steps = 20", "steps = 200")
        .replace("[output]", "[health]\nevery = 1\nmax_cfl = 2.0\n[output]");
    std::fs::write(dir.path().join("unstable.toml"), case).unwrap();
    let out = settle(&["run", "unstable.toml", "--out", "run"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("diverged at step"), "{stderr}");
    assert!(stderr.contains("health.max_cfl"), "{stderr}");
    assert!(dir.path().join("run/fields/last_good.vtr").exists());
    assert!(dir.path().join("run/timeseries.csv").exists());
    assert!(!stderr.contains("panicked"));
}

#[test]
fn help_has_examples_and_verify_lists_every_case() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["verify", "--help"],
        vec!["bench", "fluid", "--help"],
    ] {
        let out = settle(&args, dir.path());
        assert!(out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Examples:"),
            "{args:?}"
        );
    }
    let out = settle(&["verify", "--list"], dir.path());
    let listing = String::from_utf8_lossy(&out.stdout);
    for case in settle::verify::registry() {
        assert!(listing.contains(case.name), "{} not listed", case.name);
    }
}

#[test]
fn the_bundled_example_is_a_valid_case() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/examples/cavity.toml");
    let case = Case::load(std::path::Path::new(path)).unwrap();
    assert_eq!(case.grid.cells, [64, 64, 1]);
}

/// A yield-stress fluid may leave through an outflow face (issue 21; validated by the developing
/// Herschel–Bulkley channel of `tests/far_field.rs`): the Bingham lid cavity with its x_max wall
/// replaced by an outflow face runs to the end, its viscous solves converged and its velocity
/// divergence-free.
#[test]
fn a_yield_stress_fluid_runs_with_an_outflow_face() {
    let dir = tempfile::tempdir().unwrap();
    let case =
        with_bingham_fluid(&SMALL_CAVITY.replacen("x_max = \"wall\"", "x_max = \"outflow\"", 1));
    assert!(case.contains("outflow") && case.contains("bingham"));
    std::fs::write(dir.path().join("outflow.toml"), case).unwrap();
    let out = settle(&["run", "outflow.toml", "--out", "outflow"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&dir.path().join("outflow/timeseries.csv"));
    let last = rows.last().unwrap();
    let column = |name: &str| last[header.iter().position(|h| h == name).unwrap()];
    assert_eq!(column("step"), 20.0);
    assert_eq!(column("viscous_converged"), 1.0);
    assert!(column("kinetic_energy").is_finite() && column("kinetic_energy") > 0.0);
    assert!(
        column("max_divergence_dt") < 1e-9,
        "{}",
        column("max_divergence_dt")
    );
}

/// The bundled Bingham channel (VALIDATION.md §5.1): runs to a steady state, its plug moves at the
/// the rms speed it should, the yielded mask and viscosity are in the snapshots, and the
/// yielded volume in the series is the exact one within one cell on each side of each yield surface.
#[test]
fn the_bingham_channel_example_flows_with_a_plug() {
    let dir = tempfile::tempdir().unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/examples/bingham_channel.toml"
    );
    let out = settle(&["run", path, "--out", "bingham"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = dir.path().join("bingham");
    let series = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = series
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let column = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    // 32 cells of 0.625 mm; the plug |η| < 3 mm covers 9.6 cells of the 32.
    let volume = 0.0025 * 0.02 * 0.000625;
    let cell = volume / 32.0;
    let exact_yielded = 0.7 * volume;
    assert!(
        (column("yielded_volume") - exact_yielded).abs() <= 2.0 * cell,
        "yielded volume {} vs {exact_yielded}",
        column("yielded_volume")
    );
    assert!(column("max_viscosity") / column("min_viscosity") > 100.0);
    let vtr = std::fs::read(run.join("fields/step_00000000.vtr")).unwrap();
    let vtr = String::from_utf8_lossy(&vtr);
    for name in ["shear_rate", "viscosity", "stress_invariant", "yielded"] {
        assert!(vtr.contains(&format!("Name=\"{name}\"")), "{name} missing");
    }
    // The resolved case reads back as the same Bingham fluid.
    let case = Case::load(&run.join("case.toml")).unwrap();
    assert_eq!(case.fluid.rheology.name(), "bingham");
    // The rms speed lies below the exact plug speed G (h − y0)²/(2μ_p) and above half of it.
    let exact_plug = 3333.3333333333335 * 0.007f64.powi(2) / 2.0;
    let rms = (2.0 * column("kinetic_energy") / 1000.0 / volume).sqrt();
    assert!(
        rms < exact_plug && rms > 0.5 * exact_plug,
        "rms {rms} vs plug {exact_plug}"
    );
}

#[test]
fn an_earlier_run_is_kept_unless_overwrite_is_given() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cavity.toml"), SMALL_CAVITY).unwrap();
    let first = settle(&["run", "cavity.toml", "--out", "run"], dir.path());
    assert_eq!(first.status.code(), Some(0));
    let series = std::fs::read(dir.path().join("run/timeseries.csv")).unwrap();

    let again = settle(&["run", "cavity.toml", "--out", "run"], dir.path());
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--overwrite"), "{stderr}");
    assert_eq!(
        std::fs::read(dir.path().join("run/timeseries.csv")).unwrap(),
        series
    );

    std::fs::write(dir.path().join("run/notes.txt"), "mine").unwrap();
    let replaced = settle(
        &["run", "cavity.toml", "--out", "run", "--overwrite"],
        dir.path(),
    );
    assert_eq!(replaced.status.code(), Some(0));
    assert!(dir.path().join("run/fields.pvd").exists());
    assert!(
        dir.path().join("run/notes.txt").exists(),
        "only the run's own files are replaced"
    );
}
