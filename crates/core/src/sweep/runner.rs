//! The interface between a sweep and whatever computes one case: the
//! coupled solver (`app::solver_runner`) in production, a test double
//! (`sweep::fake`) in the sweep's own tests.

use crate::case::Case;
use std::path::PathBuf;

/// How much of a run its MCAP file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum McapLevel {
    /// The resolved case (metadata and TOML attachment) and the `/indices`
    /// summary (`app::run_log::LogLevel::Summary`): a few kilobytes, so a
    /// large sweep can keep one per case.
    Summary,
    /// Also every time history and the `/scene` (`LogLevel::Full`), for the
    /// cases one looks at in Foxglove.
    Full,
}

impl McapLevel {
    /// The name used on the command line and in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            McapLevel::Summary => "summary",
            McapLevel::Full => "full",
        }
    }
}

/// Where and how a runner writes the case's MCAP file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct McapRequest {
    /// Final path (`<out>/cases/<case_id>.mcap`). The runner writes it
    /// atomically ([`crate::io::mcap::McapLog`] writes a temporary and renames
    /// it on `finish`), so an existing file is always complete.
    pub path: PathBuf,
    /// What to log.
    pub level: McapLevel,
}

/// One value of a result row.
#[derive(Debug, Clone, PartialEq)]
pub enum RowValue {
    /// A real number (SI units, named in the column).
    Number(f64),
    /// An integer (counts, flags as 0/1, seeds).
    Integer(i64),
    /// Text (grades, names).
    Text(String),
    /// A yes/no judgement.
    Bool(bool),
    /// No value (not computed for this case).
    Missing,
}

impl From<f64> for RowValue {
    fn from(v: f64) -> Self {
        RowValue::Number(v)
    }
}

impl From<i64> for RowValue {
    fn from(v: i64) -> Self {
        RowValue::Integer(v)
    }
}

impl From<bool> for RowValue {
    fn from(v: bool) -> Self {
        RowValue::Bool(v)
    }
}

impl From<&str> for RowValue {
    fn from(v: &str) -> Self {
        RowValue::Text(v.to_string())
    }
}

impl From<String> for RowValue {
    fn from(v: String) -> Self {
        RowValue::Text(v)
    }
}

impl<T: Into<RowValue>> From<Option<T>> for RowValue {
    fn from(v: Option<T>) -> Self {
        v.map_or(RowValue::Missing, Into::into)
    }
}

/// The flat result row of one case: ordered `(column, value)` pairs with
/// stable column names (every index of `summary.json`, with its unit in the
/// name).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CaseRow {
    /// The columns in the runner's order.
    pub columns: Vec<(String, RowValue)>,
    /// The run's warnings (`summary.json`'s `warnings`): not a column, they
    /// go into the manifest's entry of the case.
    pub warnings: Vec<String>,
}

impl CaseRow {
    /// An empty row.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a column.
    pub fn push(&mut self, name: impl Into<String>, value: impl Into<RowValue>) {
        self.columns.push((name.into(), value.into()));
    }

    /// The value of column `name`, if the row has it.
    pub fn get(&self, name: &str) -> Option<&RowValue> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

/// Runs one case of a sweep. Implementations must be deterministic (same
/// case, same row and same MCAP bytes) and must not spawn threads: the
/// sweep runs many cases at once on its own pool.
pub trait CaseRunner: Sync {
    /// The columns [`CaseRunner::run`] returns for `case`, in order, known
    /// before it runs. The results header is the union of these over all
    /// grid points (in expansion order), so it is the same for every shard
    /// and whichever cases fail.
    fn columns(&self, case: &Case) -> Vec<String>;

    /// The columns worth printing in the summary table at the end of a
    /// sweep (default: all of them).
    fn headline_columns(&self, case: &Case) -> Vec<String> {
        self.columns(case)
    }

    /// Runs one case; writes its MCAP to `mcap` when given (atomically: see
    /// [`McapRequest::path`]). Returns the case's flat result row.
    fn run(&self, case: &Case, mcap: Option<&McapRequest>) -> Result<CaseRow, crate::Error>;
}
