//! One case end to end: prepare, run, summarize, and optionally stream an
//! MCAP log and write `summary.json` — the unit of work of `run`, `sweep`
//! and the Python `run()`.

use super::run_log::{RunLog, RunLogOptions};
use crate::Error;
use crate::case::Case;
use crate::io::OutputError;
use crate::io::atomic::write_atomic;
use crate::io::mcap::LogSummary;
use crate::simulate::prepare::Prepared;
use crate::simulate::record::Histories;
use crate::simulate::run::{RunResult, Runner};
use crate::simulate::shared::SharedWork;
use crate::simulate::summary::{Summary, summarize};
use std::path::Path;

/// A finished case.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct RunOutput {
    /// Time histories.
    pub result: RunResult,
    /// Headline responses and judged indices.
    pub summary: Summary,
    /// The MCAP log written, if one was asked for.
    pub log: Option<LogSummary>,
}

/// Runs `case`; with `log`, streams it into an MCAP file (written to a
/// temporary and renamed when complete; nothing is left on failure).
pub fn run_case(case: &Case, log: Option<(&Path, RunLogOptions)>) -> Result<RunOutput, Error> {
    run_case_shared(case, log, None, Histories::All)
}

/// [`run_case`], taking the bridge, the profiles and the static reference
/// from `shared` when an earlier case of the same sweep or search built
/// them from the same input (bit-identical results; [`SharedWork`]), and
/// keeping the histories `keep` (the summary and the log are the same
/// whichever: they read only what [`Histories::ForIndices`] keeps, or
/// stream from each frame).
pub fn run_case_shared(
    case: &Case,
    log: Option<(&Path, RunLogOptions)>,
    shared: Option<&SharedWork>,
    keep: Histories,
) -> Result<RunOutput, Error> {
    let prepared = Prepared::with_shared(case, shared)?;
    let runner = Runner::new(&prepared)?.keeping(keep);
    let mut sink = match log {
        Some((path, opts)) => {
            // The log's directory is made only now, when the case has been
            // read and prepared: a bad input leaves nothing behind.
            create_parent_dir(path)?;
            Some(RunLog::create(path, &prepared, runner.probes(), &opts)?)
        }
        None => None,
    };
    let result = runner.run_shared(
        sink.as_mut()
            .map(|s| s as &mut dyn crate::simulate::record::FrameSink),
        shared,
    )?;
    let summary = summarize(&prepared, &result);
    let log = match sink {
        Some(s) => Some(s.finish(&summary)?),
        None => None,
    };
    Ok(RunOutput {
        result,
        summary,
        log,
    })
}

/// Creates the directory `path` is to be written in, if it is missing.
pub fn create_parent_dir(path: &Path) -> Result<(), OutputError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|e| OutputError::write(dir.display(), "", e))
        }
        _ => Ok(()),
    }
}

/// Writes `summary` as pretty JSON to `path`, atomically (temporary file in
/// the same directory, renamed when complete).
pub fn write_summary(path: &Path, summary: &Summary) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(summary)
        .map_err(|e| OutputError::write(path.display(), "", e))?;
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Yang & Yau sprung mass with AAR class 6 roughness, at `speed_kmh`
    /// and irregularity `seed`.
    fn case(speed_kmh: f64, seed: i64) -> Case {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../cases/benchmarks/yang-yau-sprung-mass.toml");
        Case::from_file(path)
            .unwrap()
            .with_overrides([
                ("train.speed_kmh", toml::Value::Float(speed_kmh)),
                ("irregularity.kind", toml::Value::String("aar".into())),
                ("irregularity.class", toml::Value::Integer(6)),
                ("irregularity.seed", toml::Value::Integer(seed)),
            ])
            .unwrap()
    }

    /// Everything a run gives, to the bit (`Debug` prints each f64 so that
    /// it reads back exactly).
    fn fingerprint(out: &RunOutput) -> String {
        format!("{:?}\n{:?}", out.result, out.summary)
    }

    #[test]
    fn shared_work_gives_bit_identical_runs_and_is_reused() {
        let shared = SharedWork::new();
        // Seeds and speeds of one bridge; the third case repeats the first.
        let cases = [
            case(100.0, 1),
            case(100.0, 2),
            case(100.0, 1),
            case(80.0, 1),
        ];
        for c in &cases {
            let fresh = run_case(c, None).unwrap();
            let reused = run_case_shared(c, None, Some(&shared), Histories::All).unwrap();
            assert_eq!(fingerprint(&fresh), fingerprint(&reused));
        }
        let n = shared.counts();
        // One bridge and one standing train (the speed does not enter the
        // statics of a straight track); the repeated seed's profiles reused.
        assert_eq!(n.structures, (1, 3));
        assert_eq!(n.statics, (1, 3));
        assert_eq!(n.profiles.1, 1);
        // The seeds do differ (the test would not see a profile mix-up).
        let a = run_case_shared(&cases[0], None, Some(&shared), Histories::All).unwrap();
        let b = run_case_shared(&cases[1], None, Some(&shared), Histories::All).unwrap();
        assert_ne!(fingerprint(&a), fingerprint(&b));
    }

    #[test]
    fn histories_for_the_indices_give_the_same_summary() {
        // The summary reads none of the histories `ForIndices` leaves out:
        // the same summary to the bit, the kept histories equal, the others
        // empty (a run with car DOFs: the sprung mass's axle masses).
        let c = case(100.0, 3);
        let all = run_case(&c, None).unwrap();
        let some = run_case_shared(&c, None, None, Histories::ForIndices).unwrap();
        assert_eq!(format!("{:?}", all.summary), format!("{:?}", some.summary));
        for (a, b) in all
            .result
            .point_series
            .iter()
            .zip(&some.result.point_series)
        {
            for ((name, x), (_, y)) in a.named().iter().zip(b.named()) {
                if name.starts_with("vel_") {
                    assert!(!x.is_empty() && y.is_empty(), "{name}");
                } else {
                    assert_eq!(*x, y, "{name}");
                }
            }
        }
        for (a, b) in all.result.cars.iter().zip(&some.result.cars) {
            assert!(!a.dof_disp.is_empty() && !a.dof_disp[0].is_empty());
            assert!(b.dof_disp.iter().chain(&b.dof_acc).all(|h| h.is_empty()));
            assert_eq!(a.tyre_force_n, b.tyre_force_n);
            assert_eq!(a.body_acc_vertical_mps2, b.body_acc_vertical_mps2);
        }
        assert_eq!(all.result.time_s, some.result.time_s);
    }

    #[test]
    fn shared_work_is_safe_across_threads() {
        use rayon::prelude::*;
        let shared = SharedWork::new();
        let cases: Vec<Case> = (1..=4).map(|s| case(100.0, s)).collect();
        let fresh: Vec<String> = cases
            .iter()
            .map(|c| fingerprint(&run_case(c, None).unwrap()))
            .collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let reused: Vec<String> = pool.install(|| {
            cases
                .par_iter()
                .map(|c| {
                    fingerprint(&run_case_shared(c, None, Some(&shared), Histories::All).unwrap())
                })
                .collect()
        });
        assert_eq!(fresh, reused);
        assert_eq!(shared.counts().structures.0, 1);
    }
}
