//! The sweep runner with a mock back-end: every case runs once, a failure or a panic is
//! recorded and the others go on, a restart skips what is done and reruns what was left
//! running, and shards split the cases between them.

use settle::sweep::{
    case_folder, cases, read_status, run_sweep, Backend, Counts, Manifest, Options, Shard, Spec,
    State, SweepCase,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Writes `summary.json` with the case's viscosity and counts its calls; fails at viscosity
/// 0.03 and panics at 0.04.
#[derive(Default)]
struct Mock {
    calls: Mutex<BTreeMap<String, usize>>,
}

impl Backend for Mock {
    fn run(&self, case: &SweepCase, folder: &Path) -> Result<(), String> {
        *self
            .calls
            .lock()
            .unwrap()
            .entry(case.id.clone())
            .or_default() += 1;
        let viscosity = case.inputs[0].1.as_float().unwrap();
        if viscosity == 0.03 {
            return Err("the mock fails at 0.03".into());
        }
        if viscosity == 0.04 {
            panic!("the mock panics at 0.04");
        }
        assert!(
            folder.join("case.toml").exists(),
            "the case file comes first"
        );
        let summary = format!(
            "{{\"viscosity\": {viscosity}, \"threads\": {}}}",
            rayon::current_num_threads()
        );
        std::fs::write(folder.join("summary.json"), summary).map_err(|e| e.to_string())
    }
}

fn spec(values: &str) -> Spec {
    let text =
        format!("base = \"cavity.toml\"\n[[axes]]\nkey = \"fluid.viscosity\"\nvalues = [{values}]");
    Spec::from_toml(&text, "mock.toml", Path::new("sweeps/examples")).unwrap()
}

fn options(jobs: usize, shard: Shard) -> Options {
    Options {
        jobs,
        threads_per_job: 1,
        shard,
        retry_failed: false,
    }
}

fn run(
    cases: &[SweepCase],
    dir: &Path,
    backend: &Mock,
    options: &Options,
) -> settle::sweep::Report {
    let seen = Mutex::new(Vec::<Counts>::new());
    let report = run_sweep("mock.toml", cases, dir, backend, options, &|c: &Counts| {
        seen.lock().unwrap().push(*c)
    })
    .unwrap();
    let seen = seen.into_inner().unwrap();
    assert_eq!(seen.last(), Some(&report.counts));
    assert!(seen
        .iter()
        .all(|c| c.done + c.failed + c.running <= c.total));
    report
}

fn manifest(dir: &Path) -> Manifest {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn every_case_runs_once_and_a_failure_or_a_panic_is_recorded_while_the_others_go_on() {
    let dir = tempfile::tempdir().unwrap();
    let cases = cases(&spec("0.01, 0.02, 0.03, 0.04, 0.05")).unwrap();
    let mock = Mock::default();
    let report = run(&cases, dir.path(), &mock, &options(2, Shard::ALL));
    assert_eq!(
        (
            report.counts.done,
            report.counts.failed,
            report.counts.total
        ),
        (3, 2, 5)
    );
    assert_eq!(mock.calls.lock().unwrap().values().sum::<usize>(), 5);
    let m = manifest(dir.path());
    assert_eq!(m.cases.len(), 5);
    let states: Vec<State> = m.cases.iter().map(|e| e.status.state).collect();
    use State::{Done, Failed};
    assert_eq!(states, vec![Done, Done, Failed, Failed, Done]);
    assert_eq!(m.cases[0].inputs["fluid.viscosity"], 0.01);
    assert_eq!(
        m.cases[2].status.error.as_deref(),
        Some("the mock fails at 0.03")
    );
    assert!(m.cases[3]
        .status
        .error
        .as_deref()
        .unwrap()
        .contains("panics at 0.04"));
    let failed: Vec<&str> = report.failures.iter().map(|(id, _)| id.as_str()).collect();
    let mut expected = vec![cases[2].id.as_str(), cases[3].id.as_str()];
    expected.sort();
    assert_eq!(failed, expected);
    for case in &cases {
        let folder = case_folder(dir.path(), &case.id);
        let resolved = std::fs::read_to_string(folder.join("case.toml")).unwrap();
        assert_eq!(resolved, case.resolved);
    }
}

#[test]
fn a_restart_skips_the_done_cases_reruns_the_interrupted_ones_and_keeps_the_failed_ones() {
    let dir = tempfile::tempdir().unwrap();
    let cases = cases(&spec("0.01, 0.02, 0.03")).unwrap();
    let first = Mock::default();
    run(&cases, dir.path(), &first, &options(1, Shard::ALL));
    // As a sweep killed while running case 1 would leave it.
    let interrupted = case_folder(dir.path(), &cases[1].id);
    std::fs::write(interrupted.join("status.json"), "{\"state\": \"running\"}").unwrap();
    std::fs::remove_file(interrupted.join("summary.json")).unwrap();
    let second = Mock::default();
    let report = run(&cases, dir.path(), &second, &options(1, Shard::ALL));
    let calls = second.calls.lock().unwrap().clone();
    assert_eq!(calls, BTreeMap::from([(cases[1].id.clone(), 1)]));
    assert_eq!(
        (
            report.counts.skipped,
            report.counts.done,
            report.counts.failed
        ),
        (1, 2, 1)
    );
    assert_eq!(report.failures.len(), 1, "the kept failure still counts");
    assert_eq!(read_status(&interrupted).state, State::Done);
    assert!(interrupted.join("summary.json").exists());
    // Asked to, it runs the failed case again.
    let third = Mock::default();
    let mut retry = options(1, Shard::ALL);
    retry.retry_failed = true;
    run(&cases, dir.path(), &third, &retry);
    let calls = third.calls.lock().unwrap().clone();
    assert_eq!(calls, BTreeMap::from([(cases[2].id.clone(), 1)]));
}

#[test]
fn shards_split_the_cases_and_jobs_do_not_change_what_a_case_writes() {
    let values = "0.01, 0.02, 0.05, 0.06, 0.07";
    let cases = cases(&spec(values)).unwrap();
    let split = tempfile::tempdir().unwrap();
    let mock = Mock::default();
    for index in 0..2 {
        let shard = Shard { index, count: 2 };
        let report = run(&cases, split.path(), &mock, &options(2, shard));
        assert_eq!(report.counts.total, [3, 2][index]);
    }
    let calls = mock.calls.lock().unwrap().clone();
    assert_eq!(calls.len(), 5);
    assert!(calls.values().all(|&n| n == 1));
    let whole = tempfile::tempdir().unwrap();
    run(
        &cases,
        whole.path(),
        &Mock::default(),
        &options(1, Shard::ALL),
    );
    let summaries = |dir: &Path| -> Vec<String> {
        cases
            .iter()
            .map(|c| {
                let path: PathBuf = case_folder(dir, &c.id).join("summary.json");
                std::fs::read_to_string(path).unwrap()
            })
            .collect()
    };
    assert_eq!(summaries(split.path()), summaries(whole.path()));
    assert!(manifest(split.path())
        .cases
        .iter()
        .all(|e| e.status.state == State::Done));
}

#[test]
fn shards_parse_as_i_of_n() {
    assert_eq!(Shard::parse("1/4"), Some(Shard { index: 1, count: 4 }));
    for bad in ["4/4", "1", "a/2", "1/0", "-1/2"] {
        assert_eq!(Shard::parse(bad), None, "{bad}");
    }
}
