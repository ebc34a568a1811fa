//! DEM-only runs from a case file (`[contacts]` and no `[fluid]`): the outputs, the resolved case,
//! determinism over thread counts, and the rules of the case.

mod common;

use common::{rejected_with, settle};
use settle::config::{DemCase, Input};

/// 99 spheres (φ = 0.12) dropped onto a floor, sideways periodic.
const SMALL_POUR: &str = r#"
[domain]
size = [0.006, 0.006, 0.012]

[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "wall"
z_max = "wall"

[time]
steps = 3000

[output]
series_every = 100
fields_interval = 0.005

[packing]
seed = 3
volume_fraction = 0.12

[[packing.species]]
diameter = 0.001
density = 2500.0

[contacts]
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "glass"
young_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.5
friction = 0.5
"#;

#[test]
fn a_dem_only_case_is_read_as_one_and_its_resolved_form_reads_back_the_same() {
    let Input::DemOnly(case) = Input::from_toml(SMALL_POUR, "pour.toml").unwrap() else {
        panic!("a case with [contacts] and no [fluid] is DEM-only");
    };
    assert_eq!(case.particles.len(), 99, "φ V_box / V_sphere");
    assert_eq!(case.dt, None, "the contact step by default");
    let again = DemCase::from_toml(&case.to_toml(), "resolved.toml").unwrap();
    assert_eq!(again, *case);
}

#[test]
fn a_dem_only_run_writes_energies_contacts_and_spheres_the_same_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pour.toml"), SMALL_POUR).unwrap();
    for threads in ["1", "2"] {
        let out = settle(
            &[
                "run",
                "pour.toml",
                "--out",
                &format!("run{threads}"),
                "--threads",
                threads,
            ],
            dir.path(),
        );
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let series = read("run1/timeseries.csv");
    assert!(series
        .starts_with("step,time,dt,kinetic_energy,elastic_energy,gravitational_energy,contacts"));
    assert_eq!(
        series.lines().count(),
        1 + 30,
        "a row every 100 of 3000 steps"
    );
    // The spheres fall: potential energy turns into kinetic energy and some into heat.
    let rows: Vec<Vec<f64>> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert!(last[5] < first[5], "gravitational energy falls");
    assert!(last[3] + last[4] + last[5] <= first[3] + first[4] + first[5]);
    assert_eq!(read("run1/particles.csv"), read("run2/particles.csv"));
    assert_eq!(
        read("run1/timeseries.csv").lines().count(),
        read("run2/timeseries.csv").lines().count()
    );
    let index = read("run1/fields.pvd");
    assert!(index.contains("particles_00000000.vtp"), "{index}");
    assert!(
        !index.contains(".vtr"),
        "no fields without a fluid: {index}"
    );
    assert!(read("run1/case.toml").contains("[[particles]]"));
}

/// (what, line to replace, replacement, expected message).
const RULES: &[(&str, &str, &str, &str)] = &[
    (
        "a grid",
        "size = [0.006, 0.006, 0.012]",
        "size = [0.006, 0.006, 0.012]\ncells = [8, 8, 16]",
        "domain.cells must be left out of a DEM-only case",
    ),
    (
        "a CFL number",
        "steps = 3000",
        "steps = 3000\ncfl = 0.5",
        "time.cfl must be left out of a DEM-only case",
    ),
    (
        "the stability step limit",
        "steps = 3000",
        "steps = 3000\nstep_limit = \"stability\"",
        "time.step_limit must be left out of a DEM-only case",
    ),
    (
        "a solver table",
        "[output]",
        "[solver]\nviscous_tolerance = 1e-8\n[output]",
        "solver must be left out of a DEM-only case",
    ),
    (
        "no spheres",
        "[packing]\nseed = 3\nvolume_fraction = 0.12\n\n[[packing.species]]\ndiameter = 0.001\ndensity = 2500.0\n",
        "",
        "particles is required",
    ),
];

#[test]
fn dem_only_cases_with_fluid_settings_exit_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (what, line, replacement, expected)) in RULES.iter().enumerate() {
        assert!(
            SMALL_POUR.contains(line),
            "{what}: `{line}` not in the case"
        );
        let text = SMALL_POUR.replace(line, replacement);
        rejected_with(dir.path(), &format!("rule_{i}"), &text, what, expected);
    }
}

#[test]
fn the_bundled_poured_packing_example_is_a_dem_only_case() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sweeps/examples/poured_packing.toml");
    let Input::DemOnly(case) = Input::load(&path).unwrap() else {
        panic!("the example has [contacts] and no [fluid]");
    };
    assert_eq!(case.particles.len(), 859);
    assert_eq!(case.steady_tolerance, Some(0.05));
}
