//! The design envelope of every variant of a grid (issue 17): for each grid
//! point (a variant: span, pier, load, roughness…), the intervals of one
//! searched scalar key (`train.speed_kmh`) in which every judged index of
//! the coupled run holds its limit (`sweep::envelope::search`), written to
//! `envelope.csv` / `envelope.jsonl` (`docs/sweeps.md`, *Design envelopes*).
//!
//! One realisation per evaluation: with random roughness the envelope is
//! that of the grid point's irregularity seed, not a quantile over seeds
//! (stated in the output).

use crate::case::{Case, CaseError, Validator};
use crate::sweep::RowValue;
use crate::sweep::envelope::{Boundary, Envelope, Evaluation, SearchRange, search};
use crate::sweep::results::{Cell, ResultsWriter};
use crate::sweep::{Grid, SweepError};
use rayon::prelude::*;

/// The envelope of one variant (grid point).
#[derive(Debug, Clone)]
pub struct VariantEnvelope {
    /// Grid point index.
    pub index: usize,
    /// The search, or why a run of it failed (a diverging run stops the
    /// variant's search; the other variants go on).
    pub envelope: Result<Envelope, String>,
}

/// A search checked against its grid ([`Search::checked`]): what
/// [`envelopes`] runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// The searched key path.
    pub key: String,
    /// Its range and resolution.
    pub range: SearchRange,
}

impl Search {
    /// Checks a search before anything runs: every grid point is a valid
    /// case (`Grid::validate`), `key` is not an axis of `grid`, and the base
    /// case with `key = range.lo` is valid (the key exists and takes a
    /// number).
    pub fn checked(grid: &Grid, key: &str, range: SearchRange) -> Result<Search, SweepError> {
        check_search(grid, key, &range)?;
        Ok(Search {
            key: key.to_string(),
            range,
        })
    }
}

fn check_search(grid: &Grid, key: &str, range: &SearchRange) -> Result<(), SweepError> {
    grid.validate()?;
    let v = Validator::new(grid.label());
    if let Some(a) = grid.axes().iter().find(|a| a.key == key) {
        return Err(v
            .error(
                "--search",
                key,
                format!(
                    "is an axis of the grid ({} values): the searched key varies within each variant; remove the axis or search another key",
                    a.values.len()
                ),
            )
            .into());
    }
    grid.base()
        .with_overrides([(key, toml::Value::Float(range.lo))])
        .map_err(SweepError::from)?;
    Ok(())
}

/// Runs `s` (checked against `grid`) for every grid point, on `jobs`
/// threads (0: all cores); variants in grid order, whatever `jobs`.
pub fn envelopes(grid: &Grid, s: &Search, jobs: usize) -> Result<Vec<VariantEnvelope>, SweepError> {
    let (key, range) = (s.key.as_str(), s.range);
    let (_, pool) = crate::sweep::build_pool(jobs)?;
    let out = pool.install(|| {
        (0..grid.len())
            .into_par_iter()
            .map(|k| -> Result<VariantEnvelope, SweepError> {
                let case = grid.case(k)?;
                let envelope =
                    search(range, |x| evaluate(&case, key, x)).map_err(|e| e.to_string());
                Ok(VariantEnvelope { index: k, envelope })
            })
            .collect::<Result<Vec<_>, _>>()
    })?;
    Ok(out)
}

/// One coupled run of `case` with `key = x`: the margins of its indices.
fn evaluate(case: &Case, key: &str, x: f64) -> Result<Evaluation, crate::Error> {
    let c = case
        .with_overrides([(key, toml::Value::Float(x))])
        .map_err(|e: CaseError| crate::Error::from(e))?;
    let out = super::job::run_case(&c, None)?;
    Ok(Evaluation::from_indices(&out.summary.indices))
}

/// The columns of `envelope.csv`: `variant`, the grid's axes, then
/// [`ENVELOPE_COLUMNS`].
pub fn header(grid: &Grid) -> Vec<String> {
    let mut h = vec!["variant".to_string()];
    h.extend(grid.axes().iter().map(|a| a.key.clone()));
    h.extend(ENVELOPE_COLUMNS.iter().map(|c| c.to_string()));
    h
}

/// The envelope columns of a row, one row per passing interval.
pub const ENVELOPE_COLUMNS: [&str; 10] = [
    "interval",
    "from",
    "from_governing",
    "to",
    "to_governing",
    "to_failing_value",
    "to_margin",
    "runs",
    "status",
    "error",
];

/// The rows of one variant: one per passing interval, or one with empty
/// bounds and status `none-passes` (or `failed` with the error).
fn rows(grid: &Grid, v: &VariantEnvelope) -> Vec<Vec<Cell>> {
    let num = |x: f64| Cell::value(&RowValue::Number(x));
    let missing = || Cell::value(&RowValue::Missing);
    // The cells of a boundary: value, governing index, failing value, margin.
    let bound = |b: &Boundary| match b {
        Boundary::RangeEnd(x) => [num(*x), Cell::text("range-end"), missing(), missing()],
        Boundary::Limit {
            value,
            failing_value,
            governing,
            margin,
        } => [
            num(*value),
            Cell::text(governing),
            num(*failing_value),
            num(*margin),
        ],
    };
    // One row: variant, axes, then ENVELOPE_COLUMNS.
    let row = |interval: Option<usize>,
               bounds: Option<[Cell; 6]>,
               runs: Option<usize>,
               status: &str,
               error: Option<&str>| {
        let mut r = vec![Cell::value(&RowValue::Integer(v.index as i64))];
        r.extend(grid.point(v.index).into_iter().map(Cell::axis));
        r.push(interval.map_or_else(missing, |i| Cell::value(&RowValue::Integer(i as i64))));
        r.extend(bounds.unwrap_or_else(|| std::array::from_fn(|_| missing())));
        r.push(runs.map_or_else(missing, |n| Cell::value(&RowValue::Integer(n as i64))));
        r.push(Cell::text(status));
        r.push(Cell::optional_text(error));
        r
    };
    match &v.envelope {
        Err(e) => vec![row(None, None, None, "failed", Some(e))],
        Ok(env) if env.intervals.is_empty() => {
            vec![row(None, None, Some(env.runs()), "none-passes", None)]
        }
        Ok(env) => env
            .intervals
            .iter()
            .enumerate()
            .map(|(i, iv)| {
                let [from, from_gov, _, _] = bound(&iv.start);
                let [to, to_gov, to_fail, to_margin] = bound(&iv.end);
                let bounds = [from, from_gov, to, to_gov, to_fail, to_margin];
                row(Some(i), Some(bounds), Some(env.runs()), "ok", None)
            })
            .collect(),
    }
}

/// `envelope.csv` and `envelope.jsonl` in `dir` (created if needed),
/// written atomically: every variant's rows in grid order.
pub fn write(
    dir: &std::path::Path,
    grid: &Grid,
    variants: &[VariantEnvelope],
) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
    let mut w = ResultsWriter::create_named(dir, (ENVELOPE_CSV, ENVELOPE_JSONL), header(grid))?;
    for v in variants {
        for r in rows(grid, v) {
            w.row(&r)?;
        }
    }
    w.commit()
}

/// The envelope's CSV file.
pub const ENVELOPE_CSV: &str = "envelope.csv";
/// The same rows as JSON objects, one per line.
pub const ENVELOPE_JSONL: &str = "envelope.jsonl";
