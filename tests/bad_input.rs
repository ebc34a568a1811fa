//! Malformed case files: each gives exit status 2 and one line naming the file and the key,
//! never a panic (issue 2, "Bad input").

mod common;
use common::{
    read_csv, rejected_with, run_case, settle, with_bingham_fluid, CONTACTS, SMALL_CAVITY,
    SMALL_SETTLING, SMALL_STREAM,
};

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
        "unknown key `fluid.visc` (allowed here: density, viscosity, gravity, body_force, rheology)",
    ),
    (
        "unknown table",
        ("[output]", "[outputs]"),
        "unknown key `outputs` (allowed here: kind, domain, boundary,",
    ),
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
        "free stream without its velocity",
        ("x_min = \"wall\"", "x_min = \"free-stream\""),
        "boundary.x_min.velocity",
    ),
    (
        "free-stream and periodic faces on one axis",
        (
            "z_max = \"periodic\"",
            "z_max = { type = \"free-stream\", velocity = [1.0, 0.0, 0.0] }",
        ),
        "boundary.z_max must be periodic, since its opposite face boundary.z_min is",
    ),
    (
        "an unknown step limit",
        ("cfl = 0.5", "cfl = 0.5\nstep_limit = \"fast\""),
        "time.step_limit must be \"cfl\" or \"stability\", got \"fast\"",
    ),
    (
        "a step limit with a fixed step",
        ("cfl = 0.5", "dt = 0.01\nstep_limit = \"stability\""),
        "time.step_limit must be given only without a fixed time.dt",
    ),
    (
        "an inexact viscous solve on a time-accurate path",
        ("[output]", "[solver]\nviscous_reduction = 0.01\n\n[output]"),
        "solver.viscous_reduction must be given only with time.step_limit = \"stability\"",
    ),
    (
        "an inexact viscous solve that reduces nothing",
        (
            "cfl = 0.5\n\n[output]",
            "cfl = 0.5\nstep_limit = \"stability\"\n\n[solver]\nviscous_reduction = 1.0\n\n[output]",
        ),
        "solver.viscous_reduction must be in (0, 1), got 1",
    ),
    (
        "a velocity on an outflow face",
        (
            "x_max = \"wall\"",
            "x_max = { type = \"outflow\", velocity = [1.0, 0.0, 0.0] }",
        ),
        "boundary.x_max.velocity must be given only for a wall or a free stream",
    ),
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
        rejected_with(
            dir.path(),
            &format!("rheology_{i:02}"),
            &text,
            what,
            expected,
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

/// (what is wrong, the `[[particles]]` block replacing the valid one, text the message must name)
const PARTICLE_CASES: &[(&str, &str, &str)] = &[
    (
        "overlapping spheres",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.008, 0.012, 0.016]\n[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.014, 0.012, 0.016]",
        "particles[1].position must not overlap particles[0]",
    ),
    (
        "spheres closer than one cell",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.006, 0.012, 0.016]\n[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.0145, 0.012, 0.016]",
        "particles[1].position must keep at least one cell",
    ),
    (
        "sphere crossing a wall",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.002, 0.012, 0.016]",
        "particles[0].position[0] must keep the sphere inside the domain along x",
    ),
    (
        "sphere outside the domain",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.5]",
        "particles[0].position[2]",
    ),
    (
        "sphere touching the wall within a cell",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.0045, 0.012, 0.016]",
        "from the x_min boundary",
    ),
    (
        "fewer than 8 cells per diameter",
        "[[particles]]\ndiameter = 0.006\ndensity = 1500.0\nposition = [0.012, 0.012, 0.016]",
        "particles[0].diameter must span at least 8 cells",
    ),
    (
        "negative density",
        "[[particles]]\ndiameter = 0.008\ndensity = -1.0\nposition = [0.012, 0.012, 0.016]",
        "particles[0].density must be > 0",
    ),
    (
        "a release time for a free sphere",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.016]\nrelease_time = 0.1",
        "particles[0].release_time must be given only for a prescribed sphere",
    ),
    (
        "unknown motion",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.016]\nmotion = \"towed\"",
        "particles[0].motion",
    ),
    (
        "a fixed sphere with a velocity",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.016]\nmotion = \"fixed\"\nvelocity = [0.0, 0.0, 1.0]",
        "particles[0].velocity must be left out (or zero) for a fixed particle",
    ),
    (
        "misspelt particle key",
        "[[particles]]\ndiameter = 0.008\ndensity = 1500.0\ncentre = [0.012, 0.012, 0.016]",
        "centre",
    ),
    (
        "a packing that cannot be reached",
        "[packing]\nseed = 1\nvolume_fraction = 0.45\n[[packing.species]]\ndiameter = 0.008\ndensity = 1500.0",
        "packing.volume_fraction must be reachable",
    ),
    (
        "packing shares that do not sum to one",
        "[packing]\nvolume_fraction = 0.05\n[[packing.species]]\ndiameter = 0.008\ndensity = 1500.0\nshare = 0.5\n[[packing.species]]\ndiameter = 0.009\ndensity = 1500.0\nshare = 0.3",
        "packing.species must have shares that sum to 1",
    ),
    (
        "the withdrawn forcing iteration count",
        "[ibm]\nforcing_iterations = 2\n[[particles]]\ndiameter = 0.008\ndensity = 1500.0\nposition = [0.012, 0.012, 0.016]",
        "ibm.forcing_iterations is no longer an input: the forcing is solved each step to a slip tolerance",
    ),
];

#[test]
fn invalid_particles_exit_2_naming_the_key_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let valid = SMALL_SETTLING
        .find("[[particles]]")
        .expect("the small settling case lists its particle");
    for (i, (what, block, expected)) in PARTICLE_CASES.iter().enumerate() {
        let text = format!("{}{block}\n", &SMALL_SETTLING[..valid]);
        rejected_with(
            dir.path(),
            &format!("particles_{i:02}"),
            &text,
            what,
            expected,
        );
    }
}

#[test]
fn particles_on_non_cubic_cells_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let text = SMALL_SETTLING.replace(
        "size = [0.024, 0.024, 0.032]",
        "size = [0.024, 0.03, 0.032]",
    );
    std::fs::write(dir.path().join("stretched.toml"), text).unwrap();
    let out = settle(&["run", "stretched.toml"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("domain.size must give cubic cells"),
        "{stderr}"
    );
}

/// (what is wrong, the `[stream]` line replaced, its replacement, text the message must name)
const STREAM_CASES: &[(&str, &str, &str, &str)] = &[
    (
        "a stream with two components",
        "velocity = [0.1, 0.0, 0.0]",
        "velocity = [0.1, 0.05, 0.0]",
        "stream.velocity must have exactly one non-zero component",
    ),
    (
        "a stream against a wall",
        "velocity = [0.1, 0.0, 0.0]",
        "velocity = [0.0, 0.0, 0.1]",
        "stream.velocity must point along a periodic axis (boundary z_min and z_max periodic)",
    ),
    (
        "a fringe beyond the domain",
        "fringe = [0.02, 0.032]",
        "fringe = [0.02, 0.04]",
        "stream.fringe must lie within [0, 0.032] along x",
    ),
    (
        "a fringe shorter than four cells",
        "fringe = [0.02, 0.032]",
        "fringe = [0.029, 0.032]",
        "end − start ≥ 4e-3 m (4 cells)",
    ),
    (
        "a sphere in the fringe",
        "fringe = [0.02, 0.032]",
        "fringe = [0.01, 0.032]",
        "particles[0].position must keep the sphere out of the stream's fringe",
    ),
    (
        "a negative fringe rate",
        "fringe = [0.02, 0.032]",
        "fringe = [0.02, 0.032]\nrate = -1.0",
        "stream.rate must be > 0",
    ),
    ("no fringe", "fringe = [0.02, 0.032]", "", "stream.fringe"),
];

#[test]
fn invalid_streams_exit_2_naming_the_key_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (what, line, replacement, expected)) in STREAM_CASES.iter().enumerate() {
        assert!(
            SMALL_STREAM.contains(line),
            "{what}: `{line}` not in the case"
        );
        let text = SMALL_STREAM.replace(line, replacement);
        rejected_with(dir.path(), &format!("stream_{i:02}"), &text, what, expected);
    }
}

/// (what, line of `SMALL_SETTLING` + `CONTACTS` to replace, replacement, expected message).
const CONTACT_CASES: &[(&str, &str, &str, &str)] = &[
    (
        "a sphere of an unknown material",
        "density = 1500.0",
        "density = 1500.0\nmaterial = \"brass\"",
        "particles[0].material must name one of the [[materials]]: steel",
    ),
    (
        "two stiffnesses",
        "collision_time = 1e-3",
        "collision_time = 1e-3\nyoung_modulus = 2e11",
        "materials[0].collision_time must not be given together with young_modulus",
    ),
    (
        "no stiffness",
        "collision_time = 1e-3",
        "",
        "materials[0].young_modulus is required",
    ),
    (
        "a restitution of zero",
        "restitution = 0.9",
        "restitution = 0.0",
        "materials[0].restitution must be in (0, 1]",
    ),
    (
        "an incompressible Poisson ratio",
        "poisson_ratio = 0.3",
        "poisson_ratio = 0.5",
        "materials[0].poisson_ratio must be in [0, 0.5)",
    ),
    (
        "negative friction",
        "friction = 0.3",
        "friction = -0.1",
        "materials[0].friction must be ≥ 0",
    ),
    (
        "too few sub-steps per collision",
        "steps_per_collision = 20",
        "steps_per_collision = 5",
        "contacts.steps_per_collision must be ≥ 10",
    ),
    (
        "two materials of one name",
        "friction = 0.3",
        "friction = 0.3\n[[materials]]\nname = \"steel\"\nyoung_modulus = 1e9\npoisson_ratio = 0.3\nrestitution = 0.5\nfriction = 0.1",
        "materials[1].name must differ from materials[0].name",
    ),
    (
        "a zero skin",
        "steps_per_collision = 20",
        "steps_per_collision = 20\nskin = 0.0",
        "contacts.skin must be > 0",
    ),
    (
        "a pipe across a wall axis",
        "steps_per_collision = 20",
        "steps_per_collision = 20\n[contacts.pipe]\naxis = \"z\"\ncentre = [0.012, 0.012]\nradius = 0.01",
        "contacts.pipe.axis must be a periodic axis of the domain",
    ),
    (
        "materials without contacts",
        "[contacts]\nimpact_velocity = 0.2\nsteps_per_collision = 20",
        "",
        "contacts is required",
    ),
];

#[test]
fn invalid_contacts_exit_2_naming_the_key_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let base = format!("{SMALL_SETTLING}{CONTACTS}");
    for (i, (what, line, replacement, expected)) in CONTACT_CASES.iter().enumerate() {
        assert!(base.contains(line), "{what}: `{line}` not in the case");
        let text = base.replacen(line, replacement, 1);
        rejected_with(
            dir.path(),
            &format!("contacts_{i:02}"),
            &text,
            what,
            expected,
        );
    }
}

#[test]
fn contacts_without_materials_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{SMALL_SETTLING}\n[contacts]\nimpact_velocity = 0.2\n");
    rejected_with(
        dir.path(),
        "no_materials",
        &text,
        "contacts without materials",
        "materials is required",
    );
}

/// The small cavity on a stretched grid: a 16² core of 0.4 m in the middle of the 1 m square,
/// 8 cells on each side growing by about 1.1 to the walls.
fn stretched_cavity() -> String {
    SMALL_CAVITY.replacen(
        "size = [1.0, 1.0, 0.0625]\ncells = [16, 16, 1]\n",
        "size = [1.0, 1.0, 0.025]\ncells = [32, 32, 1]\n\n[domain.core]\nlower = [0.3, 0.3, 0.0]\nsize = [0.4, 0.4, 0.025]\ncells = [16, 16, 1]\n",
        1,
    )
}

#[test]
fn a_stretched_cavity_runs() {
    let dir = tempfile::tempdir().unwrap();
    let text = stretched_cavity();
    assert!(text.contains("[domain.core]"));
    std::fs::write(dir.path().join("stretched.toml"), text).unwrap();
    let out = settle(&["run", "stretched.toml"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A yield-stress fluid on a stretched grid (issue 21; validated by `hb_poiseuille_stretched`):
/// the Bingham lid cavity on the stretched grid runs, every viscous solve converged.
#[test]
fn a_stretched_yield_stress_cavity_runs() {
    let dir = tempfile::tempdir().unwrap();
    runs_with_every_viscous_solve_converged(
        dir.path(),
        "stretched",
        &with_bingham_fluid(&stretched_cavity()),
    );
}

/// Runs `text` as `NAME.toml` in `dir` and asserts that it succeeds with every viscous solve of
/// its series converged.
fn runs_with_every_viscous_solve_converged(dir: &std::path::Path, name: &str, text: &str) {
    run_case(dir, name, text);
    let (header, rows) = read_csv(&dir.join(name).join("timeseries.csv"));
    let converged = header
        .iter()
        .position(|h| h == "viscous_converged")
        .unwrap();
    assert!(!rows.is_empty() && rows.iter().all(|row| row[converged] == 1.0));
}

/// (what is wrong, the edit on the stretched cavity, the key and rule named)
const STRETCH_CASES: &[(&str, (&str, &str), &str)] = &[
    (
        "a ratio of one",
        ("cells = [16, 16, 1]\n", "cells = [16, 16, 1]\nmax_ratio = 1.0\n"),
        "domain.core.max_ratio must be above 1 and at most 1.3",
    ),
    (
        "a ratio above the limit",
        ("cells = [16, 16, 1]\n", "cells = [16, 16, 1]\nmax_ratio = 1.5\n"),
        "domain.core.max_ratio must be above 1 and at most 1.3",
    ),
    (
        "too few cells beyond the core",
        ("cells = [32, 32, 1]", "cells = [24, 32, 1]"),
        "domain.cells[0] must give enough cells beyond the core along x for a ratio of neighbouring widths ≤ domain.core.max_ratio = 1.1",
    ),
    (
        "more stretched cells than fit",
        ("cells = [32, 32, 1]", "cells = [32, 96, 1]"),
        "domain.cells[1] must leave room beyond the core along y",
    ),
    (
        "a core outside the domain",
        ("lower = [0.3, 0.3, 0.0]", "lower = [0.7, 0.3, 0.0]"),
        "domain.core.lower[0] must put the core inside the domain along x",
    ),
    (
        "a core with more cells than the domain",
        ("cells = [16, 16, 1]\n", "cells = [40, 16, 1]\n"),
        "domain.core.cells[0] must be between 1 and domain.cells[0] = 32",
    ),
    (
        "a whole-axis core with stretched cells",
        ("cells = [32, 32, 1]", "cells = [32, 32, 2]"),
        "domain.core.cells[2] must equal domain.cells[2] when the core spans the whole z axis",
    ),
    (
        "a core without its lower corner",
        ("lower = [0.3, 0.3, 0.0]\n", ""),
        "domain.core.lower",
    ),
];

#[test]
fn bad_stretching_exits_2_naming_the_key_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let base = stretched_cavity();
    for (i, (what, (from, to), expected)) in STRETCH_CASES.iter().enumerate() {
        assert!(base.contains(from), "{what}: the edit must apply");
        let text = base.replacen(from, to, 1);
        rejected_with(
            dir.path(),
            &format!("stretch_{i:02}"),
            &text,
            what,
            expected,
        );
    }
}

#[test]
fn a_sphere_whose_kernels_leave_the_core_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    // The small settling box stretched along x: a core of 0.010 m in the middle, too narrow for
    // the sphere of 0.008 m and its kernels' 2 cells on either side.
    let text = SMALL_SETTLING.replacen(
        "cells = [24, 24, 32]\n",
        "cells = [22, 24, 32]\n\n[domain.core]\nlower = [0.007, 0.0, 0.0]\nsize = [0.010, 0.024, 0.032]\ncells = [10, 24, 32]\n",
        1,
    );
    rejected_with(
        dir.path(),
        "outside_core",
        &text,
        "a sphere reaching beyond the core",
        "particles[0].position[0] must keep the sphere and its kernels (radius + 2 cells) inside the uniform core along x",
    );
}

/// The stability step limit with a yield-stress fluid (issue 21): the Bingham lid cavity runs
/// at the limit of its least lagged viscosity, every viscous solve converged.
#[test]
fn the_stability_step_limit_runs_a_yield_stress_fluid() {
    let dir = tempfile::tempdir().unwrap();
    let text = with_bingham_fluid(&SMALL_CAVITY.replacen(
        "cfl = 0.5",
        "cfl = 0.5\nstep_limit = \"stability\"",
        1,
    ));
    runs_with_every_viscous_solve_converged(dir.path(), "yield_stability", &text);
}

#[test]
fn a_uniform_periodic_axis_of_a_stretched_grid_keeps_the_power_of_two_rule() {
    let dir = tempfile::tempdir().unwrap();
    let text = stretched_cavity()
        .replacen("cells = [32, 32, 1]", "cells = [32, 32, 3]", 1)
        .replacen("cells = [16, 16, 1]", "cells = [16, 16, 3]", 1)
        .replacen("size = [0.4, 0.4, 0.025]", "size = [0.4, 0.4, 0.075]", 1)
        .replacen("size = [1.0, 1.0, 0.025]", "size = [1.0, 1.0, 0.075]", 1);
    rejected_with(
        dir.path(),
        "stretched_periodic_three",
        &text,
        "three periodic cells along the uniform z axis of a stretched grid",
        "domain.cells[2] must be a power of two on a periodic axis",
    );
}
