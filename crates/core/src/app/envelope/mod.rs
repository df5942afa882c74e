//! The design envelope of every variant of a grid (issue 17): for each
//! variant (span, pier, load, track quality…), the intervals of one
//! searched scalar key (`train.speed_kmh`) in which every judged index of
//! the coupled run holds its limit (`sweep::envelope::search`), written to
//! `envelope.csv` / `envelope.jsonl` (`docs/sweeps.md`, *Design envelopes*).
//!
//! A grid with sample axes (`statistics_over`, by default the irregularity
//! seeds) is a Monte Carlo: a variant is a group of grid points sharing the
//! other axes, each evaluation runs all its samples and combines them by a
//! [`Criterion`] (the 95 % value of each index by default, or an upper
//! confidence bound of it). Without sample axes every grid point is a
//! variant and an evaluation is one run.

mod journal;

pub use journal::{ENVELOPE_JOURNAL, ENVELOPE_LOCK, EvaluationJournal};

use crate::case::{Case, CaseError, Validator};
use crate::simulate::shared::SharedWork;
use crate::sweep::RowValue;
use crate::sweep::envelope::{
    Boundary, Criterion, CriterionError, Envelope, Evaluation, SearchRange, search,
};
use crate::sweep::results::{Cell, ResultsWriter};
use crate::sweep::{Grid, SweepError};
use rayon::prelude::*;

/// A variant of the grid: the grid points that differ only in the sample
/// axes (one point without sample axes).
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Variant number, in grid order of first points.
    pub index: usize,
    /// Its grid points (the Monte Carlo samples), in grid order.
    pub points: Vec<usize>,
}

/// The envelope of one variant.
#[derive(Debug, Clone)]
pub struct VariantEnvelope {
    /// The variant.
    pub variant: Variant,
    /// The search, or why a run of it failed (a diverging run stops the
    /// variant's search; the other variants go on).
    pub envelope: Result<Envelope, String>,
}

impl VariantEnvelope {
    /// Coupled runs the search used: evaluations × samples (`None` when a
    /// run failed).
    pub fn runs(&self) -> Option<usize> {
        self.envelope
            .as_ref()
            .ok()
            .map(|e| e.runs() * self.variant.points.len())
    }
}

/// A search checked against its grid ([`Search::checked`]): what
/// [`envelopes`] runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// The searched key path.
    pub key: String,
    /// Its range and resolution.
    pub range: SearchRange,
    /// How the samples of an evaluation combine ([`Criterion::Single`]
    /// without sample axes).
    pub criterion: Criterion,
    /// The variants.
    pub variants: Vec<Variant>,
}

/// The default Monte Carlo criterion: the 95 % value of each index.
pub const DEFAULT_QUANTILE: f64 = 0.95;

impl Search {
    /// Checks a search before anything runs: every grid point is a valid
    /// case (`Grid::validate`), `key` is not an axis of `grid`, the base
    /// case with `key = range.lo` is valid (the key exists and takes a
    /// number), and the criterion fits the samples: `quantile` (default
    /// [`DEFAULT_QUANTILE`]) and `confidence` need sample axes, and a
    /// confidence bound needs enough samples per variant.
    pub fn checked(
        grid: &Grid,
        key: &str,
        range: SearchRange,
        quantile: Option<f64>,
        confidence: Option<f64>,
    ) -> Result<Search, SweepError> {
        check_search(grid, key, &range)?;
        let variants = variants(grid);
        let v = Validator::new(grid.label());
        let n = variants.iter().map(|g| g.points.len()).min().unwrap_or(0);
        let criterion = if grid.statistics_over().is_empty() {
            if let Some((flag, x)) = quantile
                .map(|q| ("--quantile", q))
                .or(confidence.map(|c| ("--confidence", c)))
            {
                return Err(v
                    .error(
                        flag,
                        x,
                        "needs Monte Carlo samples: the grid has no sample axis (an `irregularity.seed` axis or `statistics_over`)",
                    )
                    .into());
            }
            Criterion::Single
        } else {
            let p = quantile.unwrap_or(DEFAULT_QUANTILE);
            match confidence {
                None => Criterion::Quantile { p },
                Some(c) => Criterion::Bound { p, confidence: c },
            }
        };
        let criterion = criterion.checked(n).map_err(|e| {
            // A bad quantile level is --quantile's; the rest is --confidence's.
            let (flag, x) = match (&e, confidence) {
                (
                    CriterionError::Level {
                        what: "quantile", ..
                    },
                    _,
                )
                | (_, None) => ("--quantile", quantile.unwrap_or(DEFAULT_QUANTILE)),
                (_, Some(c)) => ("--confidence", c),
            };
            SweepError::from(v.error(flag, x, e.to_string()))
        })?;
        Ok(Search {
            key: key.to_string(),
            range,
            criterion,
            variants,
        })
    }

    /// What identifies the search in its journal: the grid, key, range,
    /// criterion and engine version.
    pub fn journal_header(&self, grid: &Grid) -> serde_json::Value {
        let r = &self.range;
        serde_json::json!({
            "grid_hash": grid.hash(),
            "key": self.key,
            "range": [r.lo.to_bits(), r.hi.to_bits(), r.step.to_bits(), r.tolerance.to_bits()],
            "criterion": self.criterion.to_string(),
            "version": crate::VERSION,
        })
    }
}

/// The variants of `grid`: groups of points sharing every axis but the
/// sample axes, in order of their first point.
pub fn variants(grid: &Grid) -> Vec<Variant> {
    let mut out: Vec<Variant> = Vec::new();
    let mut seen: std::collections::HashMap<String, usize> = Default::default();
    for k in 0..grid.len() {
        let key: Vec<String> = variant_values(grid, k)
            .iter()
            .map(|v| v.to_string())
            .collect();
        let n = out.len();
        let g = *seen.entry(key.join("\u{1f}")).or_insert(n);
        if g == n {
            out.push(Variant {
                index: n,
                points: Vec::new(),
            });
        }
        out[g].points.push(k);
    }
    out
}

/// The axes that tell variants apart (the grid's axes but its sample axes).
pub fn variant_axes(grid: &Grid) -> Vec<String> {
    let over = grid.statistics_over();
    grid.axes()
        .iter()
        .filter(|a| !over.contains(&a.key))
        .map(|a| a.key.clone())
        .collect()
}

/// The values of [`variant_axes`] at grid point `k` (those of its variant).
pub fn variant_values(grid: &Grid, k: usize) -> Vec<&toml::Value> {
    let over = grid.statistics_over();
    grid.axes()
        .iter()
        .zip(grid.point(k))
        .filter(|(a, _)| !over.contains(&a.key))
        .map(|(_, v)| v)
        .collect()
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

/// Runs `s` (checked against `grid`) for every variant on `jobs` threads
/// (0: all cores), the samples of an evaluation in parallel too; variants
/// in grid order and results bit-identical whatever `jobs`. With a
/// `journal`, runs it holds are not made again and new ones are recorded.
pub fn envelopes(
    grid: &Grid,
    s: &Search,
    jobs: usize,
    journal: Option<&EvaluationJournal>,
) -> Result<Vec<VariantEnvelope>, SweepError> {
    let (_, pool) = crate::sweep::build_pool(jobs)?;
    // Every run of the search shares the bridge, modes and static reference
    // of its variant (and profiles of equal seeds).
    let shared = SharedWork::new();
    pool.install(|| {
        s.variants
            .par_iter()
            .map(|variant| -> Result<VariantEnvelope, SweepError> {
                let cases = variant
                    .points
                    .iter()
                    .map(|&k| grid.case(k))
                    .collect::<Result<Vec<_>, _>>()?;
                // A journal error (the disk) stops everything; a run's error
                // only this variant.
                let mut io_error = None;
                let envelope = search(s.range, |x| {
                    evaluate(&cases, &s.key, x, &s.criterion, journal, &shared).map_err(|e| match e
                    {
                        Failure::Run(m) => m,
                        Failure::Journal(e) => {
                            let m = crate::error::error_chain(&e);
                            io_error = Some(e);
                            m
                        }
                    })
                });
                if let Some(e) = io_error {
                    return Err(e);
                }
                Ok(VariantEnvelope {
                    variant: variant.clone(),
                    envelope,
                })
            })
            .collect()
    })
}

/// Why an evaluation did not give margins.
enum Failure {
    /// A run failed (its message).
    Run(String),
    /// The journal could not be written.
    Journal(SweepError),
}

/// The samples of one evaluation with `key = x`, each run (or read from the
/// journal), combined by `criterion`.
fn evaluate(
    cases: &[Case],
    key: &str,
    x: f64,
    criterion: &Criterion,
    journal: Option<&EvaluationJournal>,
    shared: &SharedWork,
) -> Result<Evaluation, Failure> {
    let samples = cases
        .par_iter()
        .map(|case| {
            let c = case
                .with_overrides([(key, toml::Value::Float(x))])
                .map_err(|e: CaseError| Failure::Run(crate::error::error_chain(&e)))?;
            let hash = c.input_hash();
            if let Some(e) = journal.and_then(|j| j.get(&hash)) {
                return Ok(e.clone());
            }
            let out = super::job::run_case_shared(
                &c,
                None,
                Some(shared),
                crate::simulate::record::Histories::ForIndices,
            )
            .map_err(|e| Failure::Run(crate::error::error_chain(&e)))?;
            let e = Evaluation::from_indices(&out.summary.indices);
            if let Some(j) = journal {
                j.record(&hash, &e).map_err(Failure::Journal)?;
            }
            Ok(e)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(criterion.combine(&samples))
}

/// The columns of `envelope.csv`: `variant`, the variant axes (the grid's
/// axes but the sample axes), then [`ENVELOPE_COLUMNS`].
pub fn header(grid: &Grid) -> Vec<String> {
    let mut h = vec!["variant".to_string()];
    h.extend(variant_axes(grid));
    h.extend(ENVELOPE_COLUMNS.iter().map(|c| c.to_string()));
    h
}

/// The envelope columns of a row, one row per passing interval.
pub const ENVELOPE_COLUMNS: [&str; 13] = [
    "interval",
    "from",
    "from_governing",
    "to",
    "to_governing",
    "to_failing_value",
    "to_margin",
    "runs",
    "samples",
    "criterion",
    "confidence",
    "status",
    "error",
];

/// The rows of one variant: one per passing interval, or one with empty
/// bounds and status `none-passes` (or `failed` with the error).
fn rows(grid: &Grid, s: &Search, v: &VariantEnvelope) -> Vec<Vec<Cell>> {
    let num = |x: f64| Cell::value(&RowValue::Number(x));
    let int = |n: usize| Cell::value(&RowValue::Integer(n as i64));
    let missing = || Cell::value(&RowValue::Missing);
    let axes: Vec<Cell> = variant_values(grid, v.variant.points[0])
        .into_iter()
        .map(Cell::axis)
        .collect();
    let samples = v.variant.points.len();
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
    let row =
        |interval: Option<usize>, bounds: Option<[Cell; 6]>, status: &str, error: Option<&str>| {
            let mut r = vec![int(v.variant.index)];
            r.extend(axes.iter().cloned());
            r.push(interval.map_or_else(missing, int));
            r.extend(bounds.unwrap_or_else(|| std::array::from_fn(|_| missing())));
            r.push(v.runs().map_or_else(missing, int));
            r.push(int(samples));
            r.push(Cell::text(&s.criterion.to_string()));
            r.push(s.criterion.confidence(samples).map_or_else(missing, num));
            r.push(Cell::text(status));
            r.push(Cell::optional_text(error));
            r
        };
    match &v.envelope {
        Err(e) => vec![row(None, None, "failed", Some(e))],
        Ok(env) if env.intervals.is_empty() => vec![row(None, None, "none-passes", None)],
        Ok(env) => env
            .intervals
            .iter()
            .enumerate()
            .map(|(i, iv)| {
                let [from, from_gov, _, _] = bound(&iv.start);
                let [to, to_gov, to_fail, to_margin] = bound(&iv.end);
                let bounds = [from, from_gov, to, to_gov, to_fail, to_margin];
                row(Some(i), Some(bounds), "ok", None)
            })
            .collect(),
    }
}

/// The rows of `envelope.jsonl` as JSON values (one per [`header`]
/// column), every variant's rows in grid order — what the Python
/// `envelope()` returns.
pub fn json_rows(
    grid: &Grid,
    s: &Search,
    variants: &[VariantEnvelope],
) -> Vec<Vec<serde_json::Value>> {
    variants
        .iter()
        .flat_map(|v| rows(grid, s, v))
        .map(|r| r.into_iter().map(|c| c.json).collect())
        .collect()
}

/// `envelope.csv` and `envelope.jsonl` in `dir` (created if needed),
/// written atomically: every variant's rows in grid order.
pub fn write(
    dir: &std::path::Path,
    grid: &Grid,
    s: &Search,
    variants: &[VariantEnvelope],
) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
    let mut w = ResultsWriter::create_named(dir, (ENVELOPE_CSV, ENVELOPE_JSONL), header(grid))?;
    for v in variants {
        for r in rows(grid, s, v) {
            w.row(&r)?;
        }
    }
    w.commit()
}

/// The envelope's CSV file.
pub const ENVELOPE_CSV: &str = "envelope.csv";
/// The same rows as JSON objects, one per line.
pub const ENVELOPE_JSONL: &str = "envelope.jsonl";
