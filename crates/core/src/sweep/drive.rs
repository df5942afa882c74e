//! Driving the cases: a pool of worker threads of the sweep's own, each
//! taking the next case when it is free, and one case run with its errors
//! and panics turned into a failure text.

use super::error::SweepError;
use super::grid::Grid;
use super::journal::Outcome;
use super::runner::{CaseRow, CaseRunner, McapRequest};
use crate::error::error_chain;
use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The most worker threads a sweep takes: each case runs on one thread, so
/// more than the cores only costs memory; this bounds a mistyped `--jobs`.
pub const MAX_JOBS: usize = 256;

/// The worker threads (`jobs`, or all cores for 0) and a rayon pool of
/// that many threads, owned by one sweep call (never the global pool).
/// More than [`MAX_JOBS`] is refused.
pub(crate) fn build_pool(jobs: usize) -> Result<(usize, rayon::ThreadPool), SweepError> {
    if jobs > MAX_JOBS {
        return Err(SweepError::TooManyJobs {
            jobs,
            max: MAX_JOBS,
        });
    }
    let jobs = if jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_JOBS))
    } else {
        jobs
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|source| SweepError::Pool { jobs, source })?;
    Ok((jobs, pool))
}

/// Calls `body(i)` for `i` in `0..n` on `workers` threads of `pool`, each
/// taking the next `i` when it is free; no new `i` starts once `cancel` or
/// `stop` is set.
pub(super) fn drive(
    pool: &rayon::ThreadPool,
    workers: usize,
    n: usize,
    cancel: &AtomicBool,
    stop: &AtomicBool,
    body: impl Fn(usize) + Sync,
) {
    let next = AtomicUsize::new(0);
    let worker = || {
        while !(cancel.load(Ordering::SeqCst) || stop.load(Ordering::SeqCst)) {
            let i = next.fetch_add(1, Ordering::SeqCst);
            if i >= n {
                break;
            }
            body(i);
        }
    };
    pool.scope(|s| {
        for _ in 0..workers.min(n) {
            s.spawn(|_| worker());
        }
    });
}

/// Warns (once per column) about columns of `row` that the runner's
/// `columns()` did not announce: they are left out of the results.
pub(super) fn warn_unannounced(
    announced: &HashSet<&str>,
    row: &CaseRow,
    case_id: &str,
    warned: &mut HashSet<String>,
    warnings: &mut Vec<String>,
) {
    for (name, _) in &row.columns {
        if !announced.contains(name.as_str()) && warned.insert(name.clone()) {
            warnings.push(format!(
                "case {case_id}: the runner returned column `{name}`, which its columns() did not list; it is left out of the results"
            ));
        }
    }
}

/// Text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string())
}

/// Why a case did not give a row.
pub(super) struct Failure {
    /// The failure text (one line).
    pub(super) message: String,
    /// An output file could not be written (no space, permission, a
    /// removed directory): the environment's fault, not the case's, so the
    /// sweep stops and the case stays pending for `--resume`.
    pub(super) environmental: bool,
}

/// Whether `e` is an output file that cannot be written, rather than
/// something the case itself causes.
fn is_environmental(e: &crate::Error) -> bool {
    use crate::io::OutputError;
    matches!(
        e,
        crate::Error::Output(OutputError::Write { .. } | OutputError::Mcap { .. })
            | crate::Error::Sweep(SweepError::Io { .. })
    )
}

/// Runs point `k`; any error or panic becomes the failure text (one line).
pub(super) fn run_one(
    grid: &Grid,
    runner: &dyn CaseRunner,
    k: usize,
    mcap: Option<&McapRequest>,
) -> Result<CaseRow, Failure> {
    let fail = |message: String, environmental: bool| Failure {
        message: message
            .split('\n')
            .map(str::trim_end)
            .collect::<Vec<_>>()
            .join("; "),
        environmental,
    };
    let case = grid.case(k).map_err(|e| fail(error_chain(&e), false))?;
    match catch_unwind(AssertUnwindSafe(|| runner.run(&case, mcap))) {
        Ok(Ok(row)) => Ok(row),
        Ok(Err(e)) => Err(fail(error_chain(&e), is_environmental(&e))),
        Err(payload) => Err(fail(
            format!("the runner panicked: {}", panic_message(payload.as_ref())),
            false,
        )),
    }
}

/// A case that ran (or failed), with its wall time.
pub(super) struct Ran {
    pub(super) outcome: Outcome,
    pub(super) error: Option<String>,
    /// Set when the case could not write its output ([`Failure::environmental`]).
    pub(super) environmental: bool,
    pub(super) row: CaseRow,
    pub(super) elapsed: Duration,
}

/// [`run_one`] timed, its failure turned into an empty row.
pub(super) fn run_timed(
    grid: &Grid,
    runner: &dyn CaseRunner,
    k: usize,
    mcap: Option<&McapRequest>,
) -> Ran {
    let t0 = Instant::now();
    let result = run_one(grid, runner, k, mcap);
    let elapsed = t0.elapsed();
    match result {
        Ok(row) => Ran {
            outcome: Outcome::Ok,
            error: None,
            environmental: false,
            row,
            elapsed,
        },
        Err(f) => Ran {
            outcome: Outcome::Failed,
            error: Some(f.message),
            environmental: f.environmental,
            row: CaseRow::new(),
            elapsed,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jobs_are_bounded() {
        let e = build_pool(100_000).err().unwrap();
        assert!(e.is_input_error());
        assert_eq!(
            e.to_string(),
            "jobs = 100000: at most 256 worker threads (each case runs on one thread)"
        );
        assert_eq!(build_pool(2).unwrap().0, 2);
    }
}
