//! The errors of a sweep: a bad grid or grid point (the user's input), an
//! output directory that cannot be used, a file that cannot be written.

use crate::case::CaseError;

/// Errors of a sweep. Grid and output-directory problems are the user's
/// input ([`SweepError::is_input_error`]); a failing *case* is not an
/// error of the sweep but a row with status `failed`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The grid file is invalid (syntax, unknown key, bad axis or zip
    /// group); names the grid file and the key path.
    #[error(transparent)]
    Grid(CaseError),
    /// A grid point that the base case rejects (unknown key path, wrong
    /// type, value out of range), found before anything runs.
    #[error(transparent)]
    Point(Box<InvalidPoint>),
    /// The output directory cannot be used (it holds another sweep and
    /// `resume` is off, or it is not a directory).
    #[error("--out {path}: {reason}")]
    OutDir {
        /// The directory.
        path: String,
        /// Why.
        reason: String,
    },
    /// An output file cannot be written or read back.
    #[error("{path}{}", colon(context))]
    Io {
        /// The file.
        path: String,
        /// What was being done, or what is wrong when nothing else is (a
        /// journal line that is not an entry); empty when the cause says it
        /// all.
        context: String,
        /// The cause (an I/O, CSV or JSON error), if any.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
    /// A case could not write its output (no space left, permission
    /// denied, a removed directory): not a failure of the case, so the sweep
    /// stops and the case stays pending; a plain `--resume` reruns it.
    #[error(
        "case {case_id}: the output cannot be written, the sweep stopped: {message} (fix the cause, e.g. free disk space, then --resume reruns the unfinished cases)"
    )]
    Environment {
        /// The case that could not write.
        case_id: String,
        /// The I/O error, with its cause (e.g. "No space left on device").
        message: String,
    },
    /// The runner's columns clash with the sweep's own (`case_id`,
    /// `status`, `error`, an axis key).
    #[error("the runner's column `{name}` clashes with {with}")]
    ColumnClash {
        /// The column name.
        name: String,
        /// What it clashes with.
        with: String,
    },
    /// More worker threads asked for than [`super::MAX_JOBS`].
    #[error("jobs = {jobs}: at most {max} worker threads (each case runs on one thread)")]
    TooManyJobs {
        /// Requested threads.
        jobs: usize,
        /// The limit.
        max: usize,
    },
    /// The thread pool cannot be built.
    #[error("cannot start {jobs} worker threads")]
    Pool {
        /// Requested threads.
        jobs: usize,
        /// Why rayon could not build the pool (the operating system's
        /// message).
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// The sweep was stopped (Ctrl-C, SIGTERM) before every case ran; the
    /// finished cases are kept and `--resume` continues.
    #[error("stopped: {pending} of {total} cases did not run; continue with --resume")]
    Interrupted {
        /// Cases not run.
        pending: usize,
        /// Cases in the shard.
        total: usize,
    },
}

/// A grid point that the base case rejects; see [`SweepError::Point`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.message())]
pub struct InvalidPoint {
    /// Grid file label.
    pub grid: String,
    /// The axis the error is about (`None` when it is at another key,
    /// e.g. one that two axes' values make inconsistent).
    pub axis: Option<String>,
    /// That axis's value at this point.
    pub value: Option<String>,
    /// The other overrides of this point (`key = value, ...`).
    pub others: String,
    /// Zero-based index of the point in expansion order.
    pub index: usize,
    /// Number of grid points.
    pub count: usize,
    /// How many grid points are invalid in all.
    pub invalid_points: usize,
    /// What the case loader said, with its cause (part of this error's
    /// message, so not a separate `source()`).
    pub error: CaseError,
}

impl InvalidPoint {
    fn message(&self) -> String {
        let count = self.count;
        let point = format!("grid point {} of {count}", self.index + 1);
        let head = match (&self.axis, &self.value) {
            (Some(a), Some(v)) if self.others.is_empty() => format!("axis `{a}` = {v} ({point})"),
            (Some(a), Some(v)) => format!("axis `{a}` = {v} ({point}, with {})", self.others),
            _ => format!("{point} ({})", self.others),
        };
        let more = if self.invalid_points > 1 {
            format!(
                " ({} of the {count} grid points are invalid; this is the first)",
                self.invalid_points
            )
        } else {
            String::new()
        };
        format!(
            "{}: {head}: {}{more}",
            self.grid,
            crate::error::error_chain(&self.error)
        )
    }
}

impl SweepError {
    /// Whether the error is the user's input (grid, a grid point, the output
    /// directory): exit status 2.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            SweepError::Grid(_)
                | SweepError::Point(_)
                | SweepError::OutDir { .. }
                | SweepError::TooManyJobs { .. }
        )
    }

    /// [`SweepError::Io`] of `path` caused by `e`.
    pub(crate) fn io(
        path: &std::path::Path,
        e: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        SweepError::Io {
            path: path.display().to_string(),
            context: String::new(),
            source: Some(e.into()),
        }
    }

    /// [`SweepError::Io`] of `path` with no cause but `what`.
    pub(crate) fn io_without_cause(path: &std::path::Path, what: impl Into<String>) -> Self {
        SweepError::Io {
            path: path.display().to_string(),
            context: what.into(),
            source: None,
        }
    }
}

/// `": {text}"`, or nothing for an empty `text`.
fn colon(text: &str) -> String {
    if text.is_empty() {
        String::new()
    } else {
        format!(": {text}")
    }
}

impl From<CaseError> for SweepError {
    fn from(e: CaseError) -> Self {
        SweepError::Grid(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::error_chain;
    use std::error::Error as _;

    #[test]
    fn io_error_keeps_its_cause_as_source() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("no-dir").join("journal.jsonl");
        let io = std::fs::File::open(&path).unwrap_err();
        let old = format!("{}: {io}", path.display());
        let e = SweepError::io(&path, io);
        assert!(
            e.source()
                .and_then(|s| s.downcast_ref::<std::io::Error>())
                .is_some()
        );
        assert_eq!(e.to_string(), path.display().to_string());
        assert_eq!(error_chain(&e), old);
        // Through the top-level error, as the sweep's `error` column and
        // Python print it.
        assert_eq!(error_chain(&crate::Error::Sweep(e)), old);
        let e = SweepError::io_without_cause(&path, "the line at byte 3 is not a journal entry");
        assert!(e.source().is_none());
        assert_eq!(
            error_chain(&e),
            format!(
                "{}: the line at byte 3 is not a journal entry",
                path.display()
            )
        );
    }

    #[test]
    fn an_output_error_keeps_its_cause_through_the_sweep() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("no-dir").join("results.csv");
        let e = super::super::files::create(&path).err().unwrap();
        assert!(matches!(e, SweepError::Io { .. }), "{e}");
        let io = e
            .source()
            .and_then(|s| s.downcast_ref::<std::io::Error>())
            .expect("an io::Error source");
        // As before: `P: cannot create a temporary file in D: <io error>`.
        assert_eq!(
            error_chain(&e),
            format!(
                "{}: cannot create a temporary file in {}: {io}",
                path.display(),
                path.parent().unwrap().display()
            )
        );
    }

    #[test]
    fn a_grids_syntax_error_keeps_the_parsers_error_as_source() {
        let text = "[axes\n";
        let e = crate::sweep::Grid::from_toml_str(text, "g.toml", ".").unwrap_err();
        let SweepError::Grid(g) = &e else {
            panic!("{e:?}")
        };
        let toml = e
            .source()
            .and_then(|s| s.downcast_ref::<crate::case::Cause>())
            .and_then(|c| c.get_ref().downcast_ref::<toml::de::Error>())
            .expect("the parser's error");
        let old = format!("g.toml: syntax error: {}", toml.to_string().trim_end());
        assert_eq!(g.to_string(), "g.toml: syntax error");
        assert_eq!(error_chain(&e), old);
        assert_eq!(error_chain(&crate::Error::Sweep(e)), old);
    }

    #[test]
    fn pool_error_keeps_rayons_error_as_source() {
        // The second global pool cannot be built (the first may already
        // be, with these same default settings).
        let _ = rayon::ThreadPoolBuilder::new().build_global();
        let source = rayon::ThreadPoolBuilder::new().build_global().unwrap_err();
        let old = format!("cannot start 3 worker threads: {source}");
        let e = SweepError::Pool { jobs: 3, source };
        assert!(
            e.source()
                .and_then(|s| s.downcast_ref::<rayon::ThreadPoolBuildError>())
                .is_some()
        );
        assert_eq!(e.to_string(), "cannot start 3 worker threads");
        assert_eq!(error_chain(&e), old);
    }
}
