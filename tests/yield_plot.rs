//! `settle plot yield`: the yielded region of a towed Bingham sphere drawn from its last
//! snapshot, and the plane's envelope against the summary's; bad input exits 2.

mod common;
use common::{settle, SMALL_SETTLING};

/// A parsed `… A d along the motion, B d across` line of the plot's output.
fn envelope_in_plane(stdout: &str) -> (f64, f64) {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("yielded envelope in the plane:"))
        .unwrap_or_else(|| panic!("no envelope line in {stdout}"));
    let numbers: Vec<f64> = line.split(' ').filter_map(|w| w.parse().ok()).collect();
    (numbers[0], numbers[1])
}

#[test]
fn the_yield_surface_of_a_towed_bingham_sphere_is_drawn_with_the_summarys_envelope() {
    let dir = tempfile::tempdir().unwrap();
    // Re 1, Bi 10, n 0.7 in the 8 d × 4 d × 4 d box at 8 cells per diameter, for 1 d/U.
    let case = "kind = \"towed\"\n[towed]\nreynolds = 1.0\nbingham = 10.0\nflow_index = 0.7\nlength = 8\nwidth = 4\nduration = 1.0\n[output]\nseries_every = 10\n";
    std::fs::write(dir.path().join("towed.toml"), case).unwrap();
    let out = settle(&["run", "towed.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = settle(&["plot", "yield", "run"], dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The towed sphere moves along x relative to the fluid: the plane holds x.
    assert!(stdout.contains("plane y–x"), "{stdout}");
    let svg = std::fs::read_to_string(dir.path().join("run/yield_surface.svg")).unwrap();
    assert!(
        svg.contains("yield surface") && svg.contains("Bi 10, n 0.7"),
        "{svg:.2000}"
    );
    let png = std::fs::read(dir.path().join("run/yield_surface.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // The plane holds the axis, so it sees the envelope's 3-D extent along the motion within
    // the cell (d/8) a plane on a Cartesian lattice can miss. Across, it sees one azimuth: here
    // the envelope fills the 4 d box to its corners (2.8 d from the axis), the plane only to
    // its sides (2 d); it can never see farther than the 3-D envelope, beyond the half cell its
    // layers lie off the plane.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("run/summary.json")).unwrap(),
    )
    .unwrap();
    let (along, across) = envelope_in_plane(&stdout);
    let expected = |key: &str| summary["outputs"][key].as_f64().unwrap();
    let cell = 0.125;
    assert!(
        along > 0.5,
        "the envelope reaches beyond the surface: {along} d"
    );
    assert!(
        (along - expected("envelope_along")).abs() <= cell + 1e-9,
        "along: {along} d in the plane, {} d in the summary",
        expected("envelope_along")
    );
    assert!(
        across <= expected("envelope_across") + cell / 2.0,
        "across: {across} d in the plane, {} d in the summary",
        expected("envelope_across")
    );
    // Another snapshot by its step; a missing one is named with those there are.
    let out = settle(
        &["plot", "yield", "run", "--step", "0", "-o", "first"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.path().join("first.svg").exists() && dir.path().join("first.png").exists());
    let out = settle(&["plot", "yield", "run", "--step", "7"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--step 7") && stderr.contains("it has 0, "),
        "{stderr}"
    );
}

#[test]
fn a_fluid_without_a_yield_stress_or_a_folder_without_a_run_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("newtonian.toml"), SMALL_SETTLING).unwrap();
    let out = settle(&["run", "newtonian.toml", "--out", "run"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (args, expected) in [
        (
            vec!["plot", "yield", "run"],
            "fluid.yield_stress must be > 0",
        ),
        (
            vec!["plot", "yield", "nowhere"],
            "nowhere/case.toml: cannot read",
        ),
        (
            vec!["plot", "yield", "run", "--window", "0"],
            "--window must be a positive",
        ),
    ] {
        let out = settle(&args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}
