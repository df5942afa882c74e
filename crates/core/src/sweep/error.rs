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
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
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
    #[error("cannot start {jobs} worker threads: {message}")]
    Pool {
        /// Requested threads.
        jobs: usize,
        /// The operating system's message.
        message: String,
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
    /// What the case loader said (part of this error's message, so not
    /// a separate `source()`).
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
        format!("{}: {head}: {}{more}", self.grid, self.error)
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

    pub(crate) fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        SweepError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl From<CaseError> for SweepError {
    fn from(e: CaseError) -> Self {
        SweepError::Grid(e)
    }
}
