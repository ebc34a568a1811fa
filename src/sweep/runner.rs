//! Running a sweep: the cases of this shard that are not done, `jobs` at a time, each on its
//! own pool of `threads_per_job` threads.
//!
//! A started sweep skips the cases whose status is done, runs again those left running by a
//! killed sweep (the back-end resumes them from what their folder holds) and, unless asked
//! to retry them, leaves the failed ones as they are. A case that fails, or whose back-end
//! panics, is recorded as failed with its error and the others go on. Shard $i$ of $N$ takes
//! the cases whose index is $i$ modulo $N$.

use super::design::SweepCase;
use super::manifest::{
    case_folder, entry, read_status, write_manifest, write_status, Manifest, State, Status,
};
use crate::io::write_atomic;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// What runs one case.
pub trait Backend: Sync {
    /// Runs `case` (its resolved file is `folder/case.toml`) with its outputs in `folder`,
    /// continuing an interrupted run found there; an error says why it failed.
    fn run(&self, case: &SweepCase, folder: &Path) -> Result<(), String>;
}

/// One shard of a sweep split over `count` processes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `i/N` (0 ≤ i < N).
    pub fn parse(text: &str) -> Option<Shard> {
        let (i, n) = text.split_once('/')?;
        let (index, count) = (i.trim().parse().ok()?, n.trim().parse().ok()?);
        (index < count).then_some(Shard { index, count })
    }

    pub fn holds(&self, case: &SweepCase) -> bool {
        case.index % self.count == self.index
    }
}

/// How a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    pub jobs: usize,
    pub threads_per_job: usize,
    pub shard: Shard,
    /// Run the failed cases again.
    pub retry_failed: bool,
}

/// The counts a progress display shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Cases of this shard.
    pub total: usize,
    pub done: usize,
    pub running: usize,
    pub failed: usize,
    /// Done before this start.
    pub skipped: usize,
}

/// What a sweep did.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub counts: Counts,
    /// The failed cases of this shard (before this start too, unless retried): id and error.
    pub failures: Vec<(String, String)>,
    pub manifest: PathBuf,
}

/// Why a sweep could not run at all.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot start the threads of a job: {0}")]
    Threads(String),
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The manifest of a sweep in memory, written out on every change.
struct Record<'a> {
    sweep: &'a Path,
    spec: String,
    cases: &'a [SweepCase],
    statuses: Mutex<Vec<Status>>,
}

impl Record<'_> {
    fn set(&self, index: usize, status: Status) -> Result<(), SweepError> {
        let mut statuses = self
            .statuses
            .lock()
            .expect("no job panics holding the lock");
        statuses[index] = status;
        self.write(&statuses)
    }

    fn write(&self, statuses: &[Status]) -> Result<(), SweepError> {
        let manifest = Manifest {
            spec: self.spec.clone(),
            version: env!("CARGO_PKG_VERSION").into(),
            cases: self
                .cases
                .iter()
                .zip(statuses.iter())
                .map(|(case, status)| entry(case, status.clone()))
                .collect(),
        };
        let path = self.sweep.join("manifest.json");
        write_manifest(self.sweep, &manifest).map_err(io_error(&path))
    }
}

/// Runs the `cases` of `spec_file` in `sweep` with `backend`; `progress` sees the counts after
/// every change.
pub fn run_sweep(
    spec_file: &str,
    cases: &[SweepCase],
    sweep: &Path,
    backend: &dyn Backend,
    options: &Options,
    progress: &(dyn Fn(&Counts) + Sync),
) -> Result<Report, SweepError> {
    std::fs::create_dir_all(sweep).map_err(io_error(sweep))?;
    let statuses: Vec<Status> = cases
        .iter()
        .map(|c| read_status(&case_folder(sweep, &c.id)))
        .collect();
    let mine: Vec<usize> = (0..cases.len())
        .filter(|&k| options.shard.holds(&cases[k]))
        .collect();
    let waiting: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&k| match statuses[k].state {
            State::Done => false,
            State::Failed => options.retry_failed,
            State::Pending | State::Running => true,
        })
        .collect();
    let failed_before: Vec<(String, String)> = mine
        .iter()
        .filter(|&&k| statuses[k].state == State::Failed && !options.retry_failed)
        .map(|&k| {
            let error = statuses[k].error.clone().unwrap_or_default();
            (cases[k].id.clone(), error)
        })
        .collect();
    let done_before = mine
        .iter()
        .filter(|&&k| statuses[k].state == State::Done)
        .count();
    let counts = Mutex::new(Counts {
        total: mine.len(),
        skipped: done_before,
        done: done_before,
        failed: failed_before.len(),
        running: 0,
    });
    let record = Record {
        sweep,
        spec: spec_file.into(),
        cases,
        statuses: Mutex::new(statuses),
    };
    // The manifest lists every case from the start.
    record.write(&record.statuses.lock().expect("not poisoned"))?;
    progress(&counts.lock().expect("not poisoned"));
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(failed_before);
    let job = || -> Result<(), SweepError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(options.threads_per_job)
            .build()
            .map_err(|e| SweepError::Threads(e.to_string()))?;
        loop {
            let Some(&k) = waiting.get(next.fetch_add(1, Ordering::Relaxed)) else {
                return Ok(());
            };
            let case = &cases[k];
            let folder = case_folder(sweep, &case.id);
            let case_file = folder.join("case.toml");
            write_atomic(&case_file, case.resolved.as_bytes()).map_err(io_error(&case_file))?;
            let running = Status {
                state: State::Running,
                error: None,
                wall_time: None,
            };
            write_status(&folder, &running).map_err(io_error(&folder))?;
            record.set(k, running)?;
            counts.lock().expect("not poisoned").running += 1;
            progress(&counts.lock().expect("not poisoned"));
            let clock = Instant::now();
            let result = catch_unwind(AssertUnwindSafe(|| {
                pool.install(|| backend.run(case, &folder))
            }))
            .unwrap_or_else(|panic| {
                let reason = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown".into());
                Err(format!("the run panicked: {reason}"))
            });
            let wall_time = Some(clock.elapsed().as_secs_f64());
            let status = match result {
                Ok(()) => Status {
                    state: State::Done,
                    error: None,
                    wall_time,
                },
                Err(error) => {
                    failures
                        .lock()
                        .expect("not poisoned")
                        .push((case.id.clone(), error.clone()));
                    Status {
                        state: State::Failed,
                        error: Some(error),
                        wall_time,
                    }
                }
            };
            write_status(&folder, &status).map_err(io_error(&folder))?;
            let state = status.state;
            record.set(k, status)?;
            let mut c = counts.lock().expect("not poisoned");
            c.running -= 1;
            if state == State::Done {
                c.done += 1;
            } else {
                c.failed += 1;
            }
            progress(&c);
        }
    };
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..options.jobs.max(1)).map(|_| scope.spawn(job)).collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .expect("a job's own errors are returned, not thrown")
            })
            .collect::<Result<Vec<()>, SweepError>>()
    })?;
    let mut failures = failures.into_inner().expect("not poisoned");
    failures.sort();
    Ok(Report {
        counts: counts.into_inner().expect("not poisoned"),
        failures,
        manifest: sweep.join("manifest.json"),
    })
}
