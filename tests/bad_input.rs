//! Malformed case files: each gives exit status 2 and one line naming the file and the key,
//! never a panic (issue 2, "Bad input").

mod common;
use common::{settle, SMALL_CAVITY};

/// (what is wrong, the TOML edit as (from, to) on the small cavity, text the message must name)
const CASES: &[(&str, (&str, &str), &str)] = &[
    (
        "negative viscosity",
        ("viscosity = 0.01", "viscosity = -1"),
        "fluid.viscosity must be > 0, got -1",
    ),
    (
        "zero density",
        ("density = 1.0", "density = 0.0"),
        "fluid.density",
    ),
    (
        "misspelt key",
        ("viscosity = 0.01", "visc = 0.01"),
        "fluid.visc",
    ),
    ("unknown table", ("[output]", "[outputs]"), "outputs"),
    (
        "cell count the multigrid cannot coarsen",
        ("cells = [16, 16, 1]", "cells = [18, 16, 1]"),
        "domain.cells[0]",
    ),
    (
        "periodic count not a power of two",
        ("cells = [16, 16, 1]", "cells = [16, 16, 3]"),
        "domain.cells[2]",
    ),
    (
        "unpaired periodic face",
        ("z_max = \"periodic\"", "z_max = \"wall\""),
        "boundary.z_max",
    ),
    (
        "wall moving through itself",
        ("velocity = [1.0, 0.0, 0.0]", "velocity = [1.0, 0.5, 0.0]"),
        "boundary.y_max.velocity[1]",
    ),
    (
        "unknown boundary type",
        ("x_min = \"wall\"", "x_min = \"wal\""),
        "boundary.x_min",
    ),
    ("missing face", ("x_min = \"wall\"\n", ""), "boundary.x_min"),
    (
        "missing viscosity",
        ("viscosity = 0.01\n", ""),
        "fluid.viscosity",
    ),
    ("no stop condition", ("steps = 20\n", ""), "time.end_time"),
    (
        "fixed dt together with cfl",
        ("cfl = 0.5", "cfl = 0.5\ndt = 0.01"),
        "time.cfl",
    ),
    ("CFL above one", ("cfl = 0.5", "cfl = 1.5"), "time.cfl"),
    (
        "negative domain size",
        ("size = [1.0, 1.0, 0.0625]", "size = [1.0, -1.0, 0.0625]"),
        "domain.size[1]",
    ),
    (
        "cells given as a string",
        ("cells = [16, 16, 1]", "cells = \"16\""),
        "domain.cells",
    ),
    ("zero steps", ("steps = 20", "steps = 0"), "time.steps"),
    (
        "series interval zero",
        ("series_every = 5", "series_every = 0"),
        "output.series_every",
    ),
    (
        "velocity on a free-slip face",
        (
            "x_min = \"wall\"",
            "x_min = { type = \"free-slip\", velocity = [0.0, 1.0, 0.0] }",
        ),
        "boundary.x_min.velocity",
    ),
    (
        "divergence tolerance above one",
        ("[output]", "[solver]\ndivergence_tolerance = 2.0\n[output]"),
        "solver.divergence_tolerance",
    ),
    (
        "health CFL below the target",
        ("[output]", "[health]\nmax_cfl = 0.4\n[output]"),
        "health.max_cfl",
    ),
    (
        "stretched cells",
        ("size = [1.0, 1.0, 0.0625]", "size = [4.0, 1.0, 0.0625]"),
        "domain.size",
    ),
    (
        "unknown key in a face table",
        (
            "type = \"wall\", velocity",
            "type = \"wall\", speed = 1.0, velocity",
        ),
        "boundary.y_max.speed",
    ),
    (
        "TOML syntax error",
        ("density = 1.0", "density = = 1.0"),
        "TOML syntax error",
    ),
];

#[test]
fn malformed_case_files_exit_2_with_a_one_line_message_naming_the_key() {
    assert!(CASES.len() >= 15);
    let dir = tempfile::tempdir().unwrap();
    for (i, (what, (from, to), expected)) in CASES.iter().enumerate() {
        assert!(SMALL_CAVITY.contains(from), "{what}: the edit must apply");
        let text = SMALL_CAVITY.replacen(from, to, 1);
        let name = format!("bad_{i:02}.toml");
        std::fs::write(dir.path().join(&name), text).unwrap();
        let out = settle(&["run", &name, "--out", &format!("out_{i:02}")], dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{what}: exit status; stderr: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{what}: panicked: {stderr}");
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{what}: one line expected, got: {stderr}");
        assert!(
            lines[0].contains(&name),
            "{what}: the message names the file: {stderr}"
        );
        assert!(
            lines[0].contains(expected),
            "{what}: expected `{expected}` in: {stderr}"
        );
        assert!(
            !dir.path().join(format!("out_{i:02}")).exists(),
            "{what}: nothing written"
        );
    }
}

/// (what is wrong, the `[fluid.rheology]` table that replaces `viscosity = 0.01`, the key named)
const RHEOLOGY_CASES: &[(&str, &str, &str)] = &[
    (
        "negative yield stress",
        "model = \"bingham\"\nyield_stress = -1.0\nplastic_viscosity = 0.1\nregularisation = \"papanastasiou\"\nexponent = 100.0",
        "fluid.rheology.yield_stress must be ≥ 0",
    ),
    (
        "flow index zero",
        "model = \"herschel-bulkley\"\nyield_stress = 1.0\nconsistency = 0.1\nflow_index = 0.0\nregularisation = \"papanastasiou\"\nexponent = 100.0",
        "fluid.rheology.flow_index must be > 0",
    ),
    (
        "papanastasiou exponent zero (unbounded viscosity)",
        "model = \"bingham\"\nyield_stress = 1.0\nplastic_viscosity = 0.1\nregularisation = \"papanastasiou\"\nexponent = 0.0",
        "fluid.rheology.exponent must be > 0",
    ),
    (
        "plateau below the plastic viscosity",
        "model = \"bingham\"\nyield_stress = 1.0\nplastic_viscosity = 0.1\nregularisation = \"bi-viscosity\"\nplateau_viscosity = 0.05",
        "fluid.rheology.plateau_viscosity",
    ),
    (
        "negative Bercovier–Engelman epsilon",
        "model = \"bingham\"\nyield_stress = 1.0\nplastic_viscosity = 0.1\nregularisation = \"bercovier-engelman\"\nepsilon = -1e-3",
        "fluid.rheology.epsilon must be > 0",
    ),
    (
        "yield-stress model without a regularisation",
        "model = \"bingham\"\nyield_stress = 1.0\nplastic_viscosity = 0.1",
        "fluid.rheology.regularisation",
    ),
    (
        "parameter of another regularisation",
        "model = \"bingham\"\nyield_stress = 1.0\nplastic_viscosity = 0.1\nregularisation = \"papanastasiou\"\nexponent = 100.0\nepsilon = 1e-3",
        "fluid.rheology.epsilon",
    ),
    (
        "unknown model",
        "model = \"casson\"",
        "fluid.rheology.model",
    ),
    (
        "power law without a shear-rate floor",
        "model = \"power-law\"\nconsistency = 0.1\nflow_index = 0.5",
        "fluid.rheology.minimum_shear_rate",
    ),
    (
        "misspelt rheology key",
        "model = \"newtonian\"\nviscocity = 0.01",
        "fluid.rheology.viscocity",
    ),
];

#[test]
fn meaningless_rheology_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (what, table, expected)) in RHEOLOGY_CASES.iter().enumerate() {
        let text = SMALL_CAVITY.replacen(
            "viscosity = 0.01",
            &format!("\n[fluid.rheology]\n{table}"),
            1,
        );
        let name = format!("rheology_{i:02}.toml");
        std::fs::write(dir.path().join(&name), text).unwrap();
        let out = settle(&["run", &name, "--out", &format!("out_{i:02}")], dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{what}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{what}: expected `{expected}` in: {stderr}"
        );
    }
}

#[test]
fn viscosity_and_a_rheology_table_together_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let text = SMALL_CAVITY.replacen(
        "viscosity = 0.01",
        "viscosity = 0.01\n\n[fluid.rheology]\nmodel = \"newtonian\"\nviscosity = 0.01",
        1,
    );
    std::fs::write(dir.path().join("both.toml"), text).unwrap();
    let out = settle(&["run", "both.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fluid.viscosity must be left out"));
}

#[test]
fn a_missing_case_file_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = settle(&["run", "no_such_case.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no_such_case.toml"));
}

#[test]
fn an_unknown_verification_case_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = settle(&["verify", "no_such_case"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ghia_re100_centreline"));
}

#[test]
fn bad_arguments_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = settle(&["run", "case.toml", "--threads", "0"], dir.path());
    assert_eq!(out.status.code(), Some(2));
}
