//! `settle sweep`: bad specs exit 2 naming the key, a real sweep of tiny cases runs to the
//! end and a second start skips it, and the Slurm script runs the shards.

mod common;

use common::{settle, SMALL_CAVITY};
use std::path::Path;

fn write_sweep(dir: &Path, spec: &str) {
    std::fs::write(dir.join("base.toml"), SMALL_CAVITY).unwrap();
    std::fs::write(
        dir.join("spec.toml"),
        format!("base = \"base.toml\"\n{spec}"),
    )
    .unwrap();
}

/// The `manifest.json` of the sweep folder `sweep`.
fn read_manifest(sweep: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(sweep.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn bad_specs_exit_2_and_name_the_key() {
    let axis = "[[axes]]\nkey = \"fluid.viscosity\"\n";
    for (what, spec, expected) in [
        (
            "an unknown spec key",
            format!("{axis}values = [0.01]\nshards = 2"),
            "unknown field `shards`",
        ),
        (
            "an empty range",
            format!("{axis}linear = {{ from = 0.01, to = 0.02, count = 0 }}"),
            "axes[0].linear.count must be ≥ 1, got 0",
        ),
        (
            "a cap exceeded",
            format!("cap = 2\n{axis}log = {{ from = 0.01, to = 0.1, count = 3 }}"),
            "cap must be ≥ the number of cases the design gives (3), got 2",
        ),
        (
            "an axis on a key the case does not have",
            "[[axes]]\nkey = \"fluid.viscosty\"\nvalues = [0.01]".into(),
            "unknown key `fluid.viscosty`",
        ),
        (
            "a value the case rejects",
            format!("{axis}values = [0.01, -1.0]"),
            "case 1 (fluid.viscosity = -1.0): fluid.viscosity must be > 0",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        write_sweep(dir.path(), &spec);
        let out = settle(&["sweep", "run", "spec.toml"], dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{what}: expected `{expected}` in {stderr}"
        );
        assert!(!dir.path().join("runs").exists(), "{what}: nothing is run");
    }
}

#[test]
fn a_sweep_of_tiny_cases_runs_to_the_end_and_a_second_start_skips_it() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(
        dir.path(),
        "[[axes]]\nkey = \"fluid.viscosity\"\nlog = { from = 0.01, to = 0.1, count = 3 }",
    );
    let args = ["sweep", "run", "spec.toml", "--jobs", "2", "--out", "sweep"];
    let out = settle(&args, dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("3 of 3 cases done (0 before this start), 0 failed"),
        "{stdout}"
    );
    let manifest = read_manifest(&dir.path().join("sweep"));
    let cases = manifest["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for case in cases {
        assert_eq!(case["state"], "done");
        let folder = dir
            .path()
            .join("sweep/cases")
            .join(case["id"].as_str().unwrap());
        assert!(folder.join("timeseries.csv").exists());
    }
    // The middle of a log axis is the geometric mean of its ends.
    let middle = cases[1]["inputs"]["fluid.viscosity"].as_f64().unwrap();
    assert!((middle / 1e-3f64.sqrt() - 1.0).abs() < 1e-15, "{middle}");
    let again = settle(&args, dir.path());
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(
        stdout.contains("3 of 3 cases done (3 before this start)"),
        "{stdout}"
    );
}

#[test]
fn a_failed_case_makes_the_sweep_exit_1_after_the_others_ran() {
    let dir = tempfile::tempdir().unwrap();
    // A fixed step of 1 s drives the CFL number past the health limit: that run diverges.
    std::fs::write(
        dir.path().join("base.toml"),
        SMALL_CAVITY.replace("cfl = 0.5", "dt = 0.01"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("spec.toml"),
        "base = \"base.toml\"\n[[axes]]\nkey = \"time.dt\"\nvalues = [1.0, 0.01]",
    )
    .unwrap();
    let out = settle(&["sweep", "run", "spec.toml", "--out", "sweep"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("1 case(s) failed"), "{stderr}");
    assert!(stderr.contains("exceeds health.max_cfl"), "{stderr}");
    let manifest = read_manifest(&dir.path().join("sweep"));
    assert_eq!(manifest["cases"][0]["state"], "failed");
    assert!(manifest["cases"][0]["error"]
        .as_str()
        .unwrap()
        .contains("diverged"));
    assert_eq!(
        manifest["cases"][1]["state"], "done",
        "the other case still ran"
    );
}

#[test]
fn the_slurm_script_runs_one_shard_per_array_task() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(
        dir.path(),
        "[[axes]]\nkey = \"fluid.viscosity\"\nvalues = [0.01, 0.02, 0.03]",
    );
    let out = settle(
        &[
            "sweep",
            "slurm",
            "spec.toml",
            "--shards",
            "2",
            "--cpus-per-task",
            "4",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let script = std::fs::read_to_string(dir.path().join("runs/spec/sweep.slurm")).unwrap();
    assert!(script.contains("#SBATCH --array=0-1\n"), "{script}");
    assert!(script.contains("#SBATCH --cpus-per-task=4\n"), "{script}");
    assert!(
        script.contains("--shard \"$SLURM_ARRAY_TASK_ID/2\""),
        "{script}"
    );
}

/// `timeseries.csv` without its last column (the wall time).
fn series_without_wall_time(folder: &Path) -> String {
    std::fs::read_to_string(folder.join("timeseries.csv"))
        .unwrap()
        .lines()
        .map(|line| line.rsplit_once(',').unwrap().0.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_sweep_killed_with_sigkill_and_started_again_gives_what_an_uninterrupted_one_gives() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("base.toml"),
        SMALL_CAVITY.replace("steps = 20", "steps = 400"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("spec.toml"),
        "base = \"base.toml\"\n[[axes]]\nkey = \"fluid.viscosity\"\nvalues = [0.01, 0.02, 0.03, 0.04]",
    )
    .unwrap();
    // A checkpoint at every health check (every 10 steps).
    let run = |out: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_settle"))
            .args([
                "sweep",
                "run",
                "spec.toml",
                "--out",
                out,
                "--threads-per-job",
                "1",
                "--checkpoint-interval",
                "1e-9",
            ])
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    assert!(run("whole").wait().unwrap().success());
    // Kill the second sweep once its second case is running and has a checkpoint.
    let mut child = run("killed");
    let cases = dir.path().join("killed/cases");
    let running = |folder: &Path| {
        std::fs::read_to_string(folder.join("status.json")).is_ok_and(|s| s.contains("running"))
    };
    let checkpointed = |folder: &Path| running(folder) && folder.join("checkpoint.bin").exists();
    let clock = std::time::Instant::now();
    let mut killed_mid_case = false;
    while clock.elapsed().as_secs() < 60 {
        let done = std::fs::read_dir(&cases).map_or(0, |entries| {
            entries
                .flatten()
                .filter(|e| !running(&e.path()) && e.path().join("status.json").exists())
                .count()
        });
        let busy = std::fs::read_dir(&cases)
            .is_ok_and(|mut entries| entries.any(|e| e.is_ok_and(|e| checkpointed(&e.path()))));
        if done >= 1 && busy {
            child.kill().unwrap();
            killed_mid_case = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.wait().unwrap();
    assert!(killed_mid_case, "the sweep was killed while a case ran");
    let left_running = std::fs::read_dir(&cases)
        .unwrap()
        .flatten()
        .filter(|e| running(&e.path()))
        .count();
    assert_eq!(left_running, 1, "SIGKILL left one case running");
    let interrupted: Vec<_> = std::fs::read_dir(&cases)
        .unwrap()
        .flatten()
        .filter(|e| running(&e.path()))
        .map(|e| e.path())
        .collect();
    assert!(run("killed").wait().unwrap().success());
    let log = std::fs::read_to_string(interrupted[0].join("run.log")).unwrap();
    assert!(
        log.contains("resumed from"),
        "the interrupted case started over: {log}"
    );
    let (whole, resumed) = (
        read_manifest(&dir.path().join("whole")),
        read_manifest(&dir.path().join("killed")),
    );
    let ids: Vec<&str> = whole["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids.len(), 4);
    for (n, id) in ids.iter().enumerate() {
        assert_eq!(resumed["cases"][n]["id"], *id);
        assert_eq!(resumed["cases"][n]["state"], "done");
        assert_eq!(
            series_without_wall_time(&dir.path().join("whole/cases").join(id)),
            series_without_wall_time(&dir.path().join("killed/cases").join(id)),
            "case {id}"
        );
    }
    // And the two give the same dataset, but for the wall time.
    let dataset = |sweep: &str| {
        let out = settle(
            &["aggregate", sweep, "-o", &format!("{sweep}.csv")],
            dir.path(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut reader = csv::Reader::from_path(dir.path().join(format!("{sweep}.csv"))).unwrap();
        let header = reader.headers().unwrap().clone();
        let wall = header.iter().position(|h| h == "wall_time").unwrap();
        let rows: Vec<Vec<String>> = reader
            .records()
            .map(|r| {
                let r = r.unwrap();
                let mut row: Vec<String> = r.iter().map(String::from).collect();
                row.remove(wall);
                row
            })
            .collect();
        assert_eq!(rows.len(), 4);
        rows
    };
    assert_eq!(dataset("whole"), dataset("killed"));
}

#[test]
fn the_bundled_example_spec_gives_three_valid_cases() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/examples/cavity_reynolds.toml"
    );
    let spec = settle::sweep::Spec::load(Path::new(path)).unwrap();
    let cases = settle::sweep::cases(&spec).unwrap();
    assert_eq!(cases.len(), 3);
}

#[test]
fn every_bundled_case_and_sweep_spec_is_valid() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let (mut cases, mut specs) = (0, 0);
    for folder in [root.clone(), root.join("examples")] {
        for entry in std::fs::read_dir(&folder).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.display().to_string();
            if text.lines().any(|l| l.starts_with("base = ")) {
                let spec = settle::sweep::Spec::load(&path).unwrap();
                let expanded = settle::sweep::cases(&spec);
                assert!(expanded.is_ok(), "{name}: {:?}", expanded.err());
                specs += 1;
            } else {
                let input = settle::config::Input::from_toml(&text, &name);
                assert!(input.is_ok(), "{name}: {:?}", input.err());
                cases += 1;
            }
        }
    }
    assert!(cases >= 9 && specs >= 3, "{cases} cases, {specs} specs");
}
